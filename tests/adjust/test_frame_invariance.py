"""The plan does not depend on the frame the input was written in.

Another generator, or a site survey in projected coordinates, may give the same floor
turned by any angle and far from the origin. Nothing in the cues or the solve may
assume axis-aligned buildings or coordinates near zero: the plan of the turned and
shifted input, moved back, is the plan of the input.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest
from shapely.geometry import Polygon

from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.geometry import map_hallway_area, room_polygon
from floored.io.native import parse_document
from floored.model.transform import transform_map
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

TURN_DEG = 17.0
SHIFT = (500_000.0, 5_400_000.0)  # a UTM easting and northing


def _turned(raw: dict[str, Any], degrees: float, shift: tuple[float, float]) -> dict[str, Any]:
    """The document turned by ``degrees`` about the origin, then moved by ``shift``."""
    out = copy.deepcopy(raw)
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)

    def move(x: Any, y: Any) -> tuple[list[float], list[float]]:
        x, y = np.asarray(x, float), np.asarray(y, float)
        return (c * x - s * y + shift[0]).tolist(), (s * x + c * y + shift[1]).tolist()

    def move_points(points: list) -> list:
        p = np.asarray(points, float).reshape(-1, 2)
        xs, ys = move(p[:, 0], p[:, 1])
        return [list(q) for q in zip(xs, ys)]

    for lm in out["landmarks"]:
        sm = lm["samples"]
        sm["x"], sm["y"] = move(sm["x"], sm["y"])
        sm["phi"] = (np.asarray(sm["phi"], float) + a).tolist()
    for t in out["traces"]:
        t["points"] = move_points(t["points"])
    truth = out["truth"]
    for lm in truth["landmarks"]:
        (lm["x"],), (lm["y"],) = move([lm["x"]], [lm["y"]])
        lm["phi"] = float(np.mod(lm["phi"] + a, np.pi))
    for kind in ("hallways", "rooms"):
        for item in truth[kind]:
            item["polygon"] = move_points(item["polygon"])
    return out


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
    there = parse_document(_turned(raw, TURN_DEG, SHIFT))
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
    # Rooms: the same shapes, within 3% of their area (with OpenCV's float32 geometry
    # in site coordinates, a circle came out a polygon and rooms moved by metres).
    rooms = {r.id: room_polygon(r) for r in here.rooms}
    for r in there.rooms:
        p: Polygon = room_polygon(r)
        q = rooms[r.id]
        assert r.shape == {x.id: x for x in here.rooms}[r.id].shape, r.id
        assert p.symmetric_difference(q).area < 0.03 * q.area, r.id
