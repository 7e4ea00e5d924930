"""Where the solved floor sits: placed by its walks' starts, where dead reckoning is
surest, not by the landmarks seen from the walks' drifted middles."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point

from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry

LENGTH = 120.0
HALF = 1.25
DRIFT_DEG = 2.0


def _drifted_corridor(seed: int = 0) -> dict:
    """A 120 m corridor along y = 0, walked twice from each end. Each walk starts on
    the centreline at its fix and its heading is 2 degrees off, so it is 4.2 m north of
    the corridor at the far end; posters on both walls every 6 m, each placed where the
    walks that saw it had drifted to (on average 2.1 m north, all of them)."""
    rng = np.random.default_rng(seed)
    slope = np.tan(np.radians(DRIFT_DEG))
    s = np.arange(0.0, LENGTH + 1e-9, 0.7)
    traces = []
    for k, (x0, sign) in enumerate([(0.0, 1), (LENGTH, -1), (0.0, 1), (LENGTH, -1)]):
        x = x0 + sign * s
        y = slope * s + rng.normal(0, 0.05, len(s))
        traces.append(
            {"id": f"T{k}", "kind": "hallway", "points": np.column_stack([x, y]).tolist()}
        )
    landmarks, truth = [], []
    for j, x in enumerate(np.arange(3.0, LENGTH - 2.0, 6.0)):
        drift = slope * 0.5 * (x + (LENGTH - x))  # the mean of the walks from either end
        for side in (-1, 1):
            lid = f"L{j}{'ab'[side > 0]}"
            n = 50
            landmarks.append(
                {
                    "id": lid,
                    "kind": "poster",
                    "samples": {
                        "x": (x + rng.normal(0, 0.1, n)).tolist(),
                        "y": (side * HALF + drift + rng.normal(0, 0.1, n)).tolist(),
                        "phi": rng.normal(0, np.radians(1.0), n).tolist(),
                        "wl": [2.0] * n,
                        "wr": [2.0] * n,
                        "weight": [1.0] * n,
                    },
                }
            )
            truth.append({"id": lid, "x": float(x), "y": side * HALF, "phi": 0.0})
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "landmarks": landmarks,
        "traces": traces,
        "truth": {
            "landmarks": truth,
            "hallways": [
                {"id": "H0", "polygon": [[0, -HALF], [LENGTH, -HALF], [LENGTH, HALF], [0, HALF]]}
            ],
            "rooms": [],
        },
    }


def test_a_corridor_whose_walks_all_drifted_one_way_is_placed_by_their_starts():
    doc = parse_document(_drifted_corridor())
    reg = Registry()
    assert reg.add(CollinearWalls, "test").loaded
    optimize(doc, reg)
    (corridor,) = [h for h in doc.map.hallways if h.straight]
    axis = LineString(corridor.axis)
    # By the landmarks, the corridor would sit 2.1 m north, where they all are. Its
    # walks started on its centreline at both ends: the least that moves their starts
    # puts each 0.3 m inside its wall (the walks' margin), the axis 0.95 m from y = 0.
    for x in (5.0, LENGTH / 2, LENGTH - 5.0):
        y = axis.interpolate(axis.project(Point(x, 0.0))).y
        assert abs(y) < 1.2, (x, y)
    lms = {e.id: e for e in doc.map.landmarks}
    err = [abs(lms[t.id].y - t.y) for t in doc.truth.landmarks]
    assert float(np.median(err)) < 1.2


def test_the_walks_carried_to_the_placed_floor_are_the_walks_warped_afresh():
    # The warped walks and their shifts computed for the walk starts are moved with the
    # floor's shift and reused for its plan: the same plan as warping them again.
    from floored.adjust.engine import _solution, accepted_constraints, network_of
    from floored.adjust.plan import build_plan
    from floored.geometry import map_hallway_area

    doc = parse_document(_drifted_corridor())
    reg = Registry()
    assert reg.add(CollinearWalls, "test").loaded
    optimize(doc, reg)
    constraints = accepted_constraints(doc)
    net = network_of(doc)
    sol = _solution(doc, net, constraints)
    assert "_walks" in sol.__dict__
    reused = map_hallway_area(build_plan(doc, net, sol, constraints)[0])
    sol.__dict__.pop("_walks")
    sol.__dict__.pop("_solved_parts", None)
    fresh = map_hallway_area(build_plan(doc, net, sol, constraints)[0])
    assert reused.symmetric_difference(fresh).area < 1e-6 * fresh.area
