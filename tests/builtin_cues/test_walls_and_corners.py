"""Golden floors for cues 1 and 2 on the constraint model: hallways from the walks,
landmarks on their walls, right angles made exact, other angles left alone."""

from __future__ import annotations

import numpy as np
import pytest
from golden_floors import l_floor

from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.commands import History, RejectCommand
from floored.io.native import parse_document
from floored.pipeline import optimize, propose
from floored.registry import Registry


def registry(*cues):
    reg = Registry()
    for c in cues:
        assert reg.add(c, "test").loaded
    return reg


def orientations(doc) -> list[float]:
    """Axis orientations of the straight hallways, degrees in [-45, 135)."""
    out = []
    for h in doc.map.hallways:
        if h.straight:
            (x0, y0), (x1, y1) = h.axis
            out.append((np.degrees(np.arctan2(y1 - y0, x1 - x0)) + 45) % 180 - 45)
    return sorted(out)


def test_walls_find_both_hallways_and_put_landmarks_on_the_walls():
    doc = parse_document(l_floor(90.0))
    run = propose(doc, CollinearWalls)
    kinds = [p.kind for p in run.proposals]
    assert kinds.count("hallway") == 2 and kinds.count("wall") == 4
    optimize(doc, registry(CollinearWalls))
    assert orientations(doc) == [pytest.approx(0.0, abs=0.5), pytest.approx(90.0, abs=0.5)]
    widths = [h.width for h in doc.map.hallways if h.straight]
    assert widths == [pytest.approx(2.5, abs=0.3)] * 2
    # Every landmark ends on a wall line: 1.25 m from its hallway's centreline.
    for e in doc.map.landmarks:
        off = abs(e.y) if abs(np.sin(e.phi)) < 0.5 else abs(e.x)
        assert off == pytest.approx(1.25, abs=0.3), e.id


def test_a_corner_3_degrees_off_is_made_exact_turning_both_hallways_least():
    doc = parse_document(l_floor(93.0))
    optimize(doc, registry(CollinearWalls, RightAngleCorners))
    a, b = orientations(doc)
    assert b - a == pytest.approx(90.0, abs=0.05)
    # Least movement: the 40 m hallway turns less than the 24 m one.
    assert abs(a) < abs(b - 93.0)
    assert doc.map.corners and doc.map.corners[0].status == "accepted"


def test_a_60_degree_corner_is_left_alone():
    doc = parse_document(l_floor(60.0))
    assert propose(doc, RightAngleCorners).proposals == []
    optimize(doc, registry(CollinearWalls, RightAngleCorners))
    assert orientations(doc) == [pytest.approx(0.0, abs=0.5), pytest.approx(60.0, abs=0.5)]


def test_a_rejected_corner_is_not_proposed_again():
    doc = parse_document(l_floor(92.0))
    (proposal,) = propose(doc, RightAngleCorners).proposals
    History(doc).push(RejectCommand(proposal.key))
    again = propose(doc, RightAngleCorners)
    assert again.proposals == [] and again.skipped_rejected == 1


def test_proposal_keys_are_stable_across_runs():
    doc = parse_document(l_floor(90.0))
    first = sorted(p.key for p in propose(doc, CollinearWalls).proposals)
    second = sorted(p.key for p in propose(parse_document(l_floor(90.0)), CollinearWalls).proposals)
    assert first == second
    assert all(k.startswith("walls:") for k in first)
