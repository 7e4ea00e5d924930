"""The room rows cue on floored's golden floors (built in code: a straight corridor
walked down its middle, posters on its walls, rooms walked from their doors to known
depths), through floored's public API and the fixtures floored ships for plugin authors
(``cue_registry``, ``sample_document``)."""

from __future__ import annotations

import numpy as np
import pytest
from floored.adjust.engine import accepted_keys_of
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.commands import History, RejectCommand
from floored.cues import manifest
from floored.geometry import room_polygon
from floored.io.native import parse_document
from floored.model import Document
from floored.pipeline import optimize, propose
from floored.registry import Registry
from golden_floors import room_walk, row_floor

from floored_room_rows.cue import RoomRows, row_confidence

ROW = [(5.0, 13.0, 5.4), (13.0, 21.0, 6.0), (21.0, 29.0, 6.6)]
"""Three 8 m rooms north of the corridor, walked 5.4, 6 and 6.6 m deep."""


def shaped(rooms: list[tuple[float, float, float]], side: int = 1) -> Document:
    """The golden floor with its walls and room shapes accepted (what the cue reads)."""
    doc = parse_document(row_floor(rooms, side=side))
    for cue in (CollinearWalls, RoomShapes):
        history = History(doc)
        for p in propose(doc, cue).proposals:
            history.push(p.fix())
    return doc


def back_walls(doc: Document) -> list[float]:
    """How far north (or south) each room reaches."""
    return [
        max(abs(room_polygon(r).bounds[1]), abs(room_polygon(r).bounds[3])) for r in doc.map.rooms
    ]


def test_a_row_of_rooms_is_proposed_with_the_median_depth() -> None:
    doc = shaped(ROW)
    run = propose(doc, RoomRows)
    assert not run.error
    (p,) = run.proposals
    assert (p.cue, p.code, p.kind) == ("room-rows", "row", "room")
    assert p.objects == ("R1", "R2", "R3") and p.key == "room-rows:row:R1,R2,R3"
    depths = p.evidence["depths_m"]
    assert depths == sorted(depths) and depths[-1] - depths[0] == pytest.approx(1.2, abs=0.3)
    assert p.evidence["depth_m"] == pytest.approx(np.median(depths), abs=1e-3)
    assert p.evidence["side"] == 1 and p.evidence["hallway"] == "S1"
    spread = max(abs(d - p.evidence["depth_m"]) for d in depths)
    assert p.confidence == pytest.approx(row_confidence(spread, 1.5, 3), abs=1e-3)
    assert p.geometry is not None and p.geometry.area > 100


def test_optimize_puts_the_row_on_one_back_wall(cue_registry) -> None:
    doc = parse_document(row_floor(ROW))
    report = optimize(doc, cue_registry(CollinearWalls, RoomShapes, RoomRows))
    assert report.ok, report.table()
    assert [(r.cue_id, r.accepted) for r in report.runs][-1] == ("room-rows", 1)
    walls = back_walls(doc)
    assert max(walls) - min(walls) < 0.05
    assert "room-rows:row:R1,R2,R3" in accepted_keys_of(doc)
    assert report.checks_after.room_overlaps == 0 and report.checks_after.unreachable_rooms == 0
    # Optimizing the optimized floor again proposes the same row: the same back wall.
    again = optimize(doc, cue_registry(CollinearWalls, RoomShapes, RoomRows))
    assert again.ok and max(back_walls(doc)) - min(back_walls(doc)) < 0.05


def test_accepting_and_undoing() -> None:
    doc = shaped(ROW)
    before = doc.map
    spread = max(back_walls(doc)) - min(back_walls(doc))
    assert spread > 1.0
    history = History(doc)
    (p,) = propose(doc, RoomRows).proposals
    history.push(p.fix())
    assert max(back_walls(doc)) - min(back_walls(doc)) < 0.05
    history.undo()
    assert doc.map is before and p.key not in accepted_keys_of(doc)


def test_equal_widths_only_where_the_widths_agree() -> None:
    (p,) = propose(shaped([(5, 13, 6.0), (13, 21, 6.0), (21, 29, 6.0)]), RoomRows).proposals
    # 8 m rooms; the rooms cue grows each outline by 0.4 m, which the arrangement
    # leaves at the row's ends and where neighbours meet unevenly.
    assert 8.0 <= p.evidence["width_m"] <= 9.2
    assert p.evidence["width_m"] == pytest.approx(np.mean(p.evidence["widths_m"]), abs=1e-3)
    assert "equal widths" in p.message
    (q,) = propose(shaped([(5, 11, 6.0), (11, 20, 6.0), (20, 32, 6.0)]), RoomRows).proposals
    assert q.evidence["width_m"] is None and "equal widths" not in q.message
    # Two rooms are no module, and the option turns widths off.
    (r,) = propose(shaped([(5, 13, 6.0), (13, 21, 6.0)]), RoomRows).proposals
    assert r.evidence["width_m"] is None
    doc = shaped([(5, 13, 6.0), (13, 21, 6.0), (21, 29, 6.0)])
    (s,) = propose(doc, RoomRows, {"equal_widths": False}).proposals
    assert s.evidence["width_m"] is None


def test_a_gap_or_a_much_deeper_room_ends_the_run() -> None:
    run = propose(shaped([(2, 10, 6.0), (10, 18, 6.0), (26, 34, 6.0), (34, 42, 6.0)]), RoomRows)
    assert sorted(p.objects for p in run.proposals) == [("R1", "R2"), ("R3", "R4")]
    run = propose(shaped([(2, 10, 6.0), (10, 18, 6.0), (18, 26, 12.0)]), RoomRows)
    assert [p.objects for p in run.proposals] == [("R1", "R2")]
    # A wider tolerance keeps the deep room in; a longer gap joins the two runs.
    run = propose(
        shaped([(2, 10, 6.0), (10, 18, 6.0), (18, 26, 12.0)]), RoomRows, {"depth_tolerance_m": 8}
    )
    assert [p.objects for p in run.proposals] == [("R1", "R2", "R3")]
    doc = shaped([(2, 10, 6.0), (10, 18, 6.0), (26, 34, 6.0), (34, 42, 6.0)])
    assert len(propose(doc, RoomRows, {"max_gap_m": 10}).proposals) == 1


def test_a_single_room_and_a_row_on_the_other_side() -> None:
    assert propose(shaped([(5, 13, 6.0)]), RoomRows).proposals == []
    (p,) = propose(shaped(ROW, side=-1), RoomRows).proposals
    assert p.evidence["side"] == -1  # right of the corridor as walked (+x): south


def test_a_room_closing_the_corridors_end_is_in_no_row() -> None:
    """A room across the corridor's end, entered off-centre from its end wall, reaches
    6 m behind the north wall as its neighbours do; it lies across the centreline, so
    it is no room of the north row (a row's rectangle would cut it in half)."""
    data = row_floor([(26.0, 34.0, 6.0), (34.0, 42.0, 6.0), (42.0, 50.3, 6.0)])
    ring = np.array([[50.3, 0.6], [50.3, -7.25], [58.0, -7.25], [58.0, 7.25], [50.3, 7.25]])
    rng = np.random.default_rng(5)
    data["landmarks"].append(
        {
            "id": "D4",
            "kind": "door",
            "room": "R4",
            "samples": {
                "x": (50.3 + rng.normal(0, 0.1, 60)).tolist(),
                "y": (0.6 + rng.normal(0, 0.1, 60)).tolist(),
                "phi": [np.pi / 2] * 60,
                "wl": [1.0] * 60,
                "wr": [1.0] * 60,
                "weight": [1.0] * 60,
            },
        }
    )
    walk = room_walk(ring, seed=9)
    data["traces"].append(
        {"id": "TR4", "kind": "room", "room": "R4", "door": "D4", "points": walk.tolist()}
    )
    doc = parse_document(data)
    for cue in (CollinearWalls, RoomShapes):
        history = History(doc)
        for p in propose(doc, cue).proposals:
            history.push(p.fix())
    assert "R4" in {r.id for r in doc.map.rooms}
    assert [p.objects for p in propose(doc, RoomRows).proposals] == [("R1", "R2", "R3")]


def test_before_the_hallways_are_straight_nothing_is_proposed() -> None:
    doc = parse_document(row_floor(ROW))
    assert propose(doc, RoomRows).proposals == []


def test_the_confidence_formula() -> None:
    assert row_confidence(0.0, 1.5, 2) == pytest.approx(0.7)
    assert row_confidence(1.5, 1.5, 5) == pytest.approx(0.4)
    assert row_confidence(0.0, 1.5, 5) == pytest.approx(0.88)
    assert row_confidence(0.9, 1.5, 2) > 0.5 > row_confidence(1.1, 1.5, 2)


def test_options() -> None:
    assert [o.name for o in RoomRows.option_specs()] == [
        "depth_tolerance_m",
        "max_gap_m",
        "min_rooms",
        "min_fill",
        "equal_widths",
        "width_tolerance_m",
        "min_confidence",
    ]
    assert RoomRows.options({"depth_tolerance_m": "2"}).depth_tolerance_m == 2.0
    assert len(propose(shaped(ROW), RoomRows, {"min_rooms": 4}).proposals) == 0


def test_rejected_proposal_is_not_proposed_again() -> None:
    doc = shaped(ROW)
    (p,) = propose(doc, RoomRows).proposals
    History(doc).push(RejectCommand(p.key))
    run = propose(doc, RoomRows)
    assert run.proposals == [] and run.skipped_rejected == 1


def test_entry_point_is_registered_from_its_manifest() -> None:
    registry = Registry.discover()
    (record,) = [r for r in registry.records if r.id == "room-rows"]
    assert record.loaded, record.error
    assert record.origin == "package floored-room-rows"
    assert record.manifest is not None and record.order == 40  # read, not imported
    assert record.cue_class is RoomRows
    assert registry.get("room-rows") is RoomRows


def test_optimize_on_the_sample_floor(cue_registry, sample_document) -> None:
    report = optimize(sample_document, cue_registry(RoomRows))
    assert report.ok, report.table()
    assert [r.cue_id for r in report.runs] == ["room-rows"]


def test_the_manifest_matches_the_code() -> None:
    """floored-cues.json is generated: python -m floored.cues.manifest --dist floored-room-rows"""
    assert manifest.main(["--dist", "floored-room-rows", "--check"]) == 0
