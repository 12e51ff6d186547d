"""redcrl-jsbsim: a JSBSim fixed-wing guidance harness for reinforcement learning.

Importing the package registers the Gymnasium environment ``redcrl_jsbsim/LRGDE-v0``
(the env module itself loads only when an env is made).
"""

from __future__ import annotations

__version__ = "0.2.0"
ENV_ID = "redcrl_jsbsim/LRGDE-v0"


def register_envs() -> None:
    """Register the envs with Gymnasium once (safe to call again)."""
    from gymnasium.envs.registration import register, registry

    if ENV_ID not in registry:
        register(id=ENV_ID, entry_point="redcrl_jsbsim.env.lrgde:LRGDEEnv")


register_envs()


def load_policy(path, device="cpu"):
    """A trained policy from a policy file (``policies/*.pt``) or a run's checkpoint, with ``reset()`` and
    ``act(obs, info)``; see :mod:`redcrl_jsbsim.policy` (imported on first use: torch is heavy)."""
    from redcrl_jsbsim.policy import load_policy as _load

    return _load(path, device)
