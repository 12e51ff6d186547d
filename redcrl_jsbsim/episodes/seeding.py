"""Every random stream of a training run, derived from the run's one seed.

Scheme 2 (:data:`SCHEME`, runs started since issue 11): each purpose is a child of the root
``SeedSequence(seed)`` with its own first spawn-key word, so no two streams can coincide:

==================  ==========================  =====================================================
purpose             spawn_key                   stream
==================  ==========================  =====================================================
:data:`EPISODES`    ``(0, e)``                  env seed of in-process training episode ``e``
:data:`AGENT`       ``(1,)``                    the agent's network init, learner and noise streams
:data:`WORKERS`     ``(2, n)``, ``(2, n, k)``   rollout worker start ``n``; the env seed of its episode ``k``
:data:`REPLAY`      ``(3,)``                    the replay sampler's Generator
:data:`DEMOS`       ``(5, k)``                  env seed of demonstration ``k`` (``demo_episodes``)
==================  ==========================  =====================================================

Which scenario a training episode plays (``mix_scenarios``, ``mix_share``) is :func:`mix_draw` of its env seed,
so an in-process episode and a worker's draw it the same way and a resume draws it again.

Validation episodes (:mod:`~redcrl_jsbsim.training.validation`) are not drawn from the run's seed: they are the
fixed env seeds ``validation_seed + i`` inside :data:`VALIDATION_SEEDS` (3000..3999), the same for every run,
so validations of different runs compare; no test set of the project uses them (tests 1000..1099, the shipped
policies' selection 2000..2149, their test 5000..5019), and validation draws nothing from the streams above.

Scheme 1 (:data:`LEGACY_SCHEME`, checkpoints without ``run.seeding``) is how runs were seeded before:
episodes ``SeedSequence([seed, e])``, agent ``SeedSequence(seed)``, replay ``SeedSequence([seed, 1])``,
workers as in scheme 2. numpy pads entropy with zeros, so ``SeedSequence(seed) == SeedSequence([seed, 0])``:
the agent's noise stream drew exactly what episode 0's env drew, and the replay sampler was seeded like
episode 1's env. It is kept only so that such a run resumes with the seeds it started with.
"""

from __future__ import annotations

import numpy as np

from redcrl_jsbsim.agent.config import VALIDATION_SEEDS

__all__ = ["AGENT", "DEMOS", "EPISODES", "LEGACY_SCHEME", "MIX", "REPLAY", "SCHEME", "SCHEMES", "VALIDATION_SEEDS",
           "WORKERS", "agent_seeds", "demo_seed", "episode_seed", "mix_draw", "replay_seeds", "validation_seeds",
           "worker_episode_seed", "worker_seeds"]

EPISODES, AGENT, WORKERS, REPLAY = 0, 1, 2, 3
"""First spawn-key word of each purpose (scheme 2)."""
MIX = 4
"""Spawn key of :func:`mix_draw` under an episode's env seed."""
DEMOS = 5
"""First spawn-key word of the demonstrations' env seeds (scheme 2; :func:`demo_seed`)."""
SCHEME = 2
"""The seeding scheme of new runs, stored in the checkpoint as ``run.seeding``."""
LEGACY_SCHEME = 1
"""The scheme of a checkpoint without ``run.seeding``."""
SCHEMES = (LEGACY_SCHEME, SCHEME)


def _child(seed: int, *key: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(seed, spawn_key=key)


def episode_seed(seed: int, episode: int, scheme: int = SCHEME) -> int:
    """The env seed of in-process training episode ``episode`` (0-based) of run ``seed``."""
    seeds = np.random.SeedSequence([seed, episode]) if scheme == LEGACY_SCHEME else _child(seed, EPISODES, episode)
    return int(seeds.generate_state(1)[0])


def demo_seed(seed: int, k: int) -> int:
    """The env seed of demonstration ``k`` (0-based) of run ``seed`` (:mod:`~redcrl_jsbsim.training.demonstrations`)."""
    return int(_child(seed, DEMOS, k).generate_state(1)[0])


def agent_seeds(seed: int, scheme: int = SCHEME) -> np.random.SeedSequence:
    """What the run's :class:`~redcrl_jsbsim.agent.agent.Agent` derives its streams from."""
    return np.random.SeedSequence(seed) if scheme == LEGACY_SCHEME else _child(seed, AGENT)


def replay_seeds(seed: int, scheme: int = SCHEME) -> np.random.SeedSequence:
    """What the replay sampler's Generator is seeded with."""
    return np.random.SeedSequence([seed, 1]) if scheme == LEGACY_SCHEME else _child(seed, REPLAY)


def worker_seeds(seed: int, start: int) -> np.random.SeedSequence:
    """The seed sequence of worker start ``start`` (0-based over the run, replacements included; both schemes)."""
    return _child(seed, WORKERS, start)


def worker_episode_seed(seed: int, start: int, k: int) -> int:
    """The env seed of the ``k``-th episode of worker start ``start`` (both schemes)."""
    return int(_child(seed, WORKERS, start, k).generate_state(1)[0])


def mix_draw(env_seed: int) -> float:
    """A number in [0, 1) fixed by a training episode's env seed: it picks the episode's scenario
    (:meth:`~redcrl_jsbsim.env.contract.EnvAdapter.reset_options`)."""
    return float(np.random.default_rng(np.random.SeedSequence(env_seed, spawn_key=(MIX,))).random())


def validation_seeds(first: int, episodes: int) -> range:
    """The env seeds of a validation of ``episodes`` episodes from ``first`` (the config's ``validation_seed``)."""
    return range(first, first + episodes)
