"""Right-angle corners (paper section IV-B): where straight hallways meet, and squaring
them onto the axes of the longest hallway (Manhattan world).

Corners are measured between the arms of two hallways that meet: from the crossing of
their centrelines towards each hallway's far end, so a 93-degree turn reads 93, not 87.

Squaring (the paper's "rotates hallways around corner intersecting points ... gradually")
walks the hallway graph breadth-first from the longest hallway. Across every accepted
corner the child hallway is turned about the corner point onto the nearest axis of the
longest hallway, and everything beyond it turns with it: the hallways further down the
tree and the landmarks, walls and rooms attached to them, since the heading error of a
turn rotates all that was walked after it. Squaring always starts again from the
longest hallway over all accepted corners, so the result does not depend on the order
in which a person accepts them.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from floored.model import FloorMap, Hallway
from floored.structure.lines import Line, along, angle_diff_pi, direction, offsets

RIGHT_ANGLE_RANGE_DEG = 30.0
"""Accepted corners this far from 90 degrees are not right angles to square."""


@dataclass
class CornerFit:
    """Two hallways meeting at ``point`` with ``angle_deg`` between their arms."""

    a: str
    b: str
    point: np.ndarray
    angle_deg: float

    @property
    def key_ids(self) -> tuple[str, str]:
        """The hallway ids, sorted."""
        return tuple(sorted((self.a, self.b)))  # type: ignore[return-value]


def hallway_line(h: Hallway) -> tuple[Line, float, float]:
    """A straight hallway's centreline and its extent along it."""
    assert h.axis is not None
    p0, p1 = np.asarray(h.axis[0]), np.asarray(h.axis[1])
    v = p1 - p0
    phi = float(np.mod(np.arctan2(v[1], v[0]), np.pi))
    s0, s1 = sorted((float(along(*p0, phi)), float(along(*p1, phi))))
    return Line(phi, float(offsets(p0[0], p0[1], phi))), s0, s1


def find_corners(
    plan: FloorMap, reach: float = 3.0, min_angle_deg: float = 20.0
) -> list[CornerFit]:
    """Every pair of straight hallways whose centrelines cross within ``reach`` of both
    (all pairs at once with numpy: squaring asks again after every accepted corner)."""
    straight = [h for h in plan.hallways if h.straight]
    if len(straight) < 2:
        return []
    lines = [hallway_line(h) for h in straight]
    phi = np.array([ln.phi for ln, _, _ in lines])
    d = np.array([ln.d for ln, _, _ in lines])
    s0 = np.array([a for _, a, _ in lines])
    s1 = np.array([b for _, _, b in lines])
    half = np.array([(h.width or 0.0) / 2 for h in straight])
    i, k = np.triu_indices(len(straight), 1)
    nx, ny = -np.sin(phi), np.cos(phi)
    det = nx[i] * ny[k] - ny[i] * nx[k]
    ok = (np.abs(angle_diff_pi(phi[i], phi[k])) >= np.radians(min_angle_deg)) & (np.abs(det) > 1e-9)
    i, k, det = i[ok], k[ok], det[ok]
    x = (d[i] * ny[k] - ny[i] * d[k]) / det
    y = (nx[i] * d[k] - nx[k] * d[i]) / det
    sa = x * np.cos(phi[i]) + y * np.sin(phi[i])
    sb = x * np.cos(phi[k]) + y * np.sin(phi[k])
    ra, rb = reach + half[k], reach + half[i]
    meet = (s0[i] - ra <= sa) & (sa <= s1[i] + ra) & (s0[k] - rb <= sb) & (sb <= s1[k] + rb)
    found = []
    for a_, b_, xa, ya, pa, pb in zip(
        i[meet], k[meet], x[meet], y[meet], sa[meet], sb[meet], strict=True
    ):
        arm_a = direction(phi[a_]) * (1 if s1[a_] - pa >= pa - s0[a_] else -1)
        arm_b = direction(phi[b_]) * (1 if s1[b_] - pb >= pb - s0[b_] else -1)
        angle = float(np.degrees(np.arccos(np.clip(arm_a @ arm_b, -1, 1))))
        found.append(CornerFit(straight[a_].id, straight[b_].id, np.array([xa, ya]), angle))
    return found


def _rotate_points(xy: np.ndarray, centre: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    r = np.array([[c, -s], [s, c]])
    return (np.asarray(xy, dtype=np.float64) - centre) @ r.T + centre


def attachments(plan: FloorMap) -> dict[str, str]:
    """Which hallway each landmark, wall and room belongs to (by walls, doors, or the
    nearest straight hallway): what moves when a hallway turns."""
    straight = [h for h in plan.hallways if h.straight]
    owner: dict[str, str] = {}
    for h in straight:
        for wid in h.walls:
            owner[f"wall:{wid}"] = h.id
    walls = {w.id: w for w in plan.walls}
    for h in straight:
        for wid in h.walls:
            for lid in walls[wid].landmarks if wid in walls else []:
                owner[f"landmark:{lid}"] = h.id

    def nearest(xy: np.ndarray) -> str | None:
        best, best_d = None, np.inf
        for h in straight:
            line, s0, s1 = hallway_line(h)
            s = float(np.clip(along(*xy, line.phi), s0, s1))
            d = float(np.hypot(*(line.point(s) - xy)))
            if d < best_d:
                best, best_d = h.id, d
        return best

    for e in plan.landmarks:
        key = f"landmark:{e.id}"
        if key not in owner and (h := nearest(np.array([e.x, e.y]))):
            owner[key] = h
    for w in plan.walls:
        key = f"wall:{w.id}"
        if key not in owner and (h := nearest(0.5 * (np.array(w.a) + np.array(w.b)))):
            owner[key] = h
    for r in plan.rooms:
        door = owner.get(f"landmark:{r.door}") if r.door else None
        owner[f"room:{r.id}"] = door or nearest(r.polygon.mean(axis=0)) or ""
    return owner


def rotate_group(
    plan: FloorMap, hallway_ids: set[str], centre: np.ndarray, angle: float, owner: dict[str, str]
) -> None:
    """Turn hallways and everything attached to them about ``centre`` by ``angle``."""
    for h in plan.hallways:
        if h.id in hallway_ids:
            h.polygon = _rotate_points(h.polygon, centre, angle)
            h.holes = [_rotate_points(r, centre, angle) for r in h.holes]
            if h.axis is not None:
                a, b = _rotate_points(np.array(h.axis), centre, angle)
                h.axis = ((float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
    for e in plan.landmarks:
        if owner.get(f"landmark:{e.id}") in hallway_ids:
            e.x, e.y = (float(v) for v in _rotate_points(np.array([e.x, e.y]), centre, angle))
            e.phi = float(np.mod(e.phi + angle, np.pi))
    for w in plan.walls:
        if owner.get(f"wall:{w.id}") in hallway_ids:
            a, b = _rotate_points(np.array([w.a, w.b]), centre, angle)
            w.a, w.b = (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))
    for r in plan.rooms:
        if owner.get(f"room:{r.id}") in hallway_ids:
            r.polygon = _rotate_points(r.polygon, centre, angle)
            if r.circle is not None:
                r.circle.cx, r.circle.cy = (
                    float(v)
                    for v in _rotate_points(np.array([r.circle.cx, r.circle.cy]), centre, angle)
                )
    for c in plan.corners:
        if set(c.hallways) <= hallway_ids:
            c.x, c.y = (float(v) for v in _rotate_points(np.array([c.x, c.y]), centre, angle))


def reference_hallway(plan: FloorMap) -> Hallway | None:
    """The longest straight hallway: its orientation is the building's axis."""
    straight = [h for h in plan.hallways if h.straight]
    if not straight:
        return None
    return max(straight, key=lambda h: np.hypot(*np.subtract(h.axis[1], h.axis[0])))


def consensus_orientation(plan: FloorMap) -> float:
    """The building's axes as the length-weighted mean of every straight hallway's
    orientation modulo 90 degrees (angles multiplied by four so that 0, 90, 180 and 270
    agree): one skewed hallway, however long, moves it only by its share of the floor."""
    straight = [h for h in plan.hallways if h.straight]
    phis = np.array([hallway_line(h)[0].phi for h in straight])
    lengths = np.array([np.hypot(*np.subtract(h.axis[1], h.axis[0])) for h in straight])
    angle = np.arctan2(np.sum(lengths * np.sin(4 * phis)), np.sum(lengths * np.cos(4 * phis)))
    return float(np.mod(angle / 4, np.pi / 2))


def square_accepted(
    plan: FloorMap, reach: float = 3.0, axes: str = "longest", anchor: str = "shift"
) -> None:
    """Turn hallways across every accepted corner onto the building's axes (see module).

    ``axes`` = "longest" (the default) is the paper's choice, the longest hallway's
    orientation; "consensus" is :func:`consensus_orientation`, and then the longest
    hallway itself is turned onto it too (about its middle) when it takes part in an
    accepted corner. On the simulated floors consensus did not beat the paper's choice
    (office orientation p90 5.2 against 3.5 degrees, lab alike; bench/accuracy.py
    --set corners.axes=consensus), so the paper's is the default.
    """
    ref = reference_hallway(plan)
    if ref is None:
        return
    ref_phi = hallway_line(ref)[0].phi if axes == "longest" else consensus_orientation(plan)
    # Only right angles are squared: a corner another cue accepted at another angle (a
    # 45-degree diagonal, say) is kept as it is.
    accepted = {
        tuple(sorted(c.hallways))
        for c in plan.corners
        if c.status == "accepted"
        and len(c.hallways) == 2
        and abs(c.angle_deg - 90.0) < RIGHT_ANGLE_RANGE_DEG
    }
    # The tree: breadth first from the reference, across accepted corners first (so a
    # hallway turns about the corner a person accepted), then across the other meetings
    # (so hallways beyond a corner that stays as it is still move with their neighbour).
    adjacency: dict[str, list[str]] = {}
    for c in find_corners(plan, reach):
        adjacency.setdefault(c.a, []).append(c.b)
        adjacency.setdefault(c.b, []).append(c.a)
    parent: dict[str, str] = {}
    order = [ref.id]
    for accepted_only in (True, False):
        queue = deque(order)
        while queue:
            node = queue.popleft()
            for nxt in sorted(adjacency.get(node, [])):
                edge = tuple(sorted((node, nxt)))
                if nxt in parent or nxt == ref.id or (accepted_only and edge not in accepted):
                    continue
                parent[nxt] = node
                order.append(nxt)
                queue.append(nxt)
    children: dict[str, list[str]] = {}
    for child, par in parent.items():
        children.setdefault(par, []).append(child)

    def subtree(root: str) -> set[str]:
        out, stack = set(), [root]
        while stack:
            n = stack.pop()
            out.add(n)
            stack.extend(children.get(n, []))
        return out

    owner = attachments(plan)
    before = {e.id: (e.x, e.y) for e in plan.landmarks}
    if axes != "longest" and any(ref.id in edge for edge in accepted):
        line, s0, s1 = hallway_line(ref)
        delta = _to_axes(ref_phi, line.phi)
        if abs(delta) > 1e-12:
            rotate_group(
                plan,
                {h.id for h in plan.hallways},
                line.point(0.5 * (s0 + s1)),
                delta,
                {k: v if v else "" for k, v in owner.items()},
            )
    for child in order[1:]:
        if tuple(sorted((child, parent[child]))) not in accepted:
            continue
        by_id = {h.id: h for h in plan.hallways}
        line_c, _, _ = hallway_line(by_id[child])
        line_p, _, _ = hallway_line(by_id[parent[child]])
        x = line_c.intersect(line_p)
        if x is None:
            continue
        delta = _to_axes(ref_phi, line_c.phi)
        if abs(delta) > 1e-12:
            rotate_group(plan, subtree(child), x, delta, owner)
    keep_in_place(plan, before, anchor)


def _to_axes(axis: float, phi: float) -> float:
    """The least turn that brings orientation ``phi`` onto one of the two axes."""
    delta = float(angle_diff_pi(axis, phi))
    return float(angle_diff_pi(axis + np.pi / 2, phi)) if abs(delta) > np.pi / 4 else delta


def keep_in_place(
    plan: FloorMap, before: dict[str, tuple[float, float]], anchor: str = "shift"
) -> None:
    """Move the whole plan back onto where its landmarks were before squaring.

    Squaring turns hallways about corners, pivoting on the longest hallway; the choice of
    pivot should not shift the floor as a whole away from the frame of its data (whose
    walks started from known entrances). ``anchor`` = "shift" (the default) undoes only
    the shift of the landmarks' centroid, so the longest hallway keeps its orientation
    as the paper has it; "rigid" also turns the floor by the rotation (Kabsch) that best
    maps the squared landmarks back onto their earlier places, spreading the turn over
    the whole floor instead of leaving it all on the hallways beyond corners.
    """
    ids = [e.id for e in plan.landmarks if e.id in before]
    if not ids:
        return
    now = np.array([[e.x, e.y] for e in plan.landmarks if e.id in before])
    then = np.array([before[i] for i in ids])
    cn, ct = now.mean(axis=0), then.mean(axis=0)
    if anchor == "rigid" and len(ids) >= 2:
        u, _, vt = np.linalg.svd((now - cn).T @ (then - ct))
        r = (u @ vt).T
        if np.linalg.det(r) > 0:
            angle = float(np.arctan2(r[1, 0], r[0, 0]))
            owner = {f"landmark:{e.id}": "*" for e in plan.landmarks}
            owner.update({f"wall:{w.id}": "*" for w in plan.walls})
            owner.update({f"room:{x.id}": "*" for x in plan.rooms})
            rotate_group(plan, {h.id for h in plan.hallways} | {"*"}, cn, angle, owner)
    _translate(plan, ct - cn)


def _translate(plan: FloorMap, shift: np.ndarray) -> None:
    """Move every element of a plan by ``shift``."""
    dx, dy = float(shift[0]), float(shift[1])
    for h in plan.hallways:
        h.polygon = h.polygon + shift
        h.holes = [r + shift for r in h.holes]
        if h.axis is not None:
            h.axis = (
                (h.axis[0][0] + dx, h.axis[0][1] + dy),
                (h.axis[1][0] + dx, h.axis[1][1] + dy),
            )
    for e in plan.landmarks:
        e.x, e.y = e.x + dx, e.y + dy
    for w in plan.walls:
        w.a, w.b = (w.a[0] + dx, w.a[1] + dy), (w.b[0] + dx, w.b[1] + dy)
    for r in plan.rooms:
        r.polygon = r.polygon + shift
        if r.circle is not None:
            r.circle.cx, r.circle.cy = r.circle.cx + dx, r.circle.cy + dy
    for c in plan.corners:
        c.x, c.y = c.x + dx, c.y + dy
