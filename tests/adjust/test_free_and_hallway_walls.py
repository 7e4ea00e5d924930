"""A floor with landmarks on free walls beside those on hallway walls: the solve's
Jacobian handled them with arrays of different lengths (corridor seed 163 at 100
particles: the walls cue's accepting raised and was rolled back, and optimize exited
3). That floor's free wall is now a bundle's wall (its landmarks lie beside a walk the
input placed apart), so the floor here is made to have one."""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import landmark, walked_floor

from floored.adjust.assign import assign_landmarks, hallway_evidence
from floored.adjust.engine import accepted_keys_of
from floored.adjust.network import build_network
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.structure.lines import angle_diff_pi


def test_free_walls_and_hallway_walls_solve_together() -> None:
    data = walked_floor([((0, 0), (60, 0))], spacing=9.0)
    for k, x in enumerate((20.0, 26.0, 32.0)):  # a wall 9 m north, along no walk
        data["landmarks"].append(landmark(f"F{k}", x, 9.0, seed=7 + k))
    doc = parse_document(data)
    reg = Registry()
    assert reg.add(CollinearWalls, "test").loaded
    report = optimize(doc, reg)
    (walls,) = report.runs
    assert not walls.error and not walls.rolled_back
    keys = accepted_keys_of(doc)
    assert "walls:hallway:S1" in keys
    assert "walls:wall:F0,F1,F2" in keys  # the free wall, off the hallway
    held = [k for k in keys if k.startswith("walls:wall:L")]
    assert len(held) == 2  # both of the hallway's walls
    (free,) = [w for w in doc.map.walls if "F0" in w.landmarks]
    assert abs(free.a[1] - 9.0) < 0.3 and abs(free.b[1] - 9.0) < 0.3


def _posters(offset: float, phi: float = 0.0) -> dict:
    """A 60 m corridor along y = 0 walked once, with a poster every 6 m on each side,
    ``offset`` metres either side of its walk, all at wall orientation ``phi``."""
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    for k, x in enumerate(np.arange(3.0, 58.0, 6.0)):
        for side in (-1, 1):
            data["landmarks"].append(
                landmark(f"P{k}{side}", float(x), side * offset, phi, n=40, seed=3 * k + side + 1)
            )
    return data


def test_a_hallways_walls_are_voted_along_its_walks():
    # Every poster's orientation is 6 degrees off (the sightings'), its place right.
    doc = parse_document(_posters(1.25, np.radians(6.0)))
    net = build_network(doc)
    (ev,) = hallway_evidence(doc, net, assign_landmarks(doc, net))
    for w in ev.walls:
        assert abs(float(np.degrees(angle_diff_pi(w.vote.line.phi, ev.segment.phi)))) <= 0.6
    assert ev.width == pytest.approx(2.5, abs=0.2)


def test_walls_voted_closer_than_any_hallway_are_spread_to_the_typical_width():
    # Posters 0.4 m either side of the walk: walls 0.8 m apart, no hallway's width.
    doc = parse_document(_posters(0.4))
    net = build_network(doc)
    (ev,) = hallway_evidence(doc, net, assign_landmarks(doc, net))
    assert ev.width == pytest.approx(float(np.clip(net.width, 1.2, 5.0)), abs=1e-6)
    lo, hi = (float(ev.segment.offset(np.array([w.vote.line.point(0.0)]))[0]) for w in ev.walls)
    assert abs(hi - lo) == pytest.approx(ev.width, abs=0.05)
    assert abs(0.5 * (hi + lo) - float(np.median(ev.segment.offset(ev.segment.points)))) < 0.2
