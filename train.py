"""Train an agent from a checkout: ``python train.py --help`` (installed: ``redcrl-train``).

The command lives in :mod:`redcrl_jsbsim.commands.train`.
"""

import sys

from redcrl_jsbsim.commands.train import main

if __name__ == "__main__":
    sys.exit(main())
