"""``python -m redcrl_jsbsim.sweep``: a whole comparison in one command (see redcrl_jsbsim.commands.sweep)."""

import sys

from redcrl_jsbsim.commands.sweep import main

if __name__ == "__main__":
    sys.exit(main())
