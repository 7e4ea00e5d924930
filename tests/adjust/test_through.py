"""A corridor's two arms that the input put apart become one corridor again.

The golden floor: a corridor along y = 0 from x = 0 to 90 with a wing going north at
x = 30, walked as three walks (the west arm, the wing, the east arm), the east arm's
walk turned 4 degrees about its far end, as a walk that the filter placed by its
landmarks with a heading error would be: its west end 4.2 m up the wing.
"""

from __future__ import annotations

import numpy as np
from adjust_floors import rotate_about, walked_floor
from test_walks_and_doors import _registry

from floored.adjust.constraints import Through
from floored.adjust.engine import accepted_constraints, solve_document
from floored.adjust.network import NetworkParams, Segment, build_network
from floored.adjust.through import through_pair, through_pairs
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize

T_FLOOR = [((0, 0), (30, 0)), ((30, 0), (30, 30)), ((30, 0), (90, 0))]


def _skewed_east_arm(degrees: float = -4.0):
    return rotate_about((90.0, 0.0), degrees, where=lambda p: p[:, 0] > 30.5)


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


def test_the_skewed_arm_of_a_t_is_made_one_corridor_with_the_other():
    doc = parse_document(walked_floor(T_FLOOR, _skewed_east_arm(), spacing=8.0))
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
    # Without it, squaring leaves the jog: the test sees the constraint's work.
    rest = [c for c in accepted if not isinstance(c, Through)]
    assert _jog(doc, solve_document(doc, rest).solution, a, b, 30.0) > 1.5


def test_the_solvers_jacobian_holds_with_a_corridor_and_its_joined_junctions(monkeypatch):
    """Against central differences: the corridor's offset residual, the wing's
    junction taken off the chains and the bridging edges."""
    from scipy.optimize._numdiff import approx_derivative

    import floored.adjust.solver as solver

    doc = parse_document(walked_floor(T_FLOOR, _skewed_east_arm(), spacing=8.0))
    seen = {}
    real = solver.least_squares

    def spy(fun, x0, jac=None, **kw):
        seen.update(fun=fun, jac=jac, x0=x0)
        return real(fun, x0, jac=jac, **kw)

    monkeypatch.setattr(solver, "least_squares", spy)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    assert any(isinstance(c, Through) for c in accepted_constraints(doc))
    net = build_network(doc)
    throughs = [c for c in accepted_constraints(doc) if isinstance(c, Through)]
    dropped, bridges = solver.joined_junctions(net, throughs)
    assert dropped and bridges
    rng = np.random.default_rng(2)
    for x in (seen["x0"], seen["x0"] + rng.normal(0, 0.02, len(seen["x0"]))):
        analytic = seen["jac"](x).toarray()
        numeric = approx_derivative(seen["fun"], x, method="3-point")
        assert np.abs(analytic - numeric).max() < 1e-6 * max(1.0, np.abs(numeric).max())
