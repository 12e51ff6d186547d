"""Re-simulate a recorded episode through the real env and measure how far it strays from the file.

The env is deterministic (same seed, same actions and operator edits at the
same decisions, same trajectory bit for bit), so the expected deviation is exactly zero; anything else means the
recording, the scenario resolution or the simulation changed.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from redcrl_jsbsim import ENV_ID
from redcrl_jsbsim.env.contract import adapter_for
from redcrl_jsbsim.env.make import env_for
from redcrl_jsbsim.env.operator import edit_from_json
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.export.capture import EpisodeCapture
from redcrl_jsbsim.export.recording import RADII_FIELDS, Recording
from redcrl_jsbsim.scenario import validate_scenario

class Deviation(NamedTuple):
    """Largest absolute difference over every recorded column (on the rows both runs have), and where."""

    max_abs: float
    field: str
    step: int  #: row of the largest difference (-1 if none)
    first_step: int  #: first row where any column differs (-1 if none)
    steps_recorded: int
    steps_resimulated: int
    fields: dict[str, float]
    events_equal: bool
    outcome_equal: bool

    @property
    def exact(self) -> bool:
        return (self.max_abs == 0.0 and self.steps_recorded == self.steps_resimulated
                and self.events_equal and self.outcome_equal)

    def describe(self) -> str:
        where = f" ({self.field} at step {self.step}, first difference at step {self.first_step})" \
            if self.max_abs > 0 else ""
        length = "" if self.steps_resimulated == self.steps_recorded else \
            f", but the re-simulation ran {self.steps_resimulated} steps"
        return (f"verify: largest deviation {self.max_abs:.6g}{where} over {self.steps_recorded} steps{length}; "
                f"events {'identical' if self.events_equal else 'DIFFER'}, "
                f"outcome {'identical' if self.outcome_equal else 'DIFFERS'}")


def resimulate(recording: Recording, source: str = "episode") -> Recording:
    """Run the recorded actions again from the recorded seed; returns the new recording."""
    h = recording.header
    if h.seed is None:
        raise ConfigError(source, "header.seed",
                          "a seed (this episode was reset without one and cannot be re-simulated)")
    scenario = validate_scenario(h.scenario.resolved, f"{source}: header.scenario.resolved")
    env = env_for(scenario, aircraft=h.aircraft)
    try:
        capture, world = EpisodeCapture(), adapter_for(env).world()
        options = {key: value for key, value in h.options.items() if key not in ("scenario", "aircraft")}
        _, info = env.reset(seed=h.seed, options=options)
        capture.begin(env, info, h.seed, h.episode_index, h.options, ENV_ID, h.stage)
        edits: dict[int, list] = {}
        for item in h.edits:
            edits.setdefault(item["step"], []).append(edit_from_json(item))
        for i, action in enumerate(recording["actions"]):
            for edit in edits.get(i, ()):
                world.edit(edit)
            _, reward, terminated, truncated, info = env.step(action)
            capture.add(env, action, reward, info)
            if terminated or truncated:
                break
        return capture.recording()
    finally:
        env.close()


def compare(recorded: Recording, resimulated: Recording) -> Deviation:
    """Compare every recorded column on the rows both have (NaN equals NaN, NaN against a number is inf)."""
    n = min(recorded.n_steps, resimulated.n_steps)
    fields: dict[str, float] = {}
    worst, worst_field, worst_step, first = 0.0, "", -1, -1
    theirs = resimulated.columns()
    for name, mine in recorded.columns().items():
        per_step = name not in RADII_FIELDS  # the radii are per threat, fixed for the episode
        a = (mine[:n] if per_step else mine).astype(np.float64)
        b = (theirs[name][:n] if per_step else theirs[name]).astype(np.float64)
        if a.shape != b.shape:  # a different number of threats
            fields[name] = math.inf
            worst, worst_field, worst_step, first = math.inf, name, 0, 0
            continue
        diff = np.where(np.isnan(a) & np.isnan(b), 0.0, np.abs(a - b))
        diff = np.where(np.isnan(diff), math.inf, diff)
        rows = diff.reshape(diff.shape[0], -1).max(axis=1) if per_step else np.array([diff.max(initial=0.0)])
        fields[name] = float(rows.max(initial=0.0))
        if fields[name] > worst:
            worst, worst_field, worst_step = fields[name], name, int(np.argmax(rows))
        differing = np.flatnonzero(rows > 0)
        if differing.size and (first < 0 or differing[0] < first):
            first = int(differing[0])
    same_outcome = (recorded.header.reason, recorded.header.threat_index) == (
        resimulated.header.reason, resimulated.header.threat_index)
    return Deviation(worst, worst_field, worst_step, first, recorded.n_steps, resimulated.n_steps, fields,
                     recorded.events == resimulated.events, same_outcome)
