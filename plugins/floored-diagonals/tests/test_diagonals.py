"""The diagonal-corners cue, on golden floors built here, through floored's public API and
the fixtures floored ships for plugin authors (``cue_registry``, ``sample_document``)."""

from __future__ import annotations

import numpy as np
import pytest
from floored.commands import History, RejectCommand
from floored.model import Document, FloorMap, Hallway, LandmarkEstimate
from floored.pipeline import optimize, propose
from floored.registry import Registry
from floored.structure.corners import find_corners

from floored_diagonals.cue import DiagonalCorners

LONG, SHORT = 20.0, 8.0


def hallway(hid: str, start: tuple[float, float], heading_deg: float, length: float) -> Hallway:
    """A straight hallway 2 m wide from ``start`` along ``heading_deg``."""
    p0 = np.asarray(start, dtype=np.float64)
    u = np.array([np.cos(np.radians(heading_deg)), np.sin(np.radians(heading_deg))])
    n = np.array([-u[1], u[0]])
    p1 = p0 + length * u
    polygon = np.array([p0 - n, p1 - n, p1 + n, p0 + n])
    return Hallway(hid, polygon, axis=(tuple(p0), tuple(p1)), width=2.0)


def golden_floor(angle_deg: float) -> Document:
    """H1 (20 m) along x from the origin and H2 (8 m) leaving the origin so that their
    arms meet at ``angle_deg``; landmark D1 on H1, D2 near the far end of H2."""
    u = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))])
    d2 = 7.0 * u + 0.8 * np.array([-u[1], u[0]])
    plan = FloorMap(
        hallways=[
            hallway("H1", (0.0, 0.0), 0.0, LONG),
            hallway("H2", (0.0, 0.0), angle_deg, SHORT),
        ],
        landmarks=[
            LandmarkEstimate("D1", 12.0, 0.9, 0.0),
            LandmarkEstimate("D2", float(d2[0]), float(d2[1]), float(np.radians(angle_deg))),
        ],
        source="optimized",
    )
    return Document(name=f"golden {angle_deg}", map=plan)


def corner_angle(doc: Document) -> float:
    (c,) = find_corners(doc.map, reach=3.0)
    return c.angle_deg


@pytest.mark.parametrize(("measured", "target"), [(47.0, 45.0), (133.0, 135.0), (42.5, 45.0)])
def test_near_diagonal_is_proposed_and_fixed(measured: float, target: float) -> None:
    doc = golden_floor(measured)
    run = propose(doc, DiagonalCorners)
    assert not run.error
    (p,) = run.proposals
    assert (p.cue, p.code, p.kind, p.objects) == ("diagonals", "diagonal", "corner", ("H1", "H2"))
    off = abs(measured - target)
    assert p.confidence == pytest.approx(1.0 - 0.5 * off / 5.0)
    assert p.geometry is not None and p.geometry.contains(p.geometry.centroid)
    assert p.evidence["turned"] == "H2" and p.evidence["target_deg"] == target
    assert "H1" in p.message and "H2" in p.message

    d1_before = next(e for e in doc.map.landmarks if e.id == "D1")
    d1_before = (d1_before.x, d1_before.y)
    d2 = next(e for e in doc.map.landmarks if e.id == "D2")
    d2_before = np.array([d2.x, d2.y])
    history = History(doc)
    history.push(p.fix())

    assert corner_angle(doc) == pytest.approx(target, abs=0.1)
    by_id = {e.id: e for e in doc.map.landmarks}
    assert (by_id["D1"].x, by_id["D1"].y) == pytest.approx(d1_before)  # the kept hallway's
    turn = np.radians(target - measured)  # H2 turns about the origin, D2 with it
    r = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    assert [by_id["D2"].x, by_id["D2"].y] == pytest.approx(r @ d2_before, abs=1e-9)
    assert np.hypot(*(np.array([by_id["D2"].x, by_id["D2"].y]) - d2_before)) > 0.1
    (corner,) = doc.map.corners
    assert corner.status == "accepted" and corner.angle_deg == pytest.approx(target)
    assert sorted(corner.hallways) == ["H1", "H2"]

    # Done: a second run has nothing to say; undo brings the old angle back.
    assert propose(doc, DiagonalCorners).proposals == []
    history.undo()
    assert corner_angle(doc) == pytest.approx(measured, abs=1e-6)


@pytest.mark.parametrize("angle", [90.0, 60.0, 88.0, 30.0])
def test_right_angles_and_other_angles_are_not_proposed(angle: float) -> None:
    doc = golden_floor(angle)
    assert corner_angle(doc) == pytest.approx(angle)  # the corner is there, just not diagonal
    run = propose(doc, DiagonalCorners)
    assert not run.error and run.proposals == []


def test_tolerance_parameter() -> None:
    doc = golden_floor(52.0)
    assert propose(doc, DiagonalCorners).proposals == []
    assert len(propose(doc, DiagonalCorners, {"tolerance_deg": 8}).proposals) == 1


def test_rejected_proposal_is_not_proposed_again() -> None:
    doc = golden_floor(47.0)
    (p,) = propose(doc, DiagonalCorners).proposals
    History(doc).push(RejectCommand(p.key))
    run = propose(doc, DiagonalCorners)
    assert run.proposals == [] and run.skipped_rejected == 1


def test_entry_point_is_registered() -> None:
    registry = Registry.discover()
    (record,) = [r for r in registry.records if r.id == "diagonals"]
    assert record.loaded, record.error
    assert record.origin == "package floored-diagonals"
    assert record.cue_class is DiagonalCorners
    assert registry.get("diagonals") is DiagonalCorners


def test_optimize_on_the_sample_floor(cue_registry, sample_document) -> None:
    report = optimize(sample_document, cue_registry(DiagonalCorners))
    assert report.ok, report.table()
    assert [r.cue_id for r in report.runs] == ["diagonals"]


def test_optimize_accepts_by_default_policy(cue_registry) -> None:
    doc = golden_floor(46.0)
    report = optimize(doc, cue_registry(DiagonalCorners))
    assert report.ok and report.runs[0].accepted == 1
    assert corner_angle(doc) == pytest.approx(45.0, abs=0.1)


def test_a_later_right_angle_fix_keeps_the_diagonal(cue_registry) -> None:
    from floored.builtin_cues.corners import RightAngleCorners

    plan = golden_floor(47.0).map
    plan.hallways.append(hallway("H3", (LONG, 0.0), 92.0, 6.0))
    doc = Document(map=plan)
    registry = cue_registry(RightAngleCorners, DiagonalCorners)
    for _ in range(2):  # optimizing an optimized floor again
        assert optimize(doc, registry).ok
    angles = {c.key_ids: c.angle_deg for c in find_corners(doc.map, reach=3.0)}
    assert angles.get(("H1", "H2")) == pytest.approx(45.0, abs=0.1)
