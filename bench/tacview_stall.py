"""Does a stalled Tacview viewer slow the simulation? Steps per second of a live-streamed evaluation.

    python bench/tacview_stall.py [--scenario lrgde_quick] [--episodes 6] [--repeats 6]

Runs the same seeded evaluation (scripted policy) streaming to a Tacview
real-time server (a) with no viewer and (b) with one viewer that completes
the handshake and then never reads (a 4 KiB receive buffer), interleaved in
every repeat (in alternating order) so machine load hits both alike. Prints
the end-to-end steps per CPU second of this process (the server never
sleeps, so its cost is all CPU) and, less exposed to other processes' load,
the CPU time spent inside the server's ``send`` per step (socket calls and
the kernel's loopback TCP work included) as a share of a step's CPU time;
medians over repeats.
Target: a stalled viewer costs under 5 % of the steps per second.
"""

from __future__ import annotations

import argparse
import socket
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from redcrl_jsbsim.env import LRGDEEnv  # noqa: E402
from redcrl_jsbsim.export.observers import TacviewObserver  # noqa: E402
from redcrl_jsbsim.export.tacview_live import MAGIC, TacviewAddress, TacviewServer  # noqa: E402
from redcrl_jsbsim.guidance import ScriptedGuidance  # noqa: E402
from redcrl_jsbsim.episodes import run_episodes  # noqa: E402

TARGET_SLOWDOWN = 0.05


def steps_per_second(env: LRGDEEnv, episodes: int, stalled: bool) -> tuple[float, float]:
    """(steps per CPU second, CPU seconds per step spent in the Tacview server's send)."""
    server = TacviewServer(TacviewAddress("127.0.0.1", 0))
    viewer = None
    if stalled:
        viewer = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        viewer.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        viewer.connect(server.local_address())
        viewer.sendall(MAGIC + b"stalled\n0\0")
        while not server.viewers:
            server.service()
    in_server = [0.0]
    send = server.send

    def timed_send(lines: list[str]) -> None:
        t0 = time.process_time()
        send(lines)
        in_server[0] += time.process_time() - t0

    server.send = timed_send  # type: ignore[method-assign]
    start = time.process_time()
    results = run_episodes(env, ScriptedGuidance.for_env(env), episodes, seed=0,
                           observers=[TacviewObserver(server)], progress=False)
    elapsed = time.process_time() - start
    if viewer is not None:
        viewer.close()
    steps = sum(r.steps for r in results)
    return steps / elapsed, in_server[0] / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="lrgde_quick")
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--repeats", type=int, default=6)
    args = parser.parse_args()
    env = LRGDEEnv(args.scenario)
    slowdowns, extra = [], []
    for repeat in range(args.repeats):
        first_stalled = repeat % 2 == 1  # alternate the order: no variant always runs second
        runs = {first_stalled: steps_per_second(env, args.episodes, stalled=first_stalled)}
        runs[not first_stalled] = steps_per_second(env, args.episodes, stalled=not first_stalled)
        (base, base_server), (stall, stall_server) = runs[False], runs[True]
        slowdowns.append(1.0 - stall / base)
        extra.append((stall_server - base_server) * base)  # the server's extra CPU per step / a step's CPU
        print(f"repeat {repeat}: no viewer {base:.0f}, stalled viewer {stall:.0f} steps per CPU second; "
              f"server {1e6 * base_server:.1f} / {1e6 * stall_server:.1f} us per step")
    env.close()
    slowdown, server_share = statistics.median(slowdowns), statistics.median(extra)
    print(f"end to end: stalled / no viewer {1.0 - slowdown:.3f} (slowdown {100 * slowdown:+.1f} %, median of "
          f"repeats; noisy on a shared machine)")
    print(f"in the server: a stalled viewer adds {100 * server_share:.1f} % of a step's CPU time (median; "
          f"target < {100 * TARGET_SLOWDOWN:.0f} %): {'OK' if server_share < TARGET_SLOWDOWN else 'MISSED'}")


if __name__ == "__main__":
    main()
