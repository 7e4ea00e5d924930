"""One global, robust least-squares adjustment of all accepted constraints.

Unknowns: the deformation graph's node rotations and translations; for every hallway
held straight its orientation, centreline offset, width and the offset of where people
walk from its middle; for every free wall its orientation and offset. Residuals, each
divided by its standard deviation (the ``SIGMA`` table) so they are comparable:

- as-rigid-as-possible between neighbouring nodes (the warp is smooth, yet a turn may
  kink it: the loss is robust);
- the gauge: least total movement from the input, so the floor as a whole turns or
  shifts only as far as the constraints ask, never onto one hallway's axis; the turn
  of each straight hallway counts once per node (its length) and, being robust, as an
  L1 cost: the floor keeps the median orientation of its walked hallways;
- a straight hallway's nodes on its centreline and turned with it; its width near the
  voted one;
- a wall's landmarks (their voted positions, warped) on its line, at its orientation;
  a hallway's wall is its side line, at half its width from the centreline;
- two hallways at their accepted angle;
- two hallways of one corridor (:class:`Through`) parallel, their centrelines' offset
  where they meet near zero.

``scipy.optimize.least_squares`` (trust region reflective) with an analytic sparse
Jacobian (a test checks it against central differences; finite differences grouped by
the sparsity pattern took two thirds of the solve) and the soft-L1 loss so that one
wrong constraint cannot drag the floor. The constraints are taken sorted by key and the
solve always starts from the input, so the plan is a function of the accepted *set*.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy import sparse
from scipy.optimize import OptimizeResult, least_squares

from floored.adjust.constraints import Angle, Constraint, HallwayStraight, Through, WallLine
from floored.adjust.deformation import Binding, bind_along, bind_nearest, stack, warp_points
from floored.adjust.network import HallwayNetwork
from floored.adjust.uncertainty import covariance_blocks
from floored.structure.lines import angle_diff_pi

SIGMA = {
    "arap_m": 0.02,  # plus ARAP_PER_M of the edge length
    "gauge_m": 10.0,
    "gauge_rad": 0.3,  # a node's own turn: weak, the hallway's turn below is the gauge
    "turn_gauge_rad": np.radians(0.033),
    "centreline_m": 0.2,
    "node_turn_rad": np.radians(1.0),
    "walk_bias_m": 0.1,
    "wall_m": 0.5,
    "wall_bias_m": 0.2,  # shared by the landmarks of one wall (see the note below)
    "wall_rad": np.radians(1.0),
    "angle_rad": np.radians(0.001),
    "through_m": 0.2,  # two hallways of one corridor: their centrelines' offset
}
"""Standard deviations of the residuals. The ARAP term allows a bend of about 0.6
degrees per edge. Where a hallway lies comes mostly from the walks: people walk near
its middle (``walk_bias_m``, 10 cm), and the median walk at every node is a good
estimate, while a landmark's own place across its wall is off by up to a metre or more
in rough inputs (across error p90 1.2 m, biased per wall), so a wall landmark pulls
with 0.5 m, plus ``wall_bias_m`` (20 cm) times the square root of its wall's landmark
count: the error a wall's landmarks share is counted once, not once per landmark (a
wall of 13 pulls each with 0.86 m). The vote still sets the orientation (1 degree) and
the width. Measured on
the six simulated buildings: walls at 15 cm and walks at 30 cm put the corridor's
rectangle 0.6 m off its walks and truth. The rotation gauge is tight so that, under
the soft-L1 loss, it is an L1 cost beyond a tenth of a degree: the floor's frame is the
(length-weighted) *median* of its hallways' turns, so one skewed hallway, even the
longest, turns alone instead of turning the floor with it."""
ARAP_PER_M = 0.01
SOLVE_TOL = 1e-8
"""Relative tolerances of the solve: below a millimetre on a floor of a kilometre, and
a fifth of the iterations of 1e-10 for the same cost."""
MIN_HALLWAY_WIDTH_M = 0.6
"""The least width of a straight hallway: a solve that gives one less is solved again
with the widths bounded there (``least_squares``' bounds). Narrower than anyone
walks, so a hallway squeezed against it is a plan the checks see as worse (its walks
fall outside), never a negative width."""
LSMR_TOL = 1e-7
"""Tolerances of each step's inner sparse solve (LSMR; scipy's default 1e-6). Steps
solved that loosely took the lab twice the iterations (31 against 15, 66 against 43 ms)
to a plan 18 mm from the optimum of a solve to 1e-13 (14 mm at 1e-7); the grid's solve
costs a sixth more (69 -> 81 ms), its nodes within 3 mm either way."""
LOSS_SCALE = 3.0
"""Residuals within 3 standard deviations count in full (soft-L1 beyond)."""
BLAS_THREADS = 1
"""BLAS threads during the solve. Its BLAS work is vector operations of the sparse
trust-region steps (norms and dots of 10^5 numbers), which a second thread does not
speed up, and on a machine whose cores are busy each call waited for one: a norm took
5.0 ms with two OpenBLAS threads and 0.13 ms with one, at load 8 (14.6 s of the
5,016-landmark floor's profile). threadpoolctl sets it for the solve only."""


def csr_pattern(rows: np.ndarray, cols: np.ndarray, n_rows: int) -> dict[str, np.ndarray]:
    """The CSR structure of a matrix given as (row, column) entries, duplicates merged:
    its ``indices`` and ``indptr``, and each entry's ``slot`` in the merged data, so
    that ``np.bincount(slot, values)`` is its data. The Jacobian's pattern is the same
    at every step of the solve; building it once took a third off each evaluation."""
    order = np.lexsort((cols, rows))
    r, c = rows[order], cols[order]
    new = np.ones(len(r), dtype=bool)
    new[1:] = (r[1:] != r[:-1]) | (c[1:] != c[:-1])
    slot = np.empty(len(r), dtype=np.intp)
    slot[order] = np.cumsum(new) - 1
    indptr = np.searchsorted(r[new], np.arange(n_rows + 1))
    return {"indices": c[new].astype(np.int32), "indptr": indptr.astype(np.int32), "slot": slot}


@dataclass
class LandmarkEvidence:
    """Where a landmark is in the input (its best sample, or its voted wall's projection)
    and its wall orientation there."""

    xy: np.ndarray
    phi: float


@dataclass
class HallwayFit:
    """A straight hallway in the solved plan: centreline through ``centre`` + ``rho`` n at
    orientation ``theta``; walls at +-width/2."""

    segment: str
    theta: float
    centre: np.ndarray
    rho: float
    width: float
    bias: float

    def normal(self) -> np.ndarray:
        return np.array([-np.sin(self.theta), np.cos(self.theta)])

    def direction(self) -> np.ndarray:
        return np.array([np.cos(self.theta), np.sin(self.theta)])

    def origin(self) -> np.ndarray:
        """A point on the centreline."""
        return self.centre + self.rho * self.normal()


@dataclass
class WallFit:
    """A solved wall line: through ``origin`` at orientation ``theta``."""

    key: str
    theta: float
    origin: np.ndarray
    segment: str | None
    side: int


@dataclass
class Solution:
    """The solved warp, hallways and walls, with how the solve went."""

    rotation: np.ndarray
    translation: np.ndarray
    hallways: dict[str, HallwayFit]
    walls: dict[str, WallFit]
    landmark_binding: dict[str, Binding]
    evidence: dict[str, LandmarkEvidence]
    wall_of: dict[str, str]
    """The wall constraint key each landmark is held by."""
    seconds: float = 0.0
    iterations: int = 0
    cost: float = 0.0
    ignored: list[str] = field(default_factory=list)
    covariance: dict[str, np.ndarray] = field(default_factory=dict)
    """Per straight hallway (by segment id): the covariance of its (orientation, centreline
    offset, width); per free wall (by key): of its (orientation, offset); given the warp
    (:mod:`floored.adjust.uncertainty`)."""


def _wrap(a: np.ndarray) -> np.ndarray:
    return angle_diff_pi(a, 0.0)


def _tie_orientations(
    angles: list[Angle], h_index: dict[str, int], theta0: np.ndarray
) -> tuple[np.ndarray, np.ndarray, list[Angle]]:
    """For each held hallway, the hallway whose orientation it follows (``root``) and the
    constant ``tie`` so that its turn is the root's plus ``tie``; and the angles left as
    residuals (those closing a loop: kept only if they disagree with the tree)."""
    n = len(theta0)
    root = np.arange(n)
    tie = np.zeros(n)
    adj: dict[int, list[tuple[int, float]]] = {i: [] for i in range(n)}
    for c in angles:
        a, b = h_index[c.a], h_index[c.b]
        turn = np.radians(c.turn_deg)
        adj[a].append((b, turn))
        adj[b].append((a, -turn))
    seen = np.zeros(n, dtype=bool)
    orient = theta0.astype(float).copy()  # the tied orientation, relative to its root's
    for start in range(n):
        if seen[start]:
            continue
        seen[start] = True
        queue = [start]
        while queue:
            i = queue.pop()
            for j, turn in adj[i]:
                if not seen[j]:
                    seen[j] = True
                    root[j] = start
                    orient[j] = orient[i] + turn
                    # The follower's turn from its own input direction, given the root's.
                    tie[j] = float(angle_diff_pi(orient[j] - theta0[j], 0.0))
                    queue.append(j)
    loose = []
    for c in angles:
        a, b = h_index[c.a], h_index[c.b]
        closing = (theta0[b] + tie[b]) - (theta0[a] + tie[a]) - np.radians(c.turn_deg)
        if abs(float(angle_diff_pi(closing, 0.0))) > np.radians(0.01):
            loose.append(c)
    return root, tie, loose


def _line_distance(
    p: np.ndarray, theta: np.ndarray, centre: np.ndarray, rho: np.ndarray
) -> np.ndarray:
    """Signed distances of points ``p`` from the lines at ``theta`` through ``centre``
    + ``rho`` times their normal (positive to the left)."""
    rel = p - centre
    return -np.sin(theta) * rel[:, 0] + np.cos(theta) * rel[:, 1] - rho


def wall_landmark_sd(count: np.ndarray) -> np.ndarray:
    """The standard deviation each landmark of a wall of ``count`` landmarks pulls it
    with. The landmarks of one wall share part of their error (``wall_bias_m``: the
    walks that saw them were placed off together), so n of them tell as much about the
    line as n independent ones at this sd: together at most 1 / wall_bias_m**2, however
    many there are, instead of growing with n."""
    return np.sqrt(
        SIGMA["wall_m"] ** 2 + np.asarray(count, dtype=float) * SIGMA["wall_bias_m"] ** 2
    )


def landmark_bindings(
    net: HallwayNetwork,
    evidence: dict[str, LandmarkEvidence],
    walls: list[WallLine],
) -> tuple[dict[str, Binding], dict[str, str]]:
    """Each landmark's binding: along its hallway when a wall holds it there, else to
    its nearest nodes."""
    seg = {s.id: s for s in net.segments}
    wall_of: dict[str, str] = {}
    bindings: dict[str, Binding] = {}
    for w in walls:
        for lid in w.landmarks:
            if lid in evidence and lid not in wall_of:
                wall_of[lid] = w.key
                if w.segment in seg:
                    bindings[lid] = bind_along(seg[w.segment], evidence[lid].xy)
    rest = sorted(lid for lid in evidence if lid not in bindings)
    if rest:
        nearest = bind_nearest(net.nodes, np.array([evidence[lid].xy for lid in rest]))
        for k, lid in enumerate(rest):
            bindings[lid] = Binding(nearest.nodes[k : k + 1], nearest.weights[k : k + 1])
    return bindings, wall_of


def solve(
    net: HallwayNetwork,
    landmarks: dict[str, LandmarkEvidence],
    constraints: list[Constraint],
) -> Solution:
    """Solve the warp and the fitted structure for the accepted ``constraints``."""
    start = time.perf_counter()
    constraints = sorted(constraints, key=lambda c: c.key)
    segs = {s.id: s for s in net.segments}
    hallways = [c for c in constraints if isinstance(c, HallwayStraight) and c.segment in segs]
    held = {c.segment for c in hallways}
    hallways = list({c.segment: c for c in hallways}.values())
    ignored = []
    walls: list[WallLine] = []
    for c in constraints:
        if isinstance(c, WallLine):
            if c.segment is not None and c.segment not in held:
                ignored.append(c.key)  # a hallway's wall waits for its hallway
            else:
                walls.append(c)
    angles = [c for c in constraints if isinstance(c, Angle) and c.a in held and c.b in held]
    throughs = [c for c in constraints if isinstance(c, Through) and c.a in held and c.b in held]
    kept = {c.key for c in angles + throughs}  # a set: 40,000 corners searched a list
    ignored += [c.key for c in constraints if isinstance(c, Angle | Through) and c.key not in kept]

    evidence = dict(landmarks)
    for w in walls:  # the vote moves each landmark across onto its wall's line
        u = np.array([np.cos(w.phi), np.sin(w.phi)])
        n = np.array([-u[1], u[0]])
        for lid in w.landmarks:
            if lid in evidence:
                p = evidence[lid].xy
                evidence[lid] = LandmarkEvidence(p - (p @ n - w.d) * n, w.phi)
    bindings, wall_of = landmark_bindings(net, evidence, walls)

    g = net.nodes
    n_nodes = len(g)
    h_index = {c.segment: k for k, c in enumerate(hallways)}
    free = [w for w in walls if w.segment is None]
    f_index = {w.key: k for k, w in enumerate(free)}
    A0, T0 = 0, n_nodes
    H0 = 3 * n_nodes
    F0 = H0 + 4 * len(hallways)
    n_vars = F0 + 2 * len(free)

    def a_col(i: np.ndarray) -> np.ndarray:
        return A0 + np.asarray(i)

    def tx_col(i: np.ndarray) -> np.ndarray:
        return T0 + 2 * np.asarray(i)

    # ARAP edges.
    ei, ej = net.edges[:, 0], net.edges[:, 1]
    e_len = np.hypot(*(g[ej] - g[ei]).T)
    e_sd = SIGMA["arap_m"] + ARAP_PER_M * e_len
    # Gauge.
    allnodes = np.arange(n_nodes)
    # Hallway nodes on their centrelines; node turns.
    hn_node, hn_h = [], []
    shared = np.bincount(
        np.concatenate(
            [
                np.asarray(s.nodes + [n for ch in s.chains for n in ch], dtype=int)
                for s in net.segments
            ]
            or [np.zeros(0, int)]
        ),
        minlength=n_nodes,
    )
    for c in hallways:  # its nodes, and those of walks placed beside it (its bundles)
        seg = segs[c.segment]
        for node in seg.nodes + [n for ch in seg.chains for n in ch]:
            hn_node.append(node)
            hn_h.append(h_index[c.segment])
    hn_node_a = np.asarray(hn_node, dtype=int)
    hn_h_a = np.asarray(hn_h, dtype=int)
    turn_mask = shared[hn_node_a] == 1 if len(hn_node_a) else np.zeros(0, bool)
    tn_node, tn_h = hn_node_a[turn_mask], hn_h_a[turn_mask]
    theta0 = np.array([segs[c.segment].phi for c in hallways])
    centre = np.array([segs[c.segment].centre for c in hallways]).reshape(-1, 2)
    w0 = np.array([c.width for c in hallways])
    w_sd = np.array([max(c.width_sd, 0.02) for c in hallways])
    # Wall landmarks.
    wl_ids, wl_h, wl_f, wl_side, wl_theta, wl_n = [], [], [], [], [], []
    for w in walls:
        held = [lid for lid in w.landmarks if wall_of.get(lid) == w.key]
        for lid in held:
            wl_n.append(len(held))
            wl_ids.append(lid)
            wl_h.append(h_index[w.segment] if w.segment is not None else -1)
            wl_f.append(f_index[w.key] if w.segment is None else -1)
            wl_side.append(w.side)
            wl_theta.append(evidence[lid].phi)
    wl_bind = stack([bindings[lid] for lid in wl_ids])
    wl_xy = np.array([evidence[lid].xy for lid in wl_ids]).reshape(-1, 2)
    wl_h_a, wl_f_a = np.asarray(wl_h, dtype=int), np.asarray(wl_f, dtype=int)
    wl_side_a = np.asarray(wl_side, dtype=float)
    wl_theta_a = np.asarray(wl_theta, dtype=float)
    on_h = wl_h_a >= 0
    wl_sw = wall_landmark_sd(np.asarray(wl_n, dtype=float))
    free_theta0 = np.array([w.phi for w in free])
    free_centre = np.array(
        [
            np.mean([evidence[lid].xy for lid in w.landmarks if lid in evidence], axis=0)
            for w in free
        ]
    ).reshape(-1, 2)
    # Angles: hallways joined by accepted angles turn together, exactly (their
    # orientations are one unknown plus fixed turns); an angle that closes a loop
    # inconsistently with the others stays a residual.
    # A corridor's two hallways are parallel: an angle of 0 (modulo 180) between them.
    parallel = [Angle(c.key, c.a, c.b, 180.0, 0.0, c.point) for c in throughs]
    root, tie, loose = _tie_orientations(angles + parallel, h_index, theta0)
    thr_a = np.array([h_index[c.a] for c in throughs], dtype=int)
    thr_b = np.array([h_index[c.b] for c in throughs], dtype=int)
    thr_p = np.array([c.point for c in throughs], dtype=float).reshape(-1, 2)
    # +1 when the two run the same way, -1 when opposite (their normals then flip).
    thr_sgn = np.sign(np.cos((theta0[thr_b] + tie[thr_b]) - (theta0[thr_a] + tie[thr_a])))
    ang_a = np.array([h_index[c.a] for c in loose], dtype=int)
    ang_b = np.array([h_index[c.b] for c in loose], dtype=int)
    ang_turn = np.radians([c.turn_deg for c in loose])

    hk, fk = np.maximum(wl_h_a, 0), np.maximum(wl_f_a, 0)

    def wall_frame(hv: np.ndarray, fv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each wall landmark's line: its orientation, and the point its offset is from
        (its hallway's centre, or its free wall's)."""
        th_w = np.where(
            on_h,
            theta0[hk] + hv[hk, 0] if len(hv) else 0.0,
            free_theta0[fk] + fv[fk, 0] if len(fv) else 0.0,
        )
        c0 = np.where(
            on_h[:, None], centre[hk] if len(hv) else 0.0, free_centre[fk] if len(fv) else 0.0
        )
        return th_w, c0

    def fun(x: np.ndarray) -> np.ndarray:
        a = x[A0:T0]
        t = x[T0:H0].reshape(-1, 2)
        hv = x[H0:F0].reshape(-1, 4).copy()
        hv[:, 0] = hv[root, 0] + tie
        fv = x[F0:].reshape(-1, 2)
        out = []
        for p, q in ((ei, ej), (ej, ei)):
            d = g[q] - g[p]
            c, s = np.cos(a[p]), np.sin(a[p])
            rx = c * d[:, 0] - s * d[:, 1] + g[p, 0] + t[p, 0] - g[q, 0] - t[q, 0]
            ry = s * d[:, 0] + c * d[:, 1] + g[p, 1] + t[p, 1] - g[q, 1] - t[q, 1]
            out += [rx / e_sd, ry / e_sd]
        out += [t[:, 0] / SIGMA["gauge_m"], t[:, 1] / SIGMA["gauge_m"], a / SIGMA["gauge_rad"]]
        th = theta0[hn_h_a] + hv[hn_h_a, 0]
        moved = g[hn_node_a] + t[hn_node_a] - centre[hn_h_a]
        off = -np.sin(th) * moved[:, 0] + np.cos(th) * moved[:, 1]
        out.append((off - hv[hn_h_a, 1] - hv[hn_h_a, 3]) / SIGMA["centreline_m"])
        out.append((a[tn_node] - hv[tn_h, 0]) / SIGMA["node_turn_rad"])
        out.append(hv[hn_h_a, 0] / SIGMA["turn_gauge_rad"])
        out.append((hv[:, 2] - w0) / w_sd)
        out.append(hv[:, 3] / SIGMA["walk_bias_m"])
        if len(wl_ids):
            pw, turn = warp_points(wl_bind, wl_xy, g, a, t)
            th_w, c0 = wall_frame(hv, fv)
            rho = np.where(
                on_h,
                (hv[hk, 1] + 0.5 * wl_side_a * hv[hk, 2]) if len(hv) else 0.0,
                fv[fk, 1] if len(fv) else 0.0,
            )
            rel = pw - c0
            across = -np.sin(th_w) * rel[:, 0] + np.cos(th_w) * rel[:, 1] - rho
            out.append(across / wl_sw)
            out.append(_wrap(wl_theta_a + turn - th_w) / SIGMA["wall_rad"])
        else:
            out += [np.zeros(0), np.zeros(0)]
        dth = (
            (theta0[ang_b] + hv[ang_b, 0]) - (theta0[ang_a] + hv[ang_a, 0])
            if len(ang_a)
            else np.zeros(0)
        )
        out.append(_wrap(dth - ang_turn) / SIGMA["angle_rad"])
        out.append(through_offsets(hv) / SIGMA["through_m"])
        return np.concatenate(out)

    def through_offsets(hv: np.ndarray) -> np.ndarray:
        """Each corridor's offset between its two centrelines at its meeting point:
        the point's signed distance from b's line (as seen from a) minus from a's."""
        if not len(thr_a):
            return np.zeros(0)
        da = _line_distance(thr_p, theta0[thr_a] + hv[thr_a, 0], centre[thr_a], hv[thr_a, 1])
        db = _line_distance(thr_p, theta0[thr_b] + hv[thr_b, 0], centre[thr_b], hv[thr_b, 1])
        return thr_sgn * db - da

    th_col = H0 + 4 * root  # the column each hallway's (tied) orientation lives in
    pattern: dict[str, np.ndarray] = {}

    def jac(x: np.ndarray) -> sparse.csr_matrix:
        """The Jacobian of ``fun``, analytic, in the order of its residuals (a finite
        difference Jacobian cost about two thirds of the solve)."""
        a = x[A0:T0]
        t = x[T0:H0].reshape(-1, 2)
        hv = x[H0:F0].reshape(-1, 4).copy()
        hv[:, 0] = hv[root, 0] + tie
        fv = x[F0:].reshape(-1, 2)
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        vals: list[np.ndarray] = []
        row = 0
        first = not pattern

        def put(r: np.ndarray, c: np.ndarray, v: np.ndarray) -> None:
            if first:  # the pattern does not depend on x: its indices are kept once
                rows.append(np.broadcast_to(r, np.shape(v)).ravel())
                cols.append(np.broadcast_to(c, np.shape(v)).ravel())
            vals.append(np.asarray(v, dtype=np.float64).ravel())

        n_e = len(ei)
        for p, q in ((ei, ej), (ej, ei)):
            d = g[q] - g[p]
            c, s = np.cos(a[p]), np.sin(a[p])
            rx, ry = row + np.arange(n_e), row + n_e + np.arange(n_e)
            put(rx, a_col(p), (-s * d[:, 0] - c * d[:, 1]) / e_sd)
            put(rx, tx_col(p), 1.0 / e_sd)
            put(rx, tx_col(q), -1.0 / e_sd)
            put(ry, a_col(p), (c * d[:, 0] - s * d[:, 1]) / e_sd)
            put(ry, tx_col(p) + 1, 1.0 / e_sd)
            put(ry, tx_col(q) + 1, -1.0 / e_sd)
            row += 2 * n_e
        r = row + np.arange(n_nodes)
        put(r, tx_col(allnodes), np.full(n_nodes, 1.0 / SIGMA["gauge_m"]))
        put(r + n_nodes, tx_col(allnodes) + 1, np.full(n_nodes, 1.0 / SIGMA["gauge_m"]))
        put(r + 2 * n_nodes, a_col(allnodes), np.full(n_nodes, 1.0 / SIGMA["gauge_rad"]))
        row += 3 * n_nodes
        n_hn = len(hn_node_a)
        if n_hn:
            th = theta0[hn_h_a] + hv[hn_h_a, 0]
            m = g[hn_node_a] + t[hn_node_a] - centre[hn_h_a]
            sc = SIGMA["centreline_m"]
            r = row + np.arange(n_hn)
            put(r, tx_col(hn_node_a), -np.sin(th) / sc)
            put(r, tx_col(hn_node_a) + 1, np.cos(th) / sc)
            put(r, th_col[hn_h_a], (-np.cos(th) * m[:, 0] - np.sin(th) * m[:, 1]) / sc)
            put(r, H0 + 4 * hn_h_a + 1, np.full(n_hn, -1.0 / sc))
            put(r, H0 + 4 * hn_h_a + 3, np.full(n_hn, -1.0 / sc))
        row += n_hn
        r = row + np.arange(len(tn_node))
        put(r, a_col(tn_node), np.full(len(tn_node), 1.0 / SIGMA["node_turn_rad"]))
        put(r, th_col[tn_h], np.full(len(tn_node), -1.0 / SIGMA["node_turn_rad"]))
        row += len(tn_node)
        put(row + np.arange(n_hn), th_col[hn_h_a], np.full(n_hn, 1.0 / SIGMA["turn_gauge_rad"]))
        row += n_hn
        n_h = len(hallways)
        put(row + np.arange(n_h), H0 + 4 * np.arange(n_h) + 2, 1.0 / w_sd)
        row += n_h
        put(
            row + np.arange(n_h),
            H0 + 4 * np.arange(n_h) + 3,
            np.full(n_h, 1.0 / SIGMA["walk_bias_m"]),
        )
        row += n_h
        n_l = len(wl_ids)
        if n_l:
            pw, _ = warp_points(wl_bind, wl_xy, g, a, t)
            th_w, c0 = wall_frame(hv, fv)
            rel = pw - c0
            nx, ny = -np.sin(th_w), np.cos(th_w)
            sw, sr = wl_sw, SIGMA["wall_rad"]
            k_nodes, k_w = wl_bind.nodes, wl_bind.weights  # (L, K)
            ak = a[k_nodes]
            dk = wl_xy[:, None, :] - g[k_nodes]
            ca, sa = np.cos(ak), np.sin(ak)
            dpx, dpy = -sa * dk[..., 0] - ca * dk[..., 1], ca * dk[..., 0] - sa * dk[..., 1]
            r = (row + np.arange(n_l))[:, None]
            sw_k = sw[:, None]
            put(r, a_col(k_nodes), k_w * (nx[:, None] * dpx + ny[:, None] * dpy) / sw_k)
            put(r, tx_col(k_nodes), k_w * nx[:, None] / sw_k)
            put(r, tx_col(k_nodes) + 1, k_w * ny[:, None] / sw_k)
            r1 = row + np.arange(n_l)
            theta_cols = np.where(on_h, th_col[hk] if len(hv) else 0, F0 + 2 * fk)
            put(r1, theta_cols, (-np.cos(th_w) * rel[:, 0] - np.sin(th_w) * rel[:, 1]) / sw)
            rho_cols = np.where(on_h, H0 + 4 * hk + 1, F0 + 2 * fk + 1)
            put(r1, rho_cols, np.full(n_l, -1.0 / sw))
            if on_h.any():
                put(r1[on_h], H0 + 4 * hk[on_h] + 2, -0.5 * wl_side_a[on_h] / sw[on_h])
            row += n_l
            put((row + np.arange(n_l))[:, None], a_col(k_nodes), k_w / sr)
            put(row + np.arange(n_l), theta_cols, np.full(n_l, -1.0 / sr))
            row += n_l
        n_a = len(ang_a)
        if n_a:
            r = row + np.arange(n_a)
            put(r, th_col[ang_b], np.full(n_a, 1.0 / SIGMA["angle_rad"]))
            put(r, th_col[ang_a], np.full(n_a, -1.0 / SIGMA["angle_rad"]))
            row += n_a
        n_t = len(thr_a)
        if n_t:
            r = row + np.arange(n_t)
            st = SIGMA["through_m"]
            for k, sign in ((thr_a, -1.0), (thr_b, thr_sgn)):
                th = theta0[k] + hv[k, 0]
                rel = thr_p - centre[k]
                # d(distance)/d(theta) = -u . (p - centre); d(distance)/d(rho) = -1
                along = np.cos(th) * rel[:, 0] + np.sin(th) * rel[:, 1]
                put(r, th_col[k], -sign * along / st)
                put(r, H0 + 4 * k + 1, -sign * np.ones(n_t) / st)
            row += n_t
        if first:
            pattern.update(csr_pattern(np.concatenate(rows), np.concatenate(cols), row))
        # duplicates (a node bound twice, a tied turn) are summed
        data = np.bincount(pattern["slot"], np.concatenate(vals), len(pattern["indices"]))
        return sparse.csr_matrix((data, pattern["indices"], pattern["indptr"]), shape=(row, n_vars))

    x0 = np.zeros(n_vars)
    if len(hallways):
        x0[H0 + 2 : F0 : 4] = w0
    result = None
    if n_vars and len(fun(x0)):
        from threadpoolctl import threadpool_limits  # 20 ms of imports: only when solving

        def run(bounds: tuple) -> OptimizeResult:
            return least_squares(
                fun,
                x0,
                jac=jac,
                method="trf",
                loss="soft_l1",
                f_scale=LOSS_SCALE,
                x_scale="jac",
                xtol=SOLVE_TOL,
                ftol=SOLVE_TOL,
                gtol=SOLVE_TOL,
                max_nfev=200,
                bounds=bounds,
                tr_options={"atol": LSMR_TOL, "btol": LSMR_TOL},
            )

        with threadpool_limits(limits=BLAS_THREADS, user_api="blas"):
            result = run((-np.inf, np.inf))
            widths = result.x[H0 + 2 : F0 : 4]
            if len(widths) and float(widths.min()) < MIN_HALLWAY_WIDTH_M:
                # Solved again with the widths bounded below, only where a width fell
                # short: unbounded, a hallway whose walls' landmarks pull across each
                # other came out -2.9 m wide (its sides swapped), a plan floored cannot
                # save, and the whole walls cue was rolled back (a simulated grid, seed
                # 104, 100 particles). Bounds change the trust region's scaling (and
                # slowed the bench floors by a tenth), so every other solve is left
                # unbounded.
                lower = np.full(n_vars, -np.inf)
                lower[H0 + 2 : F0 : 4] = np.minimum(MIN_HALLWAY_WIDTH_M, 0.5 * w0)
                result = run((lower, np.inf))
        x = result.x
    else:
        x = x0
    a = x[A0:T0]
    t = x[T0:H0].reshape(-1, 2)
    hv = x[H0:F0].reshape(-1, 4).copy()
    hv[:, 0] = hv[root, 0] + tie
    fv = x[F0:].reshape(-1, 2)
    fits = {
        c.segment: HallwayFit(
            c.segment,
            float(theta0[k] + hv[k, 0]),
            centre[k].copy(),
            float(hv[k, 1]),
            float(hv[k, 2]),
            float(hv[k, 3]),
        )
        for k, c in enumerate(hallways)
    }
    wall_fits: dict[str, WallFit] = {}
    for w in walls:
        if w.segment is not None:
            h = fits[w.segment]
            origin = h.origin() + 0.5 * w.side * h.width * h.normal()
            wall_fits[w.key] = WallFit(w.key, h.theta, origin, w.segment, w.side)
        else:
            k = f_index[w.key]
            th = float(free_theta0[k] + fv[k, 0])
            n = np.array([-np.sin(th), np.cos(th)])
            wall_fits[w.key] = WallFit(w.key, th, free_centre[k] + fv[k, 1] * n, None, 0)
    return Solution(
        rotation=a.copy(),
        translation=t.copy(),
        hallways=fits,
        walls=wall_fits,
        landmark_binding=bindings,
        evidence=evidence,
        wall_of=wall_of,
        seconds=time.perf_counter() - start,
        iterations=int(result.nfev) if result is not None else 0,
        cost=float(result.cost) if result is not None else 0.0,
        ignored=ignored,
        covariance=_covariance(result, hallways, free, th_col, H0, F0),
    )


def _covariance(
    result: object,
    hallways: list[HallwayStraight],
    free: list[WallLine],
    th_col: np.ndarray,
    h0: int,
    f0: int,
) -> dict[str, np.ndarray]:
    """The structure's covariance given the warp, from the solve's Jacobian (see
    :mod:`floored.adjust.uncertainty`); empty when nothing was solved."""
    jac = getattr(result, "jac", None)
    if jac is None or not (hallways or free):
        return {}
    blocks = [np.array([th_col[k], h0 + 4 * k + 1, h0 + 4 * k + 2]) for k in range(len(hallways))]
    blocks += [np.array([f0 + 2 * k, f0 + 2 * k + 1]) for k in range(len(free))]
    covs = covariance_blocks(jac, blocks)
    keys = [c.segment for c in hallways] + [w.key for w in free]
    return dict(zip(keys, covs, strict=True))
