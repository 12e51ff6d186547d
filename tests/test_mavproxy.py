"""MAVProxy (the package index's, headless, driven through its standard input) against redcrl-fly: it lists the
fence and the mission, pauses (`long DO_PAUSE_CONTINUE 0`), and `guided LAT LON ALT` retasks the UAV."""

from __future__ import annotations

import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

from gcs_support import LOOPBACK, Fly, Gcs, m
from redcrl_jsbsim.export.mavlink_link import deg_e7

MAVPROXY = shutil.which("mavproxy.py") or str(Path(sys.executable).parent / "mavproxy.py")


class MavProxy:
    """mavproxy.py on ``--master=udpout:127.0.0.1:PORT``; commands go to its standard input, its output is kept."""

    def __init__(self, port: int, state_dir: Path) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, MAVPROXY, f"--master=udpout:{LOOPBACK}:{port}", f"--state-basedir={state_dir}",
             "--default-modules=wp,fence,mode,cmdlong,param", "--source-system=250"],
            cwd=state_dir, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines: list[str] = []
        threading.Thread(target=lambda: self.lines.extend(self.proc.stdout), daemon=True).start()  # type: ignore

    def text(self) -> str:
        return "".join(self.lines)

    def wait_for(self, needle: str, timeout: float = 20.0) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if needle in self.text():
                return True
            time.sleep(0.05)
        return False

    def run(self, command: str, until: str) -> bool:
        self.proc.stdin.write(command + "\n")  # type: ignore[union-attr]
        self.proc.stdin.flush()  # type: ignore[union-attr]
        return self.wait_for(until)

    def close(self) -> None:
        try:
            self.proc.stdin.close()  # type: ignore[union-attr]  # end of input: MAVProxy stops
            self.proc.wait(10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()
            self.proc.wait()


def test_mavproxy_lists_the_fence_and_the_mission_and_guided_retasks_the_uav(tmp_path):
    with Fly("--policy", "scripted", "--scenario", "lrgde_quick", "--mavlink", f"udpin:{LOOPBACK}:0") as fly:
        mavproxy = MavProxy(fly.port, tmp_path)
        try:
            assert mavproxy.wait_for("online system 1"), mavproxy.text()
            assert mavproxy.run("fence list", "Saved 2 fence items"), mavproxy.text()
            assert mavproxy.run("wp list", "Saved 1 waypoints"), mavproxy.text()
            assert mavproxy.run("long DO_PAUSE_CONTINUE 0", "DO_PAUSE_CONTINUE: ACCEPTED"), mavproxy.text()
            assert mavproxy.run("guided 40.01 20.01 0", "DO_REPOSITION: ACCEPTED"), mavproxy.text()
        finally:
            mavproxy.close()
        gcs = Gcs(fly.port)
        gcs.hello()
        (target,) = gcs.download(m.MAV_MISSION_TYPE_MISSION)
    fence_lines = [line for line in mavproxy.text().splitlines() if line.startswith("5004 ")]
    assert len(fence_lines) == 2 and all(" p1=" in line for line in fence_lines)  # two circles with radii
    assert (target.x, target.y) == (deg_e7(40.01), deg_e7(20.01))
    assert mavproxy.proc.returncode is not None
