"""Which plan elements an edit touched, so that proposals made before it can be marked
stale (no Qt).

A proposal names the elements it is about (:attr:`floored.cues.api.Proposal.objects`):
rooms, walls, hallways, landmark estimates or corners. An edit that changes, moves,
adds or removes any of them makes the proposal stale: the cue saw other geometry.
"""

from __future__ import annotations

from collections.abc import Hashable

import numpy as np

from floored.model import FloorMap

DIGITS = 6
"""Coordinates are compared to a micrometre."""


def _points(values: object) -> tuple:
    arr = np.round(np.asarray(values, dtype=np.float64), DIGITS)
    return tuple(map(tuple, arr.reshape(-1, arr.shape[-1]))) if arr.ndim > 1 else tuple(arr)


def fingerprints(fmap: FloorMap | None) -> dict[tuple[str, str], Hashable]:
    """(kind, id) -> a value that changes whenever the element's geometry does."""
    if fmap is None:
        return {}
    out: dict[tuple[str, str], Hashable] = {}
    for r in fmap.rooms:
        circle = (r.circle.cx, r.circle.cy, r.circle.r) if r.circle is not None else None
        out[("room", r.id)] = (_points(r.polygon), r.shape, r.door, circle)
    for w in fmap.walls:
        out[("wall", w.id)] = (_points([w.a, w.b]), tuple(w.landmarks))
    for h in fmap.hallways:
        out[("hallway", h.id)] = (
            _points(h.polygon),
            tuple(_points(hole) for hole in h.holes),
            tuple(h.walls),
        )
    for e in fmap.landmarks:
        out[("landmark", e.id)] = _points([e.x, e.y, e.phi])
    for c in fmap.corners:
        out[("corner", c.id)] = (_points([c.x, c.y, c.angle_deg]), c.status)
    return out


def touched_ids(before: FloorMap | None, after: FloorMap | None) -> frozenset[str]:
    """Ids of the elements changed, added or removed between two plans. A changed
    wall also touches the landmarks it holds (a wall is its landmarks' geometry)."""
    a, b = fingerprints(before), fingerprints(after)
    changed = {key for key in a.keys() | b.keys() if a.get(key) != b.get(key)}
    ids = {ident for _kind, ident in changed}
    for plan in (before, after):
        for w in plan.walls if plan is not None else ():
            if ("wall", w.id) in changed:
                ids.update(w.landmarks)
    return frozenset(ids)
