"""README.md's commands run as written on a copy of the checkout (slow: run by .ci/run with ``-m slow``).

The shell blocks (```sh) are run line by line in order, in one copy, with ``.venv/bin/python`` standing for
this interpreter and episode counts cut to 2 (``--episodes N``); the python blocks are run as scripts. The
set-up command's install part and the test command are not run here: .ci/run runs exactly those (checked).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
INSTALL = "python3 -m venv .venv && .venv/bin/pip install -e '.[dev,docs]' && "
TEST_COMMAND = ".venv/bin/python -m pytest"
SHORT_EPISODES = 2


def blocks(text: str, language: str) -> list[str]:
    """The fenced blocks of ``language`` in ``text``, in order."""
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.M | re.S)


def commands(text: str) -> list[str]:
    """Every command line of the shell blocks (backslash continuations joined)."""
    lines = "\n".join(blocks(text, "sh")).replace("\\\n", " ").splitlines()
    return [line.strip() for line in lines if line.strip() and not line.startswith("#")]


def shortened(command: str) -> str:
    """``command`` with this interpreter for .venv/bin/python and at most SHORT_EPISODES episodes."""
    command = command.replace(".venv/bin/python", sys.executable)
    return re.sub(r"--episodes (\d+)", lambda m: f"--episodes {min(int(m.group(1)), SHORT_EPISODES)}", command)


def test_ci_runs_the_readmes_install_and_test_commands():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    first = commands(readme)[0]
    assert first.startswith(INSTALL)
    assert "pip install --quiet -e '.[dev,docs]'" in ci
    assert f"```\n{TEST_COMMAND}\n```" in readme and f"\n{TEST_COMMAND}\n" in ci
    assert len(readme.splitlines()) <= 300


def _copy(tmp_path: Path) -> Path:
    tracked = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.split()
    copy = tmp_path / "checkout"
    for name in tracked:
        if (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    return copy


@pytest.mark.slow
def test_readme_commands_run_as_written(tmp_path):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    copy = _copy(tmp_path)
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "PYTHONPATH": str(copy), "NO_MKDOCS_2_WARNING": "1"}
    lines = commands(readme)
    lines[0] = lines[0].removeprefix(INSTALL)
    for line in lines:
        out = subprocess.run(shortened(line), shell=True, cwd=copy, env=env, capture_output=True, text=True,
                             timeout=600)
        assert out.returncode == 0, f"{line}\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}"
    assert (copy / "runs/redcrl_lrgde_quick_seed0/ckpt/latest.pt").is_file()
    assert (copy / "out/tour.zip.acmi").is_file() and (copy / "out/tour.png").is_file()
    assert (copy / "site/index.html").is_file()
    for script in blocks(readme, "python"):
        out = subprocess.run([sys.executable, "-c", script], cwd=copy, env=env, capture_output=True, text=True,
                             timeout=600)
        assert out.returncode == 0, f"{script}\n{out.stderr[-2000:]}"
