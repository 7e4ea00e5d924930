"""The editor shows how sure the solve is of a selected wall and door."""

from __future__ import annotations

from floored.app.edit_items import DoorItem, WallItem
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.pipeline import optimize
from floored.registry import Registry


def test_a_selected_wall_and_door_show_their_standard_errors(make_window, lab_doc):
    lab_doc.truth = None
    reg = Registry()
    for cue in (CollinearWalls, RightAngleCorners):
        reg.add(cue, "test")
    optimize(lab_doc, reg)
    se = lab_doc.map.extra["adjustment"]["standard_errors"]
    window = make_window(lab_doc)
    wall_id = sorted(se["walls"])[0]
    item = next(i for i in window.scene.items() if isinstance(i, WallItem) and i.wall_id == wall_id)
    item.setSelected(True)
    expected = f"±{se['walls'][wall_id]['across_m']:.2f} m"
    assert f"placed to {expected}" in window.selection_label.text()
    assert f"placed it to {expected}" in window.attributes_panel.title.text()
    item.setSelected(False)
    doors = [
        i
        for i in window.scene.items()
        if isinstance(i, DoorItem) and i.landmark_id in se["landmarks"]
    ]
    assert doors, "the lab's doors are drawn"
    doors[0].setSelected(True)
    title = window.attributes_panel.title.text()
    assert title.startswith(f"Door {doors[0].landmark_id} · ±") and "across its wall" in title
