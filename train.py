"""Train an agent from a checkout: ``python train.py --help`` (installed: ``redcrl-train``).

The command lives in :mod:`redcrl_jsbsim.commands.train`.
"""

from redcrl_jsbsim.commands.train import cli, main  # noqa: F401 (main: for callers that import the script)

if __name__ == "__main__":
    cli()
