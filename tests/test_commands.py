"""Commands and history: undo is exact, redo repeats, rejections are remembered."""

from __future__ import annotations

from floored.commands import History, MacroCommand, MapCommand, RejectCommand, rejected_keys
from floored.io.native import dumps_document, load_document, parse_document, save_document


def test_undo_returns_to_the_exact_bytes_and_redo_repeats(doc_dict):
    doc = parse_document(doc_dict)
    original = dumps_document(doc)
    history = History(doc)

    def drop_first_room(plan):
        plan.rooms.pop(0)

    history.push(MapCommand("delete room", drop_first_room))
    assert doc.map is not None and doc.map.rooms == []
    after = dumps_document(doc)
    history.push(RejectCommand("rooms:shape:R1"))
    assert rejected_keys(doc) == {"rooms:shape:R1"}
    history.undo()
    history.undo()
    assert dumps_document(doc) == original
    assert history.undo() is None
    history.redo()
    assert dumps_document(doc) == after
    history.redo()
    assert rejected_keys(doc) == {"rooms:shape:R1"}
    assert history.redo() is None


def test_macro_undoes_in_reverse_order(doc_dict):
    doc = parse_document(doc_dict)
    original = dumps_document(doc)
    history = History(doc)
    steps = [
        MapCommand("a", lambda p: p.rooms.clear()),
        MapCommand("b", lambda p: p.walls.clear()),
        RejectCommand("k"),
    ]
    history.push(MacroCommand("all", steps))
    assert doc.map.rooms == [] and doc.map.walls == []
    history.undo()
    assert dumps_document(doc) == original


def test_rejections_survive_save_and_load(doc_dict):
    doc = parse_document(doc_dict)
    RejectCommand("walls:wall:L1,L2").do(doc)
    again = parse_document(__import__("json").loads(dumps_document(doc)))
    assert rejected_keys(again) == {"walls:wall:L1,L2"}


def test_listener_hears_every_change(doc_dict):
    doc = parse_document(doc_dict)
    calls = []
    history = History(doc, listener=lambda: calls.append(1))
    history.push(RejectCommand("k"))
    history.undo()
    history.redo()
    assert len(calls) == 3


def test_plan_clone_is_deep_and_equal(doc_dict):
    from floored.io.native import map_to_dict
    from floored.mapping import build_uncorrected_map

    plan = build_uncorrected_map(parse_document(doc_dict))
    plan.extra["notes"] = {"k": [1]}
    twin = plan.clone()
    assert map_to_dict(twin) == map_to_dict(plan)
    twin.rooms[0].polygon[0, 0] += 1.0
    twin.walls[0].landmarks.append("X")
    twin.extra["notes"]["k"].append(2)
    assert map_to_dict(twin) != map_to_dict(plan)
    assert plan.extra["notes"] == {"k": [1]} and "X" not in plan.walls[0].landmarks


def test_a_first_edit_of_a_raw_input_with_a_degenerate_room_trace_saves_and_reloads(
    doc_dict, tmp_path
):
    """A room trace that backtracks onto itself has no outline: the uncorrected map (the
    start of the first edit) used to give its room an empty polygon, and the save a file
    that floored then refused. The room is now left out of the plan (its trace stays)."""
    pts = doc_dict["traces"][1]["points"]
    doc_dict["traces"][1]["points"] = pts[:3] + pts[:3][::-1]
    room = doc_dict["traces"][1].get("room")
    doc = parse_document(doc_dict)
    MapCommand("no change", lambda plan: None).do(doc)
    assert all(len(r.polygon) >= 3 for r in doc.map.rooms)
    assert room not in {r.id for r in doc.map.rooms}
    out = tmp_path / "edited.floored.json"
    save_document(doc, out)
    again = load_document(out)
    assert len(again.traces) == len(doc.traces)
