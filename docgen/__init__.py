"""Documentation generated from the code at ``mkdocs build`` time (hook: :mod:`docgen.hook`).

:mod:`docgen.keys` reads every scenario, aircraft and agent-config key from the pydantic models and the
``AgentConfig`` dataclass, :mod:`docgen.flags` every flag from the commands' argparse parsers, and
:mod:`docgen.pages` renders them as Markdown pages, so the reference cannot drift from the code.
Not part of the installed package.
"""
