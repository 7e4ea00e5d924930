"""The bundled sample is never overwritten, and the small things of issue 9 (bugs 5
and 7): review actions follow the selection, exports start beside the document,
mnemonics, the recovery folder."""

from __future__ import annotations

from pathlib import Path

from app_helpers import run_all
from PySide6.QtWidgets import QMessageBox

from floored.app import dialogs, launch, settings
from floored.io.native import load_document, save_document


def test_the_bundled_sample_opens_as_an_untitled_copy(
    qtbot, make_window, dialog, tmp_path, monkeypatch
):
    if not launch.SAMPLE.is_file():
        import pytest

        pytest.skip("no bundled sample")
    original = launch.SAMPLE.read_bytes()
    doc, path, title = launch.load_sample()
    window = make_window(doc, path=path)  # what `make gui` and File > Open sample do
    assert window.session.path is None
    assert window.session.title == "lab (sample copy)"
    assert window.editor.move_room("R3", 1.0, 0.0)
    dialog.save_path_answer = None  # Save asks where: cancelled here
    assert not window.files.save()
    assert launch.SAMPLE.read_bytes() == original
    dialog.save_path_answer = str(tmp_path / "mine.floored.json")
    assert window.files.save()
    assert window.session.path == tmp_path / "mine.floored.json"
    assert launch.SAMPLE.read_bytes() == original

    assert window.files.open_path(launch.SAMPLE)  # Ctrl+O on the sample: a copy too
    assert window.session.path is None
    assert window.editor.move_room("R3", 1.0, 0.0)
    asked = []
    monkeypatch.setattr(
        dialogs, "save_path", lambda _p, _t, suggested, *_a: asked.append(suggested)
    )
    assert not window.files.save()
    assert Path(asked[0]).parent != launch.SAMPLE.parent
    assert launch.SAMPLE.read_bytes() == original


def test_accept_and_reject_are_enabled_only_for_a_selected_pending_proposal(qtbot, window):
    assert not window.act_accept.isEnabled() and not window.act_reject.isEnabled()
    assert not window.act_accept_all.isEnabled()
    run_all(qtbot, window)
    panel = window.proposals_panel
    assert window.act_accept.isEnabled() and window.act_reject.isEnabled()  # one is selected
    assert window.act_accept_all.isEnabled()
    panel.tree.setCurrentItem(None)
    assert not window.act_accept.isEnabled() and not window.act_reject.isEnabled()
    first = panel.proposals()[0]
    panel.select(first)
    window.accept([first])
    panel.select(first)  # accepted: nothing left to do with it
    assert not window.act_accept.isEnabled() and not window.act_reject.isEnabled()


def test_accept_all_says_its_threshold_and_has_no_ellipsis(window):
    panel = window.proposals_panel
    panel.threshold.setValue(0.65)
    text = window.act_accept_all.text()
    assert "…" not in text and "..." not in text
    assert "0.65" in text and "&" in text
    panel.threshold.setValue(0.9)
    assert "0.90" in window.act_accept_all.text()


def test_the_first_export_dialog_opens_beside_the_document(window, raw_doc, tmp_path, monkeypatch):
    folder = tmp_path / "survey"
    folder.mkdir()
    path = folder / "floor2.floored.json"
    save_document(raw_doc, path)
    assert window.files.open_path(path)
    settings.Settings().set_last_dir(tmp_path / "elsewhere")
    asked: list[str] = []
    monkeypatch.setattr(
        dialogs, "save_path", lambda _p, _t, suggested, *_a: asked.append(suggested)
    )
    window.exports.ask_and_export("dxf")
    assert Path(asked[0]) == folder / "floor2.dxf"
    assert load_document(path).landmarks  # nothing was written over it


def test_the_unsaved_changes_dialog_and_the_export_menu_have_mnemonics(window):
    box = dialogs.save_changes_box(window, "lab")
    texts = [b.text() for b in box.buttons()]
    assert len(texts) == 3 and all("&" in t for t in texts)
    keys = [t[t.index("&") + 1].lower() for t in texts]
    assert len(set(keys)) == 3
    assert box.defaultButton() is box.button(QMessageBox.StandardButton.Save)
    box.deleteLater()
    actions = window.export_menu.actions()
    assert actions and all("&" in a.text() for a in actions)
    keys = [a.text()[a.text().index("&") + 1].lower() for a in actions]
    assert len(keys) == len(set(keys))
    file_menu = window.export_menu.menuAction()
    assert file_menu.text() == "&Export"


def test_the_recovery_folder_is_not_doubled(monkeypatch, tmp_path):
    monkeypatch.setattr(settings, "_data_override", None)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "share"))
    folder = settings.data_dir()
    assert folder == tmp_path / "share" / "floored"


def test_a_recovery_copy_in_the_old_doubled_folder_is_still_offered(
    make_window, raw_doc, dialog, monkeypatch, tmp_path
):
    import json

    monkeypatch.setattr(settings, "_data_override", None)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "share"))
    old = tmp_path / "share" / "floored" / "floored" / "recovery"
    old.mkdir(parents=True)
    raw_doc.name = "before the upgrade"
    save_document(raw_doc, old / "abc.floored.json")
    (old / "abc.meta.json").write_text(
        json.dumps({"path": None, "title": "lab (crashed)", "saved_at": "yesterday"})
    )
    window = make_window()
    assert window.files.offer_recovery()
    assert window.session.title == "lab (crashed)" and window.session.modified
    assert not (old / "abc.floored.json").exists()  # taken over by this window
