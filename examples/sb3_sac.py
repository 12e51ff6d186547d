"""Train Stable-Baselines3's SAC (or TD3) on redcrl_jsbsim/LRGDE-v0, then evaluate it as evaluate.py does.

    python examples/sb3_sac.py --scenario lrgde_quick --minutes 5 --eval-episodes 50
    python examples/sb3_sac.py --algo td3 --timesteps 20000 --save runs/sb3_td3.zip

The env comes from ``gym.make`` unchanged and the algorithm with SB3's
defaults ("MlpPolicy", gamma 0.99, ...), as a new user would start. Every
training episode flies the scenario's own (final) detection range: there is
no curriculum here, unlike train.py. The evaluation uses seeds the training
never drew (``--eval-seed`` onwards) and prints the lines evaluate.py prints.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback

import redcrl_jsbsim
from redcrl_jsbsim.cli import positive_float, positive_int
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.episodes import format_summary, run_episodes, summarize

ALGOS: dict[str, type[BaseAlgorithm]] = {"sac": SAC, "td3": TD3}


class Budget(BaseCallback):
    """Stops ``learn`` after ``seconds`` of wall time; counts episodes and their successes."""

    def __init__(self, seconds: float | None) -> None:
        super().__init__()
        self.seconds, self.episodes, self.successes = seconds, 0, 0
        self.deadline = float("inf")

    def _on_training_start(self) -> None:
        if self.seconds is not None:
            self.deadline = time.monotonic() + self.seconds

    def _on_step(self) -> bool:
        for done, info in zip(self.locals["dones"], self.locals["infos"]):
            if done:
                self.episodes += 1
                self.successes += info["reason"] == "success"
        return time.monotonic() < self.deadline


class SB3Policy:
    """The project's Policy protocol over a trained SB3 model (deterministic actions)."""

    def __init__(self, model: BaseAlgorithm) -> None:
        self.model = model

    def reset(self) -> None:
        pass

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return self.model.predict(obs, deterministic=True)[0]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--algo", choices=list(ALGOS), default="sac", help="SB3 algorithm (default: sac)")
    parser.add_argument("--scenario", default="lrgde_quick", help="scenario file or name (default: %(default)s)")
    parser.add_argument("--timesteps", type=positive_int, default=1_000_000, help="most env steps to train")
    parser.add_argument("--minutes", type=positive_float, default=None, help="also stop after M minutes of training")
    parser.add_argument("--learning-starts", type=int, default=100, help="random steps before learning (SB3: 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the model and the first training episode")
    parser.add_argument("--eval-episodes", type=int, default=20, help="deterministic test episodes (default: 20)")
    parser.add_argument("--eval-seed", type=int, default=100_000, help="seed of the first test episode")
    parser.add_argument("--save", metavar="PATH", help="write the trained model (SB3 .zip) to PATH")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        env = gym.make(redcrl_jsbsim.ENV_ID, scenario=args.scenario)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    env.reset(seed=args.seed)
    torch.set_num_threads(1)  # small networks learn fastest single-threaded on a CPU (as train.py does)
    model = ALGOS[args.algo]("MlpPolicy", env, learning_starts=args.learning_starts, seed=args.seed, device="cpu")
    budget = Budget(None if args.minutes is None else 60.0 * args.minutes)
    start = time.monotonic()
    model.learn(total_timesteps=args.timesteps, callback=budget)
    minutes = (time.monotonic() - start) / 60.0
    env.close()
    print(f"{args.algo} on {args.scenario}: {model.num_timesteps} steps, {budget.episodes} episodes in "
          f"{minutes:.1f} min; training SR {budget.successes}/{budget.episodes}", flush=True)
    if args.save:
        model.save(args.save)
        print(f"wrote {args.save}")
    if args.eval_episodes > 0:
        test_env = gym.make(redcrl_jsbsim.ENV_ID, scenario=args.scenario)
        results = run_episodes(test_env, SB3Policy(model), args.eval_episodes, args.eval_seed, progress=False)
        test_env.close()
        print(format_summary(summarize(results)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
