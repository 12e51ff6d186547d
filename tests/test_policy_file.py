"""Policy files: exported from a real run, small, weights-only, act exactly like the run's agent, load through
``redcrl_jsbsim.load_policy`` and ``evaluate.py --checkpoint``; a policy file is no checkpoint to resume."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

import redcrl_jsbsim
from agent_support import SMALL, TINY, load_script, set_flags
from redcrl_jsbsim.agent.agent import Agent
from redcrl_jsbsim.agent.checkpoint import checkpoint_path, load_checkpoint
from redcrl_jsbsim.errors import ConfigError
from redcrl_jsbsim.policy import export_policy, main, read_card

CPU = torch.device("cpu")


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("policy") / "run"
    train = load_script("train")
    assert train.main(["--algo", "redcrl", "--scenario", str(TINY), "--episodes", "2", "--run-dir", str(path),
                       "--device", "cpu", "--no-progress", "--seed", "3", *set_flags(SMALL)]) == 0
    return path


def test_exported_policy_acts_like_the_runs_agent(run: Path, tmp_path: Path) -> None:
    out = tmp_path / "p.pt"
    card = export_policy(run, out)
    assert out.stat().st_size < checkpoint_path(run).stat().st_size / 5  # no replay, critics or optimisers
    assert (card["algo"], card["scenario"], card["aircraft"], card["seed"], card["episodes"]) == \
        ("redcrl", "tiny_quick", "f16", 3, 2)
    assert card["updates"] > 0 and card["wall_s"] > 0 and read_card(out) == card
    raw = torch.load(out, weights_only=True)  # plain tensors and containers only
    assert "replay" not in raw and "agent" not in raw and set(raw["actor"]) == \
        set(Agent.from_checkpoint(run, CPU).learner.actor.state_dict())
    full, small = Agent.from_checkpoint(run, CPU), redcrl_jsbsim.load_policy(out)
    obs = np.random.default_rng(0).uniform(-1, 1, (12, 11)).astype(np.float32)
    full.reset()
    small.reset()
    actions = [(full.act(o), small.act(o)) for o in obs]
    assert all(np.array_equal(a, b) for a, b in actions)
    assert len({float(a[0]) for a, _ in actions}) > 1  # a real, input-dependent policy


def test_evaluate_takes_a_policy_file(run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.pt"
    export_policy(run, out)
    evaluate = load_script("evaluate")
    assert evaluate.main(["--checkpoint", str(out), "--scenario", str(TINY), "--episodes", "2",
                          "--no-progress"]) == 0
    assert "SR" in capsys.readouterr().out


def test_a_policy_file_is_not_a_checkpoint_to_resume(run: Path, tmp_path: Path) -> None:
    out = tmp_path / "p.pt"
    export_policy(run, out)
    with pytest.raises(ConfigError, match="format"):
        load_checkpoint(out)  # what --resume reads
    with pytest.raises(ConfigError, match="policy file"):
        read_card(checkpoint_path(run))


def test_cli_errors_are_one_line_and_write_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.pt"
    assert main([str(tmp_path / "absent"), str(out)]) == 2
    assert main([str(tmp_path), str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("error: ") == 2 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_a_policy_reshipped_for_another_scenario_keeps_its_weights_and_names_both(run: Path, tmp_path: Path,
                                                                                  capsys: pytest.CaptureFixture[str]
                                                                                  ) -> None:
    first, second = tmp_path / "p.pt", tmp_path / "q.pt"
    export_policy(run, first)
    assert main([str(first), str(second), "--for-scenario", "lrgde_default"]) == 0
    card, raw_first, raw_second = read_card(second), torch.load(first), torch.load(second)
    assert (card["scenario"], card["trained_on"]) == ("lrgde_default", "tiny_quick")
    assert {k: v for k, v in card.items() if k not in ("scenario", "trained_on")} == \
        {k: v for k, v in read_card(first).items() if k not in ("scenario", "trained_on")}
    assert all(torch.equal(raw_first["actor"][k], raw_second["actor"][k]) for k in raw_first["actor"])
    assert main([str(first), str(tmp_path / "r.pt"), "--for-scenario", "no_such_scenario"]) == 2
    assert "no_such_scenario" in capsys.readouterr().err and not (tmp_path / "r.pt").exists()
