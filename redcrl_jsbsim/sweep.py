"""``python -m redcrl_jsbsim.sweep``: a whole comparison in one command (see redcrl_jsbsim.commands.sweep)."""

from redcrl_jsbsim.commands.sweep import cli, main  # noqa: F401 (main: for callers that import the module)

if __name__ == "__main__":
    cli()
