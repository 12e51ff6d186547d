"""Training episodes from rollout workers: the learner keeps learning while the workers play.

:class:`WorkerFeed` is an ``EpisodeFeed`` for :func:`~redcrl_jsbsim.training.training.train`. Between
finished episodes it makes TD3 updates from the replay, as many as the in-process loop would have made for
the steps received (:func:`~redcrl_jsbsim.training.schedule.updates_owed`), and it makes all of them
before it takes the next episode, so the replay ratio is the in-process one at episode granularity (neither
above it nor, with a learner slower than its workers, below it); it waits for episodes only when that budget
is spent. A worker whose episode is not taken waits on its full pipe (or, on Ray, for its next call), so
workers run at most an episode or two ahead of the learner. Every ``sync_every``
updates, and whenever the curriculum changes stage, the workers get the new acting weights, the noise
schedule and R_det (:class:`~redcrl_jsbsim.episodes.workers.WorkerState`). Finished episodes are stored
whole (``replay.add_episode``) and booked in the order they finish, each with the weight version that acted.
Runs with workers are not bit-for-bit reproducible (the order of arrival depends on timing); ``--workers 0``
stays so.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from tqdm import tqdm

from redcrl_jsbsim.episodes.rollout import EpisodeObserver
from redcrl_jsbsim.training.train_log import EpisodeSummary
from redcrl_jsbsim.training.training import Trainer
from redcrl_jsbsim.episodes.workers import EpisodeData, WorkerSpec, WorkerState, actor_arrays

IDLE_WAIT_S = 0.05
"""How long the learner waits for an episode when it has no update left to make."""


class WorkerPool(Protocol):
    """Local processes (episodes.pool.LocalPool) or Ray actors (episodes.ray_pool.RayPool)."""

    def publish(self, state: WorkerState) -> None: ...

    def poll(self, timeout: float) -> list[EpisodeData]: ...

    def close(self) -> None: ...


PoolFactory = Callable[[int, Callable[[int], WorkerSpec], Callable[[str], None]], WorkerPool]


class WorkerFeed:
    """``n`` workers made by ``make_pool(n, make_spec, report)``; close it to end them."""

    def __init__(self, trainer: Trainer, n: int, make_pool: PoolFactory,
                 report: Callable[[str], None] = tqdm.write,
                 observers: Callable[[int], Sequence[EpisodeObserver]] | None = None) -> None:
        self.trainer = trainer
        self._observers = observers
        self._pending: deque[EpisodeData] = deque()
        self._synced_at = trainer.updates
        self._stage = trainer.curriculum.stage
        self.pool = make_pool(n, self._spec, report)
        try:
            self.publish()
        except BaseException:
            self.pool.close()
            raise

    def _spec(self, slot: int) -> WorkerSpec:
        t = self.trainer
        return WorkerSpec(t.config.to_dict(), t.scenario, t.seed, slot, t.next_worker_start(), self._observers)

    def publish(self) -> None:
        t = self.trainer
        self._synced_at, self._stage = t.updates, t.curriculum.stage
        self.pool.publish(WorkerState(t.updates, actor_arrays(t.agent), t.agent.noise.state_dict(),
                                      t.curriculum.r_det, t.curriculum.stage))

    def run_episode(self) -> EpisodeSummary | None:
        """Learn until a worker's episode is in, then book it; None once a stop is requested."""
        t = self.trainer
        start = time.perf_counter()
        while True:
            if t.stop_requested:
                t.add_wall_time(time.perf_counter() - start)
                return None
            if t.update_owed():  # the updates owed for the steps booked so far come first
                t.update()
                if t.updates - self._synced_at >= t.config.sync_every:
                    self.publish()
                continue
            if self._pending:
                break
            self._pending.extend(self.pool.poll(IDLE_WAIT_S))
        data = self._pending.popleft()
        t.store_episode(data.obs, data.actions, data.rewards, data.terminated, data.truncated,
                        data.result.final_distance_m if data.result.success else None)
        t.add_wall_time(time.perf_counter() - start)
        summary = t.finish_episode(data.result, data.r_det, data.stage, data.version)
        if t.curriculum.stage != self._stage:
            self.publish()
        return summary

    def close(self) -> None:
        self.pool.close()

    def __enter__(self) -> WorkerFeed:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
