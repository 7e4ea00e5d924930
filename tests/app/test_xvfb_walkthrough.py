"""The editor under a real X server (Xvfb, QT_QPA_PLATFORM=xcb), driven with xdotool the
way a person would: open, run cues, review, validate, measure, edit, save, export,
reopen, quit, with no traceback (``scripts/xvfb-walkthrough.py``)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "xvfb-walkthrough.py"
MISSING = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]


@pytest.mark.skipif(
    bool(MISSING),
    reason=f"{' and '.join(MISSING)} not installed (Debian: apt-get install xvfb xdotool, "
    "listed in scripts/system-packages.txt)",
)
def test_a_person_at_a_real_x_server(tmp_path):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--python", sys.executable, "--keep", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=400,
    )
    assert done.returncode == 0, done.stderr + done.stdout
    steps = [line for line in done.stdout.splitlines() if line.startswith("ok  ")]
    assert len(steps) == 11, done.stdout
    assert "no traceback" in steps[-1]
