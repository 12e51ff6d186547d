"""Every hyper-parameter of an agent and its training loop, in one documented dataclass.

The defaults are the project's CPU-sized REDCRL (measured on a 2-core machine,
see ``bench/agent.py`` and docs/benchmarks.md); the presets in :mod:`redcrl_jsbsim.agent.presets`
override the fields that make each baseline, and ``configs/paper.yaml`` holds the
authors' reference values. YAML/JSON config files and CLI flags are applied with
:func:`apply_overrides`, which rejects unknown fields and wrong types with a
:class:`~redcrl_jsbsim.errors.ConfigError`.
"""

from __future__ import annotations

import dataclasses
import os
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.validate import is_real

LearnerKind = Literal["td3", "sac"]
NetworkKind = Literal["mlp", "lstm", "blpn"]
ReplayKind = Literal["uniform", "prioritized", "mfte"]
CurriculumKind = Literal["adt", "fixed"]
NoiseKind = Literal["gaussian", "ou", "adaptive_gaussian", "adaptive_ou"]
LossKind = Literal["mse", "huber"]
StageSwitchKind = Literal["keep", "relabel", "retire"]
LambdaMode = Literal["constant", "stage"]
OptimizerKind = Literal["adam", "adamw"]


@dataclass
class AgentConfig:
    """Hyper-parameters. Paper/authors' value in brackets where it differs."""

    algo: str = "redcrl"
    """Preset name this configuration was built from (recorded in checkpoints)."""

    # --- networks -------------------------------------------------------------------
    network: NetworkKind = "blpn"
    """mlp: current observation only; lstm: one-way LSTM over (o, a_prev); blpn: Bi-LSTM over (o2, a_prev) + dense o1."""
    history_len: int = 10
    """N_o, steps in the history window of recurrent networks; MLP networks always see 1 (see ``window``) [15]."""
    o1_dim: int = 3
    """Leading observation entries that are the UAV's own state (o1 = obs[:3]), fed only at the current step."""
    hidden: tuple[int, ...] = (128, 128)
    """Fully connected layers: the whole MLP, or the middle block after a recurrent input block [4 x 256]."""
    lstm_hidden: int = 32
    """Units per LSTM direction [128]."""
    actor_lstm_layers: int = 1
    """Stacked LSTM layers in the actor [2]."""
    critic_lstm_layers: int = 1
    """Stacked LSTM layers in each critic [4]."""
    o1_hidden: int = 32
    """Width of BLPN's dense o1 branch."""

    # --- update rule (TD3; DDPG/RDPG = one critic, no delay, no smoothing) --------------
    learner: LearnerKind = "td3"
    """The update rule (:data:`~redcrl_jsbsim.agent.learners.LEARNERS`): td3 (DDPG with ``n_critics: 1``) or sac
    (soft actor-critic, :mod:`redcrl_jsbsim.agent.sac`; docs/guide/sac.md)."""
    init_temperature: float = 0.1
    """SAC: the entropy temperature at the start (learned from there towards entropy -act_dim)."""
    lr_temperature: float = 3e-4
    """SAC: learning rate of the log-temperature."""
    n_critics: int = 2
    """2 = clipped double-Q (TD3); 1 = a single critic (DDPG)."""
    policy_delay: int = 2
    """Critic updates per actor and target update (d)."""
    target_noise: float = 0.1
    """Std of the Gaussian added to the target action (target policy smoothing); 0 disables."""
    target_noise_clip: float = 0.2
    """The target smoothing noise is clipped to +-this."""
    gamma: float | None = 0.99
    """Discount per decision: 0.99 is a 10 s horizon at 0.1 s decisions, about the time a turn around a threat
    takes. None = the scenario's ``reward.gamma``, the one that keeps its potential shaping policy-invariant
    (gamma Phi(s') - Phi(s) telescopes only under the same gamma) [0.9]."""
    n_step: int = 10
    """Steps summed into each TD target's reward before bootstrapping (1 = TD3 as published) [1]. 10 (1 s):
    a crash's cost reaches the decisions that could have avoided it ten times faster (docs/defaults.md)."""
    tau: float = 0.01
    """Soft target update rate."""
    lr_actor: float = 3e-4
    """Actor learning rate [1e-5]."""
    lr_critic: float = 1e-3
    """Critic learning rate [1e-4]."""
    optimizer: OptimizerKind = "adam"
    """adam, or adamw (with amsgrad and weight_decay) [adamw]."""
    weight_decay: float = 0.0
    """AdamW weight decay [0.01]."""
    amsgrad: bool = False
    """AMSGrad variant of Adam(W) [True]."""
    loss: LossKind = "mse"
    """Critic loss on the importance-weighted TD error."""
    preact_penalty: float = 1e-2
    """Weight of mean(z^2) on the actor's pre-tanh output in the actor loss: keeps it out of saturation; 0 disables [0]."""
    max_grad_norm: float = 10.0
    """Gradient norm clip for actor and critics; 0 disables [0]."""
    grad_clip_value: float = 0.0
    """Clip every gradient element to +-this before the norm clip (``clip_grad_value_``); 0 disables [100]."""
    batch_size: int = 64
    """Transitions per update [512]; at most ``buffer_size``. 64: a BLPN update takes ~14 ms at 64 and ~18 ms at
    128 on this CPU."""

    # --- replay ---------------------------------------------------------------------
    replay: ReplayKind = "mfte"
    """uniform, prioritized (|TD| priorities, PER) or mfte (learning value + diversity + intrinsic value)."""
    buffer_size: int = 1_000_000
    """Transitions kept in the replay buffer; at most what fits in half of the machine's memory at
    ``REPLAY_BYTES_PER_STEP`` (256) bytes a step [100000]. 10**6 keeps every transition of a 15-minute run, so the
    early stage's episodes and threat hits stay in it (at 10**5 they were gone after 150-250 episodes and the
    validations swung; docs/defaults.md). MFTE's re-scoring cost grows with what is stored."""
    priority_exponent: float = 0.3
    """alpha of prioritized replay, P(i) = p_i^alpha / sum p^alpha (read from the old key ``alpha`` too,
    :data:`RENAMED`)."""
    beta0: float = 1.0
    """Initial importance-sampling exponent, annealed to 1 [0.1]. 1: the sampling bias is corrected from the
    first update. At an update every 4 steps the authors' 0.1 reaches 1 only after ~60 episodes, and until
    then MFTE's skew steered REDCRL into long orbits (docs/defaults.md)."""
    beta_increment: float = 1e-4
    """Added to beta after each sample() call."""
    mfte_weights: tuple[float, float, float] = (1 / 3, 1 / 3, 1 / 3)
    """(w_LV, w_DV, w_IV) of the MFTE priority."""
    mfte_k1: float = 1.0
    """Slope of the learning value below lambda."""
    mfte_k2: float = 1.0
    """Slope of the learning value above lambda."""
    mfte_lambda: float = 0.5
    """Curriculum factor lambda: the |TD| at which the learning value peaks (at the first ADT stage with
    ``mfte_lambda_mode: stage``)."""
    mfte_lambda_mode: LambdaMode = "constant"
    """constant: lambda = ``mfte_lambda`` throughout (the authors' code); stage: lambda follows the ADT stage, the
    paper's "curriculum factor that indicates the learning stages": mfte_lambda + f(g_i) (mfte_lambda_final -
    mfte_lambda), f(g_i) the stage difficulty (0 first, 1 last; 1 without a curriculum). docs/guide/agents.md."""
    mfte_lambda_final: float = 2.0
    """lambda at the last ADT stage with ``mfte_lambda_mode: stage``. 2: in REDCRL checkpoints on lrgde_quick
    crash steps (|TD| ~ 1..5, median of all ~ 0.2) are then drawn at 0.89..0.95x the uniform rate, against
    0.75..0.87x at 0.5 (docs/guide/agents.md, "AMFER at a stage switch")."""
    rescore_every: int = 1000
    """Updates between re-scoring every stored transition's TD error (MFTE); 0 disables."""

    # --- curriculum -----------------------------------------------------------------
    curriculum: CurriculumKind = "adt"
    """adt: R_det stages from the scenario's ``curriculum`` section (easy, large) down to its own R_det; fixed: always its own."""
    csr: float = 0.8
    """Converged success rate: DSR threshold that moves ADT to the next subtask and defines LT."""
    dsr_window: int = 50
    """N_DSR, episodes in the DSR window."""
    stage_switch: StageSwitchKind = "keep"
    """What happens to stored successes farther from the target than the new R_det after an ADT switch: keep
    (the paper), relabel (no longer terminal, success bonus removed: they bootstrap) or retire (no longer
    sampled, with the n_step - 1 steps whose returns reach them). agent/replay/stage_switch.py; docs/guide/agents.md."""

    # --- exploration ----------------------------------------------------------------
    noise: NoiseKind = "adaptive_ou"
    """Exploration noise added to the actor's action while training [adaptive_gaussian]. Correlated: the n_z
    autopilot settles in about 2.5 s, so independent per-step noise averages out before it moves the path."""
    noise_sigma: float = 0.1
    """Initial std (Gaussian, adaptive Gaussian) or the OU step sigma (stationary std sigma / sqrt(theta (2 - theta)),
    0.32 at the defaults) [1.0]."""
    noise_sigma_min: float = 0.05
    """Floor of the adaptive (Gaussian or OU) sigma [0.01]. At 0.05 (reached after 70 episodes at the defaults) a
    run keeps exploring after LT; on three seeds it beat 0.01 by 5 to 10 points, on all eight it is a wash
    (docs/results)."""
    noise_decay: float = 1.01
    """Adaptive noises: sigma /= this after every episode [1.001]."""
    noise_reset_every: int = 0
    """Adaptive noises: sigma restarts from ``noise_sigma`` every this many episodes; 0 = never [200]."""
    ou_theta: float = 0.05
    """OU mean-reversion rate per step: the correlation time is about 1/theta decisions (2 s at the default)."""

    # --- training loop --------------------------------------------------------------
    update_every: int = 4
    """k: env steps between updates [not given]. 4 keeps a REDCRL episode of 500 decisions near 2 s of CPU."""
    updates_per_step: int = 1
    """Updates made each time an update is due."""
    learning_starts: int = 1000
    """Env steps collected before the first update."""
    checkpoint_every: int = 25
    """Episodes between checkpoints (one is also written at the end and on Ctrl-C)."""
    sync_every: int = 50
    """With rollout workers (train.py --workers N): learner updates between sending the workers new acting
    weights (each episode records the version that acted in episodes.csv). Unused in-process."""
    torch_threads: int = 1
    """torch.set_num_threads on CPU: small networks are fastest single-threaded and leave a core to JSBSim."""

    # --- validation, best policy, early stopping (training/validation.py; docs/guide/validation.md) -----------
    validate_every: int = 20
    """Training episodes between validations (0 = off): the acting actor, without exploration noise, plays
    ``validation_episodes`` episodes at the scenario's own R_det; the result is applied ``validate_every``
    episodes later (timing never changes a run), and the best one is kept as ckpt/best.pt."""
    validation_episodes: int = 50
    """Episodes per validation, seeds ``validation_seed`` .. ``validation_seed + validation_episodes - 1``."""
    validation_seed: int = 3000
    """First validation seed; every validation seed lies in :data:`VALIDATION_SEEDS` (3000..3999), which no
    other stream uses."""
    early_stop_sr: float | None = None
    """Stop the run once a validation's SR reaches this (None = never)."""
    patience: int = 0
    """Stop the run after this many validations in a row without a new best (0 = never)."""
    actor_ema_tau: float = 0.0
    """Polyak rate of an averaged (EMA) actor, updated after every actor step: ema <- (1 - tau) ema + tau actor;
    when on it is the actor of validation, policy export and evaluation (training still acts with the
    online actor). 0 = off."""
    reselect_top: int = 3
    """At the end of the run the snapshots of this many best validations (kept as ckpt/candidates/) play again on
    fresh seeds, ``reselect_episodes`` on the training scenario and ``reselect_scenario_episodes`` on each of
    ``reselect_scenarios``; the one with the highest mean SR over these scenarios becomes the best policy
    (ties: the better first-stage validation). Re-validating removes the winner's curse of picking the best of
    many validations, and the second scenario selects for transfer. 0 = off (the best validation is kept)."""
    reselect_episodes: int = 100
    """Re-validation episodes per candidate on the training scenario, seeds ``reselect_seed`` ..."""
    reselect_scenarios: tuple[str, ...] = ("lrgde_default",)
    """Further scenarios (names or files) each candidate plays at the end; () = the training scenario only."""
    reselect_scenario_episodes: int = 30
    """Re-validation episodes per candidate on each of ``reselect_scenarios``, seeds ``reselect_seed`` ..."""
    reselect_seed: int = 3500
    """First re-validation seed: inside 3000..3999 and apart from the validation seeds."""
    mix_scenarios: tuple[str, ...] = ("lrgde_quick_wide",)
    """Scenarios (names or files; same aircraft and rates as the training scenario) that a share ``mix_share``
    of the training episodes plays on, picked by each episode's env seed; validation, tests and the curriculum's
    R_det are the run's own. The default launches lrgde_quick's task like lrgde_default: farther, faster, higher,
    wider headings. LRGDE only (a plain Gymnasium env has no scenarios)."""
    mix_share: float = 0.3
    """Share of training episodes played on ``mix_scenarios`` (0 = the training scenario only)."""
    demo_episodes: int = 0
    """Demonstrations in the replay: before a new run's first episode the scripted guidance flies this many
    episodes (launches as in training, the mix included; R_det the curriculum's stages in turn) and every step
    goes into the replay; they are not training episodes (no curriculum outcome, no env steps counted, no
    updates). 0 = off (the paper's method). training/demonstrations.py."""
    late_lr_factor: float = 1.0
    """From LT on (the first episode whose DSR against the final R_det reaches ``csr``) the actor and the critics
    learn at this times ``lr_actor`` and ``lr_critic`` (smaller steps once the task is learned). 1 = the same
    rates throughout."""

    time_cost: float = 0.0
    """A cost per decision c taken off every reward the learner stores (its own, its workers' and the
    demonstrations' steps): an episode that circles until the time limit then costs about c / (1 - gamma), where
    the paper's reward charges it little. A terminated step that is not a success also pays c gamma / (1 - gamma),
    the cost of the time it leaves, so that leaving the zone or hitting a threat is never a way to stop paying.
    The env's reward, the returns in episodes.csv and every metric stay the paper's. 0 = off (the paper's
    method)."""

    @property
    def window(self) -> int:
        """Steps per stored/acted window: N_o for recurrent networks, 1 for MLPs (they read the current step only)."""
        return 1 if self.network == "mlp" else self.history_len

    def to_dict(self) -> dict[str, Any]:
        """Plain types only (tuples as lists): safe for YAML, JSON and weights_only checkpoints."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}


_HINTS = typing.get_type_hints(AgentConfig)


def _coerce(source: str | Path | None, name: str, value: Any) -> Any:
    """Check one override against the field's declared type; ints may stand for floats."""
    hint = _HINTS[name]
    args = typing.get_args(hint)
    if type(None) in args:  # "X | None": None, or a valid X
        if value is None:
            return None
        hint = next(a for a in args if a is not type(None))
    origin = typing.get_origin(hint)
    if origin is Literal:
        allowed = typing.get_args(hint)
        if value not in allowed:
            raise ConfigError(source, name, f"one of {', '.join(map(str, allowed))}, got {value!r}")
        return value
    if origin is tuple:
        args = typing.get_args(hint)
        if not isinstance(value, (list, tuple)) or (args[-1] is not Ellipsis and len(value) != len(args)):
            n = "a list of numbers" if args[-1] is Ellipsis else f"a list of {len(args)} numbers"
            raise ConfigError(source, name, f"{n}, got {value!r}")
        element = args[0]
        return tuple(_scalar(source, f"{name}[{i}]", element, v) for i, v in enumerate(value))
    return _scalar(source, name, hint, value)


def _scalar(source: str | Path | None, name: str, kind: type, value: Any) -> Any:
    if kind is bool:
        if isinstance(value, bool):
            return value
    elif kind is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif kind is float:
        if is_real(value):
            return float(value)
        if isinstance(value, float):
            raise ConfigError(source, name, f"a finite number, got {value!r}")
    elif kind is str:
        if isinstance(value, str):
            return value
    what = {bool: "true or false", int: "an integer", float: "a number", str: "a text"}.get(kind, kind.__name__)
    raise ConfigError(source, name, f"{what}, got {value!r}")


#: Old key -> its new name: config files, flags and checkpoints written before the rename still load.
RENAMED = {"alpha": "priority_exponent"}


def apply_overrides(config: AgentConfig, overrides: dict[str, Any], source: str | Path | None = None) -> AgentConfig:
    """A copy of ``config`` with ``overrides`` applied (old keys under their :data:`RENAMED` names), every key
    and value checked, then validated."""
    if not isinstance(overrides, dict):
        raise ConfigError(source, None, f"a mapping of hyper-parameter names to values, got {type(overrides).__name__}")
    known = {f.name for f in dataclasses.fields(AgentConfig)}
    for old, new in RENAMED.items():
        if old in overrides and new in overrides:
            raise ConfigError(source, old, f"given once: {old!r} is the old name of {new!r}, which is given too")
    changes = {}
    for key, value in overrides.items():
        name = RENAMED.get(key, key)
        if name not in known:
            raise ConfigError(source, str(name), f"a known hyper-parameter ({', '.join(sorted(known))})")
        changes[name] = _coerce(source, name, value)
    result = dataclasses.replace(config, **changes)
    validate(result, source)
    return result


_BIG = 10**9
VALIDATION_SEEDS = range(3000, 4000)
"""Env seeds of validation episodes: disjoint from training (hashed, episodes/seeding.py), test (1000..1099),
the shipped policies' selection (2000..2149) and shipped-policy test (5000..5019) seeds."""
#: Integer fields: (smallest, largest) value. Upper bounds keep a typo from allocating or looping for hours.
INT_RANGES: dict[str, tuple[int, int]] = {
    "history_len": (1, 1000), "lstm_hidden": (1, 4096), "actor_lstm_layers": (1, 16), "critic_lstm_layers": (1, 16),
    "o1_hidden": (1, 4096), "o1_dim": (0, 1000), "policy_delay": (1, 1000), "n_step": (1, 1000),
    "batch_size": (1, 65536), "buffer_size": (1, 10**8), "dsr_window": (1, 10**6), "update_every": (1, 10**6),
    "updates_per_step": (1, 1000), "checkpoint_every": (1, 10**6), "sync_every": (1, 10**6), "torch_threads": (1, 256),
    "rescore_every": (0, _BIG), "learning_starts": (0, _BIG), "noise_reset_every": (0, _BIG),
    "validate_every": (0, 10**6), "validation_episodes": (1, len(VALIDATION_SEEDS)),
    "validation_seed": (VALIDATION_SEEDS.start, VALIDATION_SEEDS.stop - 1),
    "patience": (0, 10**6), "reselect_top": (0, 100), "reselect_episodes": (1, 500),
    "reselect_scenario_episodes": (1, 500), "reselect_seed": (VALIDATION_SEEDS.start, VALIDATION_SEEDS.stop - 1),
    "demo_episodes": (0, 100_000),
}
#: Float fields: (low, high, low is exclusive). All must be finite.
FLOAT_RANGES: dict[str, tuple[float, float, bool]] = {
    "gamma": (0.0, 1.0, True), "tau": (0.0, 1.0, True), "csr": (0.0, 1.0, True),
    "lr_actor": (0.0, 1.0, True), "lr_critic": (0.0, 1.0, True), "lr_temperature": (0.0, 1.0, True),
    "init_temperature": (0.0, 100.0, True), "priority_exponent": (0.0, 10.0, True),
    "noise_decay": (0.0, 10.0, True), "target_noise": (0.0, 10.0, False), "target_noise_clip": (0.0, 10.0, False),
    "weight_decay": (0.0, 1.0, False), "preact_penalty": (0.0, 1e3, False), "max_grad_norm": (0.0, 1e6, False),
    "grad_clip_value": (0.0, 1e6, False),
    "beta0": (0.0, 1.0, False), "beta_increment": (0.0, 1.0, False), "noise_sigma": (0.0, 10.0, False),
    "noise_sigma_min": (0.0, 10.0, False), "ou_theta": (0.0, 1.0, False), "mfte_k1": (0.0, 1e3, False),
    "mfte_k2": (0.0, 1e3, False), "mfte_lambda": (0.0, 1e3, False), "mfte_lambda_final": (0.0, 1e3, False),
    "early_stop_sr": (0.0, 1.0, True), "actor_ema_tau": (0.0, 1.0, False), "mix_share": (0.0, 1.0, False),
    "late_lr_factor": (0.0, 1.0, True), "time_cost": (0.0, 1.0, False),
}
#: Fields whose rule is not a plain range: the text their error message gives as expected.
RULES: dict[str, str] = {
    "hidden": "1..16 layer widths 1..8192", "n_critics": "1 or 2",
    "mfte_weights": "three weights 0..1000 with a positive sum",
}
ABSENT_BEFORE_VALIDATION = {"validate_every": 0, "validation_episodes": 50, "validation_seed": 3000,
                            "early_stop_sr": None, "patience": 0, "actor_ema_tau": 0.0, "reselect_top": 0,
                            "mix_share": 0.0}
"""What a configuration written before these keys existed (an older run's checkpoint or config.yaml) means:
no validation, no EMA actor, no re-validation at the end, no scenario mix -- so such a run resumes as it started."""


def fill_absent(mapping: dict[str, Any]) -> dict[str, Any]:
    """``mapping`` (a stored configuration) with the keys of :data:`ABSENT_BEFORE_VALIDATION` it lacks added."""
    return {**ABSENT_BEFORE_VALIDATION, **mapping}


REPLAY_BYTES_PER_STEP = 256
"""Generous estimate of the replay's memory per stored step (observation, action, flags, priority trees)."""


def range_text(name: str) -> str:
    """The values ``validate`` accepts for field ``name``, as the reference prints them ("" when any value of
    its type is accepted)."""
    if name in INT_RANGES:
        low, high = INT_RANGES[name]
        return f"{low}..{high}"
    if name in FLOAT_RANGES:
        low, high, open_low = FLOAT_RANGES[name]
        return f"{'(' if open_low else '['}{low:g}, {high:g}]"
    return RULES.get(name, "")


def physical_memory_bytes() -> int:
    """RAM of this machine (0 where the OS does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return 0


def _check_seed_span(config: AgentConfig, count: str, source: str | Path | None) -> None:
    """Re-validation seeds ``reselect_seed`` .. + ``count`` - 1 inside 3000..3999 and apart from validation's."""
    first, last = config.reselect_seed, config.reselect_seed + getattr(config, count) - 1
    if last >= VALIDATION_SEEDS.stop:
        raise ConfigError(source, count, f"at most {VALIDATION_SEEDS.stop - first} from reselect_seed {first} "
                          f"(validation seeds lie in {VALIDATION_SEEDS.start}..{VALIDATION_SEEDS.stop - 1}), "
                          f"got {getattr(config, count)}")
    if first < config.validation_seed + config.validation_episodes and config.validation_seed <= last:
        raise ConfigError(source, "reselect_seed", f"re-validation seeds apart from the validation seeds "
                          f"{config.validation_seed}..{config.validation_seed + config.validation_episodes - 1}, "
                          f"got {first}..{last}")


def validate(config: AgentConfig, source: str | Path | None = None) -> None:
    """Ranges and combinations that would otherwise fail deep inside torch or the loop."""
    for name, (low, high) in INT_RANGES.items():
        if not low <= getattr(config, name) <= high:
            raise ConfigError(source, name, f"an integer {range_text(name)}, got {getattr(config, name)}")
    for name, (low, high, open_low) in FLOAT_RANGES.items():
        value = getattr(config, name)
        if value is not None and not (low < value <= high if open_low else low <= value <= high):
            raise ConfigError(source, name, f"a number in {range_text(name)}, got {value}")
    if not 1 <= len(config.hidden) <= 16 or any(not 1 <= h <= 8192 for h in config.hidden):
        raise ConfigError(source, "hidden", f"{RULES['hidden']}, got {list(config.hidden)}")
    if config.n_critics not in (1, 2):
        raise ConfigError(source, "n_critics", f"{RULES['n_critics']}, got {config.n_critics}")
    if any(not 0 <= w <= 1e3 for w in config.mfte_weights) or sum(config.mfte_weights) <= 0:
        raise ConfigError(source, "mfte_weights", f"{RULES['mfte_weights']}, got {list(config.mfte_weights)}")
    last = VALIDATION_SEEDS.stop - 1
    if config.validation_seed + config.validation_episodes - 1 > last:
        raise ConfigError(source, "validation_episodes", f"at most {last + 1 - config.validation_seed} from "
                          f"validation_seed {config.validation_seed} (validation seeds lie in "
                          f"{VALIDATION_SEEDS.start}..{last}), got {config.validation_episodes}")
    if config.reselect_top:
        for count in ("reselect_episodes", "reselect_scenario_episodes"):
            _check_seed_span(config, count, source)
    if not config.validate_every and (config.early_stop_sr is not None or config.patience):
        raise ConfigError(source, "early_stop_sr" if config.early_stop_sr is not None else "patience",
                          "left unset with validate_every 0 (early stopping decides on validations)")
    if config.time_cost and config.gamma is not None and config.gamma >= 1.0:
        raise ConfigError(source, "time_cost", "0 with gamma 1 (a terminated step pays c gamma / (1 - gamma)), "
                          f"got {config.time_cost}")
    if config.batch_size > config.buffer_size:
        raise ConfigError(source, "batch_size", f"at most buffer_size ({config.buffer_size}), got {config.batch_size}")
    memory = physical_memory_bytes()
    if memory and config.buffer_size * REPLAY_BYTES_PER_STEP > memory // 2:
        raise ConfigError(source, "buffer_size", f"a replay that fits in half of this machine's "
                          f"{memory / 2**30:.0f} GiB memory (at most {memory // 2 // REPLAY_BYTES_PER_STEP} steps), "
                          f"got {config.buffer_size}")
