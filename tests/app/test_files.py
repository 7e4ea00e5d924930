"""Open, save, reopen, bad files, recent files, unsaved changes, crash recovery."""

from __future__ import annotations

import json

from app_helpers import run_all

from floored.app.files import recovery_dir
from floored.app.settings import Settings
from floored.io.native import dumps_document, save_document


def test_save_and_reopen(qtbot, window, tmp_path):
    run_all(qtbot, window)
    window.proposals_panel.next_pending()
    window.proposals_panel.accept_current()
    path = tmp_path / "edited.floored.json"
    assert window.files.write(path)
    assert not window.session.modified and not window.isWindowModified()
    saved = dumps_document(window.session.doc)
    assert window.open_path(path)
    assert dumps_document(window.session.doc) == saved
    assert window.session.path == path
    assert window.session.stack.count() == 0
    assert "edited.floored.json" in window.windowTitle()
    assert Settings().recent_files()[0] == str(path.resolve())
    assert window.recent_menu.actions()[0].text().endswith("edited.floored.json")


def test_save_as_asks_for_a_path(window, dialog, tmp_path):
    dialog.save_path_answer = str(tmp_path / "as.floored.json")
    assert window.files.save()  # untitled: Save is Save As
    assert (tmp_path / "as.floored.json").is_file()
    assert window.session.path == tmp_path / "as.floored.json"


def test_a_bad_file_shows_one_line_and_keeps_the_document(window, dialog, tmp_path):
    doc = window.session.doc
    bad = tmp_path / "bad.floored.json"
    bad.write_text(
        '{"format": "floored", "version": 1, "units": "m", "landmarks": [1], "traces": []}'
    )
    assert not window.open_path(bad)
    assert len(dialog.errors) == 1
    title, text = dialog.errors[0]
    assert "\n" not in text and "Traceback" not in text
    assert str(bad) in text and "landmarks[0]" in text
    assert window.session.doc is doc and window.isVisible()
    broken = tmp_path / "broken.json"
    broken.write_text("{nope")
    assert not window.open_path(broken)
    assert "malformed JSON" in dialog.errors[1][1]
    assert not window.open_path(tmp_path / "missing.json")
    assert "cannot read" in dialog.errors[2][1]
    assert window.session.doc is doc


def test_unsaved_changes_prompt_on_close(qtbot, window, dialog, tmp_path):
    window.flush()
    window.scene.select_element("room", "R1")
    window.act_delete.trigger()
    assert window.session.modified
    dialog.save_answer = "cancel"
    assert not window.close()
    assert window.isVisible() and dialog.asked == [f"save {window.session.title}"]
    dialog.save_answer = "save"
    dialog.save_path_answer = str(tmp_path / "closing.floored.json")
    assert window.close()
    assert (tmp_path / "closing.floored.json").is_file()


def test_opening_another_file_asks_first(window, dialog, raw_doc, tmp_path):
    other = tmp_path / "other.floored.json"
    save_document(raw_doc, other)
    window.flush()
    window.scene.select_element("room", "R1")
    window.act_delete.trigger()
    dialog.save_answer = "cancel"
    assert not window.open_path(other)
    assert window.session.modified
    dialog.save_answer = "discard"
    assert window.open_path(other)
    assert not window.session.modified


def test_autosave_and_recovery_after_a_crash(qtbot, make_window, raw_doc, dialog, tmp_path):
    path = tmp_path / "lab.floored.json"
    save_document(raw_doc, path)
    first = make_window()
    assert first.open_path(path)
    first.flush()
    first.scene.select_element("room", "R2")
    first.act_delete.trigger()
    assert first.files.autosave(wait=True)
    copies = list(recovery_dir().glob("*.floored.json"))
    assert len(copies) == 1
    meta = json.loads(next(recovery_dir().glob("*.meta.json")).read_text())
    assert meta["path"] == str(path)
    changed = dumps_document(first.session.doc)

    second = make_window()
    assert second.files.pending_recoveries() == []  # the first window is still running
    first.files._lock.unlock()  # the first window "crashes": its lock goes, its copy stays
    first.files._lock = None
    first.files.timer.stop()
    first.files.ident = "gone"  # so its clean close does not remove the copy

    third = make_window()
    assert third.files.offer_recovery()
    assert dialog.asked[-1] == "restore lab.floored.json"
    assert dumps_document(third.session.doc) == changed
    assert third.session.modified and third.session.path == path
    assert not list(recovery_dir().glob(f"{first.files.ident}*"))
    # a clean save removes the restored window's own recovery copy
    assert third.files.write(path)
    assert not list(recovery_dir().glob("*.floored.json"))
    second.close()
    first.session.set_document(raw_doc)


def test_no_recovery_copy_without_changes(window):
    assert not window.files.autosave(wait=True)
    assert not recovery_dir().exists() or not list(recovery_dir().iterdir())


def test_discarding_a_recovery_copy(make_window, raw_doc, dialog):
    first = make_window(raw_doc)
    first.flush()
    first.scene.select_element("room", "R2")
    first.act_delete.trigger()
    first.files.autosave(wait=True)
    first.files._lock.unlock()
    first.files._lock = None
    first.files.ident = "gone"
    dialog.restore_answer = False
    second = make_window()
    assert not second.files.offer_recovery()
    assert not list(recovery_dir().glob("*.floored.json"))


CRASHING_EDITOR = """
import os, sys
os.environ["QT_QPA_PLATFORM"] = "offscreen"
from floored.app import settings
from floored.app.launch import application
app = application()
settings.use_directory(sys.argv[1])
from floored.app.main_window import MainWindow
from floored.registry import Registry
window = MainWindow(registry=Registry())
assert window.open_path(sys.argv[2])
window.flush()
window.scene.select_element("room", "R3")
window.act_delete.trigger()
assert window.files.autosave(wait=True)
os._exit(3)  # a crash: no close, no clean-up, the lock file stays behind
"""


def test_recovery_after_a_real_crash(make_window, raw_doc, dialog, tmp_path):
    import subprocess
    import sys

    path = tmp_path / "lab.floored.json"
    save_document(raw_doc, path)
    script = tmp_path / "crash.py"
    script.write_text(CRASHING_EDITOR)
    folder = tmp_path / "app"  # the private_settings fixture's folder
    done = subprocess.run(
        [sys.executable, str(script), str(folder), str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 3, done.stderr
    assert list(recovery_dir().glob("*.lock"))  # left by the dead process
    window = make_window()
    assert window.files.offer_recovery()
    assert "R3" not in {r.id for r in window.session.current_map().rooms}
    assert window.session.modified and window.session.path == path
