"""The runs of a sweep as Ray tasks (``python -m redcrl_jsbsim.sweep --runs-on ray [--ray-address ADDR]``).

Each run is one task asking for 1 + ``--workers`` CPUs: on whichever node Ray places it, the task starts the
same ``train.py`` argv the local sweep would (experiments.run_process: its own session, ends with the task) with
its output in OUT/<run>.log, and waits for it. Ray queues the tasks until a node has the CPUs free.

The runs write OUT/<run> on their node, so with a real cluster OUT must be a path every node sees (a shared
or NFS file system mounted at the same place): the driver leaves a token in OUT and each task reports its
host and whether it reads that token; a node that does not is an error for that run, and nothing runs there.

A cancelled task gets the cancel as a SIGINT handler call (Ray raises KeyboardInterrupt in a running task;
here the handler takes it instead) and passes one SIGINT to its train.py, which writes its checkpoint and
ends; the driver waits for every task, so Ctrl-C leaves every run resumable and no process behind.
"""

from __future__ import annotations

import signal
import socket
import time
import uuid
from pathlib import Path
from typing import Any

from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.experiments.run_process import start_train

TOKEN_FILE = ".sweep_node_check"
"""In OUT while the sweep runs: a task whose node reads the same token sees OUT."""
POLL_S = 0.5


def check_fits(cpus: int) -> None:
    """ConfigError unless a live node of the connected cluster has ``cpus`` CPUs (else the tasks wait forever)."""
    import ray

    largest = max((node["Resources"].get("CPU", 0.0) for node in ray.nodes() if node["Alive"]), default=0.0)
    if cpus > largest:
        raise ConfigError(None, "--workers", f"at most {int(largest) - 1} with --runs-on ray: a run takes 1 + "
                                             f"--workers = {cpus} CPUs of one node, the largest has {largest:g}")


def _run(out: str, name: str, argv: list[str], token: str, reports: Any) -> int | None:
    """On a Ray node: report (name, host, sees OUT) to ``reports`` (a ray.util.queue.Queue), then train.py ARGV
    to its end; its exit status (None when this node does not see OUT: nothing runs)."""
    token_file = Path(out) / TOKEN_FILE
    sees = token_file.is_file() and token_file.read_text() == token
    reports.put((name, socket.gethostname(), sees))
    if not sees:
        return None
    cancelled: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: cancelled.append(signum))
    try:
        with open(Path(out) / f"{name}.log", "a", encoding="utf-8") as log:
            proc, passed_on = start_train(argv, log), False
            while proc.poll() is None:
                if cancelled and not passed_on:
                    proc.send_signal(signal.SIGINT)
                    passed_on = True
                time.sleep(POLL_S)
        return proc.returncode
    finally:
        signal.signal(signal.SIGINT, previous)


def run_on_ray(jobs: list[tuple[str, list[str]]], out: Path, cpus: int, parallel: int | None = None
               ) -> list[str]:
    """Run ``(name, train.py argv)`` jobs as Ray tasks of ``cpus`` CPUs each in the connected session (at most
    ``parallel`` submitted at once; default all, Ray queues them); the names of those that failed."""
    if not jobs:
        return []
    import ray
    from ray.util.queue import Queue

    token = uuid.uuid4().hex
    token_file = out / TOKEN_FILE
    token_file.write_text(token)
    reports = Queue(actor_options={"num_cpus": 0})
    task = ray.remote(num_cpus=cpus, max_retries=0)(_run)
    waiting, running, failed = list(jobs), {}, []
    try:
        while waiting or running:
            while waiting and len(running) < (parallel or len(jobs)):
                name, argv = waiting.pop(0)
                running[task.remote(str(out), name, argv, token, reports)] = name
            ready, _ = ray.wait(list(running), num_returns=1, timeout=POLL_S)
            for name, host, sees in reports.get_nowait_batch(reports.qsize()):
                print(f"started {name} on {host} (log {out / name}.log)" if sees else
                      f"error: {name}: node {host} does not see {out} (with a Ray cluster --out must be on a file "
                      "system every node mounts at the same path, e.g. NFS)", flush=True)
            for ref in ready:
                name = running.pop(ref)
                try:
                    code = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the task failed (its node was lost, say), not train.py
                    code = f"its Ray task failed ({type(exc).__name__})"
                if code != 0:
                    failed.append(name)
                if code is not None:  # None: reported above
                    print(f"{name}: {'done' if code == 0 else code if isinstance(code, str) else f'exit {code}'}",
                          flush=True)
    finally:
        try:  # interrupted: each task passes one SIGINT to its run, which writes its checkpoint and ends
            for ref in running:
                ray.cancel(ref)
            if running:
                ray.wait(list(running), num_returns=len(running))
        finally:
            reports.shutdown()
            token_file.unlink(missing_ok=True)
    return failed
