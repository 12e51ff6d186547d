"""Config -> parts: the one place that maps AgentConfig fields onto replay, noise and curriculum constructors."""

from __future__ import annotations

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.agent.curriculum import DetectionCurriculum
from redcrl_jsbsim.agent.noise import (DecayingGaussianNoise, DecayingOUNoise, ExplorationNoise, GaussianNoise,
                                      OrnsteinUhlenbeckNoise)
from redcrl_jsbsim.agent.replay import MFTEReplay, PrioritizedReplay, SequenceReplay
from redcrl_jsbsim.scenario import Scenario


def build_replay(config: AgentConfig, obs_dim: int, act_dim: int) -> SequenceReplay:
    """The sampler ``config.replay`` names, holding windows of ``config.window`` steps, summing ``n_step`` returns."""
    args = (config.buffer_size, obs_dim, act_dim, config.window)
    returns = {"n_step": config.n_step, "gamma": config.gamma}
    if config.replay == "uniform":
        return SequenceReplay(*args, **returns)
    if config.replay == "prioritized":
        return PrioritizedReplay(*args, alpha=config.alpha, beta0=config.beta0, beta_increment=config.beta_increment,
                                 **returns)
    return MFTEReplay(*args, alpha=config.alpha, beta0=config.beta0, beta_increment=config.beta_increment,
                      weights=config.mfte_weights, k1=config.mfte_k1, k2=config.mfte_k2,
                      curriculum_factor=config.mfte_lambda, **returns)


def build_noise(config: AgentConfig, act_dim: int) -> ExplorationNoise:
    """The exploration process ``config.noise`` names."""
    if config.noise == "gaussian":
        return GaussianNoise(act_dim, config.noise_sigma)
    if config.noise == "ou":
        return OrnsteinUhlenbeckNoise(act_dim, config.noise_sigma, config.ou_theta)
    if config.noise == "adaptive_ou":
        return DecayingOUNoise(act_dim, config.noise_sigma, config.ou_theta, config.noise_sigma_min, config.noise_decay,
                               config.noise_reset_every)
    return DecayingGaussianNoise(act_dim, config.noise_sigma, config.noise_sigma_min, config.noise_decay,
                                 config.noise_reset_every)


def build_curriculum(config: AgentConfig, scenario: Scenario) -> DetectionCurriculum:
    """ADT over the scenario's ``curriculum`` range, or its own R_det throughout (``fixed``)."""
    cur = scenario.curriculum
    if config.curriculum == "fixed" or cur.n_stages == 1:
        return DetectionCurriculum.fixed(scenario.r_det_m, config.dsr_window, config.csr)
    return DetectionCurriculum(cur.r_det_min_m, cur.r_det_max_m, cur.n_stages, config.dsr_window, config.csr)


def curriculum_factor(config: AgentConfig, curriculum: DetectionCurriculum) -> float:
    """MFTE's lambda at the curriculum's current stage: ``mfte_lambda`` (constant), or with ``stage`` linear in
    the stage difficulty f(g_i) from ``mfte_lambda`` at the first stage to ``mfte_lambda_final`` at the last."""
    if config.mfte_lambda_mode == "constant":
        return config.mfte_lambda
    return config.mfte_lambda + curriculum.difficulty * (config.mfte_lambda_final - config.mfte_lambda)
