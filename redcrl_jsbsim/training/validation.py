"""Validation inside training, the best policy kept, early stopping.

Every ``validate_every`` training episodes the learner takes a snapshot of its agent (the acting actor: the
EMA actor when ``actor_ema_tau`` > 0) and hands it to a :mod:`validator <redcrl_jsbsim.episodes.validators>`,
which plays ``validation_episodes`` deterministic episodes (no exploration noise) at the scenario's own R_det
on the fixed seeds ``validation_seed + i`` (3000..3999, :mod:`~redcrl_jsbsim.episodes.seeding`) while the
learner goes on. A validation started at episode ``k`` is applied at episode ``k + validate_every`` (the learner
waits there only if it is not done yet) and once more at the end of the run (a last snapshot is validated
there and waited for): its row goes to ``validation.csv``, its scalars to TensorBoard (``eval/``), and if it is
the best so far the snapshot is written to ``ckpt/best.pt`` and ``best_policy.pt``. When and where it was
played never changes the run, and it draws from none of the run's random streams: episodes.csv is the same
with validation on or off.

Best: the highest validation SR; an equal SR with a shorter mean time to success also counts (a later
validation must be strictly better). Early stopping: the run ends once a validation's SR reaches
``early_stop_sr``, or after ``patience`` validations in a row without a new best (no further validation then).

The checkpoint keeps this bookkeeping and the snapshot of the validation in flight, so ``--resume`` plays that
one again and continues exactly (validation.csv is cut back to the checkpoint's rows). The best files are only
ever replaced by a better validation: after a crash they may hold a better one, from episodes played after
the checkpoint, which a resumed run keeps unless it does better.

Re-validation at the end (``reselect_top`` > 0): the snapshots of the ``reselect_top`` best validations are kept
as ``ckpt/candidates/`` while the run goes on; once it ends (after its last validation, also after an early
stop) each plays again on fresh seeds (``reselect_seed`` ..) of the training scenario and of every scenario in
``reselect_scenarios``, on all cores the learner no longer needs, and the candidate with the highest mean SR over
these scenarios becomes the best policy (``reselection.csv``; ties go to the better first-stage validation). The
best files' ``validation`` record then carries a ``reselection`` section. A run with a single validation has
nothing to choose from and skips it.
"""

from __future__ import annotations

import copy
import math
import time
from pathlib import Path
from typing import Any, Protocol

from tqdm import tqdm

from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.checkpoint import BEST_FILE, load_checkpoint, write_checkpoint
from redcrl_jsbsim.agent.config import AgentConfig
from redcrl_jsbsim.atomic import write_atomically
from redcrl_jsbsim.csv_log import CsvLog
from redcrl_jsbsim.env.termination import REASONS
from redcrl_jsbsim.episodes.evaluation import summarize, wilson_interval
from redcrl_jsbsim.episodes.validators import Validator, validation_job
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.policy import export_policy, read_card
from redcrl_jsbsim.training.resume import Position, progress_section
from redcrl_jsbsim.training.run_dir import RunDir
from redcrl_jsbsim.training.tb_events import EventLog

VALIDATION_CSV = "validation.csv"
RESELECTION_CSV = "reselection.csv"
CANDIDATES_DIR = "candidates"
BEST_POLICY_FILE = "best_policy.pt"
FAILURES = tuple(r for r in REASONS if r != "success")
FIELDS = ("episode", "updates", "env_steps", "wall_s", "episodes", "successes", "sr", "sr_low", "sr_high",
          "mean_time_to_success_s", *FAILURES, "best", "applied_at", "waited_s")
"""validation.csv: the snapshot's episode, updates, steps and training wall time; SR with its 95 % Wilson interval;
episodes per end reason; whether it became the best; the episode it was applied at; how long the learner waited
for it (0 when it was done in time; in-process: all of it)."""
TIMING_FIELDS = ("wall_s", "waited_s")
RESELECTION_FIELDS = ("candidate_episode", "candidate_sr", "scenario", "seeds", "episodes", "successes", "sr",
                      "sr_low", "sr_high", *FAILURES, "score", "chosen")
"""reselection.csv: one row per candidate and scenario; ``score`` is the candidate's mean SR over the scenarios,
``chosen`` 1 on the rows of the candidate that became the best policy."""


def reselection_rank_key(record: dict[str, Any]) -> tuple[float, float]:
    """Validations ordered best first (stable: of equals the earlier stays first): a higher SR, then a shorter
    mean time to success (None: no success; records keep no NaN, which checkpoints refuse). It orders the
    candidates of the re-validation and makes :func:`better`."""
    tts = record["mean_time_to_success_s"]
    return -record["sr"], math.inf if tts is None else tts


def better(new: dict[str, Any], old: dict[str, Any] | None) -> bool:
    """The best-policy rule: a higher SR, or the same SR with a shorter mean time to success."""
    return old is None or reselection_rank_key(new) < reselection_rank_key(old)


def _identity(record: dict[str, Any] | None) -> tuple[Any, ...] | None:
    """Which validation a record is (NaN-free, so two records of one validation compare equal)."""
    return None if record is None else (record["episode"], record["updates"], record["successes"])


class ValidationState:
    """What a checkpoint keeps of a run's validations."""

    def __init__(self) -> None:
        self.pending: dict[str, Any] | None = None
        """The snapshot in flight: episode, env_steps, updates, wall_s and the agent's state."""
        self.best: dict[str, Any] | None = None
        self.since_best = 0
        self.rows = 0
        """Rows of validation.csv."""
        self.last: dict[str, Any] | None = None
        """The last validation applied."""
        self.stopped: str | None = None
        """Why the run stopped early (None: it did not)."""
        self.candidates: list[dict[str, Any]] = []
        """The records of the ``reselect_top`` best validations, best first (their snapshots: ckpt/candidates/)."""
        self.reselected = False
        """Whether the candidates have been re-validated since the last validation."""

    def state_dict(self) -> dict[str, Any]:
        return {"pending": self.pending, "best": self.best, "since_best": self.since_best, "rows": self.rows,
                "last": self.last, "stopped": self.stopped, "candidates": self.candidates,
                "reselected": self.reselected}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.pending, self.best, self.last = state["pending"], state["best"], state["last"]
        self.since_best, self.rows, self.stopped = int(state["since_best"]), int(state["rows"]), state["stopped"]
        self.candidates = list(state.get("candidates", []))  # absent before re-validation existed
        self.reselected = bool(state.get("reselected", False))



class ValidatedRun(Protocol):
    """What validation uses of its :class:`~redcrl_jsbsim.training.training.Trainer`."""

    config: AgentConfig
    agent: Agent
    scenario: str
    validation: ValidationState
    episode: int
    env_steps: int
    worker_starts: int
    stop_requested: bool

    def position(self) -> Position:
        """Where the run stands."""

    def add_wall_time(self, seconds: float) -> None:
        """Count ``seconds`` as training wall time."""

    def run_section(self) -> dict[str, Any]:
        """The checkpoint's ``run`` section."""

class Validation:
    """Drives a run's validations from :func:`~redcrl_jsbsim.training.training.train`; close it to end its
    validator."""

    def __init__(self, trainer: ValidatedRun, run: RunDir, validator: Validator) -> None:
        self.trainer, self.run, self.validator = trainer, run, validator
        self.state: ValidationState = trainer.validation
        self.log = CsvLog(run.path / VALIDATION_CSV, FIELDS)
        self.best_file = run.checkpoint_file.with_name(BEST_FILE)
        self.policy_file = run.path / BEST_POLICY_FILE
        self.candidates_dir = run.checkpoint_file.parent / CANDIDATES_DIR
        self.on_disk = load_checkpoint(self.best_file).get("validation") if self.best_file.is_file() else None
        if self.on_disk is not None and _identity(self._policy_card()) != _identity(self.on_disk):
            self._export()  # killed between the two files: the policy file follows the checkpoint
        self.log.rewrite(self.log.read()[: self.state.rows])  # rows after the checkpoint are played again
        self._running: int | None = None
        """The episode of the snapshot the validator has (None: nothing started in this session)."""
        self._launch_s = 0.0

    # -- the loop's calls --------------------------------------------------------------
    def step(self, events: EventLog) -> None:
        """At the start of a session and after every booked episode: apply the validation that is due, start
        the next one."""
        st, every, episode = self.state, self.trainer.config.validate_every, self.trainer.episode
        self._ensure_launched()  # the one in flight at the checkpoint: played again
        if st.pending is not None and episode >= st.pending["episode"] + every:
            self._apply(events, episode)
        if not st.stopped and st.pending is None and episode > 0 and episode % every == 0 and not self._done(episode):
            self._start()
            self._ensure_launched()

    def finish(self, events: EventLog) -> None:
        """The end of the run: apply the one in flight, and validate the last snapshot unless it was."""
        for last in (False, True):
            if self.state.stopped:
                return
            if last and not self._done(self.trainer.episode):
                self._start()
            if self.state.pending is not None:
                self._ensure_launched()
                self._apply(events, self.trainer.episode)

    def close(self) -> None:
        self.validator.close()

    def postfix(self) -> dict[str, str]:
        """The progress bar's entry: the last validation SR."""
        return {} if self.state.last is None else {"val_SR": f"{self.state.last['sr']:.2f}"}

    # -- inside ------------------------------------------------------------------------
    def _done(self, episode: int) -> bool:
        return self.state.last is not None and self.state.last["episode"] == episode

    def _start(self) -> None:
        t = self.trainer
        self.state.pending = {**t.position().counters(), "agent": copy.deepcopy(t.agent.state_dict())}

    def _ensure_launched(self) -> None:
        """Hand the snapshot in flight to the validator unless it has it (a resumed session's first call)."""
        snap = self.state.pending
        if snap is None or self._running == snap["episode"]:
            return
        t = self.trainer
        started = time.perf_counter()
        self.validator.start(validation_job(t.config, t.scenario, snap["agent"]))
        self._running = snap["episode"]
        self._launch_s = time.perf_counter() - started  # an in-process validation plays here
        t.add_wall_time(self._launch_s)

    def _apply(self, events: EventLog, at: int) -> None:
        st, t, cfg = self.state, self.trainer, self.trainer.config
        snap = st.pending
        assert snap is not None
        started = time.perf_counter()
        results = self.validator.result()
        if len(results) != cfg.validation_episodes:
            raise RuntimeError(f"validation of episode {snap['episode']}: {len(results)} results of "
                               f"{cfg.validation_episodes} episodes")
        s = summarize(results)
        t.add_wall_time(time.perf_counter() - started)  # the learner's wait is training wall time
        waited = time.perf_counter() - started + self._launch_s
        low, high = wilson_interval(s.successes, s.episodes)
        tts = s.mean_time_to_success_s
        record = {**{k: snap[k] for k in ("episode", "updates", "env_steps", "wall_s")},
                  "minutes": round(snap["wall_s"] / 60.0, 3), "episodes": s.episodes, "successes": s.successes,
                  "sr": s.success_rate, "sr_low": low, "sr_high": high,
                  "mean_time_to_success_s": None if math.isnan(tts) else tts,
                  "reasons": dict(s.reasons),
                  "seeds": f"{cfg.validation_seed}..{cfg.validation_seed + cfg.validation_episodes - 1}"}
        improved = better(record, st.best)
        if improved:
            st.best, st.since_best = record, 0
            self._keep_best(snap, record)
        else:
            st.since_best += 1
        if cfg.reselect_top:
            self._rank(snap, record)
        st.pending, st.last = None, record
        self._running = None
        st.rows += 1
        self.log.append({**{k: record[k] for k in FIELDS if k in record}, "wall_s": round(snap["wall_s"], 3),
                         **{r: s.reasons.get(r, 0) for r in FAILURES}, "best": int(improved), "applied_at": at,
                         "waited_s": round(waited, 3)})
        events.write({f"eval/{tag}": value for tag, value in (
            ("success_rate", s.success_rate), ("sr_low", low), ("sr_high", high),
            ("mean_time_to_success_s", s.mean_time_to_success_s), ("best_sr", st.best["sr"]),
            ("snapshot_episode", snap["episode"])) if not math.isnan(value)}, t.env_steps)
        tqdm.write(f"validation of episode {snap['episode']}: SR {s.success_rate:.1%} [{low:.1%}, {high:.1%}] over "
                   f"{s.episodes} episodes" + (" (best so far)" if improved else f" (best {st.best['sr']:.1%})"))
        if cfg.early_stop_sr is not None and s.success_rate >= cfg.early_stop_sr:
            st.stopped = f"validation SR {s.success_rate:.1%} reached early_stop_sr {cfg.early_stop_sr:g}"
        elif cfg.patience and st.since_best >= cfg.patience:
            st.stopped = f"{st.since_best} validations without a new best (patience {cfg.patience})"

    def _keep_best(self, snap: dict[str, Any], record: dict[str, Any]) -> None:
        """ckpt/best.pt and best_policy.pt, unless the files hold a better validation (from a lost timeline)."""
        if self.on_disk is not None and not better(record, self.on_disk):
            return
        state = self._snapshot_state(snap, record)
        write_atomically(self.best_file, lambda f: write_checkpoint(f, state))
        self.on_disk = record
        self._export()

    def _snapshot_state(self, snap: dict[str, Any], record: dict[str, Any]) -> dict[str, Any]:
        """A validated snapshot as a checkpoint without replay buffer (what ckpt/best.pt holds)."""
        t = self.trainer
        return {"algo": t.config.algo, "obs_dim": t.agent.obs_dim, "act_dim": t.agent.act_dim,
                "config": t.config.to_dict(), "agent": snap["agent"], "run": t.run_section(),
                "progress": progress_section(snap, t.worker_starts), "validation": record}

    # -- re-validation at the end ------------------------------------------------------
    def _candidate_file(self, record: dict[str, Any]) -> Path:
        return self.candidates_dir / f"episode_{record['episode']:06d}.pt"

    def _rank(self, snap: dict[str, Any], record: dict[str, Any]) -> None:
        """Keep the snapshot as a candidate if its validation is among the ``reselect_top`` best."""
        st = self.state
        st.candidates = sorted([*st.candidates, record], key=reselection_rank_key)[: self.trainer.config.reselect_top]
        st.reselected = False
        if any(r is record for r in st.candidates):
            self.candidates_dir.mkdir(parents=True, exist_ok=True)
            state = self._snapshot_state(snap, record)
            write_atomically(self._candidate_file(record), lambda f: write_checkpoint(f, state))

    def reselect(self, validator: Validator) -> None:
        """Re-validate the candidates on fresh seeds (module docstring) and keep the best of them as the best
        policy; ``validator`` plays them. Returns early, leaving everything as it was, on a stop request."""
        st, t, cfg = self.state, self.trainer, self.trainer.config
        if not cfg.reselect_top or st.reselected or len(st.candidates) < 2:  # one candidate: nothing to choose
            return
        plays = [(t.scenario, cfg.reselect_episodes),
                 *((name, cfg.reselect_scenario_episodes) for name in cfg.reselect_scenarios)]
        tqdm.write(f"re-validation of the {len(st.candidates)} best snapshots on "
                   + ", ".join(f"{n} {Path(s).stem}" for s, n in plays) + f" episodes, {validator.description}")
        scored = []
        try:
            for record in st.candidates:
                state = load_checkpoint(self._candidate_file(record))
                rows = []
                for scenario, episodes in plays:
                    validator.start(validation_job(cfg, scenario, state["agent"], cfg.reselect_seed, episodes))
                    rows.append(_reselection_row(record, Path(scenario).stem, cfg.reselect_seed,
                                                 summarize(validator.result())))
                    if t.stop_requested:
                        return
                score = sum(r["sr"] for r in rows) / len(rows)
                tqdm.write(f"  snapshot of episode {record['episode']} (validation SR {record['sr']:.1%}): "
                           + ", ".join(f"{r['scenario']} {r['sr']:.1%}" for r in rows) + f"; mean {score:.1%}")
                scored.append((score, record, [{**r, "score": score} for r in rows], state))
        finally:
            validator.close()
        score, record, rows, state = max(scored, key=lambda x: x[0])  # the first of equal scores: the better one
        chosen = {**record, "reselection": {"score": score, "scenarios": {
            r["scenario"]: {k: r[k] for k in ("seeds", "episodes", "successes", "sr", "sr_low", "sr_high")}
            for r in rows}}}
        CsvLog(self.run.path / RESELECTION_CSV, RESELECTION_FIELDS).rewrite(
            [{**r, "chosen": int(rec is record)} for _, rec, rs, _ in scored for r in rs])
        state = {**state, "validation": chosen}
        write_atomically(self.best_file, lambda f: write_checkpoint(f, state))
        self.on_disk = chosen
        self._export()
        kept = {self._candidate_file(r) for r in st.candidates}
        for path in self.candidates_dir.glob("*.pt"):
            if path not in kept:
                path.unlink()
        st.reselected = True
        tqdm.write(f"best policy: the snapshot of episode {record['episode']} (mean re-validation SR {score:.1%})")

    def _export(self) -> None:
        export_policy(self.best_file, self.policy_file)

    def _policy_card(self) -> dict[str, Any] | None:
        try:
            return read_card(self.policy_file).get("validation") if self.policy_file.is_file() else None
        except ConfigError:
            return None


def _reselection_row(record: dict[str, Any], scenario: str, seed: int, s: Any) -> dict[str, Any]:
    """One row of reselection.csv (without its score)."""
    low, high = wilson_interval(s.successes, s.episodes)
    return {"candidate_episode": record["episode"], "candidate_sr": record["sr"], "scenario": scenario,
            "seeds": f"{seed}..{seed + s.episodes - 1}", "episodes": s.episodes, "successes": s.successes,
            "sr": s.success_rate, "sr_low": low, "sr_high": high, **{r: s.reasons.get(r, 0) for r in FAILURES}}
