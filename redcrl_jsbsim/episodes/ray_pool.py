"""Workers as Ray actors, for more cores than one machine has (``--backend ray [--ray-address ADDR]``).

:class:`RayPool` runs what a local pool runs: training's :class:`~redcrl_jsbsim.episodes.workers.RolloutWorker`
(each call plays one whole episode and returns it), or evaluation's jobs (:func:`ray_validator`: a run's
validations on :mod:`~redcrl_jsbsim.episodes.parallel_eval`, as on local processes). Without an address a
local Ray is started on demand with this machine's cores (and shut down at the end); with one, the driver joins
that cluster, whose nodes need this package installed. Ray is an optional extra: ``pip install -e '.[ray]'``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import socket
from collections.abc import Callable
from typing import Any

from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.episodes.validators import Validator, pool_validator
from redcrl_jsbsim.episodes.deaths import Deaths, rollout_failure
from redcrl_jsbsim.episodes.pool import import_path
from redcrl_jsbsim.episodes.workers import RolloutWorker, WorkerState

ADDRESS = re.compile(r"^(auto|(ray://)?[A-Za-z0-9_.\-]+:\d{1,5})$")


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ConfigError(None, "--backend", "ray installed for --backend ray and the sweep's --runs-on ray "
                                            "(pip install -e '.[ray]')") from None
    return ray


PROBE_TIMEOUT_S = 5.0


def check_address(address: str | None) -> None:
    if address is not None and not ADDRESS.match(address):
        raise ConfigError(None, "--ray-address", f"auto, HOST:PORT or ray://HOST:PORT, got {address!r}")


def _probe(address: str) -> None:
    """A TCP connect to HOST:PORT first: Ray itself retries an unreachable address for minutes."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        socket.create_connection((host, int(port)), timeout=PROBE_TIMEOUT_S).close()
    except OSError as exc:
        raise ConfigError(None, "--ray-address", f"a reachable Ray cluster, but {address} is not "
                                                 f"({exc.strerror or exc})") from None


def connect(address: str | None = None, num_cpus: int | None = None) -> bool:
    """Join the cluster at ``address``, or start a local Ray (``num_cpus`` default: this machine's cores);
    True when this call started or joined it (the caller shuts it down), False when one was already up."""
    ray = _ray()
    check_address(address)
    if ray.is_initialized():
        return False
    local = address is None
    if address not in (None, "auto"):
        _probe(address)
    try:  # the actors import this package first from where it is here (a checkout), else as installed there
        ray.init(address=address, num_cpus=(num_cpus or os.cpu_count()) if local else None,
                 include_dashboard=False, logging_level=logging.WARNING, log_to_driver=False,
                 runtime_env={"env_vars": {"PYTHONPATH": import_path("${PYTHONPATH}")}})
    except (ConnectionError, ValueError, RuntimeError, TimeoutError) as exc:
        raise ConfigError(None, "--ray-address", f"a reachable Ray cluster ({type(exc).__name__}: {exc})") from None
    return True


def session(address: str | None = None) -> contextlib.ExitStack:
    """:func:`connect` now (a ConfigError now for a bad or unreachable address); leaving the returned context
    shuts down what this call started or joined."""
    stack = contextlib.ExitStack()
    if connect(address):
        stack.callback(shutdown)
    return stack


def session_address() -> str:
    """HOST:PORT of the running session, for other processes to join it (``--ray-address``)."""
    return _ray().get_runtime_context().gcs_address


def shutdown() -> None:
    _ray().shutdown()


class _Actor:
    """The Ray actor around a worker: ``player(spec)``, which plays each message it is given."""

    def __init__(self, player: Callable[[Any], Any], spec: Any) -> None:
        self.worker = player(spec)

    def play(self, message: Any) -> Any:
        return self.worker.play(message)

    def pid(self) -> int:
        return os.getpid()


class ActorWorker:
    """One actor of a :class:`RayPool` (``slot``, ``pid``, ``job``: the job it is playing, as a local pool's
    Worker; ``stale``: its next training call carries the newest state)."""

    def __init__(self, actor: Any, slot: int) -> None:
        self.actor, self.slot, self.pid, self.job, self.stale = actor, slot, 0, None, True


class ReplaceActor:
    """Training on Ray: a dead actor's unfinished episodes are lost and a new actor takes its slot at once, with
    the newest state (one that dies before it starts counts as another death). WorkerFailure when a slot's
    actors die :data:`~redcrl_jsbsim.episodes.deaths.MAX_DEATHS` times in a row without an episode."""

    def __init__(self) -> None:
        self._deaths = Deaths()

    def finished(self, worker: ActorWorker) -> None:
        self._deaths.finished(worker.slot)

    def died(self, pool: RayPool, worker: ActorWorker, cause: str) -> None:
        while True:
            self._deaths.died(worker.slot, rollout_failure(worker.slot, f"last: {cause}"))
            try:
                replacement = pool.restart(worker)
                break
            except pool.actor_died as died:
                cause = type(died).__name__
        pool.report(f"{pool.what.format(slot=worker.slot)} (Ray actor, pid {worker.pid}) died ({cause}); its "
                    f"unfinished episode is lost; started a new actor (pid {replacement.pid}) in its place")


class RayPool:
    """N Ray actors, one CPU each, with the interface of episodes.pool.LocalPool (``address``: the cluster to
    join, :func:`connect`; ``what``: how reports name a worker); ``on_death`` by default :class:`ReplaceActor`.

    In training each actor has ``DEPTH`` calls in flight, so it starts its next episode the moment one ends
    instead of waiting for the driver to collect the result and call again (the local processes likewise play
    on while their finished episode waits in the pipe); new weights ride on the next call made after
    ``publish``. Calls of a replaced actor are dropped, not reported again."""

    DEPTH = 2

    def __init__(self, n: int, make_spec: Callable[[int], Any], report: Callable[[str], None],
                 address: str | None = None, *, player: Callable[[Any], Any] | None = None,
                 what: str = "rollout worker {slot}", jobs: list[Any] | None = None, on_death: Any = None) -> None:
        self._ray = ray = _ray()
        self._owns = connect(address)
        self.actor_died = ray.exceptions.RayActorError
        self._actor_class = ray.remote(num_cpus=1, max_restarts=0)(_Actor)
        self._make_spec, self._player = make_spec, RolloutWorker if player is None else player
        self.report, self.jobs, self.what = report, jobs, what
        self._on_death = ReplaceActor() if on_death is None else on_death
        self._state_ref: Any = None
        self._workers: list[ActorWorker] = []
        self._calls: dict[Any, ActorWorker] = {}
        """In-flight play() call -> the actor's worker."""
        try:
            self._workers = [self._launch(slot) for slot in range(n)]
            for w, pid in zip(self._workers, ray.get([w.actor.pid.remote() for w in self._workers])):
                w.pid = pid
                self._fill(w)
        except BaseException:
            self.close()
            raise

    def _launch(self, slot: int) -> ActorWorker:
        return ActorWorker(self._actor_class.remote(self._player, self._make_spec(slot)), slot)

    def pids(self) -> list[int]:
        """Process ids of the actors (on this machine for a local Ray)."""
        return [w.pid for w in self._workers]

    def publish(self, state: WorkerState) -> None:
        self._state_ref = self._ray.put(state)
        for w in self._workers:
            w.stale = True
            self._fill(w)

    def _fill(self, w: ActorWorker) -> None:
        """The next job to an idle actor; in training calls until it has DEPTH in flight (none before the first
        publish)."""
        if self.jobs is not None:
            if w.job is None and self.jobs:
                w.job = self.jobs.pop()
                self._calls[w.actor.play.remote(w.job)] = w
            return
        if self._state_ref is None:
            return
        for _ in range(self.DEPTH - sum(1 for v in self._calls.values() if v is w)):
            state = self._state_ref if w.stale else None
            w.stale = False
            self._calls[w.actor.play.remote(state)] = w

    def poll(self, timeout: float | None) -> list[Any]:
        """The results finished so far (waiting up to ``timeout`` s for one, None: until one); dead actors are
        left to ``on_death``."""
        if not self._calls:
            return []
        refs = list(self._calls)
        ready, rest = self._ray.wait(refs, num_returns=1, timeout=timeout)
        if ready and rest:
            ready += self._ray.wait(rest, num_returns=len(rest), timeout=0)[0]
        out = []
        for ref in ready:
            w = self._calls.pop(ref)
            try:
                out.append(self._ray.get(ref))
            except self.actor_died as exc:
                if w in self._workers:
                    self._on_death.died(self, w, type(exc).__name__)
                continue
            w.job = None
            self._on_death.finished(w)
            if w in self._workers:
                self._fill(w)
        return out

    def restart(self, w: ActorWorker) -> ActorWorker:
        """A new actor in ``w``'s place (with the newest state, or the next job); :attr:`actor_died` when it dies
        before it starts."""
        self._ray.kill(w.actor, no_restart=True)
        replacement = self._launch(w.slot)
        try:
            replacement.pid = self._ray.get(replacement.actor.pid.remote())
        except self.actor_died:
            self._ray.kill(replacement.actor, no_restart=True)
            raise
        self._workers[self._workers.index(w)] = replacement
        self._fill(replacement)
        return replacement

    def drop(self, w: ActorWorker) -> None:
        """No actor in ``w``'s place."""
        self._ray.kill(w.actor, no_restart=True)
        self._workers.remove(w)

    def close(self) -> None:
        for w in self._workers:
            self._ray.kill(w.actor, no_restart=True)
        self._workers, self._calls = [], {}
        if self._owns:
            self._ray.shutdown()
            self._owns = False


def ray_validator(config: AgentConfig, workers: int, report: Callable[[str], None],
                  learner_idle: bool = False) -> Validator:
    """Evaluation actors on the cluster's CPUs left by the learner and the ``workers`` rollout actors (and the learner's
    CPU once training is over: ``learner_idle``), or the learner's process when none is left."""
    return pool_validator(config, workers, report, int(_ray().cluster_resources().get("CPU", 0)), RayPool,
                          ("Ray actor of one CPU", "Ray actors of one CPU"), learner_idle)
