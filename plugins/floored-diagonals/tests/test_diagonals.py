"""The diagonal-corners cue on floored's golden floors (built in code: two straight
hallways with walks down their centrelines and landmarks on their walls), through
floored's public API and the fixtures floored ships for plugin authors
(``cue_registry``, ``sample_document``)."""

from __future__ import annotations

import numpy as np
import pytest
from floored.adjust.engine import accepted_keys_of, network_of
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.commands import History, RejectCommand
from floored.cues import manifest
from floored.cues.toolkit import corner_confidence
from floored.io.native import parse_document
from floored.model import Document
from floored.pipeline import optimize, propose
from floored.registry import Registry
from golden_floors import l_floor

from floored_diagonals.cue import DiagonalCorners


def golden(second_deg: float) -> Document:
    """H1 along +x and H2 leaving the corner at ``second_deg`` from +x."""
    return parse_document(l_floor(second_deg))


def hallway_angle(doc: Document) -> float:
    """The angle between the lines of the plan's two straight hallways (from their
    axes' end points), in [0, 90]."""
    axes = [h.axis for h in doc.map.hallways if h.axis is not None]
    assert len(axes) == 2
    (a0, a1), (b0, b1) = axes
    phi_a = np.arctan2(a1[1] - a0[1], a1[0] - a0[0])
    phi_b = np.arctan2(b1[1] - b0[1], b1[0] - b0[0])
    d = float(np.degrees(phi_b - phi_a) % 180.0)
    return min(d, 180.0 - d)


@pytest.mark.parametrize("second", [47.0, 133.0, 42.5])
def test_a_near_diagonal_junction_is_proposed(second: float) -> None:
    doc = golden(second)
    run = propose(doc, DiagonalCorners)
    assert not run.error
    (p,) = run.proposals  # arms at 133 degrees are lines at 47: the same junction
    assert (p.cue, p.code, p.kind) == ("diagonals", "diagonal", "corner")
    assert len(p.objects) == 2 and p.key == f"diagonals:diagonal:{','.join(sorted(p.objects))}"
    measured = p.evidence["angle_deg"]
    expected = second if second < 90 else 180.0 - second
    assert measured == pytest.approx(expected, abs=0.5)
    assert p.confidence == pytest.approx(corner_confidence(abs(measured - 45.0), 5.0))
    assert p.geometry is not None and p.geometry.contains(p.geometry.centroid)
    assert all(h in p.message for h in p.objects)


def test_optimize_with_the_walls_makes_the_corner_45_degrees(cue_registry) -> None:
    doc = golden(47.0)
    report = optimize(doc, cue_registry(CollinearWalls, DiagonalCorners))
    assert report.ok, report.table()
    assert [(r.cue_id, r.accepted) for r in report.runs] == [("walls", 6), ("diagonals", 1)]
    assert hallway_angle(doc) == pytest.approx(45.0, abs=0.1)
    (corner,) = doc.map.corners
    assert corner.status == "accepted" and corner.angle_deg == pytest.approx(45.0)
    assert "diagonals:diagonal:S1,S2" in accepted_keys_of(doc)
    # Optimizing the optimized floor again changes nothing: the same accepted set.
    again = optimize(doc, cue_registry(CollinearWalls, DiagonalCorners))
    assert again.ok and hallway_angle(doc) == pytest.approx(45.0, abs=0.1)


def test_the_right_angle_cue_leaves_the_diagonal_alone(cue_registry) -> None:
    doc = golden(47.0)
    registry = cue_registry(CollinearWalls, RightAngleCorners, DiagonalCorners)
    report = optimize(doc, registry)
    assert report.ok, report.table()
    assert [r.accepted for r in report.runs] == [6, 0, 1]
    assert hallway_angle(doc) == pytest.approx(45.0, abs=0.1)


def test_accepting_solves_again_and_undo_brings_the_walked_angle_back() -> None:
    doc = golden(47.0)
    history = History(doc)
    for p in propose(doc, CollinearWalls).proposals:
        history.push(p.fix())
    straight = doc.map
    assert hallway_angle(doc) == pytest.approx(47.0, abs=0.5)
    (p,) = propose(doc, DiagonalCorners).proposals
    history.push(p.fix())
    assert hallway_angle(doc) == pytest.approx(45.0, abs=0.1)
    history.undo()
    assert doc.map is straight and p.key not in accepted_keys_of(doc)
    assert hallway_angle(doc) == pytest.approx(47.0, abs=0.5)


@pytest.mark.parametrize("second", [90.0, 88.0, 60.0, 30.0])
def test_right_angles_and_other_angles_are_not_proposed(second: float) -> None:
    doc = golden(second)
    run = propose(doc, DiagonalCorners)
    assert not run.error and run.proposals == []
    (j,) = network_of(doc).junctions  # the junction is there, just not a diagonal one
    assert j.angle_deg == pytest.approx(second, abs=0.5)


def test_tolerance_parameter() -> None:
    doc = golden(52.0)
    assert propose(doc, DiagonalCorners).proposals == []
    assert len(propose(doc, DiagonalCorners, {"tolerance_deg": 8}).proposals) == 1
    assert DiagonalCorners.options({"tolerance_deg": "8"}).tolerance_deg == 8.0
    assert [o.name for o in DiagonalCorners.option_specs()] == ["tolerance_deg", "min_confidence"]


def test_rejected_proposal_is_not_proposed_again() -> None:
    doc = golden(47.0)
    (p,) = propose(doc, DiagonalCorners).proposals
    History(doc).push(RejectCommand(p.key))
    run = propose(doc, DiagonalCorners)
    assert run.proposals == [] and run.skipped_rejected == 1


def test_entry_point_is_registered_from_its_manifest() -> None:
    registry = Registry.discover()
    (record,) = [r for r in registry.records if r.id == "diagonals"]
    assert record.loaded, record.error
    assert record.origin == "package floored-diagonals"
    assert record.manifest is not None and record.order == 25  # read, not imported
    assert record.cue_class is DiagonalCorners
    assert registry.get("diagonals") is DiagonalCorners
    assert DiagonalCorners.order == 25


def test_optimize_on_the_sample_floor(cue_registry, sample_document) -> None:
    report = optimize(sample_document, cue_registry(DiagonalCorners))
    assert report.ok, report.table()
    assert [r.cue_id for r in report.runs] == ["diagonals"]


def test_the_manifest_matches_the_code() -> None:
    """floored-cues.json is generated: python -m floored.cues.manifest --dist floored-diagonals"""
    assert manifest.main(["--dist", "floored-diagonals", "--check"]) == 0
