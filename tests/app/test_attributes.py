"""The attributes dock: room name, number and use, door width and type, each an undo
step, saved in the document and still there after a re-solve."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from floored.io.native import load_document
from floored.model.attributes import door_type, door_width, room_attributes


def room(window, room_id):
    return next(r for r in window.session.current_map().rooms if r.id == room_id)


def test_edit_a_room_name_undo_redo_save_and_reload(window, dialog, tmp_path):
    panel = window.attributes_panel
    rid = window.session.current_map().rooms[0].id
    assert window.scene.select_element("room", rid)
    assert panel.current_id() == ("room", rid)
    assert window.docks["attributes"].windowTitle() == "Attributes"
    panel.name.setFocus()
    QTest.keyClicks(panel.name, "Lab 2")
    QTest.keyClick(panel.name, Qt.Key.Key_Return)
    assert room_attributes(room(window, rid)) == {"name": "Lab 2"}
    assert window.session.stack.count() == 1
    assert window.session.modified
    panel.use.setCurrentText("cleanroom")  # free text, not in ROOM_USES
    panel.use.lineEdit().editingFinished.emit()
    assert room_attributes(room(window, rid)) == {"name": "Lab 2", "use": "cleanroom"}

    window.act_undo.trigger()
    window.act_undo.trigger()
    assert room_attributes(room(window, rid)) == {}
    window.flush()
    assert panel.name.text() == ""  # the panel follows undo
    window.act_redo.trigger()
    window.flush()
    assert room_attributes(room(window, rid)) == {"name": "Lab 2"}
    assert panel.name.text() == "Lab 2"

    path = tmp_path / "named.floored.json"
    dialog.save_path_answer = str(path)
    assert window.files.save_as()
    again = load_document(path)
    assert room_attributes(next(r for r in again.map.rooms if r.id == rid)) == {"name": "Lab 2"}
    assert window.open_path(path)
    window.flush()
    assert window.scene.select_element("room", rid)
    assert panel.name.text() == "Lab 2"


def test_room_attributes_survive_a_solve(window):
    from floored.builtin_cues.walls import CollinearWalls
    from floored.pipeline import propose

    rid = window.session.current_map().rooms[-1].id
    assert window.set_room_attribute(rid, "number", "2.14")
    proposals = propose(window.session.snapshot(), CollinearWalls).proposals
    assert window.accept(proposals[:1]) == 1  # the plan is solved anew
    assert window.session.doc.map.source == "optimized"
    assert room_attributes(room(window, rid)).get("number") == "2.14"


def test_door_width_and_type_through_undo(window):
    panel = window.attributes_panel
    door = next(lm for lm in window.session.doc.landmarks if lm.kind == "door")
    window.flush()
    assert window.scene.select_door(door.id)
    assert panel.current_id() == ("door", door.id)
    panel.width.setValue(1.2)
    panel.width.editingFinished.emit()
    panel.kind.setCurrentText("sliding")
    panel.kind.activated.emit(panel.kind.currentIndex())
    assert (door_width(door), door_type(door)) == (1.2, "sliding")
    assert window.session.stack.count() == 2
    window.act_undo.trigger()
    window.act_undo.trigger()
    assert "door_width" not in door.extra and "door_type" not in door.extra
    window.flush()
    assert window.scene.selected_door() == door.id  # kept across the rebuild
    assert panel.width.value() < 0.4  # shown as the default
