"""Does a stalled Tacview viewer slow the simulation? Steps per second of a live-streamed evaluation.

    python bench/tacview_stall.py [--scenario lrgde_quick] [--episodes 6] [--repeats 6]

Runs the same seeded evaluation (scripted policy) streaming to a Tacview
real-time server (a) with no viewer and (b) with one viewer that completes
the handshake and then never reads (a 4 KiB receive buffer), interleaved in
every repeat (in alternating order) so machine load hits both alike; steps
per CPU second of this process (what other processes on a shared machine
cannot inflate; the server never sleeps, so its cost is all CPU); prints the
fastest repeat of each and the median over repeats of (b)'s slowdown.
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
from redcrl_jsbsim.runner import run_episodes  # noqa: E402

TARGET_SLOWDOWN = 0.05


def steps_per_second(env: LRGDEEnv, episodes: int, stalled: bool) -> float:
    server = TacviewServer(TacviewAddress("127.0.0.1", 0))
    viewer = None
    if stalled:
        viewer = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        viewer.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        viewer.connect(server.local_address())
        viewer.sendall(MAGIC + b"stalled\n0\0")
        while not server.viewers:
            server.service()
    start = time.process_time()
    results = run_episodes(env, ScriptedGuidance.for_env(env), episodes, seed=0,
                           observers=[TacviewObserver(server)], progress=False)
    elapsed = time.process_time() - start
    if viewer is not None:
        viewer.close()
    return sum(r.steps for r in results) / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="lrgde_quick")
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--repeats", type=int, default=6)
    args = parser.parse_args()
    env = LRGDEEnv(args.scenario)
    best = {"no viewer": 0.0, "stalled viewer": 0.0}
    slowdowns = []
    for repeat in range(args.repeats):
        first_stalled = repeat % 2 == 1  # alternate the order: no variant always runs second
        rates = {first_stalled: steps_per_second(env, args.episodes, stalled=first_stalled)}
        rates[not first_stalled] = steps_per_second(env, args.episodes, stalled=not first_stalled)
        base, stall = rates[False], rates[True]
        best["no viewer"] = max(best["no viewer"], base)
        best["stalled viewer"] = max(best["stalled viewer"], stall)
        slowdowns.append(1.0 - stall / base)
    env.close()
    for name, rate in best.items():
        print(f"{name:15s} {rate:8.0f} steps per CPU second (fastest of {args.repeats})")
    slowdown = statistics.median(slowdowns)
    print(f"stalled / no viewer: {1.0 - slowdown:.3f} (slowdown {100 * slowdown:+.1f} %, median of repeats; "
          f"target < {100 * TARGET_SLOWDOWN:.0f} %): {'OK' if slowdown < TARGET_SLOWDOWN else 'MISSED'}")


if __name__ == "__main__":
    main()
