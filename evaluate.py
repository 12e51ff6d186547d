"""Evaluate a policy from a checkout: ``python evaluate.py --help`` (installed: ``redcrl-evaluate``).

The command lives in :mod:`redcrl_jsbsim.commands.evaluate`.
"""

from redcrl_jsbsim.commands.evaluate import cli, main  # noqa: F401 (main: for callers that import the script)

if __name__ == "__main__":
    cli()
