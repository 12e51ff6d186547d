"""Experiments over runs and policies: the paper's metrics, report tables, plots, the comparison of runs,
evaluation along one axis (threat count or a scenario key), and launching training runs locally or on Ray.

The top of three layers: imports :mod:`redcrl_jsbsim.training` and :mod:`redcrl_jsbsim.episodes`."""
