"""Hallways that continue one another: end to end, nearly parallel, one corridor.

The network (:mod:`floored.adjust.network`) makes one segment of the walks along one
hallway, but two stretches of one corridor that no walk joins are two segments. That
happens where people walk from a junction into each arm and back (a T's two arms), and
the filter placed each arm's walks by matching landmarks: a heading error of a few
degrees then puts one arm metres beside the other's line where they meet (a simulated
wing at 45 degrees, seed 5: the east arm's west end 4.7 m north of the west arm's,
its east end 0.5 m off the west arm's line). Squared, each arm is straight, and the
plan has a jog the building does not have.

A pair is proposed as one corridor (:class:`~floored.adjust.constraints.Through`) when

- the two run within ``NetworkParams.merge_angle_deg`` of each other (the same
  tolerance that makes walks one hallway);
- they lie end to end: along the longer one's axis, the other starts beyond its end
  (a gap of at most ``merge_gap_m``) or overlaps it by no more than ``reach_m`` and a
  quarter of the shorter one (more is side by side: a bundle or a second hallway);
- one comes within ``merge_offset_m`` of the other's axis somewhere along its extent:
  the two lines cross or touch there, so the offset where they meet is a skew a turn
  of a few degrees explains. Two parallel hallways a few metres apart over their whole
  length, a real jog, are not proposed; nor are two that the network cut apart at a
  jog its walks step across (``HallwayNetwork.jogs``): walked from one into the other,
  they are side by side by the walks' own evidence.

Choice beyond the paper: the paper's collinear cue joins the wall segments of one
line; a line's two stretches that a skew has moved apart are that cue's case too.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from floored.adjust.constraints import Through
from floored.adjust.network import HallwayNetwork, Junction, NetworkParams, Segment
from floored.structure.lines import angle_diff_pi


@dataclass(frozen=True)
class ThroughPair:
    """Two segments that continue one another: where they meet (the middle of their
    near ends), the angle between them, their gap along (negative: overlap) and how
    close one comes to the other's axis."""

    a: str
    b: str
    point: tuple[float, float]
    angle_deg: float
    gap_m: float
    closest_m: float
    offset_m: float
    """The near ends' distance across the longer one's axis: the jog squaring leaves."""


def _closest_approach(a: Segment, b: Segment) -> float:
    """How close ``b``'s centreline comes to ``a``'s axis over ``b``'s extent (0 when it
    crosses it)."""
    off = a.offset(b.ends())
    if off[0] * off[1] <= 0:
        return 0.0
    return float(np.abs(off).min())


def through_pair(a: Segment, b: Segment, params: NetworkParams) -> ThroughPair | None:
    """The pair when ``a`` and ``b`` continue one another (module docstring), else None."""
    if a.length < b.length:
        a, b = b, a
    angle = abs(float(angle_diff_pi(a.phi, b.phi)))
    if angle > np.radians(params.merge_angle_deg):
        return None
    overlap = a.overlap_of(b)
    if overlap < -params.merge_gap_m or overlap > min(params.reach_m, 0.25 * b.length):
        return None
    closest = min(_closest_approach(a, b), _closest_approach(b, a))
    if closest > params.merge_offset_m:
        return None
    ea, eb = a.ends(), b.ends()
    d = np.hypot(*(ea[:, None, :] - eb[None, :, :]).transpose(2, 0, 1))
    i, j = np.unravel_index(np.argmin(d), d.shape)
    point = 0.5 * (ea[i] + eb[j])
    return ThroughPair(
        a.id,
        b.id,
        (float(point[0]), float(point[1])),
        float(np.degrees(angle)),
        float(-overlap),
        closest,
        abs(float(a.offset(eb[j][None])[0])),
    )


def through_pairs(net: HallwayNetwork, params: NetworkParams | None = None) -> list[ThroughPair]:
    """Every pair of the network's segments that continue one another, by segment id.

    Pairs are tested among segments whose centrelines come within ``merge_gap_m`` plus
    ``reach_m`` of each other (an STRtree query), so a floor of many hallways costs n log n."""
    import shapely

    params = params or NetworkParams()
    segs = net.segments
    if len(segs) < 2:
        return []
    lines = [s.centreline() for s in segs]
    tree = shapely.STRtree(lines)
    left, right = tree.query(
        lines, predicate="dwithin", distance=params.merge_gap_m + params.reach_m
    )
    out = []
    jogs = {frozenset((j.a, j.b)) for j in net.jogs}  # walked across: side by side, not one
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j and frozenset((segs[i].id, segs[j].id)) not in jogs:
            pair = through_pair(segs[i], segs[j], params)
            if pair is not None:
                out.append(pair)
    return sorted(out, key=lambda p: (p.a, p.b))


JOIN_REACH_M = 10.0
"""A corridor's two hallways that each meet one third hallway within this of where they
meet (a wide junction and the skewed arm's few metres) meet it at one junction."""
SQUARE_DEG = 45.0
"""The angles buildings are laid out at are multiples of this (right angles, diagonals)."""


def _off_square(j: Junction) -> float:
    return abs(j.angle_deg - SQUARE_DEG * round(j.angle_deg / SQUARE_DEG))


def false_junctions(net: HallwayNetwork, throughs: list[Through]) -> list[tuple[str, int]]:
    """The (arm, node) of each corridor's false junction.

    Where the corridor's two hallways ``a`` and ``b`` each meet the same third hallway
    ``c`` near where they meet each other, the input put one junction in two places
    along ``c``: where the straight arm meets it and, metres away, where the skewed
    arm's line crosses it (wing45 seed 5: the wing's L at its end and a T 6.2 m up the
    wing). The false one is the one further from a multiple of :data:`SQUARE_DEG` (the
    skewed arm crosses ``c`` skewed: 49.0 degrees against 44.6); when both are as
    square (within half a degree), the one further from ``c``'s ends (``c``'s walks
    reach the real one at its end)."""
    by_seg: dict[str, list[Junction]] = {}
    for j in net.junctions:
        for sid in j.segments:
            by_seg.setdefault(sid, []).append(j)
    out: list[tuple[str, int]] = []
    for c in throughs:
        point = np.asarray(c.point, dtype=float)
        near = {
            sid: [j for j in by_seg.get(sid, []) if np.hypot(*(j.point - point)) <= JOIN_REACH_M]
            for sid in (c.a, c.b)
        }
        for ja in near[c.a]:
            third = next(s for s in ja.segments if s != c.a)
            for jb in near[c.b]:
                if third not in jb.segments or third in (c.a, c.b) or ja.node == jb.node:
                    continue
                nodes = net.segment(third).nodes
                if ja.node not in nodes or jb.node not in nodes:
                    continue
                da, db = _off_square(ja), _off_square(jb)
                if abs(da - db) > 0.5:
                    false_a = da > db
                else:
                    end = {
                        n: min(nodes.index(n), len(nodes) - 1 - nodes.index(n))
                        for n in (ja.node, jb.node)
                    }
                    false_a = end[ja.node] > end[jb.node]
                arm, node = (c.a, ja.node) if false_a else (c.b, jb.node)
                if (arm, node) not in out:
                    out.append((arm, node))
    return out


def corridor_network(net: HallwayNetwork, throughs: list[Through]) -> HallwayNetwork:
    """``net`` with each corridor's false junction (:func:`false_junctions`) taken off
    its arm: the node leaves the arm's chain (its neighbours on it are joined by an edge
    instead), so it is a node of the third hallway only. Held on the arm, it pinned the
    arm's end to the wrong place on the third hallway; taken off both, its neighbours'
    walks and landmarks followed it wherever the two pulled it (4.3 m along a crossed
    street). The arm's walks near it are warped along the arm
    (``HallwayNetwork.released``; with the node, they stayed on the wing, a 6.7 m²
    triangle of hallway beside it). ``net`` itself when there is nothing to take off."""
    off = false_junctions(net, throughs)
    if not off:
        return net
    segments = list(net.segments)
    index = {s.id: k for k, s in enumerate(segments)}
    dropped: set[tuple[int, int]] = set()
    bridges: list[tuple[int, int]] = []
    released: list[tuple[str, int]] = []
    for arm, node in off:
        seg = segments[index[arm]]
        if node not in seg.nodes or len(seg.nodes) < 3:
            continue  # an arm of one edge keeps its junction: nothing would hold it
        released.append((arm, node))
        k = seg.nodes.index(node)
        around = [seg.nodes[i] for i in (k - 1, k + 1) if 0 <= i < len(seg.nodes)]
        dropped |= {(min(n, node), max(n, node)) for n in around}
        if len(around) == 2:
            bridges.append((min(around), max(around)))
        segments[index[arm]] = replace(
            seg,
            nodes=seg.nodes[:k] + seg.nodes[k + 1 :],
            stations=seg.stations[:k] + seg.stations[k + 1 :],
        )
    if not released:
        return net
    edges = [tuple(e) for e in net.edges.tolist() if tuple(e) not in dropped]
    edges = sorted(set(edges) | set(bridges))
    return HallwayNetwork(
        segments,
        net.junctions,
        net.nodes,
        np.array(edges, dtype=int).reshape(-1, 2),
        net.loose_points,
        net.width,
        released=net.released + released,
        jogs=list(net.jogs),
    )
