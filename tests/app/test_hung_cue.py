"""A cue that never returns (it sleeps, ignoring its feedback): Cancel abandons it, Run
all works again, and closing the window ends the process."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import time
from pathlib import Path

from app_helpers import CornerCue, make_registry

from floored.io.native import save_document

SLEEPER = Path(__file__).resolve().parents[1] / "bad_plugins" / "sleeps_in_run.py"


def _sleeper_class() -> type:
    spec = importlib.util.spec_from_file_location("bad_sleeps_in_run", SLEEPER)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.SleepsInRun


def test_cancel_abandons_a_hung_cue_and_run_all_works_again(qtbot, make_window, raw_doc):
    window = make_window(raw_doc, registry=make_registry(CornerCue, _sleeper_class()))
    panel = window.cues_panel
    for _ in range(2):  # the second time: Run all is not refused
        assert panel.run_all.isEnabled()
        # The sleeper runs after the corners: wait for them, then it is asleep. (A fixed
        # 300 ms from the start failed on a loaded machine, where the corners were
        # still running at the Cancel, so the sleeper never started.)
        with qtbot.waitSignal(
            window.runner.cueFinished,
            timeout=20000,
            check_params_cb=lambda run: run.cue_id == "test-corners",
        ):
            panel.run_all.click()
        assert window.runner.running
        qtbot.wait(300)
        start = time.perf_counter()
        with qtbot.waitSignal(window.runner.finished, timeout=5000) as blocker:
            panel.cancel.click()
        assert time.perf_counter() - start < 3.0
        runs = {r.cue_id: r for r in blocker.args[0]}
        assert runs["sleeper"].canceled and "abandoned" in runs["sleeper"].error
        assert not runs["test-corners"].error
        assert not window.runner.running and panel.run_all.isEnabled()


CLOSING_EDITOR = """
import importlib.util, os, sys, time
os.environ["QT_QPA_PLATFORM"] = "offscreen"
from floored.app import settings
from floored.app.launch import application
app = application()
settings.use_directory(sys.argv[1])
spec = importlib.util.spec_from_file_location("sleeper", sys.argv[3])
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
from PySide6.QtCore import QTimer
from floored.app.main_window import MainWindow
from floored.registry import Registry
registry = Registry()
assert registry.add(module.SleepsInRun, "test").loaded
window = MainWindow(registry=registry)
window.show()
assert window.open_path(sys.argv[2])
QTimer.singleShot(200, window.cues_panel.run_all.click)
def close():
    assert window.runner.running  # the sleeper sleeps: no Cancel, just close
    print("closing", flush=True)
    window.close()
QTimer.singleShot(1200, close)
app.exec()
print("closed", flush=True)
"""


def test_closing_the_window_during_a_hung_cue_ends_the_process(raw_doc, tmp_path):
    path = tmp_path / "lab.floored.json"
    save_document(raw_doc, path)
    script = tmp_path / "editor.py"
    script.write_text(CLOSING_EDITOR)
    proc = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path / "app"), str(path), str(SLEEPER)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out, err = proc.communicate(timeout=40)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        raise AssertionError(f"the editor did not exit after its window closed: {out!r}") from None
    assert proc.returncode == 0, err
    assert out.split() == ["closing", "closed"]
