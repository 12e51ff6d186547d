"""Short demo flight of the n_z autopilot: prints its tracking figures and writes a plot.

    python -m redcrl_jsbsim.flight.demo [--aircraft f16] [--out out/flight_demo.png]

The aircraft flies level, turns right and left at its n_z limit, then at half the
limit, then levels off. Printed: the step-response figures of the two limit turns and
how well altitude and airspeed were held over the whole flight.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from redcrl_jsbsim.cli import add_version, bad_input
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.flight.aircraft import available_aircraft
from redcrl_jsbsim.flight.core import FlightCore
from redcrl_jsbsim.flight.response import demo_commands, fly, format_table, plot_tracking, step_test


def demo(aircraft: str, out: Path) -> Path:
    core = FlightCore(aircraft)
    limit = core.spec.limits.nz_max_g
    reports = [step_test(core, nz)[0] for nz in (limit, -limit)]
    traj = fly(core, demo_commands(core))
    alt, tas = traj.column("alt_m"), traj.column("tas_mps")
    print(f"{core.spec.name}: {core.spec.description}")
    print(f"n_z limit {limit:g} g, started at {alt[0]:.0f} m, {tas[0]:.0f} m/s "
          f"(status at the end: {core.status.name})")
    print(format_table(reports))
    print(f"{traj.t_s[-1]:.0f} s flight: altitude within {np.abs(alt - alt[0]).max():.1f} m, "
          f"airspeed within {100 * np.abs(tas / tas[0] - 1).max():.2f} %, "
          f"largest angle of attack {np.degrees(traj.column('alpha_rad')).max():.1f} deg")
    path = plot_tracking({f"{core.spec.name}: demo flight": traj}, out)
    print(f"plot: {path}")
    return path


def build_parser() -> argparse.ArgumentParser:
    """The arguments of ``python -m redcrl_jsbsim.flight.demo``."""
    parser = argparse.ArgumentParser(prog="python -m redcrl_jsbsim.flight.demo",
                                     description="Short demo flight of the n_z autopilot.")
    parser.add_argument("--aircraft", default="f16", help=f"one of: {', '.join(available_aircraft())}")
    parser.add_argument("--out", type=Path, default=Path("out/flight_demo.png"), help="PNG to write")
    return add_version(parser)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        demo(args.aircraft, args.out)
    except ConfigError as exc:
        return bad_input(exc)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
