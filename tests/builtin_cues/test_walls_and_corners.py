"""Golden floors for cues 1 and 2: skewed hallways come back, right angles are squared,
other angles are left alone."""

from __future__ import annotations

import numpy as np
import pytest
from golden_floors import l_floor

from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.commands import History
from floored.io.native import parse_document
from floored.pipeline import optimize, propose
from floored.registry import Registry
from floored.structure.corners import hallway_line


def registry(*cues):
    reg = Registry()
    for c in cues:
        assert reg.add(c, "test").loaded
    return reg


def orientations(doc) -> list[float]:
    """Axis orientations of the straight hallways, degrees in [-45, 135)."""
    degrees = (np.degrees(hallway_line(h)[0].phi) for h in doc.map.hallways if h.straight)
    return sorted((d + 45) % 180 - 45 for d in degrees)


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


def test_a_hallway_turned_3_degrees_comes_back_within_half_a_degree():
    doc = parse_document(l_floor(93.0))
    optimize(doc, registry(CollinearWalls, RightAngleCorners))
    assert orientations(doc) == [pytest.approx(0.0, abs=0.5), pytest.approx(90.0, abs=0.5)]
    (corner,) = doc.map.corners
    assert corner.status == "accepted" and corner.angle_deg == pytest.approx(93.0, abs=0.7)
    # Its landmarks turned with it.
    b_phis = [
        (np.degrees(e.phi) + 45) % 180 - 45 for e in doc.map.landmarks if e.id.startswith("Lb")
    ]
    assert b_phis == [pytest.approx(90.0, abs=0.5)] * len(b_phis)


def test_a_60_degree_corner_is_left_alone():
    doc = parse_document(l_floor(60.0))
    optimize(doc, registry(CollinearWalls))
    before = orientations(doc)
    run = propose(doc, RightAngleCorners)
    assert run.proposals == []
    optimize(doc, registry(RightAngleCorners))
    assert orientations(doc) == pytest.approx(before)
    assert before == [pytest.approx(0.0, abs=0.5), pytest.approx(60.0, abs=0.5)]


def test_a_rejected_corner_is_not_proposed_again():
    doc = parse_document(l_floor(92.0))
    optimize(doc, registry(CollinearWalls))
    (proposal,) = propose(doc, RightAngleCorners).proposals
    from floored.commands import RejectCommand

    History(doc).push(RejectCommand(proposal.key))
    again = propose(doc, RightAngleCorners)
    assert again.proposals == [] and again.skipped_rejected == 1


def test_proposal_keys_are_stable_across_runs():
    doc = parse_document(l_floor(90.0))
    first = sorted(p.key for p in propose(doc, CollinearWalls).proposals)
    second = sorted(p.key for p in propose(doc, CollinearWalls).proposals)
    assert first == second
    assert all(k.startswith("walls:") for k in first)


def test_hallway_votes_use_the_cues_vote_parameters():
    # Regression: the joint vote of a hallway's two walls once ran with default vote
    # settings whatever the cue was given.
    from floored.structure.hallways import HallwayParams, build_hallways
    from floored.structure.walls import WallParams, fit_walls

    class Recording(WallParams):
        calls: list = []

        def vote_parallel(self, groups, phi0):
            Recording.calls.append(self.vote_bin_deg)
            return super().vote_parallel(groups, phi0)

    doc = parse_document(l_floor(90.0))
    wall_params = Recording(vote_bin_deg=0.2)
    build_hallways(fit_walls(doc, wall_params), doc, HallwayParams(walls=wall_params))
    assert Recording.calls and set(Recording.calls) == {0.2}
