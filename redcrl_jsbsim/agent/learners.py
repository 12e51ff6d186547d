"""The update rules an agent learns with, by ``AgentConfig.learner``: :class:`~redcrl_jsbsim.agent.learner.Learner`
classes, each building itself and its networks with ``build(config, obs_dim, act_dim, device, seed)``."""

from __future__ import annotations

from redcrl_jsbsim.agent.config import LearnerKind
from redcrl_jsbsim.agent.learner import Learner
from redcrl_jsbsim.agent.registry import Registry
from redcrl_jsbsim.agent.sac import SAC
from redcrl_jsbsim.agent.td3 import TD3

LEARNERS: Registry[type[Learner]] = Registry("learner", LearnerKind)
LEARNERS.add("td3", TD3)
LEARNERS.add("sac", SAC)
