"""What a pool does when a worker dies: one rule (:class:`Deaths`, shared with the Ray pool), behaviours chosen
by the caller as ``on_death``: :class:`NewWorker` (local training), :class:`PlayAgain` (evaluation, local or
Ray). ``died(pool, worker, cause)`` hears what ended the worker (``exit code 9``, ``ActorDiedError``)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable
from typing import Any

from redcrl_jsbsim.errors import WorkerFailure

MAX_DEATHS = 3
"""Deaths of the same work (in a row, for a training slot) before a pool gives up."""


class Deaths:
    """Deaths per piece of work (a slot, an episode)."""

    def __init__(self) -> None:
        self._count: Counter[Hashable] = Counter()

    def died(self, key: Hashable, failure: str) -> None:
        """Book a death of ``key``'s worker: ``WorkerFailure(failure)`` at the :data:`MAX_DEATHS`-th."""
        self._count[key] += 1
        if self._count[key] >= MAX_DEATHS:
            raise WorkerFailure(failure)

    def finished(self, key: Hashable) -> None:
        """``key`` finished its work: its count starts again."""
        self._count.pop(key, None)


def rollout_failure(slot: int, last: str) -> str:
    """The error of a training slot whose workers keep dying (local processes and Ray actors)."""
    return f"rollout worker {slot} died {MAX_DEATHS} times in a row before finishing an episode ({last})"


class NewWorker:
    """Training: a dead worker's unfinished episode is lost; a fresh worker takes its slot with the newest
    state. WorkerFailure when a slot's workers die :data:`MAX_DEATHS` times in a row without an episode."""

    def __init__(self) -> None:
        self._deaths = Deaths()

    def finished(self, worker: Any) -> None:
        self._deaths.finished(worker.slot)

    def died(self, pool: Any, worker: Any, cause: str) -> None:
        self._deaths.died(worker.slot, rollout_failure(worker.slot, f"last {cause}"))
        replacement = pool.restart(worker)
        pool.report(f"rollout worker {worker.slot} (pid {worker.pid}) died ({cause}); its unfinished "
                    f"episode is lost; started worker pid {replacement.pid} in its place")


class PlayAgain:
    """Evaluation: a dead worker's episode goes back to the pool's jobs, played again by a fresh worker
    (none is started when no job is left). WorkerFailure when one episode ends :data:`MAX_DEATHS` workers."""

    def __init__(self) -> None:
        self._deaths = Deaths()

    def finished(self, worker: Any) -> None:
        """Each episode is played once."""

    def died(self, pool: Any, worker: Any, cause: str) -> None:
        lost = worker.job
        message = f"evaluation worker pid {worker.pid} died ({cause}) "
        if lost is None:
            message += "idle"
        else:
            self._deaths.died(lost.episode, f"evaluation episode {lost.episode} (seed {lost.seed}) ended its "
                                            f"worker process {MAX_DEATHS} times (last {cause})")
            pool.jobs.append(lost)
            message += f"playing episode {lost.episode} (seed {lost.seed}), which is played again"
        if pool.jobs:
            message += f"; started worker pid {pool.restart(worker).pid} in its place"
        else:
            pool.drop(worker)
        pool.report(message)
