"""The hallway network, built from the walking traces first.

Traces are the evidence of where people walk, so the hallway graph comes from them,
and landmarks are assigned to a segment and a side afterwards (:mod:`.assign`):

1. Each hallway walk is smoothed (hand swing) and split at its turns by
   Ramer-Douglas-Peucker simplification into straight runs; short runs are turns.
2. Runs of one hallway (parallel, laterally close, overlapping or nearly touching along
   it) are grouped by union-find; a group is a *segment*, fitted by total least squares
   over its points.
   A segment whose walks all step across at one station is cut there into two, side
   by side at a *jog* (:mod:`.jogs`), joined by an edge of the deformation graph.
3. Two segments whose centrelines cross within ``reach_m`` of both meet at a
   *junction* (L, T or X, by whether the crossing is at an end or inside each).
4. Nodes are placed along every segment every ``node_spacing_m`` at the walked
   centreline (the median of the trace points around the station, so a hallway bent by
   drift keeps its bend in the input), and one shared node at each junction. Edges
   join consecutive nodes of a segment. These are the nodes of the deformation graph.

Runs and segments are strips (:class:`~floored.structure.strip.Strip`: an axis, a point
on it and an extent along it), as the walls are. Choices where the paper is silent are
written beside the constants of :class:`NetworkParams` and :data:`NEAR_NODE`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from floored.adjust.jogs import Jog, JogParams, find_jog
from floored.model import Document
from floored.structure.lines import angle_diff_pi, direction, normal
from floored.structure.strip import Strip


@dataclass(frozen=True)
class NetworkParams:
    """How walks become segments, junctions and nodes."""

    smooth_m: float = 2.8
    """Moving-average window (metres of walk) that takes the hand swing out before
    splitting: four steps of 0.7 m. In metres, not points, so that a walk written at
    every step, at 10 Hz or every few metres is smoothed alike (five points, as it was,
    span 2.8 m of a walk written at every step, a fifth of that of one written five
    times as densely, and 8.4 m of one written every third step)."""
    simplify_m: float = 1.0
    """Ramer-Douglas-Peucker tolerance: a walk bends this far from a straight run only at
    a turn (lateral wander in a 2.5 m hallway stays well below it)."""
    min_run_m: float = 4.0
    """Runs shorter than this are the turn itself, not a hallway."""
    merge_angle_deg: float = 12.0
    """Runs of one hallway differ by less than this in direction (several degrees of
    skew between walks placed differently, far below a real turn)."""
    merge_offset_m: float = 2.0
    """... and lie within this of each other's line (about one hallway width)."""
    merge_gap_m: float = 6.0
    """... and overlap or leave at most this gap along it."""
    reach_m: float = 4.0
    """A segment ending this close to another's centreline meets it."""
    jogs: JogParams = field(default_factory=JogParams)
    """How a hallway's walks are seen to step across at a jog (:mod:`.jogs`)."""
    min_segment_m: float = 6.0
    """A group of runs shorter than this (a jog, a step aside) is not a hallway segment;
    its points stay walked area."""
    min_junction_deg: float = 20.0
    """Segments meeting at less than this are one bent hallway, not a junction."""
    node_spacing_m: float = 4.0
    """Distance between deformation nodes along a segment."""
    bundle_widths: float = 1.6
    """Parallel segments farther apart than ``merge_offset_m`` but closer than this many
    hallway widths, overlapping along most of the shorter (``bundle_overlap``), are one
    hallway walked by walks that the input placed a few metres apart (a bad match of a
    walk to the map): there is no room for a wall with rooms between them. The shorter
    becomes an offset *bundle* of the longer, with its own chain of nodes, which the solve
    pulls onto the hallway's centreline when the hallway is held straight (so the walks
    are warped onto it, and the plan draws one hallway instead of two side by side). 0
    turns this off."""
    bundle_overlap: float = 0.5
    """... overlapping along at least this share of the shorter one's length."""
    fan_start_m: float = 3.0
    """Two segments at less than ``min_junction_deg`` whose centrelines or walks come
    this close (about a hallway's width: they cross, or one leaves from the other) are
    one hallway that the input turned apart (:func:`_meets_shallow`)."""
    room_depth_quantile: float = 0.1
    """... or closer than a hallway width plus the smaller side of the floor's smaller
    rooms (this quantile of its room walks' short sides, :func:`shallow_room_depth`),
    when that is more: a room needs that much between two centrelines, so two walked
    bands with less between them are still one hallway. Rougher inputs place the walks
    of one hallway farther apart (phone errors twice the simulator's defaults put a
    corridor's walks in three bands 4 m apart, 1.9 widths), and a floor's room walks say
    how big its rooms are whatever the noise (they are short, and walked inside the
    room). Measured (``bench/robustness.py --seeds 10 --particles 300``, 60 floors):
    with phone errors twice the defaults (``--rough 2``) the floors worse than their
    input on the whole-map F fell from 25 to 16 and the rooms drawn rose from 1,436 to
    1,502; at the default noise the worse floors stayed 27 and 16 more rooms were
    drawn."""


NEAR_NODE = 0.5
"""Share of ``NetworkParams.node_spacing_m``: junctions closer than this share one node, a
regular station this close to a junction's node gives way to it, and the trace points
this close along to a station place its node across the hallway. Half a spacing, so each
point and junction belongs to its nearest station."""


@dataclass(kw_only=True)
class Segment(Strip):
    """A straight hallway run, in the input frame: the strip of its centreline (through
    ``centre`` at direction ``phi``, mod pi, extent [s0, s1] along it)."""

    id: str
    points: np.ndarray
    """The hallway trace points it explains, (n, 2)."""
    nodes: list[int] = field(default_factory=list)
    """Deformation nodes along it, in the order of their station."""
    stations: list[float] = field(default_factory=list)
    bundles: list[np.ndarray] = field(default_factory=list)
    """Trace points of walks placed beside the hallway, each bundle (n, 2) to be pulled
    onto it (see ``NetworkParams.bundle_widths``)."""
    chains: list[list[int]] = field(default_factory=list)
    """Each bundle's own chain of deformation nodes, in the order of their station."""
    runs: list[tuple[int, int, int]] = field(default_factory=list)
    """The walk runs it is made of: (trace index, first point, last point)."""

    @classmethod
    def of(
        cls, points: np.ndarray, runs: list[tuple[int, int, int]], segment_id: str = ""
    ) -> Segment:
        """The segment fitted to its trace points (:meth:`Strip.fit`)."""
        fit = Strip.fit(points)
        return cls(fit.phi, fit.centre, fit.s0, fit.s1, id=segment_id, points=points, runs=runs)


@dataclass
class Junction:
    """Where two segments meet: their centrelines' crossing in the input frame."""

    id: str
    segments: tuple[str, str]
    point: np.ndarray
    node: int
    kind: str  # "L", "T" or "X"
    angle_deg: float
    """The angle between the two segments' input directions, in (0, 90]."""


@dataclass(frozen=True)
class JogLink:
    """Two segments side by side at a jog: where it is (on the axis of the segment cut
    there), how far its walks step across, and how many walks pass it."""

    a: str
    b: str
    point: tuple[float, float]
    step_m: float
    walks: int


@dataclass
class HallwayNetwork:
    """Segments, junctions and the deformation graph's nodes and edges."""

    segments: list[Segment]
    junctions: list[Junction]
    nodes: np.ndarray  # (N, 2)
    edges: np.ndarray  # (E, 2) int
    loose_points: np.ndarray
    """Hallway trace points that no segment explains (turns, short wiggles): walked area
    the plan keeps as it was walked."""
    width: float
    """The floor's typical hallway width estimated from the uncorrected map."""
    released: list[tuple[str, int]] = field(default_factory=list)
    """(segment, node) pairs of nodes taken off a segment's chain that its walks still
    lie near (a corridor's false junction, :mod:`floored.adjust.through`): those walks
    are warped along their segment, not with the node."""
    jogs: list[JogLink] = field(default_factory=list)
    """Pairs of segments that one hallway's walks step between (:mod:`.jogs`): two
    straight hallways side by side at a jog, their nodes there joined by an edge."""

    def segment(self, segment_id: str) -> Segment:
        """The segment with this id (KeyError when there is none)."""
        by_id = self.__dict__.get("_by_id")
        if by_id is None or len(by_id) != len(self.segments):
            by_id = {s.id: s for s in self.segments}
            self.__dict__["_by_id"] = by_id
        return by_id[segment_id]

    def segments_at(self, node: int) -> list[str]:
        """Ids of the segments that pass through a node (two or more at a junction)."""
        at = self.__dict__.get("_at")
        if at is None:
            at = {}
            for s in self.segments:
                for n in s.nodes + [n for chain in s.chains for n in chain]:
                    at.setdefault(n, []).append(s.id)
            self.__dict__["_at"] = at
        return at.get(node, [])


def rdp_indices(points: np.ndarray, tolerance: float) -> list[int]:
    """Indices of the vertices kept by Ramer-Douglas-Peucker simplification (iterative,
    so a long walk cannot exhaust the stack); first and last are always kept."""
    n = len(points)
    if n < 3:
        return list(range(n))
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    stack = [(0, n - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        a, b = points[i], points[j]
        ab = b - a
        norm = float(np.hypot(*ab))
        seg = points[i + 1 : j] - a
        if norm < 1e-12:
            dist = np.hypot(seg[:, 0], seg[:, 1])
        else:
            dist = np.abs(seg[:, 0] * ab[1] - seg[:, 1] * ab[0]) / norm
        k = int(np.argmax(dist))
        if dist[k] > tolerance:
            m = i + 1 + k
            keep[m] = True
            stack.append((i, m))
            stack.append((m, j))
    return [int(i) for i in np.flatnonzero(keep)]


def _smooth(points: np.ndarray, span_m: float) -> np.ndarray:
    """Moving average along a walk over the points within ``span_m`` / 2 of arc length
    either side, the window shrinking at its ends."""
    if span_m <= 0 or len(points) < 3:
        return points
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    c = np.cumsum(np.vstack([np.zeros((1, 2)), points]), axis=0)
    eps = 1e-9 * max(1.0, float(s[-1]))  # a point exactly at the edge is in
    lo = np.searchsorted(s, s - span_m / 2 - eps, side="left")
    hi = np.searchsorted(s, s + span_m / 2 + eps, side="right")
    return (c[hi] - c[lo]) / (hi - lo)[:, None]


@dataclass(kw_only=True)
class _Run(Strip):
    """One straight run of one walk: the strip of its points."""

    points: np.ndarray
    walk: tuple[int, int, int] = (-1, 0, 0)
    """Which trace (index in the document's traces) and which of its points, i to j."""


def walk_runs(doc: Document, params: NetworkParams) -> tuple[list[_Run], np.ndarray]:
    """Straight runs of every hallway walk, and the points that fall in no run."""
    runs: list[_Run] = []
    loose: list[np.ndarray] = []
    for ti, t in enumerate(doc.traces):
        if t.kind != "hallway" or len(t.points) < 2:
            continue
        raw = np.asarray(t.points, dtype=np.float64)
        smooth = _smooth(raw, params.smooth_m)
        cut = rdp_indices(smooth, params.simplify_m)
        used = np.zeros(len(raw), dtype=bool)
        for i, j in zip(cut[:-1], cut[1:], strict=True):
            if np.hypot(*(smooth[j] - smooth[i])) < params.min_run_m:
                continue
            pts = raw[i : j + 1]
            fit = Strip.fit(pts)
            runs.append(_Run(fit.phi, fit.centre, fit.s0, fit.s1, points=pts, walk=(ti, i, j)))
            used[i : j + 1] = True
        if (~used).any():
            loose.append(raw[~used])
    return runs, (np.vstack(loose) if loose else np.zeros((0, 2)))


def _parallel_within(a: Strip, b: Strip, params: NetworkParams, across: float) -> bool:
    """Whether ``b`` runs within ``merge_angle_deg`` of ``a``'s direction with its
    centre within ``across`` metres of ``a``'s axis."""
    if a.angle_to(b) > np.radians(params.merge_angle_deg):
        return False
    return abs(float(a.offset(b.centre))) <= across


def _same_hallway(a: _Run, b: _Run, params: NetworkParams) -> bool:
    """Whether two runs walk along the same hallway: parallel, each within
    ``merge_offset_m`` of the other's axis, and ``b``'s walked ends at most
    ``merge_gap_m`` beyond ``a``'s extent."""
    if not _parallel_within(a, b, params, params.merge_offset_m):
        return False
    if abs(float(b.offset(a.centre))) > params.merge_offset_m:
        return False
    return a.overlap(*a.extent_along(b.points[[0, -1]])) >= -params.merge_gap_m


class _UnionFind:
    def __init__(self, n: int):
        self.parent = list(range(n))

    def find(self, i: int) -> int:
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def union(self, i: int, j: int) -> None:
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            self.parent[max(ri, rj)] = min(ri, rj)


def group_runs(runs: list[_Run], params: NetworkParams) -> list[list[int]]:
    """Runs grouped into hallways (union-find over near pairs from an STRtree)."""
    if not runs:
        return []
    lines = [r.centreline() for r in runs]
    tree = shapely.STRtree(lines)
    reach = max(params.merge_offset_m, params.merge_gap_m)
    left, right = tree.query(lines, predicate="dwithin", distance=reach)
    uf = _UnionFind(len(runs))
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j and _same_hallway(runs[i], runs[j], params):
            uf.union(i, j)
    groups: dict[int, list[int]] = {}
    for i in range(len(runs)):
        groups.setdefault(uf.find(i), []).append(i)
    return list(groups.values())


def _duplicates(a: Segment, b: Segment, params: NetworkParams) -> bool:
    """Whether two segments are one hallway walked by walks placed a little apart:
    parallel, ``b`` within ``merge_offset_m`` of ``a``'s axis, overlapping along it or
    at most ``merge_gap_m`` apart."""
    return (
        _parallel_within(a, b, params, params.merge_offset_m)
        and a.overlap_of(b) >= -params.merge_gap_m
    )


def _merge_duplicates(segments: list[Segment], params: NetworkParams) -> list[Segment]:
    """Duplicate segments (:func:`_duplicates`) merged until no pair is left: the first
    pair found (in list order) becomes one segment fitted to both their points, in the
    first one's place, and the search starts again."""
    # Only the pairs that may be parallel and near are tested (see _maybe_parallel),
    # in the same order; after a merge, the merged segment's row and column are redone.
    near = _maybe_parallel(segments, segments, params, params.merge_offset_m)
    while True:
        rows, cols = np.nonzero(np.triu(near, 1))  # row by row: the list order
        pair = next(
            (
                (i, j)
                for i, j in zip(rows.tolist(), cols.tolist(), strict=True)
                if _duplicates(segments[i], segments[j], params)
            ),
            None,
        )
        if pair is None:
            return segments
        i, j = pair
        a, b = segments[i], segments[j]
        segments[i] = Segment.of(np.vstack([a.points, b.points]), a.runs + b.runs, a.id)
        del segments[j]
        near = np.delete(np.delete(near, j, axis=0), j, axis=1)
        near[i, :] = _maybe_parallel(segments[i : i + 1], segments, params, params.merge_offset_m)[
            0
        ]
        near[:, i] = _maybe_parallel(segments, segments[i : i + 1], params, params.merge_offset_m)[
            :, 0
        ]


def _maybe_parallel(
    first: list[Segment],
    second: list[Segment],
    params: NetworkParams,
    across: float | np.ndarray,
    turn_deg: float | None = None,
) -> np.ndarray:
    """Which pairs (a, b) of ``first`` x ``second`` may pass :func:`_parallel_within`
    (a mask, rows ``first``): its two tests on every pair at once, with a little slack,
    so that no pair that passes is left out; callers make the exact test on these
    alone (a test of every pair, one at a time, was most of the network's cost on a
    5,000-landmark floor). Both tests are of directions and centres only. ``across``
    may be one per ``second``; ``turn_deg`` (default ``merge_angle_deg``) bounds the
    turn."""
    phi_a = np.array([s.phi for s in first], dtype=np.float64)[:, None]
    phi_b = np.array([s.phi for s in second], dtype=np.float64)[None, :]
    ca = np.array([s.centre for s in first], dtype=np.float64).reshape(-1, 2)
    cb = np.array([s.centre for s in second], dtype=np.float64).reshape(-1, 2)
    out = np.zeros((len(first), len(second)), dtype=bool)
    turn_limit = np.radians(params.merge_angle_deg if turn_deg is None else turn_deg) + 1e-9
    reach = np.broadcast_to(np.asarray(across, dtype=np.float64), (len(second),))[None, :]
    for lo in range(0, len(first), 1024):  # rows in blocks: memory stays bounded
        rows = slice(lo, lo + 1024)
        turn = np.abs(angle_diff_pi(phi_a[rows], phi_b))
        dx = cb[None, :, 0] - ca[rows, None, 0]
        dy = cb[None, :, 1] - ca[rows, None, 1]
        off = dx * -np.sin(phi_a[rows]) + dy * np.cos(phi_a[rows])
        out[rows] = (turn <= turn_limit) & (np.abs(off) <= reach + 1e-6)
    return out


def _bundle_kind(a: Segment, b: Segment, params: NetworkParams, limit: float) -> str | None:
    """Whether the shorter ``b`` is a bundle of ``a``, overlapping along at least
    ``bundle_overlap`` of its length: "parallel" (within ``limit`` of ``a``'s axis),
    "shallow" (meeting it at a shallow angle, :func:`_meets_shallow`), or None."""
    if a.overlap_of(b) < params.bundle_overlap * b.length:
        return None
    if _parallel_within(a, b, params, limit):
        return "parallel"
    return "shallow" if _meets_shallow(a, b, params, limit) else None


def _meets_shallow(a: Segment, b: Segment, params: NetworkParams, limit: float) -> bool:
    """Whether ``b`` meets ``a`` at less than ``min_junction_deg``: their centrelines,
    or either's walked points (its bundles' included) and the other's centreline, come
    within ``fan_start_m`` of each other (they cross, or one leaves from the other or
    from one of its walked bands). Two hallways never meet that shallow, so this is one
    hallway whose walks the input turned apart: phone errors twice the simulator's
    defaults fanned an L-shaped floor's long arm into two bands 12 degrees apart from a
    common start, crossed a straight corridor's walks in an X of 14 degrees, and turned
    another's walk 6 degrees off from the end of one of its bands. Only where they
    meet: two of a rough grid's parallel hallways, 35 m apart, converge at 13 degrees
    beyond their ends."""
    if a.angle_to(b) >= np.radians(params.min_junction_deg):
        return False
    reach = min(params.fan_start_m, limit)
    la, lb = a.centreline(), b.centreline()
    gap = float(shapely.distance(la, lb))
    if gap <= reach:
        return True
    for walked, line in ((a, lb), (b, la)):
        pts = np.vstack([walked.points, *walked.bundles])
        # Its points lie within their spread of its centreline: most pairs end here.
        if gap - float(np.abs(walked.offset(pts)).max()) > reach:
            continue
        if float(shapely.distance(shapely.MultiPoint(pts), line)) <= reach:
            return True
    return False


def _walked_axis(s: Segment) -> None:
    """Turn a segment's axis (about its centre) to the total-least-squares direction of
    all its walked points, its bundles' included (a mean of its walks' directions), and
    extend it over them. A hallway whose walks the input turned apart then runs along
    the mean of its walks, not along its longest band: the corridor's X of 14 degrees
    would otherwise be squared onto one of its arms. A mean, not a median: a hallway
    has few bands and any of them may be the one turned. Measured on 30 floors with
    phone errors twice the defaults (seeds 100-104, 300 particles), floors worse than
    their input on the whole-map F: this fit 2 (both grids), the points-weighted mean
    of the bands' directions 2, their weighted median 5; mean whole-map F 88.1, 87.7
    and 87.0%. Its nodes still follow each band (``_with_nodes`` places them at the
    bands' own offsets)."""
    pts = np.vstack([s.points, *s.bundles])
    s.phi = Strip.fit(pts).phi
    s.s0, s.s1 = s.extent_along(pts)


def shallow_room_depth(doc: Document, quantile: float) -> float:
    """The smaller side of the floor's smaller rooms: ``quantile`` of the short sides of
    its room walks' minimum rotated rectangles (0 with no room walk). Room walks keep
    off the walls, so this is a little less than the rooms' own."""
    rings = [
        np.asarray(t.points, dtype=np.float64)
        for t in doc.traces
        if t.kind == "room" and len(t.points) >= 3
    ]
    if not rings:
        return 0.0
    boxes = shapely.minimum_rotated_rectangle([shapely.MultiPoint(r) for r in rings])
    short = []
    for box in boxes:
        xy = shapely.get_coordinates(box)
        sides = np.hypot(*np.diff(xy, axis=0).T)
        short.append(float(sides[:2].min()) if len(sides) >= 2 else 0.0)
    return float(np.quantile(short, quantile))


def bundle_limit(params: NetworkParams, width: float, room_depth: float) -> float:
    """How far apart two parallel walked bands may be and still be one hallway: the
    larger of ``bundle_widths`` hallway widths and a width plus ``room_depth`` (the
    smaller rooms' short side: no room fits between them); 0 when bundling is off."""
    if params.bundle_widths <= 0:
        return 0.0
    return max(params.bundle_widths * width, width + room_depth)


def _merge_bundles(
    segments: list[Segment], params: NetworkParams, width: float, room_depth: float = 0.0
) -> list[Segment]:
    """Parallel segments a few metres apart along most of their length become one
    hallway with an offset bundle (:func:`bundle_limit`); the longer one is the hallway,
    its extent grown over the bundle's points. Pairs are taken longest first, so the
    result does not depend on the order of the walks."""
    limit = bundle_limit(params, width, room_depth)
    if limit <= params.merge_offset_m or len(segments) < 2:
        return segments
    order = sorted(range(len(segments)), key=lambda i: (-segments[i].length, i))
    rank = {k: n for n, k in enumerate(order)}
    # Merging leaves directions and centres as they are, so the pairs that may be
    # parallel and near are found once (see _maybe_parallel); the others would fail.
    # A fanned-out b's centre lies up to half its length times the fan's sine off a.
    half = 0.5 * np.array([s.length for s in segments], dtype=np.float64)
    fan = limit + half * np.sin(np.radians(params.min_junction_deg))
    near = _maybe_parallel(segments, segments, params, fan, params.min_junction_deg)
    gone: set[int] = set()
    fanned: set[int] = set()
    for i in order:
        if i in gone:
            continue
        a = segments[i]
        # Until none is left: a band merged into ``a`` may be where a shorter one meets it.
        merged = True
        while merged:
            merged = False
            for j in sorted(np.flatnonzero(near[i]).tolist(), key=rank.__getitem__):
                if j == i or j in gone or segments[j].length > a.length:
                    continue
                b = segments[j]
                kind = _bundle_kind(a, b, params, limit)
                if kind is None:
                    continue
                if kind == "shallow":
                    fanned.add(i)
                a.bundles += [b.points, *b.bundles]
                a.runs += b.runs
                lo, hi = a.extent_along(b.points)
                a.s0, a.s1 = min(a.s0, lo), max(a.s1, hi)
                gone.add(j)
                merged = True
    for i in sorted(fanned):  # after every merge: the pairs above were found unturned
        _walked_axis(segments[i])
    return [s for k, s in enumerate(segments) if k not in gone]


def find_junctions(
    segments: list[Segment], params: NetworkParams
) -> list[tuple[int, int, np.ndarray, str, float]]:
    """Pairs of segments whose centrelines cross within reach of both: (i, j, point,
    kind, angle in degrees)."""
    if len(segments) < 2:
        return []
    reach = params.reach_m
    lines = [s.centreline() for s in segments]
    tree = shapely.STRtree(lines)
    left, right = tree.query(lines, predicate="dwithin", distance=2 * reach)
    found = []
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i >= j:
            continue
        a, b = segments[i], segments[j]
        angle = a.angle_to(b)
        if angle < np.radians(params.min_junction_deg):
            continue
        ua, ub = direction(a.phi), direction(b.phi)
        m = np.column_stack([ua, -ub])
        ta, tb = np.linalg.solve(m, b.centre - a.centre)
        x = a.centre + ta * ua
        inside = []
        ok = True
        for s, t in ((a, ta), (b, tb)):
            if not (s.s0 - reach <= t <= s.s1 + reach):
                ok = False
                break
            inside.append(s.s0 + reach < t < s.s1 - reach)
        if not ok:
            continue
        kind = "X" if all(inside) else ("T" if any(inside) else "L")
        found.append((i, j, x, kind, float(np.degrees(angle))))
    return found


def build_network(doc: Document, params: NetworkParams | None = None) -> HallwayNetwork:
    """The hallway network of a document's hallway traces (deterministic)."""
    from floored.mapping.uncorrected import best_estimates, estimate_hallway_width

    params = params or NetworkParams()
    runs, loose = walk_runs(doc, params)
    groups = group_runs(runs, params)
    raw = [
        Segment.of(np.vstack([runs[k].points for k in g]), [runs[k].walk for k in g])
        for g in groups
    ]
    raw = _merge_duplicates(raw, params)
    raw, jogs = split_at_jogs(doc, raw, params)
    hallway_traces = [t for t in doc.traces if t.kind == "hallway"]
    width = estimate_hallway_width(hallway_traces, best_estimates(doc))
    depth = shallow_room_depth(doc, params.room_depth_quantile)
    raw = _merge_bundles(raw, params, width, depth)
    short = [s for s in raw if s.length < params.min_segment_m]
    raw = [s for s in raw if s.length >= params.min_segment_m]
    if short:
        loose = np.vstack([loose, *(s.points for s in short)])
    # Stable ids: by centre, left to right then bottom to top (rounded to a metre).
    raw.sort(key=lambda s: (round(float(s.centre[0])), round(float(s.centre[1])), s.phi))
    for k, s in enumerate(raw, start=1):
        s.id = f"S{k}"
    kept = {id(s) for s in raw}  # a jog's side may have become a bundle or too short
    jogs = [j for j in jogs if id(j[0]) in kept and id(j[1]) in kept]
    return _with_nodes(raw, find_junctions(raw, params), loose, width, params, jogs)


def _walk_profiles(
    s: Segment, trace_xy: dict[int, np.ndarray]
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each walk's points in ``s`` (its runs of one trace together) as (stations,
    offsets) along ``s``'s axis."""
    by_walk: dict[int, list[np.ndarray]] = {}
    for ti, i, j in s.runs:
        by_walk.setdefault(ti, []).append(trace_xy[ti][i : j + 1])
    walks = (np.vstack(parts) for _, parts in sorted(by_walk.items()))
    return [(s.station(pts), s.offset(pts)) for pts in walks]


def _split_at(
    s: Segment, station: float, trace_xy: dict[int, np.ndarray], overlap: float
) -> tuple[Segment, Segment] | None:
    """``s`` cut at ``station`` into the segment before it and the one after, each walk
    run cut where it passes; each side reaches ``overlap`` past the cut, as two
    hallways at a jog overlap where people cross over. None when a side would have no
    run of two points or more."""
    sides: tuple[list, list] = ([], [])
    for ti, i, j in s.runs:
        after = s.station(trace_xy[ti][i : j + 1]) >= station
        if after.all() or not after.any():
            sides[int(after[0])].append((ti, i, j))
            continue
        m = i + int(np.flatnonzero(after != after[0])[0])
        sides[int(after[0])].append((ti, i, m))
        if j > m:
            sides[1 - int(after[0])].append((ti, m, j))
    if not all(sides):
        return None
    out = []
    for runs, reach in zip(sides, (station + overlap, station - overlap), strict=True):
        pts = np.vstack([trace_xy[ti][i : j + 1] for ti, i, j in runs])
        part = Segment.of(pts, runs)
        part.s0, part.s1 = part.extent_along(np.vstack([pts, s.point(reach)[None]]))
        out.append(part)
    return out[0], out[1]


def split_at_jogs(
    doc: Document, segments: list[Segment], params: NetworkParams
) -> tuple[list[Segment], list[tuple[Segment, Segment, np.ndarray, Jog]]]:
    """Segments whose walks step across at a jog (:func:`.jogs.find_jog`) cut there into
    two, again until none has one; returns the segments and each jog's (segment before,
    segment after, point on the cut segment's axis, the jog found)."""
    trace_xy: dict[int, np.ndarray] = {}
    for s in segments:
        for ti, _, _ in s.runs:
            if ti not in trace_xy:
                trace_xy[ti] = np.asarray(doc.traces[ti].points, dtype=np.float64)
    jp = params.jogs
    out: list[Segment] = []
    jogs: list[list] = []
    todo = list(reversed(segments))
    while todo:
        s = todo.pop()
        jog = find_jog(_walk_profiles(s, trace_xy), s.s0, s.s1, jp) if s.length else None
        if jog is None:
            out.append(s)
            continue
        parts = _split_at(s, jog.station, trace_xy, jp.transition_m)
        if parts is None:
            out.append(s)
            continue
        a, b = parts
        for pair in jogs:  # a jog of ``s`` found before is now a jog of its nearer side
            for k in (0, 1):
                if pair[k] is s:
                    gap = [
                        float(shapely.distance(p.centreline(), shapely.Point(pair[2])))
                        for p in (a, b)
                    ]
                    pair[k] = a if gap[0] <= gap[1] else b
        jogs.append([a, b, s.point(jog.station), jog])
        todo += [b, a]
    return out, [(a, b, x, jog) for a, b, x, jog in jogs]


def _chain(s: Segment, pts: np.ndarray, spacing: float, nodes: list[np.ndarray]) -> list[int]:
    """Nodes along a bundle of ``s`` at the bundle's own walked offset (appended to
    ``nodes``); returns their ids in the order of their station."""
    st_pts, off_pts = s.station(pts), s.offset(pts)
    lo, hi = float(st_pts.min()), float(st_pts.max())
    count = max(1, int(np.ceil((hi - lo) / spacing)))
    stations = np.linspace(lo, hi, count + 1)
    off = _near_medians(st_pts, off_pts, stations, NEAR_NODE * spacing, float(np.median(off_pts)))
    chain = list(range(len(nodes), len(nodes) + len(stations)))
    nodes.extend(_node_points(s, stations, off))
    return chain


def _near_medians(
    st_pts: np.ndarray, off_pts: np.ndarray, stations: np.ndarray, radius: float, empty: float
) -> np.ndarray:
    """For each station, the median offset of the points at most ``radius`` from it
    along (``empty`` where there is none). The points are sorted by station once and
    each station looks at its window only (a scan of every point per station was
    quadratic in a hallway's length)."""
    order = np.argsort(st_pts, kind="stable")
    st_sorted, off_sorted = st_pts[order], off_pts[order]
    slack = 1e-9 * (1.0 + radius + float(np.abs(stations).max(initial=0.0)))
    lo = np.searchsorted(st_sorted, stations - radius - slack, side="left")
    hi = np.searchsorted(st_sorted, stations + radius + slack, side="right")
    out = np.full(len(stations), empty, dtype=np.float64)
    # Every (station, point) of the windows at once, then the exact test.
    size = hi - lo
    owner = np.repeat(np.arange(len(stations)), size)
    first = np.repeat(np.cumsum(size) - size, size)
    idx = np.repeat(lo, size) + np.arange(int(size.sum())) - first
    near = np.abs(st_sorted[idx] - stations[owner]) <= radius
    owner, values = owner[near], off_sorted[idx[near]]
    count = np.bincount(owner, minlength=len(stations))
    start = np.cumsum(count) - count
    # The medians of the stations with m points each, as one (stations, m) array.
    for m in np.unique(count[count > 0]).tolist():
        rows = np.flatnonzero(count == m)
        out[rows] = np.median(values[start[rows, None] + np.arange(m)[None, :]], axis=1)
    return out


def _node_points(s: Segment, stations: np.ndarray, off: np.ndarray) -> list[np.ndarray]:
    """The points at ``stations`` along ``s``'s axis and ``off`` across it, one a row
    (as ``s.point(st) + off * normal``, all at once)."""
    on_axis = s.centre[None, :] + stations[:, None] * direction(s.phi)[None, :]
    return list(on_axis + off[:, None] * normal(s.phi)[None, :])


class _NodeGrid:
    """Junction nodes hashed by cells of ``radius``: the first node within ``radius``
    of a point is found among the 3 x 3 cells around it, not by a scan of every node
    (quadratic in the junctions: the 20,000-landmark grid has 40,000)."""

    def __init__(self, radius: float):
        self.radius = radius
        self.cells: dict[tuple[int, int], list[int]] = {}

    def _cell(self, x: np.ndarray) -> tuple[int, int]:
        return int(np.floor(x[0] / self.radius)), int(np.floor(x[1] / self.radius))

    def first_within(self, x: np.ndarray, nodes: list[np.ndarray]) -> int | None:
        """The lowest-numbered node closer than ``radius`` to ``x``, if any."""
        cx, cy = self._cell(x)
        near = [
            n
            for dx in (-1, 0, 1)
            for dy in (-1, 0, 1)
            for n in self.cells.get((cx + dx, cy + dy), ())
            if np.hypot(*(nodes[n] - x)) < self.radius
        ]
        return min(near) if near else None

    def add(self, n: int, x: np.ndarray) -> None:
        """Hash node ``n`` at ``x``."""
        self.cells.setdefault(self._cell(x), []).append(n)


def _with_nodes(
    segments: list[Segment],
    crossings: list[tuple[int, int, np.ndarray, str, float]],
    loose: np.ndarray,
    width: float,
    params: NetworkParams,
    jogs: list[tuple[Segment, Segment, np.ndarray, Jog]] = (),
) -> HallwayNetwork:
    """Place the deformation nodes: shared ones at junctions, regular ones between, and
    an edge across each jog between its two segments' nodes nearest to it."""
    nodes: list[np.ndarray] = []
    junctions: list[Junction] = []
    at: dict[int, list[tuple[float, int]]] = {i: [] for i in range(len(segments))}
    at_nodes: dict[int, set[int]] = {i: set() for i in range(len(segments))}
    grid = _NodeGrid(NEAR_NODE * params.node_spacing_m)
    for i, j, x, kind, angle in crossings:
        # Junctions within a node spacing of each other share a node (a crossing of
        # three hallways, or two crossings a hallway width apart).
        node = grid.first_within(x, nodes)
        if node is None:
            node = len(nodes)
            nodes.append(x)
            grid.add(node, x)
        a, b = segments[i], segments[j]
        junctions.append(Junction(f"J{len(junctions) + 1}", (a.id, b.id), x, node, kind, angle))
        for k, s in ((i, a), (j, b)):
            st = float(s.station(x[None])[0])
            if node not in at_nodes[k]:
                at[k].append((st, node))
                at_nodes[k].add(node)
    edges: list[tuple[int, int]] = []
    spacing = params.node_spacing_m
    for k, s in enumerate(segments):
        fixed = sorted(at[k])
        lo = min([s.s0] + [st for st, _ in fixed])
        hi = max([s.s1] + [st for st, _ in fixed])
        s.s0, s.s1 = lo, hi
        count = max(1, int(np.ceil((hi - lo) / spacing)))
        stations = np.linspace(lo, hi, count + 1)
        st_pts = s.station(s.points)
        off_pts = s.offset(s.points)
        entries = list(fixed)
        # A station gives way to a junction's node closer than NEAR_NODE spacings: the
        # nearest junction stations are its neighbours among the sorted ones.
        free = np.ones(len(stations), dtype=bool)
        if fixed:
            f = np.array([st for st, _ in fixed], dtype=np.float64)
            k = np.searchsorted(f, stations)
            for side in (np.clip(k - 1, 0, len(f) - 1), np.clip(k, 0, len(f) - 1)):
                free &= ~(np.abs(stations - f[side]) < NEAR_NODE * spacing)
        kept = stations[free]
        off = _near_medians(st_pts, off_pts, kept, NEAR_NODE * spacing, 0.0)
        entries += [(float(st), len(nodes) + n) for n, st in enumerate(kept.tolist())]
        nodes.extend(_node_points(s, kept, off))
        entries.sort()
        s.stations = [st for st, _ in entries]
        s.nodes = [n for _, n in entries]
        edges += list(zip(s.nodes[:-1], s.nodes[1:], strict=True))
        s.chains = []
        for pts in s.bundles:
            chain = _chain(s, pts, spacing, nodes)
            s.chains.append(chain)
            edges += list(zip(chain[:-1], chain[1:], strict=True))
    node_array = np.array(nodes, dtype=np.float64).reshape(-1, 2)
    for a, b, x, _ in jogs:
        ends = [s.nodes[int(np.argmin(np.hypot(*(node_array[s.nodes] - x).T)))] for s in (a, b)]
        edges.append((ends[0], ends[1]))
    edge_array = np.array(sorted({(min(a, b), max(a, b)) for a, b in edges if a != b}), dtype=int)
    return HallwayNetwork(
        segments,
        junctions,
        node_array,
        edge_array.reshape(-1, 2),
        loose,
        width,
        jogs=[
            JogLink(a.id, b.id, (float(x[0]), float(x[1])), float(jog.step), int(jog.walks))
            for a, b, x, jog in jogs
        ],
    )
