"""Training a learner: the :class:`~redcrl_jsbsim.training.training.Trainer` and its update schedule
(in process or fed by rollout workers), the run directory with resume checks, the training log (CSV rows,
TensorBoard scalars), warm starts and validation during training.

Imports :mod:`redcrl_jsbsim.episodes`; :mod:`redcrl_jsbsim.experiments` imports it."""
