"""Rollout workers as Ray actors, for more cores than one machine has (``--backend ray [--ray-address ADDR]``).

The actors are the same :class:`~redcrl_jsbsim.runner.workers.RolloutWorker` the local processes run: each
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
from pathlib import Path
from typing import Any

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.runner.workers import EpisodeData, RolloutWorker, WorkerSpec, WorkerState

ADDRESS = re.compile(r"^(auto|(ray://)?[A-Za-z0-9_.\-]+:\d{1,5})$")
PACKAGE_PARENT = str(Path(__file__).resolve().parents[2])
"""First on the actors' PYTHONPATH, so they import this checkout of the package where the path exists."""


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
                 runtime_env={"env_vars": {"PYTHONPATH": f"{PACKAGE_PARENT}{os.pathsep}${{PYTHONPATH}}"}})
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


class RayPool:
    """N Ray actors, one CPU each; same contract as runner.process_pool.ProcessPool."""

    def __init__(self, n: int, make_spec: Callable[[int], WorkerSpec], report: Callable[[str], None],
                 address: str | None = None) -> None:
        self._ray = ray = _ray()
        self._owns = connect(address)
        self._actor_class = ray.remote(num_cpus=1, max_restarts=0)(_Actor)
        self._make_spec = make_spec
        self._report = report
        self._state_ref: Any = None
        self._actors: list[Any] = []
        self._stale: list[bool] = []
        self._calls: dict[Any, int] = {}
        """In-flight play() call -> slot."""
        try:
            for slot in range(n):
                self._actors.append(self._actor_class.remote(make_spec(slot)))
                self._stale.append(True)
        except BaseException:
            self.close()
            raise

    def publish(self, state: WorkerState) -> None:
        self._state_ref = self._ray.put(state)
        self._stale = [True] * len(self._actors)
        for slot in range(len(self._actors)):
            if slot not in self._calls.values():
                self._submit(slot)

    def _submit(self, slot: int) -> None:
        state = self._state_ref if self._stale[slot] else None
        self._stale[slot] = False
        self._calls[self._actors[slot].play.remote(state)] = slot

    def poll(self, timeout: float) -> list[EpisodeData]:
        if not self._calls:
            return []
        ready, _ = self._ray.wait(list(self._calls), num_returns=len(self._calls), timeout=timeout)
        out = []
        for ref in ready:
            slot = self._calls.pop(ref)
            try:
                out.append(self._ray.get(ref))
            except self._ray.exceptions.RayActorError as exc:
                self._replace(slot, exc)
                continue
            self._submit(slot)
        return out

    def _replace(self, slot: int, exc: Exception) -> None:
        self._ray.kill(self._actors[slot], no_restart=True)
        self._actors[slot] = self._actor_class.remote(self._make_spec(slot))
        self._stale[slot] = True
        self._submit(slot)
        self._report(f"rollout worker {slot} (Ray actor) died ({type(exc).__name__}); its unfinished episode is "
                     f"lost; started a new actor in its place")

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor, no_restart=True)
        self._actors, self._calls = [], {}
        if self._owns:
            self._ray.shutdown()
            self._owns = False
