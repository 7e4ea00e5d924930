"""The window's title, the status bar's tool hints and Help > Keyboard shortcuts, which
is read from the actions themselves."""

from __future__ import annotations

from PySide6.QtGui import QAction, QKeySequence

from floored.app.window_actions import shortcut_rows


def test_title_names_the_document_and_marks_changes(window, dialog, tmp_path):
    assert window.windowTitle() == f"{window.session.title}[*] — floored"
    assert not window.isWindowModified()
    rid = window.session.current_map().rooms[0].id
    window.editor.move_room(rid, 0.5, 0.0)
    assert window.isWindowModified()  # Qt shows the [*] as *
    dialog.save_path_answer = str(tmp_path / "lab-edited.floored.json")
    assert window.files.save_as()
    assert window.windowTitle() == "lab-edited.floored.json[*] — floored"
    assert not window.isWindowModified()


def test_the_hint_follows_the_tool_and_the_selection(window):
    assert window.tool_hint().startswith("Select:")
    assert window.hint_label.text() == window.tool_hint()
    window.act_measure.trigger()
    assert window.hint_label.text().startswith("Measure:")
    window.escape()
    rid = window.session.current_map().rooms[0].id
    window.scene.select_element("room", rid)
    assert window.hint_label.text().startswith("Room:")
    assert "Ctrl or Alt" in window.hint_label.text()
    window.set_before(True)
    assert window.hint_label.text().startswith("Before:")


def test_shortcuts_are_read_from_the_actions(window, dialog):
    rows = dict((name, keys) for keys, name in shortcut_rows(window))
    assert rows["Accept"] == "A" and rows["Measure"] == "M"
    assert rows["Snap while dragging"] == "S"
    assert rows["Undo"] == QKeySequence(QKeySequence.StandardKey.Undo).toString(
        QKeySequence.SequenceFormat.NativeText
    )
    added = QAction("Frobnicate the plan", window)
    added.setShortcut(QKeySequence("Ctrl+Alt+F"))
    window.addAction(added)
    window.act_shortcuts.trigger()
    shown = dialog.infos[-1]
    assert "Frobnicate the plan" in shown and "Ctrl+Alt+F" in shown
    assert "Wheel" in shown  # the mouse, which has no actions
    in_a_menu = window.menuBar().actions()[-1].menu().addAction("Read the manual")
    in_a_menu.setShortcut(QKeySequence("F1"))
    assert ("F1", "Read the manual") in shortcut_rows(window)  # a menu's own action too


def test_no_two_actions_share_a_shortcut(window):
    seen: dict[str, str] = {}
    for action in window.actions():
        for key in action.shortcuts():
            text = key.toString()
            assert text not in seen, f"{text}: {seen.get(text)} and {action.text()}"
            seen[text] = action.text()
