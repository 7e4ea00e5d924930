"""kill -9 at every moment of the first autosave: afterwards there is either nothing to
offer (and nothing left behind) or a complete copy that is offered and restores the
edit. A real editor process autosaves, is held at one moment and killed there."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from floored.app.files import recovery_dir
from floored.io.native import save_document

EDITOR_KILLED_AT = """
import os, sys, time
os.environ["QT_QPA_PLATFORM"] = "offscreen"
from floored.app import settings
from floored.app.launch import application
app = application()
settings.use_directory(sys.argv[1])
moment = sys.argv[3]

def hold(what):
    print(what, flush=True)
    time.sleep(60)  # killed here

import floored.app.files as files
import floored.io.atomic as atomic
real_save, real_new = files.save_document, atomic.new_temporary

def save_document(doc, path):
    if moment == "locked":  # the lock and the meta file written, the document not yet
        hold("locked")
    real_save(doc, path)
    if moment == "saved":  # the copy complete
        hold("saved")

def new_temporary(target):
    fd, name = real_new(target)
    if moment == "meta-temporary" and target.name.endswith(".meta.json"):
        hold("meta-temporary")  # the first thing written: a 0-byte temporary
    if moment == "document-temporary" and target.name.endswith(".floored.json"):
        hold("document-temporary")  # a 0-byte temporary beside the lock and the meta
    return fd, name

files.save_document, atomic.new_temporary = save_document, new_temporary
from floored.app.main_window import MainWindow
from floored.registry import Registry
window = MainWindow(registry=Registry())
assert window.open_path(sys.argv[2])
window.flush()
window.scene.select_element("room", "R3")
window.act_delete.trigger()
window.files.autosave(wait=True)
"""


@pytest.mark.parametrize(
    ("moment", "offered"),
    [
        ("meta-temporary", False),
        ("locked", False),
        ("document-temporary", False),
        ("saved", True),
    ],
)
def test_a_kill_during_the_first_autosave_leaves_nothing_or_a_complete_copy(
    make_window, raw_doc, dialog, tmp_path, monkeypatch, moment, offered
):
    path = tmp_path / "lab.floored.json"
    save_document(raw_doc, path)
    script = tmp_path / "editor.py"
    script.write_text(EDITOR_KILLED_AT)
    folder = tmp_path / "app"  # the private_settings fixture's folder
    proc = subprocess.Popen(
        [sys.executable, str(script), str(folder), str(path), moment],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == moment
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert list(recovery_dir().glob("*.lock"))  # left by the dead process
    if moment.endswith("temporary"):
        assert list(recovery_dir().glob(".*.tmp"))
    # The next start is a new process: the dead one's temporaries are older than it.
    monkeypatch.setattr("floored.io.atomic._STARTED", time.time())
    window = make_window()
    assert window.files.offer_recovery() is offered
    if offered:
        assert dialog.asked[-1] == "restore lab.floored.json"
        assert "R3" not in {r.id for r in window.session.current_map().rooms}
        assert window.session.modified and window.session.path == path
        window.files.discard_recovery()
    # Nothing of the dead window is left: no temporary, no lock, no meta file.
    assert sorted(p.name for p in recovery_dir().iterdir()) == []
