"""A corridor's two arms that the input put apart become one corridor again.

The golden floor: a corridor along y = 0 from x = 0 to 90 with a wing going north at
x = 30, walked as three walks (the west arm, the wing, the east arm), the east arm's
walk turned 4 degrees about its far end, as a walk that the filter placed by its
landmarks with a heading error would be: its west end 4.2 m up the wing.
"""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import rotate_about, walked_floor
from test_walks_and_doors import _registry

from floored.adjust.constraints import Through
from floored.adjust.engine import accepted_constraints, solve_document
from floored.adjust.network import NetworkParams, Segment, build_network
from floored.adjust.through import (
    corridor_network,
    false_junctions,
    through_pair,
    through_pairs,
)
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize

T_FLOOR = [((0, 0), (30, 0)), ((30, 0), (30, 30)), ((30, 0), (90, 0))]


X_FLOOR = [((0, 0), (30, 0)), ((30, -30), (30, 30)), ((30, 0), (90, 0))]
"""The same corridor crossed at x = 30 by a street from y = -30 to 30."""


def _skewed_east_arm(degrees: float = -4.0):
    """The east arm's walk and landmarks (east of the wing's east wall at x = 31.25)
    turned about the arm's far end."""
    return rotate_about((90.0, 0.0), degrees, where=lambda p: p[:, 0] > 32.0)


def _segment(p0, p1, sid: str) -> Segment:
    s = np.linspace(0.0, 1.0, 50)[:, None]
    pts = np.asarray(p0, float) + s * (np.asarray(p1, float) - np.asarray(p0, float))
    return Segment.of(pts, [], sid)


def _jog(doc, sol, a: str, b: str, x: float) -> float:
    """How far apart the two solved centrelines are across, at x."""
    ys = []
    for sid in (a, b):
        h = sol.hallways[sid]
        u, o = h.direction(), h.origin()
        ys.append(o[1] + (x - o[0]) * u[1] / u[0])
    return abs(ys[0] - ys[1])


def test_end_to_end_arms_whose_lines_cross_are_a_pair_and_a_real_jog_is_not():
    params = NetworkParams()
    west = _segment((0, 0), (30, 0), "S1")
    # Turned 4 degrees about its far end: it crosses the west arm's line there.
    skewed = _segment((30.1, 4.2), (90, 0), "S2")
    pair = through_pair(west, skewed, params)
    assert pair is not None
    assert {pair.a, pair.b} == {"S1", "S2"}
    assert pair.offset_m > 4.0 and pair.closest_m < 0.1
    # Parallel 4 m apart over the whole length: a real jog, not proposed.
    assert through_pair(west, _segment((30, 4), (90, 4), "S3"), params) is None
    # Side by side along most of their length: two hallways (or a bundle), not one.
    assert through_pair(west, _segment((5, 1.5), (60, 0), "S4"), params) is None
    # At a real turn: a corner, not a corridor.
    assert through_pair(west, _segment((30, 0), (60, 20), "S5"), params) is None


@pytest.mark.parametrize("floor, degrees", [(T_FLOOR, -4.0), (X_FLOOR, -5.0)])
def test_the_skewed_arm_is_made_one_corridor_with_the_other(floor, degrees):
    """At a T (the wing's L at its end and the skewed arm's T up it) and at an X (two
    crossings of the street, 5.2 m apart): the skewed arm's false junction goes."""
    doc = parse_document(walked_floor(floor, _skewed_east_arm(degrees), spacing=8.0))
    net = build_network(doc)
    pairs = through_pairs(net)
    assert len(pairs) == 1, pairs
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    accepted = accepted_constraints(doc)
    through = [c for c in accepted if isinstance(c, Through)]
    assert len(through) == 1
    sol = solve_document(doc).solution
    a, b = through[0].a, through[0].b
    assert _jog(doc, sol, a, b, 30.0) < 0.3
    # The east arm's landmarks are back on the corridor's walls with the west arm's:
    # their offsets from the truth are one shift (where the floor as a whole sits is
    # the anchor's least movement, the same with or without the corridor).
    truth = {t.id: (t.x, t.y) for t in doc.truth.landmarks}
    dy = {"west": [], "east": []}
    for lm in doc.map.landmarks:
        x, y = truth[lm.id]
        if abs(y) < 2 and abs(x - 30) > 2:
            dy["west" if x < 30 else "east"].append(lm.y - y)
    shift = np.median(dy["west"])
    assert abs(np.median(dy["east"]) - shift) < 0.3
    assert np.percentile(np.abs(np.array(dy["east"]) - shift), 90) < 0.4
    # The wing or street keeps its landmarks where they were along it.
    along = [abs(lm.y - truth[lm.id][1]) for lm in doc.map.landmarks if abs(truth[lm.id][1]) > 3]
    assert np.percentile(along, 90) < 1.2, np.round(along, 2)
    # Without it, squaring leaves the jog: the test sees the constraint's work.
    rest = [c for c in accepted if not isinstance(c, Through)]
    assert _jog(doc, solve_document(doc, rest).solution, a, b, 30.0) > 1.5


def test_the_solvers_jacobian_holds_with_a_corridor(monkeypatch):
    """Against central differences: the corridor's offset residual and its tied turn,
    on the network without the false junction."""
    from jacobian_check import assert_jacobian_matches, spy_on_solves

    doc = parse_document(walked_floor(T_FLOOR, _skewed_east_arm(), spacing=8.0))
    seen = spy_on_solves(monkeypatch)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    throughs = [c for c in accepted_constraints(doc) if isinstance(c, Through)]
    assert throughs
    net = build_network(doc)
    assert corridor_network(net, throughs).edges.tolist() != net.edges.tolist()
    assert_jacobian_matches(seen, seed=2)


def test_the_false_junction_leaves_the_skewed_arm_only():
    doc = parse_document(walked_floor(T_FLOOR, _skewed_east_arm(), spacing=8.0))
    net = build_network(doc)
    (pair,) = through_pairs(net)
    through = Through("t", pair.a, pair.b, pair.point)
    ((arm, node),) = false_junctions(net, [through])
    # The skewed arm is the east one (x > 30), its false junction the T up the wing.
    assert net.segment(arm).middle()[0] > 40
    assert net.nodes[node][1] > 3.0
    moved = corridor_network(net, [through])
    assert node not in moved.segment(arm).nodes
    wing = next(s for s in moved.segments if s.id not in (pair.a, pair.b))
    assert node in wing.nodes  # still the wing's
    assert not any(
        node in e and set(e) & set(moved.segment(arm).nodes) for e in moved.edges.tolist()
    )


def test_the_corridor_is_proposed_and_taking_it_back_restores_the_plan_exactly():
    from floored.adjust.engine import ConstraintCommand, accepted_keys_of
    from floored.commands import History
    from floored.pipeline import propose

    doc = parse_document(walked_floor(T_FLOOR, _skewed_east_arm(), spacing=8.0))
    proposals = propose(doc, CollinearWalls).proposals
    through = [p for p in proposals if p.code == "through"]
    assert len(through) == 1
    assert through[0].kind == "hallway"
    assert "one corridor" in through[0].message and "4.2 m across" in through[0].message
    history = History(doc)
    rest = [c for p in proposals if p.code != "through" for c in p.fix().constraints]
    history.push(ConstraintCommand("walls", rest))
    before = sorted((e.id, e.x, e.y) for e in doc.map.landmarks)
    command = through[0].fix()
    history.push(command)
    assert through[0].key in accepted_keys_of(doc)
    assert sorted((e.id, e.x, e.y) for e in doc.map.landmarks) != before
    history.push(ConstraintCommand("take back", command.constraints, remove=True))
    assert sorted((e.id, e.x, e.y) for e in doc.map.landmarks) == before


def test_the_simulated_wing_whose_east_arm_the_input_put_up_the_wing():
    """wing45 seed 5 (the accuracy bench's floor): the east arm's walks start 4.7 m up
    the wing. One corridor again, it is better than its input, and the arm's walks near
    the false junction go with the arm (with the junction, a triangle of hallway was
    left beside the wing)."""
    import shapely

    from floored.evaluate import evaluate_map
    from floored.mapping import build_uncorrected_map
    from floored.registry import Registry
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    doc = parse_document(simulate(BUILDINGS["wing45"](), seed=5, n_particles=500))
    before = evaluate_map(build_uncorrected_map(doc), doc.truth)
    optimize(doc, Registry.discover())
    assert any(isinstance(c, Through) for c in accepted_constraints(doc))
    after = evaluate_map(doc.map, doc.truth)
    assert after.location_error_m.p90 < 0.6 * before.location_error_m.p90
    assert after.hallway.f_score > before.hallway.f_score + 0.1
    truth = shapely.union_all([shapely.Polygon(h.polygon) for h in doc.truth.hallways])
    plan = shapely.union_all([shapely.Polygon(h.polygon) for h in doc.map.hallways])
    assert plan.difference(truth.buffer(1.0)).area < 0.5
    # The checks warp the walks from the plan's record as the plan was drawn from them.
    from floored.checks import check_plan

    assert check_plan(doc, doc.map).trace_coverage > 0.995
