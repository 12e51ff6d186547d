"""Every training run on its own (issue 19's per-seed table): how long it took to learn, which policy it hands
over and how that policy does on held-out test episodes, beside the scripted guidance on the same seeds.

    python evaluate.py --runs runs/redcrl_lrgde_quick_seed* --per-run --test-episodes 100 --workers 2 --out DIR

Per run (:func:`~redcrl_jsbsim.experiments.comparison.read_run`): its episodes, minutes and updates; LT (the
first episode whose reported DSR reaches the run's CSR, from ``episodes.csv``) with its minutes and updates, or
the peak DSR; the policy it hands over, as ``evaluate.py --checkpoint RUN_DIR`` takes it: the best validated one
(``ckpt/best.pt``, with the record of its validation) or, in a run without one (started before validation, or
with ``validate_every 0``), the latest checkpoint, said so in the row; that policy's SR and failure reasons on
each test scenario over the seeds ``TEST_SEED ..``. The scripted guidance plays the same seeds once per scenario.

Each test evaluation is kept as ``evaluate.py --out`` keeps a plain one (``episodes.csv``, ``summary.json``,
written atomically), in ``RUN/tests/<scenario>_<first seed>_<episodes>/`` (the scripted guidance's in
``DIR/tests/scripted_<scenario>_...``), and reused while its summary names the same policy file and scenario
content (both by SHA-256) and seeds: run again after adding a run, the command evaluates only the new one.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, NamedTuple

from redcrl_jsbsim.agent.checkpoint import best_or_resolved, load_checkpoint
from redcrl_jsbsim.agent.presets import DISPLAY_NAMES
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.episodes.evaluation import EvaluationSummary, summarize, write_evaluation
from redcrl_jsbsim.episodes.rollout import EpisodeResult
from redcrl_jsbsim.experiments.comparison import RunRecord, read_run
from redcrl_jsbsim.experiments.per_run_table import ActingPolicy, PerRun, ordered, per_run_markdown
from redcrl_jsbsim.experiments.plots import plot_per_run
from redcrl_jsbsim.scenario import load_scenario
from redcrl_jsbsim.scenario.schema import Scenario
from redcrl_jsbsim.training.resume import Position
from redcrl_jsbsim.validate import check_output_dir

TEST_SEED = 1000
"""First env seed of the test episodes (the README's 1000..1099; validation plays 3000..3999)."""
TEST_SCENARIOS = ("lrgde_quick", "lrgde_default")
"""What the policies are tested on unless ``--test-scenarios`` says otherwise."""
TESTS_DIR = "tests"
"""Where a run directory (and the output directory, for the scripted guidance) keeps its test evaluations."""
IDENTITY = ("policy_sha256", "scenario_sha256", "seeds")
"""What a kept evaluation must match to be reused."""

HeldOutPlay = Callable[[Path | None, str, range, str], Iterable[EpisodeResult]]
"""(policy file, or None: the scripted guidance; scenario; env seeds; progress label) -> the test episodes, in
seed order (``evaluate.py`` plays them as a plain evaluation: here or on ``--workers`` processes)."""


class HeldOutTest(NamedTuple):
    """One test evaluation: its summary, and whether it was reused from where it was kept."""

    summary: EvaluationSummary
    reused: bool


def acting_policy(run: RunRecord) -> ActingPolicy:
    """The policy ``evaluate.py --checkpoint RUN_DIR`` acts with, and where in the run it was taken."""
    file, best = best_or_resolved(run.path)
    state = load_checkpoint(file)
    if not best:
        at = Position.of_checkpoint(state)
        return ActingPolicy(file, None, at.episode, at.wall_s / 60.0, at.updates)
    record = state.get("validation")
    if not isinstance(record, dict):
        raise ConfigError(file, "validation", "the record of the validation that made it the best")
    return ActingPolicy(file, record, int(record["episode"]), float(record["wall_s"]) / 60.0, int(record["updates"]))


def file_sha256(path: Path) -> str:
    """The SHA-256 of a file's bytes (what a kept evaluation's policy is known by)."""
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


def _kept(folder: Path, about: dict[str, Any]) -> EvaluationSummary | None:
    """The summary kept in ``folder`` when it is of the evaluation ``about`` describes, else None."""
    try:
        kept = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(kept, dict) or any(kept.get(k) != about[k] for k in IDENTITY):
        return None
    if any(k not in kept for k in EvaluationSummary._fields):
        return None
    return EvaluationSummary(**{k: math.nan if kept[k] is None else kept[k] for k in EvaluationSummary._fields})


def held_out_test(folder: Path, about: dict[str, Any], play: Callable[[], Iterable[EpisodeResult]]) -> HeldOutTest:
    """The evaluation kept in ``folder`` if it matches ``about``, else ``play()``'s, kept there."""
    kept = _kept(folder, about)
    if kept is not None:
        return HeldOutTest(kept, True)
    results = list(play())
    write_evaluation(folder, results, about)
    return HeldOutTest(summarize(results), False)


def load_test_scenarios(names: Sequence[str]) -> dict[str, tuple[str, Scenario]]:
    """Scenario name -> (as given, loaded); ConfigError for a bad file or two scenarios of one name."""
    loaded: dict[str, tuple[str, Scenario]] = {}
    for given in names:
        scenario = load_scenario(given)
        if scenario.name in loaded:
            raise ConfigError(given, "--test-scenarios", f"scenarios of different names (two are {scenario.name!r})")
        loaded[scenario.name] = (given, scenario)
    return loaded


def write_per_run(run_paths: Sequence[str | Path], out_dir: Path, play: HeldOutPlay, episodes: int,
                  scenarios: Sequence[str] = TEST_SCENARIOS, report: Callable[[str], None] = print
                  ) -> tuple[str, Path, Path]:
    """Read every run and its policy and load every scenario (ConfigError before any episode), test what is not
    kept yet (``report`` hears of each evaluation, reused or played), then write ``per_run.md`` and
    ``per_run.png`` into ``out_dir``; returns the markdown and the two paths."""
    runs = [read_run(p) for p in run_paths]
    policies = [acting_policy(r) for r in runs]
    tests = load_test_scenarios(scenarios)
    for run in runs:
        check_output_dir(run.path / TESTS_DIR, "--runs")
    check_output_dir(out_dir / TESTS_DIR, "--out")
    seeds = range(TEST_SEED, TEST_SEED + episodes)
    span = f"{seeds.start}..{seeds.stop - 1}"

    def evaluate(folder: Path, file: Path | None, given: str, scenario: Scenario, label: str) -> EvaluationSummary:
        about = {"policy": "scripted" if file is None else str(file),
                 "policy_sha256": None if file is None else file_sha256(file), "scenario": scenario.name,
                 "scenario_sha256": scenario.content_sha256(), "seeds": span}
        done = held_out_test(folder, about, lambda: play(file, given, seeds, f"{label} on {scenario.name}"))
        report(f"{label} on {scenario.name}, seeds {span}: " + ("reused" if done.reused else "evaluated, kept")
               + f" in {folder}")
        return done.summary

    key = f"{TEST_SEED}_{episodes}"
    scripted = {name: evaluate(out_dir / TESTS_DIR / f"scripted_{name}_{key}", None, given, scenario,
                           "scripted guidance") for name, (given, scenario) in tests.items()}
    rows = [PerRun(run, policy, {name: evaluate(run.path / TESTS_DIR / f"{name}_{key}", policy.file, given, scenario,
                                            str(run.path)) for name, (given, scenario) in tests.items()})
            for run, policy in zip(runs, policies)]
    text = per_run_markdown(rows, scripted, seeds)
    try:
        md = write_atomically(out_dir / "per_run.md", lambda f: f.write(text.encode()))
    except OSError as exc:
        raise ConfigError(out_dir, "--out", f"a writable directory ({exc.strerror or exc})") from None
    rows = ordered(rows)
    png = plot_per_run([(DISPLAY_NAMES[r.run.algo], f"s{r.run.seed}") for r in rows],
                       {name: [r.tests[name] for r in rows] for name in tests}, scripted, out_dir / "per_run.png")
    return text, md, png
