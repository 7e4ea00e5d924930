"""Labels by zoom: a greedy placer by priority (larger rooms first) hides the labels
that would collide, and zooming in brings them back."""

from __future__ import annotations

from PySide6.QtCore import QRectF

from floored.app.label_placer import Label, place


def test_the_placer_keeps_the_higher_priority_and_falls_back_to_a_smaller_option():
    big = Label((0, 0), 10, [(-20, -10, 20, 10)])
    near = Label((30, 0), 5, [(-20, -10, 20, 10), (-5, -5, 5, 5)])  # full overlaps big
    far = Label((300, 0), 1, [(-20, -10, 20, 10)])
    under = Label((0, 5), 7, [(-20, -10, 20, 10)])
    assert place([near, big, far, under]) == [1, 0, 0, None]


def shown_boxes(window) -> list[QRectF]:
    """The viewport boxes of the label groups shown, measured on the items."""
    canvas = window.canvas
    boxes = []
    for group in window.scene.label_groups:
        shown = [item for item in group.items if item.isVisible() and item.parentItem().isVisible()]
        if not shown:
            continue
        box = QRectF()
        for item in shown:
            box = box.united(item.boundingRect().translated(canvas.mapFromScene(item.pos())))
        boxes.append(box)
    return boxes


def overlapping(boxes: list[QRectF]) -> list[tuple[int, int]]:
    return [
        (i, j)
        for i in range(len(boxes))
        for j in range(i + 1, len(boxes))
        if boxes[i].intersected(boxes[j]).width() > 1e-6
        and boxes[i].intersected(boxes[j]).height() > 1e-6
    ]


def test_fewer_labels_far_out_none_overlapping_and_back_when_zooming_in(window):
    window.flush()
    rooms = len(window.session.current_map().rooms)
    window.canvas.set_scale(2.0)
    far = shown_boxes(window)
    window.canvas.set_scale(40.0)
    near_groups = [g for g in window.scene.label_groups if g.items[0].isVisible()]
    window.canvas.set_scale(12.0)
    mid = shown_boxes(window)
    assert overlapping(far) == [] and overlapping(mid) == []
    assert len(far) < len(mid) <= len(near_groups)
    assert len(near_groups) >= rooms  # close in, every room is labelled
    largest = max(window.session.current_map().rooms, key=lambda r: abs(_area(r.polygon)))
    window.canvas.set_scale(2.0)
    by_title = {g.items[0].text: g.items[0].isVisible() for g in window.scene.label_groups}
    assert by_title[largest.id]  # the largest room keeps its label


def test_a_named_room_is_labelled_by_its_number_and_name(window):
    rid = window.session.current_map().rooms[0].id
    window.set_room_attribute(rid, "name", "Lab")
    window.set_room_attribute(rid, "number", "2.14")
    window.flush()
    assert "2.14 Lab" in [g.items[0].text for g in window.scene.label_groups]


def _area(polygon) -> float:
    from shapely.geometry import Polygon

    return Polygon(polygon).area
