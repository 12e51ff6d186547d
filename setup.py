"""Build hook: the top-level data folders go into the wheel as ``redcrl_jsbsim/data/<folder>``.

The repository keeps aircraft/, scenarios/ and configs/ at its top level (one
copy in git); a wheel carries them inside the package, where
``redcrl_jsbsim.paths`` finds them once installed. Everything else is in
pyproject.toml. Editable installs read the checkout's folders directly.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

DATA_FOLDERS = ("aircraft", "scenarios", "configs", "policies")  # the ones present are copied


class BuildPyWithData(build_py):
    def run(self) -> None:
        super().run()
        if self.editable_mode:
            return
        root = Path(__file__).resolve().parent
        for name in DATA_FOLDERS:
            if (root / name).is_dir():
                target = Path(self.build_lib) / "redcrl_jsbsim" / "data" / name
                shutil.rmtree(target, ignore_errors=True)
                shutil.copytree(root / name, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


setup(cmdclass={"build_py": BuildPyWithData})
