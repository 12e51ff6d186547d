"""Rollout workers as Ray actors, for more cores than one machine has (``--backend ray [--ray-address ADDR]``).

Validations of such a run (:func:`ray_validator`) are Ray tasks of one CPU each, every one playing a slice of
the validation's seeds with :func:`~redcrl_jsbsim.episodes.validators.play_job`.

The actors are the same :class:`~redcrl_jsbsim.episodes.workers.RolloutWorker` the local processes run: each
call plays one whole episode and returns it. Without an address a local Ray is started on demand with this
machine's cores (and shut down at the end); with one, the driver joins that cluster, whose nodes need this
package installed. Ray is an optional extra: ``pip install -e '.[ray]'``.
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
from redcrl_jsbsim.episodes.rollout import EpisodeResult
from redcrl_jsbsim.episodes.validators import InProcessValidator, ValidationJob, Validator, play_job
from redcrl_jsbsim.episodes.deaths import Deaths, rollout_failure
from redcrl_jsbsim.episodes.pool import import_path
from redcrl_jsbsim.episodes.workers import EpisodeData, RolloutWorker, WorkerSpec, WorkerState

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
    """The Ray actor around a rollout worker."""

    def __init__(self, spec: WorkerSpec) -> None:
        self.worker = RolloutWorker(spec)

    def play(self, state: WorkerState | None) -> EpisodeData:
        return self.worker.play(state)

    def pid(self) -> int:
        return os.getpid()


class RayPool:
    """N Ray actors, one CPU each; the same interface as episodes.pool.LocalPool.

    Each actor has ``DEPTH`` calls in flight, so it starts its next episode the moment one ends instead of
    waiting for the driver to collect the result and call again (the local processes likewise play on while
    their finished episode waits in the pipe); new weights ride on the next call made after ``publish``."""

    DEPTH = 2

    def __init__(self, n: int, make_spec: Callable[[int], WorkerSpec], report: Callable[[str], None],
                 address: str | None = None) -> None:
        self._ray = ray = _ray()
        self._owns = connect(address)
        self._actor_class = ray.remote(num_cpus=1, max_restarts=0)(_Actor)
        self._make_spec = make_spec
        self._report = report
        self._state_ref: Any = None
        self._actors: list[Any] = []
        self._pids: list[int] = []
        self._generation: list[int] = []
        """How many times each slot's actor was replaced: calls of a replaced actor are dropped, not re-reported."""
        self._stale: list[bool] = []
        self._deaths = Deaths()
        self._calls: dict[Any, tuple[int, int]] = {}
        """In-flight play() call -> (slot, generation)."""
        try:
            for slot in range(n):
                self._actors.append(self._actor_class.remote(make_spec(slot)))
                self._generation.append(0)
                self._stale.append(True)
            self._pids = ray.get([actor.pid.remote() for actor in self._actors])
        except BaseException:
            self.close()
            raise

    def pids(self) -> list[int]:
        """Process ids of the actors (on this machine for a local Ray)."""
        return list(self._pids)

    def publish(self, state: WorkerState) -> None:
        self._state_ref = self._ray.put(state)
        self._stale = [True] * len(self._actors)
        for slot in range(len(self._actors)):
            self._fill(slot)

    def _fill(self, slot: int) -> None:
        """Calls to ``slot``'s actor until it has DEPTH in flight (none before the first publish)."""
        if self._state_ref is None:
            return
        key = (slot, self._generation[slot])
        for _ in range(self.DEPTH - sum(1 for k in self._calls.values() if k == key)):
            state = self._state_ref if self._stale[slot] else None
            self._stale[slot] = False
            self._calls[self._actors[slot].play.remote(state)] = key

    def poll(self, timeout: float) -> list[EpisodeData]:
        """The episodes finished so far, waiting up to ``timeout`` s for the first one."""
        if not self._calls:
            return []
        refs = list(self._calls)
        ready, rest = self._ray.wait(refs, num_returns=1, timeout=timeout)
        if ready and rest:
            ready += self._ray.wait(rest, num_returns=len(rest), timeout=0)[0]
        out = []
        for ref in ready:
            slot, generation = self._calls.pop(ref)
            try:
                episode = self._ray.get(ref)
            except self._ray.exceptions.RayActorError as exc:
                if generation == self._generation[slot]:
                    self._replace(slot, exc)
                continue
            out.append(episode)
            self._deaths.finished(slot)
            if generation == self._generation[slot]:
                self._fill(slot)
        return out

    def _replace(self, slot: int, exc: Exception) -> None:
        self._ray.kill(self._actors[slot], no_restart=True)
        old = self._pids[slot]
        while True:  # a new actor; one that dies before its first episode counts as another death
            self._deaths.died(slot, rollout_failure(slot, f"last: {type(exc).__name__}"))
            actor = self._actor_class.remote(self._make_spec(slot))
            try:
                self._pids[slot] = self._ray.get(actor.pid.remote())
                break
            except self._ray.exceptions.RayActorError as died:
                self._ray.kill(actor, no_restart=True)
                exc = died
        self._actors[slot] = actor
        self._generation[slot] += 1
        self._stale[slot] = True
        self._fill(slot)
        self._report(f"rollout worker {slot} (Ray actor, pid {old}) died ({type(exc).__name__}); its unfinished episode is "
                     f"lost; started a new actor (pid {self._pids[slot]}) in its place")

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor, no_restart=True)
        self._actors, self._calls = [], {}
        if self._owns:
            self._ray.shutdown()
            self._owns = False


class RayValidator:
    """Each validation as ``tasks`` Ray tasks of one CPU, each a contiguous slice of its seeds."""

    def __init__(self, tasks: int) -> None:
        self._ray = ray = _ray()
        self._play = ray.remote(num_cpus=1, max_retries=3)(play_job)
        self.tasks = tasks
        self.description = f"on {tasks} Ray task{'s' if tasks > 1 else ''} of one CPU beside the learner"
        self._refs: list[Any] = []

    def start(self, job: ValidationJob) -> None:
        self.close()
        n = job.episodes
        bounds = [n * i // self.tasks for i in range(self.tasks + 1)]
        job_ref = self._ray.put(job)
        self._refs = [self._play.remote(job_ref, a, b - a) for a, b in zip(bounds, bounds[1:]) if b > a]

    def result(self) -> list[EpisodeResult]:
        refs, self._refs = self._refs, []
        return [r for part in self._ray.get(refs) for r in part]

    def close(self) -> None:
        for ref in self._refs:
            self._ray.cancel(ref, force=True)
        self._refs = []


def ray_validator(config: AgentConfig, workers: int) -> Validator:
    """Ray tasks on the cluster's CPUs left by the learner and the ``workers`` rollout actors, or the learner's
    process when none is left."""
    spare = int(_ray().cluster_resources().get("CPU", 0)) - 1 - workers
    if spare < 1:
        return InProcessValidator()
    return RayValidator(min(spare, config.validation_episodes))
