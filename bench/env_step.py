"""Env steps per second against raw JSBSim decisions per second, measured in the same run.

    python bench/env_step.py [--scenario lrgde_default] [--rounds 5] [--steps 3000] [--envs 4]
    python bench/env_step.py --scenario lrgde_default_weather   # wind, gusts, turbulence, sensor errors on

Raw = the bundled JSBSim f16 alone (no autopilot, no Python around it): 12
``run()`` calls per 0.1 s decision, in the scenario's air (its steady wind and
turbulence model, drawn once: turbulence is JSBSim's own work on both sides of
the ratio; a still-air raw rate is printed beside it). Flight core = the project's n_z autopilot
flying the same aircraft (issue 2). Env = ``LRGDEEnv.step`` with pre-drawn
random actions on the default scenario, resets included. The three are
measured back to back in many short rounds and the ratio is the median of
the per-round ratios, so load from other processes that comes and goes hits
both sides of a ratio alike. Prints ``ratio: X.XX`` (env / raw; target >= 0.6)
and the resident memory each extra env costs.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import time
from pathlib import Path

import jsbsim
import numpy as np

from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.weather import draw_atmosphere
from redcrl_jsbsim.flight import STILL_AIR, Atmosphere
from redcrl_jsbsim.flight.atmosphere import FT, start_turbulence
from redcrl_jsbsim.scenario import load_scenario

SUBSTEPS = 12


def raw_fdm(air: Atmosphere = STILL_AIR) -> jsbsim.FGFDMExec:
    fdm = jsbsim.FGFDMExec(str(Path(jsbsim.get_default_root_dir())))
    fdm.set_debug_level(0)
    fdm.load_model("f16")
    fdm.set_dt(1.0 / 120.0)
    fdm["ic/h-sl-ft"] = 5000.0 / 0.3048
    fdm["ic/vt-fps"] = 250.0 / 0.3048
    fdm["ic/lat-geod-deg"], fdm["ic/long-gc-deg"] = 40.0, 20.0
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    fdm["fcs/throttle-cmd-norm"] = 0.6
    fdm["atmosphere/randomseed"] = air.seed
    fdm["atmosphere/wind-north-fps"] = air.wind_north_mps / FT
    fdm["atmosphere/wind-east-fps"] = air.wind_east_mps / FT
    start_turbulence(fdm, air)
    return fdm


def raw_rate(fdm: jsbsim.FGFDMExec, n: int) -> float:
    run = fdm.run
    t0 = time.perf_counter()
    for _ in range(n):
        for _ in range(SUBSTEPS):
            run()
    return n / (time.perf_counter() - t0)


def core_rate(env: LRGDEEnv, actions: np.ndarray, n: int) -> float:
    env.reset(seed=1)
    step, nz_max = env.flight.step, env.nz_max_g
    commands = [float(a) * nz_max for a in actions[:n, 0]]
    t0 = time.perf_counter()
    for nz in commands:
        step(nz)
    return n / (time.perf_counter() - t0)


def env_rate(env: LRGDEEnv, actions: np.ndarray, n: int, seed: int) -> float:
    env.reset(seed=seed)
    step = env.step
    t0 = time.perf_counter()
    for i in range(n):
        _, _, terminated, truncated, _ = step(actions[i])
        if terminated or truncated:
            env.reset()
    return n / (time.perf_counter() - t0)


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def memory_per_env(scenario: str, count: int) -> tuple[float, int, list[LRGDEEnv]]:
    """Resident bytes each env adds after the first (created and reset), and the process's resident size.

    Measured before anything is freed (the allocator would hand freed pages to the next env); the
    envs are returned so they stay alive until the benchmark ends.
    """
    first = LRGDEEnv(scenario)
    first.reset(seed=0)
    gc.collect()
    before = rss_bytes()
    envs = [LRGDEEnv(scenario) for _ in range(count)]
    for i, e in enumerate(envs):
        e.reset(seed=i)
    after = rss_bytes()
    return (after - before) / count, after, [first, *envs]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="lrgde_default")
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--steps", type=int, default=1000, help="decisions per round and contender")
    parser.add_argument("--envs", type=int, default=4, help="envs created for the memory figure")
    args = parser.parse_args()

    per_env, total, kept = memory_per_env(args.scenario, args.envs)
    env = kept[0]
    sc = load_scenario(args.scenario)
    air = draw_atmosphere(sc.atmosphere, np.random.default_rng(0), sc.timing.time_limit_s)
    fdm, still_fdm = raw_fdm(air), raw_fdm()
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (args.steps, 1)).astype(np.float32)
    raw_rate(fdm, 200), core_rate(env, actions, 200), env_rate(env, actions, 200, 0)  # warm-up
    raws, cores, envs, env_ratios, core_ratios = [], [], [], [], []
    for r in range(args.rounds):
        raws.append(raw_rate(fdm, args.steps))
        envs.append(env_rate(env, actions, args.steps, seed=r))
        cores.append(core_rate(env, actions, args.steps))
        env_ratios.append(envs[-1] / raws[-1])
        core_ratios.append(cores[-1] / raws[-1])
    raw, core, env_steps = (statistics.median(x) for x in (raws, cores, envs))
    raw_still = statistics.median(raw_rate(still_fdm, args.steps) for _ in range(3))
    for e in kept:
        e.close()

    weather = "still air" if sc.atmosphere.still else (
        f"wind {air.wind_mps:.1f} m/s, turbulence {sc.atmosphere.turbulence.model} "
        f"(severity {sc.atmosphere.turbulence.severity}), gusts {'on' if sc.atmosphere.gusts else 'off'}")
    sensors = "perfect sensors" if sc.sensor.errors.perfect else "sensor errors on"
    print(f"scenario {args.scenario} ({weather}; {sensors}), aircraft f16, random actions, {args.rounds} rounds x "
          f"{args.steps} decisions each (medians)")
    print(f"raw JSBSim decisions/s ({SUBSTEPS} run() calls, the scenario's air): {raw:,.0f}  "
          f"(in still air: {raw_still:,.0f})")
    print(f"flight core decisions/s: {core:,.0f}  (core / raw {statistics.median(core_ratios):.2f})")
    print(f"env steps/s: {env_steps:,.0f}")
    print(f"env Python per step beyond the flight core: {1e6 * (1 / env_steps - 1 / core):.1f} us")
    print(f"ratio: {statistics.median(env_ratios):.2f}  (env / raw, median of per-round ratios "
          f"{min(env_ratios):.2f}..{max(env_ratios):.2f}; target >= 0.6)")
    print(f"resident memory per env: {per_env / 2**20:.1f} MiB  ({args.envs} envs; process RSS "
          f"{total / 2**20:.0f} MiB)")


if __name__ == "__main__":
    main()
