"""Diagonal corners: straight hallways that meet at nearly 45 or 135 degrees are made to
meet at exactly that angle.

Why: floored's built-in ``corners`` cue assumes a Manhattan world and squares only the
corners near 90 degrees; real buildings also have 45-degree wings and chamfered
corridors (the case ArcGIS's "right angles and diagonals" regularisation covers).
Left alone, such a corner keeps the heading error of the walks that mapped it.

How: the corners come from floored's own :func:`~floored.structure.corners.find_corners`
(the angle between the two hallways' arms, so a 133-degree turn reads 133). Of the two
hallways the longer one is kept (a longer fit is the better-measured orientation) and
the other is turned about the corner point, carrying everything beyond it: the
hallways reached from it through other meetings without passing the kept one, and the
landmarks, walls and rooms attached to them (:func:`~floored.structure.corners.attachments`,
:func:`~floored.structure.corners.rotate_group`), as the built-in cue does. The corner
is then recorded in ``plan.corners`` as accepted, with its new angle.

Corners near 90 degrees are the built-in cue's business and are never proposed here.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np
from floored.commands import MapCommand
from floored.cues import API_VERSION, Cue, Feedback, Param, Proposal
from floored.mapping import current_map
from floored.model import Corner, Document, FloorMap, Hallway
from floored.structure.corners import (
    CornerFit,
    attachments,
    find_corners,
    hallway_line,
    rotate_group,
)
from shapely.geometry import Point

DIAGONALS = (45.0, 135.0)
"""The angles between two hallways' arms that this cue makes exact."""


class DiagonalCorners(Cue):
    """45- and 135-degree corners between straight hallways."""

    id = "diagonals"
    name = "Diagonal corners"
    version = "1.0"
    api_version = API_VERSION
    order = 25  # after the right-angle corners (20), before the rooms (30)
    description = (
        "Finds where straight hallways meet at nearly 45 or 135 degrees and makes the "
        "angle exact by turning the shorter hallway (with everything beyond it) about "
        "the corner. Right angles are left to the corners cue."
    )
    params = (
        Param(
            "tolerance_deg",
            "float",
            5.0,
            "how far from 45 or 135 degrees a diagonal corner may be",
            minimum=0.0,
            maximum=20.0,
            unit="deg",
        ),
        Param(
            "reach_m",
            "float",
            3.0,
            "how far past its end a hallway still meets another",
            minimum=0.0,
            maximum=20.0,
            unit="m",
        ),
    )

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        plan = current_map(doc)
        by_id = {h.id: h for h in plan.hallways if h.straight}
        done = {tuple(sorted(c.hallways)) for c in plan.corners if c.status == "accepted"}
        corners = find_corners(plan, reach=params["reach_m"])
        proposals = []
        for i, c in enumerate(corners):
            feedback.check()
            feedback.progress(i / max(len(corners), 1))
            target = nearest_diagonal(c.angle_deg)
            off = abs(c.angle_deg - target)
            if off > params["tolerance_deg"]:
                continue  # a right angle, or no diagonal at all
            if off < 1e-3 and c.key_ids in done:
                continue  # made exact before: nothing left to do
            turn = turned_hallway(by_id[c.a], by_id[c.b])
            proposals.append(self._proposal(c, target, off, turn.id, params))
        feedback.progress(1.0)
        return proposals

    def _proposal(
        self, c: CornerFit, target: float, off: float, turn: str, params: dict[str, Any]
    ) -> Proposal:
        reach = params["reach_m"]
        a, b = c.key_ids

        def fix() -> MapCommand:
            return MapCommand(
                f"make the corner of {a} and {b} {target:.0f} degrees",
                lambda plan: make_diagonal(plan, a, b, target, reach),
            )

        return Proposal(
            cue=self.id,
            code="diagonal",
            kind="corner",
            objects=c.key_ids,
            message=(
                f"Hallways {a} and {b} meet at {c.angle_deg:.1f} deg, {off:.1f} deg off a "
                f"{target:.0f}-degree diagonal; turn {turn} about the corner to make it exact"
            ),
            # 1 at the exact diagonal, falling linearly to 0.5 at the tolerance.
            confidence=1.0 - 0.5 * off / max(params["tolerance_deg"], 1e-9),
            fix=fix,
            geometry=Point(c.point).buffer(1.0),
            evidence={
                "angle_deg": c.angle_deg,
                "target_deg": target,
                "off_deg": off,
                "hallways": list(c.key_ids),
                "turned": turn,
                "point": [float(c.point[0]), float(c.point[1])],
            },
        )


def nearest_diagonal(angle_deg: float) -> float:
    """45 or 135, whichever ``angle_deg`` is closer to."""
    return min(DIAGONALS, key=lambda d: abs(angle_deg - d))


def hallway_length(h: Hallway) -> float:
    """The length of a straight hallway's centreline."""
    assert h.axis is not None
    return float(np.hypot(*np.subtract(h.axis[1], h.axis[0])))


def turned_hallway(a: Hallway, b: Hallway) -> Hallway:
    """The hallway that turns: the shorter one (on a tie, the larger id, so it is stable)."""
    la, lb = hallway_length(a), hallway_length(b)
    if la != lb:
        return a if la < lb else b
    return max(a, b, key=lambda h: h.id)


def make_diagonal(plan: FloorMap, a: str, b: str, target_deg: float, reach: float) -> None:
    """Turn the shorter of hallways ``a`` and ``b`` (and what lies beyond it) about their
    crossing so that their arms meet at exactly ``target_deg``; record the corner.

    Measured on ``plan`` as it is now, not as it was when proposed, so that accepting
    after other edits still gives the exact angle.
    """
    by_id = {h.id: h for h in plan.hallways if h.straight}
    missing = [i for i in (a, b) if i not in by_id]
    if missing:
        raise ValueError(f"no straight hallway {', '.join(missing)} in the plan any more")
    turn = turned_hallway(by_id[a], by_id[b])
    keep = by_id[b] if turn.id == a else by_id[a]
    point = hallway_line(keep)[0].intersect(hallway_line(turn)[0])
    if point is None:
        raise ValueError(f"hallways {a} and {b} are parallel now")
    point = np.asarray(point, dtype=np.float64)
    u_keep, u_turn = _arm(keep, point), _arm(turn, point)
    cross = u_keep[0] * u_turn[1] - u_keep[1] * u_turn[0]
    theta = float(np.arctan2(cross, u_keep @ u_turn))  # signed, keep -> turn
    delta = float(np.copysign(np.radians(target_deg), theta) - theta)
    owner = attachments(plan)  # before turning: who belongs to whom
    rotate_group(plan, _beyond(plan, turn.id, keep.id, reach), point, delta, owner)
    _record_corner(plan, (a, b), point, target_deg)


def _arm(h: Hallway, point: np.ndarray) -> np.ndarray:
    """Unit vector from ``point`` towards the far end of ``h`` (find_corners' arm)."""
    assert h.axis is not None
    ends = np.asarray(h.axis, dtype=np.float64)
    far = ends[int(np.argmax(np.linalg.norm(ends - point, axis=1)))]
    v = far - point
    return v / np.linalg.norm(v)


def _beyond(plan: FloorMap, start: str, stop: str, reach: float) -> set[str]:
    """``start`` and every straight hallway reached from it through meetings of
    hallways without passing ``stop``: what turns with ``start``."""
    adjacency: dict[str, set[str]] = {}
    for c in find_corners(plan, reach):
        adjacency.setdefault(c.a, set()).add(c.b)
        adjacency.setdefault(c.b, set()).add(c.a)
    seen, queue = {start}, deque([start])
    while queue:
        for nxt in sorted(adjacency.get(queue.popleft(), ())):
            if nxt != stop and nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return seen


def _record_corner(
    plan: FloorMap, hallways: tuple[str, str], point: np.ndarray, angle_deg: float
) -> None:
    """Set (or add) the plan's corner between the two hallways as accepted."""
    ids = sorted(hallways)
    for corner in plan.corners:
        if sorted(corner.hallways) == ids:
            corner.status, corner.angle_deg = "accepted", float(angle_deg)
            corner.x, corner.y = float(point[0]), float(point[1])
            return
    taken = {c.id for c in plan.corners}
    k = 1
    while f"C{k}" in taken:
        k += 1
    plan.corners.append(
        Corner(
            id=f"C{k}",
            x=float(point[0]),
            y=float(point[1]),
            angle_deg=float(angle_deg),
            status="accepted",
            hallways=ids,
        )
    )
