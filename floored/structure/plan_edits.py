"""Edits of a floor plan that the cues' fixes make (plain functions on a FloorMap)."""

from __future__ import annotations

import numpy as np
from shapely.geometry import Polygon

from floored.geometry import exterior_ring, polygon_parts, ring_polygon
from floored.model import Document, FloorMap, Hallway, LandmarkEstimate, Wall
from floored.structure.lines import Line, along

MIN_REMNANT_AREA = 2.0
"""Square metres: smaller pieces of a trace area left beside fitted hallways are noise."""
MIN_REMNANT_WIDTH = 0.8
"""Metres: thinner slivers of a trace area left beside fitted hallways are noise."""


def fresh_id(taken: set[str], prefix: str) -> str:
    """The first of prefix1, prefix2, ... not in ``taken``."""
    k = 1
    while f"{prefix}{k}" in taken:
        k += 1
    return f"{prefix}{k}"


def landmark_on_line(doc: Document, landmark_id: str, line: Line) -> LandmarkEstimate:
    """A landmark moved onto a wall line: across the wall onto it, along the wall to the
    weighted mean of its samples (steadier than the single best sample), and turned to
    the wall's orientation."""
    s = doc.landmark(landmark_id).samples
    pos = np.average(along(s.x, s.y, line.phi), weights=s.weight)
    p = line.point(float(pos))
    return LandmarkEstimate(id=landmark_id, x=float(p[0]), y=float(p[1]), phi=line.phi)


def set_landmark(plan: FloorMap, estimate: LandmarkEstimate) -> None:
    """Replace (or add) one landmark estimate, keeping the plan's order."""
    for i, e in enumerate(plan.landmarks):
        if e.id == estimate.id:
            estimate.extra = e.extra
            plan.landmarks[i] = estimate
            return
    plan.landmarks.append(estimate)


def replace_walls(
    plan: FloorMap, landmarks: list[str], a: np.ndarray, b: np.ndarray, keep_id: str | None = None
) -> str:
    """Put one wall a-b in place of every wall holding any of ``landmarks``; its id."""
    held = set(landmarks)
    old = [w for w in plan.walls if held & set(w.landmarks)]
    ids = {w.id for w in plan.walls}
    wall_id = keep_id or (
        old[0].id if len(old) == 1 and not old[0].id.startswith("WL") else fresh_id(ids, "W")
    )
    plan.walls = [w for w in plan.walls if w not in old and w.id != wall_id]
    plan.walls.append(
        Wall(
            id=wall_id,
            a=(float(a[0]), float(a[1])),
            b=(float(b[0]), float(b[1])),
            landmarks=sorted(held),
        )
    )
    return wall_id


def carve_trace_area(plan: FloorMap, strip: Polygon) -> None:
    """Remove ``strip`` from the trace-made hallway areas, dropping leftover slivers."""
    kept: list[Hallway] = []
    for h in plan.hallways:
        if h.straight:
            kept.append(h)
            continue
        rest = ring_polygon(h.polygon, h.holes).difference(strip)
        pieces = [
            p
            for p in polygon_parts(rest)
            if p.area >= MIN_REMNANT_AREA and not p.buffer(-MIN_REMNANT_WIDTH / 2).is_empty
        ]
        for k, piece in enumerate(pieces):
            kept.append(
                Hallway(
                    id=h.id if k == 0 else f"{h.id}.{k}",
                    polygon=exterior_ring(piece),
                    holes=[np.asarray(r.coords)[:-1] for r in piece.interiors],
                    extra=dict(h.extra),
                )
            )
    plan.hallways = kept
