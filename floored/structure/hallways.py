"""Hallways from fitted walls and traces (paper section IV-A-3).

A hallway is a straight strip: axis orientation ``phi``, centreline offset ``d``, width,
and extent [s0, s1] along the axis. It is built in the paper's order of evidence:

1. Walls. Two walls facing each other across a plausible width bound a hallway. Their
   samples are voted on together so that both sides come out parallel (the paper turns
   them to their mean orientation afterwards; a joint vote does it inside the
   estimate), with the walked traces between them voting on the orientation too; the
   centreline moves halfway (``trace_centre``) towards the traces' median, where people
   walk. Lone walls that lie along such a hallway join its side; lone walls along one
   another merge; a remaining lone wall makes a hallway of the typical width centred on
   the traces beside it. Parallel hallways that overlap closer than their half widths
   (plus ``duplicate_gap_m``) are one corridor and merge.
2. Landmarks give the first extent (their agreed wall ends); traces extend it over the
   walked part of the strip that joins it without a gap.
3. Traces alone make the hallways that have no landmarks: walked stretches outside
   every hallway so far, cut at turns and fitted by their principal axis.
4. Crossings (Jigsaw's wall connection): a hallway that ends near another crossing it is
   extended to the other's far wall.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import Polygon

from floored.model import Document
from floored.structure.lines import (
    Line,
    along,
    angle_diff_pi,
    circular_mean_pi,
    normal,
    offsets,
)
from floored.structure.walls import WallFit, WallParams, merge_walls


@dataclass
class HallwayFit:
    """A straight hallway."""

    id: str
    phi: float
    d: float
    width: float
    s0: float
    s1: float
    walls: list[WallFit] = field(default_factory=list)
    source: str = "walls"  # "walls", "wall+traces" or "traces"
    trace_points: int = 0

    @property
    def length(self) -> float:
        """Length along the axis."""
        return self.s1 - self.s0

    @property
    def line(self) -> Line:
        """The centreline."""
        return Line(self.phi, self.d)

    def axis(self) -> tuple[np.ndarray, np.ndarray]:
        """Centreline end points."""
        return self.line.point(self.s0), self.line.point(self.s1)

    def ring(self) -> np.ndarray:
        """The hallway's rectangle, counter-clockwise."""
        n = normal(self.phi)
        a, b = self.axis()
        h = self.width / 2
        return np.array([a - h * n, b - h * n, b + h * n, a + h * n])

    def side_lines(self) -> tuple[Line, Line]:
        """The two walls: below (d - w/2) and above (d + w/2) the centreline."""
        return Line(self.phi, self.d - self.width / 2), Line(self.phi, self.d + self.width / 2)

    def polygon(self) -> Polygon:
        """The rectangle as a shapely polygon."""
        return Polygon(self.ring())


@dataclass
class HallwayParams:
    """Hallway sizing parameters (see the cue for their help)."""

    min_width_m: float = 1.2
    max_width_m: float = 5.0
    default_width_m: float = 2.5
    pair_angle_deg: float = 10.0
    max_pair_gap_m: float = 10.0
    trace_margin_m: float = 0.6
    trace_angle_deg: float = 25.0
    trace_join_gap_m: float = 3.0
    min_trace_run_m: float = 6.0
    turn_angle_deg: float = 35.0
    crossing_reach_m: float = 4.0
    trace_votes: float = 3.0
    lone_merge_m: float = 2.5
    duplicate_gap_m: float = 1.0
    """Parallel overlapping hallways closer across than their half widths plus this are
    one corridor (real parallel hallways have rooms between them)."""
    trace_centre: float = 0.5
    """How far the centreline moves from the walls' towards the traces' (0 to 1)."""
    walls: WallParams = field(default_factory=WallParams)
    min_pair_gap_m: float = 0.5


@dataclass
class TracePoints:
    """Hallway trace points with the local walking direction at each."""

    xy: np.ndarray
    heading: np.ndarray  # walking direction, radians
    trace: np.ndarray  # index of the trace each point belongs to


def trace_points(doc: Document) -> TracePoints:
    """All hallway trace points, with headings from central differences."""
    xy, heading, index = [], [], []
    for k, t in enumerate(tr for tr in doc.traces if tr.kind == "hallway"):
        p = t.points
        if len(p) < 2:
            continue
        g = np.gradient(p, axis=0)
        xy.append(p)
        heading.append(np.arctan2(g[:, 1], g[:, 0]))
        index.append(np.full(len(p), k))
    if not xy:
        return TracePoints(np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=int))
    return TracePoints(np.vstack(xy), np.concatenate(heading), np.concatenate(index))


def _in_strip(
    tp: TracePoints, phi: float, d: float, half: float, params: HallwayParams
) -> np.ndarray:
    """Trace points inside a strip and walking along it."""
    off = offsets(tp.xy[:, 0], tp.xy[:, 1], phi)
    parallel = np.abs(angle_diff_pi(tp.heading, phi)) <= np.radians(params.trace_angle_deg)
    return (np.abs(off - d) <= half) & parallel


def _join_extent(s0: float, s1: float, s: np.ndarray, gap: float) -> tuple[float, float]:
    """Extend [s0, s1] over the positions ``s`` reachable from it without a larger gap."""
    if len(s) == 0:
        return s0, s1
    order = np.sort(s)
    lo, hi = s0, s1
    for v in order[order > hi]:
        if v - hi > gap:
            break
        hi = v
    for v in order[::-1][order[::-1] < lo]:
        if lo - v > gap:
            break
        lo = v
    return float(lo), float(hi)


def pair_walls(walls: list[WallFit], params: HallwayParams) -> list[tuple[WallFit, WallFit | None]]:
    """Pair walls facing each other across a hallway; unpaired walls stand alone."""
    candidates = []
    for i, a in enumerate(walls):
        for j, b in enumerate(walls):
            if j <= i or a.side == 0 or b.side == 0:
                continue
            if abs(angle_diff_pi(a.line.phi, b.line.phi)) > np.radians(params.pair_angle_deg):
                continue
            phi = a.line.phi
            # b's offset in a's frame; a faces +side, so b must lie on that side facing back.
            cb = b.line.point(0.5 * (b.s0 + b.s1))
            db = offsets(cb[0], cb[1], phi) - a.line.d
            facing = np.sign(db) == a.side and np.cos(b.line.phi - phi) * b.side * a.side < 0
            if not facing or not params.min_pair_gap_m <= abs(db) <= params.max_width_m:
                continue
            sa0, sa1 = a.s0, a.s1
            sb = sorted(along(*b.line.point(s), phi) for s in (b.s0, b.s1))
            overlap = min(sa1, sb[1]) - max(sa0, sb[0])
            if overlap < -params.max_pair_gap_m:
                continue
            candidates.append((overlap, i, j))
    used: set[int] = set()
    pairs: list[tuple[WallFit, WallFit | None]] = []
    for _, i, j in sorted(candidates, reverse=True):
        if i in used or j in used:
            continue
        used |= {i, j}
        pairs.append((walls[i], walls[j]))
    pairs += [(w, None) for k, w in enumerate(walls) if k not in used]
    return pairs


def _wall_offset_through(wall: WallFit, phi: float) -> float:
    """The offset, for orientation ``phi``, of the line through the wall's middle."""
    c = wall.line.point(0.5 * (wall.s0 + wall.s1))
    return float(offsets(c[0], c[1], phi))


def _concat(walls: list[WallFit]) -> tuple[np.ndarray, ...]:
    """The samples of several walls as one group."""
    return tuple(np.concatenate([w.samples[k] for w in walls]) for k in range(4))


def _trace_group(
    tp: TracePoints, phi: float, d: float, width: float, params: HallwayParams
) -> tuple[np.ndarray, ...] | None:
    """The hallway trace points walking along a strip, as a vote group whose total
    weight is ``params.trace_votes`` landmarks."""
    strip = _in_strip(tp, phi, d, width / 2 + params.trace_margin_m, params)
    if strip.sum() < 5:
        return None
    xy = tp.xy[strip]
    w = np.full(len(xy), params.trace_votes / len(xy))
    return xy[:, 0], xy[:, 1], np.mod(tp.heading[strip], np.pi), w


def _paired_hallway(
    lower: list[WallFit], upper: list[WallFit], tp: TracePoints, params: HallwayParams
) -> tuple[float, float, float]:
    """Orientation, centreline offset and width of a hallway between two groups of
    walls, from one joint vote that keeps the two sides parallel.

    The hallway traces between the walls vote on the orientation too (with the weight of
    ``trace_votes`` landmarks), a choice beyond the paper: a walked hallway is straight
    evidence of its direction, where a wall of two or three landmarks may be turned by
    their particle clouds' shared orientation error.
    """
    walls = lower + upper
    phi0 = circular_mean_pi(
        np.array([w.line.phi for w in walls]),
        np.array([len(w.landmarks) for w in walls], dtype=float),
    )
    groups = [_concat(lower), _concat(upper)]
    va, vb = params.walls.vote_parallel(groups, phi0)[:2]
    for _ in range(2):
        phi, da = va.line.phi, va.line.d
        db = float(vb.line.d if np.cos(vb.line.phi - phi) > 0 else -vb.line.d)
        walked = _trace_group(tp, phi, 0.5 * (da + db), abs(db - da), params)
        if walked is None or params.trace_votes <= 0:
            break
        va, vb = params.walls.vote_parallel([*groups, walked], phi)[:2]
    phi, da = va.line.phi, va.line.d
    db = float(vb.line.d if np.cos(vb.line.phi - phi) > 0 else -vb.line.d)
    d, width = 0.5 * (da + db), abs(db - da)
    # The centreline: between the walls' and the traces' (people walk near a hallway's
    # middle), by default halfway. The two come from different evidence (landmark sightings, the
    # walks themselves) and their errors are partly independent, so their mean beats
    # either on the simulated floors (see bench/accuracy.py).
    strip = _in_strip(tp, phi, d, width / 2 + params.trace_margin_m, params)
    if params.trace_centre > 0 and strip.sum() >= 5:
        walked = float(np.median(offsets(tp.xy[strip, 0], tp.xy[strip, 1], phi)))
        d = (1 - params.trace_centre) * d + params.trace_centre * walked
    return phi, d, width


def _fits_side(
    w: WallFit,
    phi: float,
    d: float,
    width: float,
    s0: float,
    s1: float,
    doc_xy: np.ndarray,
    params: HallwayParams,
) -> int:
    """Which side (-1 lower, +1 upper, 0 neither) of a hallway a lone wall lies on."""
    if abs(angle_diff_pi(w.line.phi, phi)) > np.radians(params.pair_angle_deg):
        return 0
    off = offsets(doc_xy[:, 0], doc_xy[:, 1], phi) - d
    s = along(doc_xy[:, 0], doc_xy[:, 1], phi)
    inside = np.all(np.abs(off) <= width / 2 + params.trace_margin_m + 0.6)
    near = s.min() <= s1 + params.max_pair_gap_m and s.max() >= s0 - params.max_pair_gap_m
    if not (inside and near):
        return 0
    # A wall whose hallway lies on its normal's side (side +1) is the lower wall.
    facing = w.side * (1 if np.cos(w.line.phi - phi) > 0 else -1)
    return -facing if facing else (1 if np.median(off) > 0 else -1)


def hallways_from_walls(
    walls: list[WallFit],
    tp: TracePoints,
    params: HallwayParams,
    best_xy: dict[str, np.ndarray] | None = None,
) -> list[HallwayFit]:
    """One hallway per pair of facing walls (joined by the lone walls that lie along its
    sides), then one per remaining lone wall with a trace side; sized from landmarks and
    traces."""
    best_xy = best_xy or {}
    groups: list[tuple[list[WallFit], list[WallFit]]] = []
    lone: list[WallFit] = []
    for a, b in pair_walls(walls, params):
        if b is None:
            lone.append(a)
            continue
        # Order the pair as (lower, upper) in a's frame.
        cb = b.line.point(0.5 * (b.s0 + b.s1))
        lower_first = offsets(cb[0], cb[1], a.line.phi) > a.line.d
        groups.append(([a], [b]) if lower_first else ([b], [a]))
    shapes = [_paired_hallway(lo, up, tp, params) for lo, up in groups]
    still_lone = []
    for w in lone:
        xy = (
            np.array([best_xy[lid] for lid in w.landmarks])
            if best_xy
            else (w.line.point(0.5 * (w.s0 + w.s1))[None, :])
        )
        for k, (lo, up) in enumerate(groups):
            phi, d, width = shapes[k]
            ends = [along(*x.line.point(s), phi) for x in lo + up for s in (x.s0, x.s1)]
            side = _fits_side(w, phi, d, width, min(ends), max(ends), xy, params)
            if side:
                (lo if side < 0 else up).append(w)
                shapes[k] = _paired_hallway(lo, up, tp, params)
                break
        else:
            still_lone.append(w)
    still_lone = merge_lone_walls(still_lone, params)
    hallways: list[HallwayFit] = []
    # Landmarks' offsets are rough: a pair voted narrower than a hallway can be keeps its
    # centreline and takes the typical width of the others.
    wide = [w for _, _, w in shapes if w >= params.min_width_m]
    typical = float(np.median(wide)) if wide else params.default_width_m
    shapes = [(phi, d, w if w >= params.min_width_m else typical) for phi, d, w in shapes]
    for (lo, up), (phi, d, width) in zip(groups, shapes, strict=True):
        ends = [along(*x.line.point(s), phi) for x in lo + up for s in (x.s0, x.s1)]
        hallways.append(
            _sized(
                HallwayFit(
                    id="",
                    phi=phi,
                    d=d,
                    width=width,
                    s0=min(ends),
                    s1=max(ends),
                    walls=lo + up,
                    source="walls",
                ),
                tp,
                params,
            )
        )
    for a in still_lone:
        # A lone wall's hallway is centred on the traces beside it (people walk near a
        # hallway's middle, and traces are dense where landmark offsets are rough and
        # their facing side uncertain) and takes the typical width.
        phi = a.line.phi
        da = _wall_offset_through(a, phi)
        strip = _in_strip(tp, phi, da, typical, params)
        if strip.sum() >= 5:
            d = float(np.median(offsets(tp.xy[strip, 0], tp.xy[strip, 1], phi)))
        elif a.side != 0:
            d = da + a.side * typical / 2
        else:
            continue  # no traces and no side: not evidence of a hallway
        hallways.append(
            _sized(
                HallwayFit(
                    id="",
                    phi=phi,
                    d=d,
                    width=typical,
                    s0=a.s0,
                    s1=a.s1,
                    walls=[a],
                    source="wall+traces",
                ),
                tp,
                params,
            )
        )
    return merge_duplicates(hallways, tp, params, typical)


def merge_duplicates(
    hallways: list[HallwayFit], tp: TracePoints, params: HallwayParams, typical: float
) -> list[HallwayFit]:
    """Merge parallel hallways that overlap along most of the shorter one and lie closer
    across than their half widths plus ``duplicate_gap_m``: one walked corridor whose landmarks were rough enough
    across the wall to be grouped into two. The merged hallway is centred on the traces
    of both; walls below that centre are its lower side, the others its upper side."""
    out = list(hallways)
    merged = True
    while merged:
        merged = False
        for i, a in enumerate(out):
            for b in out[i + 1 :]:
                if abs(angle_diff_pi(a.phi, b.phi)) > np.radians(params.pair_angle_deg):
                    continue
                mb = b.line.point(0.5 * (b.s0 + b.s1))
                across = abs(float(offsets(mb[0], mb[1], a.phi)) - a.d)
                sb = sorted(float(along(*b.line.point(t), a.phi)) for t in (b.s0, b.s1))
                overlap = min(a.s1, sb[1]) - max(a.s0, sb[0])
                if across >= 0.5 * (
                    a.width + b.width
                ) + params.duplicate_gap_m or overlap < 0.5 * min(a.length, b.length):
                    continue
                out = [h for h in out if h is not a and h is not b]
                out.append(_merge_two(a, b, tp, params, typical))
                merged = True
                break
            if merged:
                break
    return out


def _merge_two(
    a: HallwayFit, b: HallwayFit, tp: TracePoints, params: HallwayParams, typical: float
) -> HallwayFit:
    walls = a.walls + b.walls
    phi = a.phi if a.length >= b.length else b.phi
    ends = [along(*h.line.point(t), phi) for h in (a, b) for t in (h.s0, h.s1)]
    da = float(offsets(*a.line.point(0.5 * (a.s0 + a.s1)), phi))
    db = float(offsets(*b.line.point(0.5 * (b.s0 + b.s1)), phi))
    strip = _in_strip(tp, phi, 0.5 * (da + db), 0.5 * abs(da - db) + typical / 2, params)
    centre = (
        float(np.median(offsets(tp.xy[strip, 0], tp.xy[strip, 1], phi)))
        if strip.sum() >= 5
        else 0.5 * (da + db)
    )
    lower = [w for w in walls if _wall_offset_through(w, phi) < centre]
    upper = [w for w in walls if _wall_offset_through(w, phi) >= centre]
    if lower and upper:
        phi, d, width = _paired_hallway(lower, upper, tp, params)
        width = width if width >= params.min_width_m else typical
        source = "walls"
    else:
        d, width, source = centre, typical, "wall+traces"
    # The joint vote may return the orientation wrapped the other way round (0 vs pi):
    # measure the extent in the orientation the hallway ends up with.
    ends = [along(*h.line.point(t), phi) for h in (a, b) for t in (h.s0, h.s1)]
    return _sized(
        HallwayFit(
            id="",
            phi=phi,
            d=d,
            width=width,
            s0=float(min(ends)),
            s1=float(max(ends)),
            walls=walls,
            source=source,
        ),
        tp,
        params,
    )


def merge_lone_walls(lone: list[WallFit], params: HallwayParams) -> list[WallFit]:
    """Join lone walls of one hallway: parallel, within ``lone_merge_m`` of each other
    across, and overlapping or near along. Each would otherwise make its own,
    overlapping, hallway. Their facing sides are not compared: a landmark's offset can be
    off by half a hallway's width, which makes the side it faces unreliable."""
    walls = list(lone)
    merged = True
    while merged:
        merged = False
        for i, a in enumerate(walls):
            for b in walls[i + 1 :]:
                if abs(angle_diff_pi(a.line.phi, b.line.phi)) > np.radians(params.pair_angle_deg):
                    continue
                cb = b.line.point(0.5 * (b.s0 + b.s1))
                across = abs(float(offsets(cb[0], cb[1], a.line.phi)) - a.line.d)
                sb = sorted(float(along(*b.line.point(t), a.line.phi)) for t in (b.s0, b.s1))
                gap = max(sb[0] - a.s1, a.s0 - sb[1])
                if across <= params.lone_merge_m and gap <= params.max_pair_gap_m:
                    walls = [w for w in walls if w is not a and w is not b]
                    walls.append(merge_walls(a, b, params.walls))
                    merged = True
                    break
            if merged:
                break
    return walls


def _sized(h: HallwayFit, tp: TracePoints, params: HallwayParams) -> HallwayFit:
    """Extend a hallway over the walked part of its strip that joins it without a gap."""
    strip = _in_strip(tp, h.phi, h.d, h.width / 2 + params.trace_margin_m, params)
    s = along(tp.xy[strip, 0], tp.xy[strip, 1], h.phi)
    h.s0, h.s1 = _join_extent(h.s0, h.s1, s, params.trace_join_gap_m)
    h.trace_points = int(strip.sum())
    return h


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Start and end (exclusive) of each run of True."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2], strict=True))


def hallways_from_traces(
    tp: TracePoints, existing: list[HallwayFit], width: float, params: HallwayParams
) -> list[HallwayFit]:
    """Hallways for the walked stretches that no hallway so far explains."""
    covered = np.zeros(len(tp.xy), dtype=bool)
    for h in existing:
        covered |= _in_strip(tp, h.phi, h.d, h.width / 2 + params.trace_margin_m, params) & (
            (along(tp.xy[:, 0], tp.xy[:, 1], h.phi) >= h.s0 - 1.0)
            & (along(tp.xy[:, 0], tp.xy[:, 1], h.phi) <= h.s1 + 1.0)
        )
    pieces = []
    for k in np.unique(tp.trace):
        idx = np.flatnonzero(tp.trace == k)
        free = ~covered[idx]
        for a, b in _runs(free):
            seg = idx[a:b]
            # Cut the run at turns of the smoothed walking direction.
            h = np.unwrap(tp.heading[seg])
            kernel = np.ones(5) / 5
            hs = np.convolve(np.pad(h, 2, mode="edge"), kernel, mode="valid")
            cut = np.flatnonzero(np.abs(np.diff(hs)) > np.radians(params.turn_angle_deg) / 4)
            bounds = [0, *(cut + 1), len(seg)]
            for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
                part = tp.xy[seg[lo:hi]]
                if len(part) >= 3 and np.hypot(*(part[-1] - part[0])) >= params.min_trace_run_m:
                    pieces.append(part)
    found: list[HallwayFit] = []
    for part in pieces:
        centred = part - part.mean(axis=0)
        _, _, vt = np.linalg.svd(centred, full_matrices=False)
        phi = float(np.mod(np.arctan2(vt[0, 1], vt[0, 0]), np.pi))
        off = offsets(part[:, 0], part[:, 1], phi)
        s = along(part[:, 0], part[:, 1], phi)
        d = float(np.median(off))
        merged = False
        for h in found:
            same = abs(angle_diff_pi(h.phi, phi)) < np.radians(params.pair_angle_deg)
            if same and abs(float(np.median(offsets(part[:, 0], part[:, 1], h.phi))) - h.d) < (
                width / 2
            ):
                sh = along(part[:, 0], part[:, 1], h.phi)
                if sh.min() <= h.s1 + params.trace_join_gap_m and sh.max() >= (
                    h.s0 - params.trace_join_gap_m
                ):
                    h.s0, h.s1 = min(h.s0, float(sh.min())), max(h.s1, float(sh.max()))
                    h.trace_points += len(part)
                    merged = True
                    break
        if not merged:
            found.append(
                HallwayFit(
                    id="",
                    phi=phi,
                    d=d,
                    width=width,
                    s0=float(s.min()),
                    s1=float(s.max()),
                    source="traces",
                    trace_points=len(part),
                )
            )
    return found


def connect_hallways(hallways: list[HallwayFit], params: HallwayParams) -> None:
    """Extend or trim hallway ends to the far wall of the hallway they run into."""
    for i, a in enumerate(hallways):
        for j, b in enumerate(hallways):
            if j <= i:
                continue
            angle = abs(angle_diff_pi(a.phi, b.phi))
            if angle < np.radians(30):
                continue
            x = a.line.intersect(b.line)
            if x is None:
                continue
            reach = params.crossing_reach_m
            sa, sb = along(x[0], x[1], a.phi), along(x[0], x[1], b.phi)
            near_a = a.s0 - reach - b.width / 2 <= sa <= a.s1 + reach + b.width / 2
            near_b = b.s0 - reach - a.width / 2 <= sb <= b.s1 + reach + a.width / 2
            if not (near_a and near_b):
                continue
            for h, s_x, other in ((a, sa, b), (b, sb, a)):
                half = other.width / 2 / max(np.sin(angle), 0.5)
                if abs(h.s1 - s_x) <= reach + half and h.s1 - s_x < half:
                    h.s1 = float(s_x + half)
                elif abs(h.s0 - s_x) <= reach + half and s_x - h.s0 < half:
                    h.s0 = float(s_x - half)


def build_hallways(walls: list[WallFit], doc: Document, params: HallwayParams) -> list[HallwayFit]:
    """Every hallway of the floor, connected, with ids H1.. (longest first)."""
    tp = trace_points(doc)
    best_xy = {lm.id: np.array(lm.samples.best()[:2]) for lm in doc.landmarks}
    hallways = hallways_from_walls(walls, tp, params, best_xy)
    widths = [h.width for h in hallways if h.source == "walls"]
    width = float(np.median(widths)) if widths else params.default_width_m
    hallways += hallways_from_traces(tp, hallways, width, params)
    hallways = [h for h in hallways if h.length > 0]
    hallways.sort(key=lambda h: -h.length)
    connect_hallways(hallways, params)
    for k, h in enumerate(hallways, start=1):
        h.id = f"H{k}"
    return hallways
