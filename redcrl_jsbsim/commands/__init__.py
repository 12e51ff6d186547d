"""The command-line programs: ``redcrl-train`` (train.py), ``redcrl-evaluate`` (evaluate.py).

Each module has ``build_parser()`` and ``main(argv) -> exit status``; the top-level
``train.py`` / ``evaluate.py`` of a checkout and the console scripts of an
installed package both call ``main``. ``redcrl-replay`` is :mod:`redcrl_jsbsim.playback`.
"""
