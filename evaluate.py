"""Evaluate a policy from a checkout: ``python evaluate.py --help`` (installed: ``redcrl-evaluate``).

The command lives in :mod:`redcrl_jsbsim.commands.evaluate`.
"""

import sys

from redcrl_jsbsim.commands.evaluate import main

if __name__ == "__main__":
    sys.exit(main())
