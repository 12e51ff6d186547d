"""What each reward term pays per episode under the scripted guidance: compares readings of the reward.

    python examples/reward_terms.py --scenario lrgde_quick --episodes 100
    python examples/reward_terms.py --scenario lrgde_quick_spec_events --episodes 100

Prints the mean return by episode end and, per term of ``info["reward_terms"]`` (the scenario's
``reward.terms``), its mean sum over an episode; for the six events also how often each fires (a term equal to its r_j: exp(-0) on the step it
occurs). Episodes use seeds ``--seed`` onwards, as evaluate.py does.
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict

from redcrl_jsbsim.cli import non_negative_int, positive_int
from redcrl_jsbsim.env import LRGDEEnv
from redcrl_jsbsim.env.reward import EVENT_NAMES
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.guidance import ScriptedGuidance
from redcrl_jsbsim.episodes import iter_episodes


class TermTotals:
    """Episode observer summing every reward term and counting event fires."""

    def __init__(self, env: LRGDEEnv) -> None:
        events = env.scenario.reward.events
        self.r_j = {name: getattr(events, name) for name in EVENT_NAMES}
        self.sums: dict[str, float] = defaultdict(float)
        self.fires: dict[str, int] = defaultdict(int)

    def on_reset(self, env, obs, info, start) -> None: ...

    def on_step(self, env, action, obs, reward, terminated, truncated, info) -> None:
        for name, value in info["reward_terms"].items():
            self.sums[name] += value
            self.fires[name] += name in self.r_j and value != 0.0 and value == self.r_j[name]

    def on_episode_end(self, env, info) -> None: ...

    def close(self) -> None: ...


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="lrgde_quick", help="a file or a name in scenarios/")
    parser.add_argument("--episodes", type=positive_int, default=100)
    parser.add_argument("--seed", type=non_negative_int, default=0)
    args = parser.parse_args(argv)
    try:
        env = LRGDEEnv(args.scenario)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    totals = TermTotals(env)
    returns: dict[str, list[float]] = defaultdict(list)
    for result in iter_episodes(env, ScriptedGuidance.for_env(env), args.episodes, args.seed, observers=[totals],
                                progress=False):
        returns[result.reason].append(result.episode_return)
    env.close()
    n = args.episodes
    print(f"{args.scenario}, scripted, seeds {args.seed}..{args.seed + n - 1}")
    print("mean return: " + ", ".join(f"{r} {sum(v) / len(v):.2f} ({len(v)})" for r, v in sorted(returns.items())))
    paid = list(totals.sums)  # the terms the scenario chose (reward.terms), in the order the env reports them
    print("per episode: " + ", ".join(f"{t} {totals.sums[t] / n:+.2f}" for t in paid))
    print("fires per episode: " + ", ".join(f"{e} {totals.fires[e] / n:.2f}" for e in EVENT_NAMES if e in paid))
    return 0


if __name__ == "__main__":
    sys.exit(main())
