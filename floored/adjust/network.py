"""The hallway network, built from the walking traces first.

Traces are the evidence of where people walk, so the hallway graph comes from them,
and landmarks are assigned to a segment and a side afterwards (:mod:`.assign`):

1. Each hallway walk is smoothed (hand swing) and split at its turns by
   Ramer-Douglas-Peucker simplification into straight runs; short runs are turns.
2. Runs of one hallway (parallel, laterally close, overlapping or nearly touching along
   it) are grouped by union-find; a group is a *segment*, fitted by total least squares
   over its points.
3. Two segments whose centrelines cross within ``reach_m`` of both meet at a
   *junction* (L, T or X, by whether the crossing is at an end or inside each).
4. Nodes are placed along every segment every ``node_spacing_m`` at the walked
   centreline (the median of the trace points around the station, so a hallway bent by
   drift keeps its bend in the input), and one shared node at each junction. Edges
   join consecutive nodes of a segment. These are the nodes of the deformation graph.

Choices where the paper is silent are written beside the constants of
:class:`NetworkParams`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString

from floored.model import Document
from floored.structure.lines import angle_diff_pi, direction, normal


@dataclass(frozen=True)
class NetworkParams:
    """How walks become segments, junctions and nodes."""

    smooth_steps: int = 5
    """Moving-average window (steps) that takes the hand swing out before splitting."""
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


@dataclass
class Segment:
    """A straight hallway run, in the input frame: centreline through ``centre`` at
    direction ``phi`` (mod pi), extent [s0, s1] along it."""

    id: str
    phi: float
    centre: np.ndarray
    s0: float
    s1: float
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

    @property
    def length(self) -> float:
        """Walked length along the centreline."""
        return self.s1 - self.s0

    def station(self, xy: np.ndarray) -> np.ndarray:
        """Positions along the centreline of points (relative to ``centre``)."""
        return (np.asarray(xy) - self.centre) @ direction(self.phi)

    def offset(self, xy: np.ndarray) -> np.ndarray:
        """Signed offsets of points from the centreline (positive to the left)."""
        return (np.asarray(xy) - self.centre) @ normal(self.phi)

    def point(self, s: float) -> np.ndarray:
        """The centreline point at station ``s``."""
        return self.centre + s * direction(self.phi)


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


def _smooth(points: np.ndarray, window: int) -> np.ndarray:
    """Moving average along a walk, shrinking the window at its ends."""
    if window <= 1 or len(points) < 3:
        return points
    half = window // 2
    c = np.cumsum(np.vstack([np.zeros((1, 2)), points]), axis=0)
    idx = np.arange(len(points))
    lo = np.maximum(idx - half, 0)
    hi = np.minimum(idx + half + 1, len(points))
    return (c[hi] - c[lo]) / (hi - lo)[:, None]


def _principal(points: np.ndarray) -> tuple[float, np.ndarray]:
    """Direction (mod pi) and centroid of points by total least squares."""
    c = points.mean(axis=0)
    q = points - c
    cov = q.T @ q
    w, v = np.linalg.eigh(cov)
    u = v[:, int(np.argmax(w))]
    return float(np.mod(np.arctan2(u[1], u[0]), np.pi)), c


@dataclass
class _Run:
    phi: float
    centre: np.ndarray
    s0: float
    s1: float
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
        smooth = _smooth(raw, params.smooth_steps)
        cut = rdp_indices(smooth, params.simplify_m)
        used = np.zeros(len(raw), dtype=bool)
        for i, j in zip(cut[:-1], cut[1:], strict=True):
            if np.hypot(*(smooth[j] - smooth[i])) < params.min_run_m:
                continue
            pts = raw[i : j + 1]
            phi, c = _principal(pts)
            s = (pts - c) @ direction(phi)
            runs.append(_Run(phi, c, float(s.min()), float(s.max()), pts, (ti, i, j)))
            used[i : j + 1] = True
        if (~used).any():
            loose.append(raw[~used])
    return runs, (np.vstack(loose) if loose else np.zeros((0, 2)))


def _same_hallway(a: _Run, b: _Run, params: NetworkParams) -> bool:
    """Whether two runs walk along the same hallway."""
    if abs(float(angle_diff_pi(a.phi, b.phi))) > np.radians(params.merge_angle_deg):
        return False
    for p, q in ((a, b), (b, a)):
        if abs(float((q.centre - p.centre) @ normal(p.phi))) > params.merge_offset_m:
            return False
    u = direction(a.phi)
    sb = (b.points[[0, -1]] - a.centre) @ u
    lo, hi = float(sb.min()), float(sb.max())
    gap = max(lo - a.s1, a.s0 - hi, 0.0)
    return gap <= params.merge_gap_m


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
    lines = [
        LineString([r.centre + r.s0 * direction(r.phi), r.centre + r.s1 * direction(r.phi)])
        for r in runs
    ]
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


def _segment_from(runs: list[_Run]) -> tuple[float, np.ndarray, float, float, np.ndarray]:
    """Direction, centre, extent and points of a group of runs."""
    pts = np.vstack([r.points for r in runs])
    phi, c = _principal(pts)
    s = (pts - c) @ direction(phi)
    return phi, c, float(s.min()), float(s.max()), pts


def _merge_duplicates(segments: list[Segment], params: NetworkParams) -> list[Segment]:
    """Parallel segments that overlap along and lie within a hallway width of each
    other are one hallway walked by walks placed a little apart: merged."""
    merged = True
    while merged:
        merged = False
        for i in range(len(segments)):
            for j in range(i + 1, len(segments)):
                a, b = segments[i], segments[j]
                if abs(float(angle_diff_pi(a.phi, b.phi))) > np.radians(params.merge_angle_deg):
                    continue
                if abs(float(a.offset(b.centre[None])[0])) > params.merge_offset_m:
                    continue
                sb = a.station(b.centre[None] + np.array([[b.s0], [b.s1]]) * direction(b.phi))
                if min(a.s1, sb.max()) - max(a.s0, sb.min()) < -params.merge_gap_m:
                    continue
                pts = np.vstack([a.points, b.points])
                phi, c = _principal(pts)
                s = (pts - c) @ direction(phi)
                segments[i] = Segment(a.id, phi, c, float(s.min()), float(s.max()), pts)
                segments[i].runs = a.runs + b.runs
                del segments[j]
                merged = True
                break
            if merged:
                break
    return segments


def _merge_bundles(segments: list[Segment], params: NetworkParams, width: float) -> list[Segment]:
    """Parallel segments a few metres apart along most of their length become one
    hallway with an offset bundle (``NetworkParams.bundle_widths``); the longer one is
    the hallway. Pairs are taken longest first, so the result does not depend on the
    order of the walks."""
    limit = params.bundle_widths * width
    if limit <= params.merge_offset_m or len(segments) < 2:
        return segments
    order = sorted(range(len(segments)), key=lambda i: (-segments[i].length, i))
    gone: set[int] = set()
    for i in order:
        if i in gone:
            continue
        a = segments[i]
        for j in order:
            if j == i or j in gone or segments[j].length > a.length:
                continue
            b = segments[j]
            if abs(float(angle_diff_pi(a.phi, b.phi))) > np.radians(params.merge_angle_deg):
                continue
            if abs(float(a.offset(b.centre[None])[0])) > limit:
                continue
            sb = a.station(np.array([b.point(b.s0), b.point(b.s1)]))
            overlap = min(a.s1, sb.max()) - max(a.s0, sb.min())
            if overlap < params.bundle_overlap * b.length:
                continue
            a.bundles += [b.points, *b.bundles]
            a.runs += b.runs
            st = a.station(b.points)
            a.s0, a.s1 = min(a.s0, float(st.min())), max(a.s1, float(st.max()))
            gone.add(j)
    return [s for k, s in enumerate(segments) if k not in gone]


def find_junctions(
    segments: list[Segment], params: NetworkParams
) -> list[tuple[int, int, np.ndarray, str, float]]:
    """Pairs of segments whose centrelines cross within reach of both: (i, j, point,
    kind, angle in degrees)."""
    if len(segments) < 2:
        return []
    reach = params.reach_m
    lines = [LineString([s.point(s.s0), s.point(s.s1)]) for s in segments]
    tree = shapely.STRtree(lines)
    left, right = tree.query(lines, predicate="dwithin", distance=2 * reach)
    found = []
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i >= j:
            continue
        a, b = segments[i], segments[j]
        angle = abs(float(angle_diff_pi(a.phi, b.phi)))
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
    raw = []
    for g in groups:
        phi, c, s0, s1, pts = _segment_from([runs[k] for k in g])
        raw.append(Segment("", phi, c, s0, s1, pts, runs=[runs[k].walk for k in g]))
    raw = _merge_duplicates(raw, params)
    hallway_traces = [t for t in doc.traces if t.kind == "hallway"]
    width = estimate_hallway_width(hallway_traces, best_estimates(doc))
    raw = _merge_bundles(raw, params, width)
    short = [s for s in raw if s.length < params.min_segment_m]
    raw = [s for s in raw if s.length >= params.min_segment_m]
    if short:
        loose = np.vstack([loose, *(s.points for s in short)])
    # Stable ids: by centre, left to right then bottom to top (rounded to a metre).
    raw.sort(key=lambda s: (round(float(s.centre[0])), round(float(s.centre[1])), s.phi))
    for k, s in enumerate(raw, start=1):
        s.id = f"S{k}"
    return _with_nodes(raw, find_junctions(raw, params), loose, width, params)


def _chain(s: Segment, pts: np.ndarray, spacing: float, nodes: list[np.ndarray]) -> list[int]:
    """Nodes along a bundle of ``s`` at the bundle's own walked offset (appended to
    ``nodes``); returns their ids in the order of their station."""
    st_pts, off_pts = s.station(pts), s.offset(pts)
    lo, hi = float(st_pts.min()), float(st_pts.max())
    count = max(1, int(np.ceil((hi - lo) / spacing)))
    chain = []
    for st in np.linspace(lo, hi, count + 1):
        near = np.abs(st_pts - st) <= 0.5 * spacing
        off = float(np.median(off_pts[near] if near.any() else off_pts))
        nodes.append(s.point(float(st)) + off * normal(s.phi))
        chain.append(len(nodes) - 1)
    return chain


def _with_nodes(
    segments: list[Segment],
    crossings: list[tuple[int, int, np.ndarray, str, float]],
    loose: np.ndarray,
    width: float,
    params: NetworkParams,
) -> HallwayNetwork:
    """Place the deformation nodes: shared ones at junctions, regular ones between."""
    nodes: list[np.ndarray] = []
    junctions: list[Junction] = []
    at: dict[int, list[tuple[float, int]]] = {i: [] for i in range(len(segments))}
    for i, j, x, kind, angle in crossings:
        # Junctions within a node spacing of each other share a node (a crossing of
        # three hallways, or two crossings a hallway width apart).
        node = next(
            (n for n, p in enumerate(nodes) if np.hypot(*(p - x)) < 0.5 * params.node_spacing_m),
            None,
        )
        if node is None:
            node = len(nodes)
            nodes.append(x)
        a, b = segments[i], segments[j]
        junctions.append(Junction(f"J{len(junctions) + 1}", (a.id, b.id), x, node, kind, angle))
        for k, s in ((i, a), (j, b)):
            st = float(s.station(x[None])[0])
            if all(n != node for _, n in at[k]):
                at[k].append((st, node))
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
        for st in stations:
            if any(abs(st - f) < 0.5 * spacing for f, _ in fixed):
                continue
            near = np.abs(st_pts - st) <= 0.5 * spacing
            off = float(np.median(off_pts[near])) if near.any() else 0.0
            nodes.append(s.point(st) + off * normal(s.phi))
            entries.append((float(st), len(nodes) - 1))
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
    edge_array = np.array(sorted({(min(a, b), max(a, b)) for a, b in edges if a != b}), dtype=int)
    return HallwayNetwork(segments, junctions, node_array, edge_array.reshape(-1, 2), loose, width)
