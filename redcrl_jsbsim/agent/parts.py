"""Config -> parts: the registries that map AgentConfig's replay, noise, curriculum and lambda-mode names
onto the constructors of those parts."""

from __future__ import annotations

from collections.abc import Callable

from redcrl_jsbsim.agent.config import AgentConfig, CurriculumKind, LambdaMode, NoiseKind, ReplayKind
from redcrl_jsbsim.agent.curriculum import DetectionCurriculum
from redcrl_jsbsim.agent.noise import (DecayingGaussianNoise, DecayingOUNoise, ExplorationNoise, GaussianNoise,
                                      OrnsteinUhlenbeckNoise)
from redcrl_jsbsim.agent.registry import Registry
from redcrl_jsbsim.agent.replay import MFTEReplay, PrioritizedReplay, SequenceReplay
from redcrl_jsbsim.scenario import Scenario

#: ``(config, obs_dim, act_dim) -> buffer`` by ``AgentConfig.replay``.
REPLAYS: Registry[Callable[[AgentConfig, int, int], SequenceReplay]] = Registry("replay", ReplayKind)
#: ``(config, act_dim) -> noise`` by ``AgentConfig.noise``.
NOISES: Registry[Callable[[AgentConfig, int], ExplorationNoise]] = Registry("noise", NoiseKind)
#: ``(config, scenario) -> curriculum`` by ``AgentConfig.curriculum``.
CURRICULA: Registry[Callable[[AgentConfig, Scenario], DetectionCurriculum]] = Registry("curriculum", CurriculumKind)
#: ``(config, curriculum) -> MFTE's lambda`` by ``AgentConfig.mfte_lambda_mode``.
LAMBDA_MODES: Registry[Callable[[AgentConfig, DetectionCurriculum], float]] = Registry("mfte_lambda_mode", LambdaMode)


def _sizes(config: AgentConfig, obs_dim: int, act_dim: int) -> dict:
    return {"capacity": config.buffer_size, "obs_dim": obs_dim, "act_dim": act_dim, "history": config.window,
            "n_step": config.n_step, "gamma": config.gamma}


def _priorities(config: AgentConfig) -> dict:
    return {"alpha": config.priority_exponent, "beta0": config.beta0, "beta_increment": config.beta_increment}


REPLAYS.add("uniform", lambda c, obs, act: SequenceReplay(**_sizes(c, obs, act)))
REPLAYS.add("prioritized", lambda c, obs, act: PrioritizedReplay(**_sizes(c, obs, act), **_priorities(c)))
REPLAYS.add("mfte", lambda c, obs, act: MFTEReplay(**_sizes(c, obs, act), **_priorities(c), weights=c.mfte_weights,
                                                   k1=c.mfte_k1, k2=c.mfte_k2, curriculum_factor=c.mfte_lambda))
NOISES.add("gaussian", lambda c, act: GaussianNoise(act, c.noise_sigma))
NOISES.add("ou", lambda c, act: OrnsteinUhlenbeckNoise(act, c.noise_sigma, c.ou_theta))
NOISES.add("adaptive_ou", lambda c, act: DecayingOUNoise(act, c.noise_sigma, c.ou_theta, c.noise_sigma_min,
                                                         c.noise_decay, c.noise_reset_every))
NOISES.add("adaptive_gaussian", lambda c, act: DecayingGaussianNoise(act, c.noise_sigma, c.noise_sigma_min,
                                                                     c.noise_decay, c.noise_reset_every))
# ADT over the scenario's ``curriculum`` range (one stage = its own R_det), or its own R_det throughout.
CURRICULA.add("adt", lambda c, sc: DetectionCurriculum(sc.curriculum.r_det_min_m, sc.curriculum.r_det_max_m,
                                                       sc.curriculum.n_stages, c.dsr_window, c.csr)
              if sc.curriculum.n_stages > 1 else DetectionCurriculum.fixed(sc.r_det_m, c.dsr_window, c.csr))
CURRICULA.add("fixed", lambda c, sc: DetectionCurriculum.fixed(sc.r_det_m, c.dsr_window, c.csr))
# constant: ``mfte_lambda``; stage: linear in the stage difficulty f(g_i), ``mfte_lambda`` at the first stage to
# ``mfte_lambda_final`` at the last.
LAMBDA_MODES.add("constant", lambda c, cur: c.mfte_lambda)
LAMBDA_MODES.add("stage", lambda c, cur: c.mfte_lambda + cur.difficulty * (c.mfte_lambda_final - c.mfte_lambda))


def build_replay(config: AgentConfig, obs_dim: int, act_dim: int) -> SequenceReplay:
    """The sampler ``config.replay`` names, holding windows of ``config.window`` steps, summing ``n_step`` returns."""
    return REPLAYS.get(config.replay)(config, obs_dim, act_dim)


def build_noise(config: AgentConfig, act_dim: int) -> ExplorationNoise:
    """The exploration process ``config.noise`` names."""
    return NOISES.get(config.noise)(config, act_dim)


def build_curriculum(config: AgentConfig, scenario: Scenario | None) -> DetectionCurriculum:
    """The R_det schedule ``config.curriculum`` names over ``scenario``; without one (a plain Gymnasium env) a
    single fixed stage (its R_det, 1 m, is never handed to the env)."""
    if scenario is None:
        return DetectionCurriculum.fixed(1.0, config.dsr_window, config.csr)
    return CURRICULA.get(config.curriculum)(config, scenario)


def curriculum_factor(config: AgentConfig, curriculum: DetectionCurriculum) -> float:
    """MFTE's lambda at the curriculum's current stage, as ``config.mfte_lambda_mode`` computes it."""
    return LAMBDA_MODES.get(config.mfte_lambda_mode)(config, curriculum)
