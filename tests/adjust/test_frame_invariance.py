"""The plan does not depend on how the input was written down.

Another generator, or a site survey in projected coordinates, may give the same floor
turned by any angle and far from the origin, its walks written at every step or many
times a second (``floored.sim.rewrite``). Nothing in the cues or the solve may assume
axis-aligned buildings, coordinates near zero or a point per step: the plan of the
turned and shifted input, moved back, is the plan of the input, and denser walks walk
the same hallways.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
import shapely

from floored.adjust.network import NetworkParams, build_network
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.geometry import map_hallway_area, room_polygon
from floored.io.native import parse_document
from floored.model.transform import transform_map
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.rewrite import densified, turned
from floored.sim.simulate import simulate
from floored.structure.lines import angle_diff_pi

TURN_DEG = 17.0
SHIFT = (500_000.0, 5_400_000.0)  # a UTM easting and northing


def _registry() -> Registry:
    reg = Registry()
    for cue in (CollinearWalls, RightAngleCorners, RoomShapes):
        assert reg.add(cue, "test").loaded
    return reg


@pytest.fixture(scope="module")
def plans():
    raw = simulate(BUILDINGS["lab"](), seed=1, n_particles=100)
    here = parse_document(copy.deepcopy(raw))
    optimize(here, _registry())
    there = parse_document(turned(raw, TURN_DEG, SHIFT))
    optimize(there, _registry())
    transform_map(there.map, shift=(-SHIFT[0], -SHIFT[1]))
    transform_map(there.map, angle=-np.radians(TURN_DEG))
    return here.map, there.map


def test_a_turned_and_shifted_input_gives_the_same_plan_moved(plans):
    here, there = plans
    assert len(there.hallways) == len(here.hallways) >= 3
    assert len(there.rooms) == len(here.rooms) >= 10
    assert len(there.corners) == len(here.corners) >= 2
    assert len(there.walls) == len(here.walls)
    # The votes' grids (theta, rho) are laid in the document's frame, so a landmark
    # may land a bin away: a few centimetres, never a different structure.
    at = {e.id: e for e in here.landmarks}
    moved = [np.hypot(e.x - at[e.id].x, e.y - at[e.id].y) for e in there.landmarks]
    assert max(moved) < 0.15
    a, b = map_hallway_area(here), map_hallway_area(there)
    assert a.symmetric_difference(b).area < 0.01 * a.area
    # Rooms: the same shapes; the rooms together cover the same area within 1%, and no
    # room differs by a tenth of its own area. Where two rooms' walks overlap, the room
    # set's cut between them is a choice that a rounding error can flip: the cut through
    # the overlap's middle, or at its edge where one room reaches no more than
    # ``CAP_M`` past it, a shared wall a metre over, which moves area from one room to
    # the other (6.9% of the lab's R9 on this floor) and leaves their union as it was.
    # With OpenCV's float32 geometry in site coordinates, a circle came out a polygon
    # and rooms moved by metres (the total difference was 16%).
    shapes = {r.id: r.shape for r in here.rooms}
    assert {r.id: r.shape for r in there.rooms} == shapes
    rooms = {r.id: room_polygon(r) for r in here.rooms}
    for r in there.rooms:
        assert room_polygon(r).symmetric_difference(rooms[r.id]).area < 0.1 * rooms[r.id].area
    union_here = shapely.union_all(list(rooms.values()))
    union_there = shapely.union_all([room_polygon(r) for r in there.rooms])
    assert union_here.symmetric_difference(union_there).area < 0.01 * union_here.area


def test_walks_written_five_times_as_densely_give_the_same_hallways():
    """A phone writing its walk at 7 Hz instead of at every step walks the same
    hallways: the hand swing is smoothed over metres of walk, not over points. (A guard:
    on this floor five points of smoothing gave the same hallways too.)"""
    raw = simulate(BUILDINGS["office"](), seed=2, n_particles=30)
    every_step = build_network(parse_document(copy.deepcopy(raw)), NetworkParams())
    dense = build_network(parse_document(densified(raw, 5)), NetworkParams())
    assert len(dense.segments) == len(every_step.segments) >= 4
    for a, b in zip(
        sorted(every_step.segments, key=lambda s: tuple(s.centre)),
        sorted(dense.segments, key=lambda s: tuple(s.centre)),
        strict=True,
    ):
        assert np.hypot(*(a.centre - b.centre)) < 0.5
        assert abs(angle_diff_pi(a.phi, b.phi)) < np.radians(0.3)
        assert abs(a.length - b.length) < 2.0
