"""Cue 1, collinear wall segments (paper section IV-A): walls and hallways.

Proposes one wall per group of collinear landmarks (moving them onto the fitted line)
and one hallway per pair of facing walls, lone wall with traces, or walked stretch
without landmarks (replacing the trace-made area it explains).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from shapely.geometry import LineString, Point

from floored.commands import MapCommand
from floored.cues import Cue, Feedback, Param, Proposal
from floored.model import Document, FloorMap, Hallway
from floored.structure.hallways import HallwayFit, HallwayParams, build_hallways
from floored.structure.lines import Line, angle_diff_pi, offsets
from floored.structure.plan_edits import (
    carve_trace_area,
    fresh_id,
    landmark_on_line,
    replace_walls,
    set_landmark,
)
from floored.structure.walls import WallFit, WallParams, fit_walls

HALLWAY_CONFIDENCE = {"walls": 0.9, "wall+traces": 0.75, "traces": 0.6}
"""How sure a hallway is, by its evidence: two walls of landmarks, one wall and the
traces beside it, or traces alone."""


class CollinearWalls(Cue):
    """Collinear wall segments: DBSCAN clustering, majority voting, hallway sizing."""

    id = "walls"
    name = "Collinear wall segments"
    version = "1.0"
    order = 10
    description = (
        "Groups landmarks into walls (DBSCAN on orientation, then offset), fits "
        "each wall by majority voting over all particle samples, and builds "
        "hallways from facing walls, landmarks, traces and crossings."
    )
    params = (
        Param(
            "orientation_eps_deg",
            "float",
            10.0,
            "DBSCAN radius for wall orientations",
            minimum=0.5,
            maximum=45.0,
            unit="deg",
        ),
        Param(
            "offset_eps_m",
            "float",
            1.2,
            "DBSCAN radius for wall offsets (eq. 2)",
            minimum=0.1,
            maximum=10.0,
            unit="m",
        ),
        Param(
            "max_gap_m",
            "float",
            25.0,
            "split a wall where landmarks are farther apart",
            minimum=1.0,
            maximum=1000.0,
            unit="m",
        ),
        Param(
            "vote_spread_deg",
            "float",
            2.0,
            "0: the paper's vote (each sample at its own orientation); > 0: each sample "
            "also votes for lines through it at nearby orientations",
            minimum=0.0,
            maximum=10.0,
            unit="deg",
        ),
        Param(
            "vote_bin_m",
            "float",
            0.05,
            "accumulator offset bin",
            minimum=0.005,
            maximum=1.0,
            unit="m",
        ),
        Param(
            "vote_bin_deg",
            "float",
            0.1,
            "accumulator orientation bin",
            minimum=0.01,
            maximum=2.0,
            unit="deg",
        ),
        Param(
            "min_width_m", "float", 1.2, "narrowest hallway", minimum=0.5, maximum=10.0, unit="m"
        ),
        Param("max_width_m", "float", 5.0, "widest hallway", minimum=0.5, maximum=20.0, unit="m"),
        Param(
            "trace_centre",
            "float",
            0.5,
            "how far a hallway's centreline moves from its walls' towards its traces' "
            "(0: walls only, as the paper; 1: traces only)",
            minimum=0.0,
            maximum=1.0,
        ),
        Param(
            "min_confidence",
            "float",
            0.3,
            "the default policy accepts proposals at least this sure",
            minimum=0.0,
            maximum=1.0,
        ),
    )

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        wall_params = WallParams(
            orientation_eps_deg=params["orientation_eps_deg"],
            offset_eps_m=params["offset_eps_m"],
            max_gap_m=params["max_gap_m"],
            vote_spread_deg=params["vote_spread_deg"],
            vote_bin_m=params["vote_bin_m"],
            vote_bin_deg=params["vote_bin_deg"],
        )
        hall_params = HallwayParams(
            min_width_m=params["min_width_m"],
            max_width_m=params["max_width_m"],
            walls=wall_params,
            trace_centre=params["trace_centre"],
        )
        walls = fit_walls(doc, wall_params)
        feedback.progress(0.5)
        feedback.check()
        hallways = build_hallways(walls, doc, hall_params)
        feedback.check()
        proposals = [self._wall_proposal(doc, w) for w in walls]
        proposals += [self._hallway_proposal(doc, h) for h in hallways]
        feedback.progress(1.0)
        return proposals

    def _wall_proposal(self, doc: Document, wall: WallFit) -> Proposal:
        a, b = wall.line.point(wall.s0), wall.line.point(wall.s1)
        n = len(wall.landmarks)
        vote = wall.vote

        def fix() -> MapCommand:
            def edit(plan: FloorMap) -> None:
                for lid in wall.landmarks:
                    set_landmark(plan, landmark_on_line(doc, lid, wall.line))
                replace_walls(plan, wall.landmarks, a, b)

            return MapCommand(f"merge {', '.join(wall.landmarks)} onto one wall", edit)

        return Proposal(
            cue=self.id,
            code="wall",
            kind="wall",
            objects=tuple(wall.landmarks),
            message=(
                f"{n} landmark{'s' if n > 1 else ''} ({', '.join(wall.landmarks)}) on one "
                f"wall at {np.degrees(wall.line.phi):.1f} deg, supported by "
                f"{vote.supporting_samples} of {vote.samples} samples"
            ),
            confidence=float(vote.support),
            fix=fix,
            geometry=LineString([a, b]),
            evidence={
                "landmarks": n,
                "samples": vote.samples,
                "supporting_samples": vote.supporting_samples,
                "orientation_deg": float(np.degrees(wall.line.phi)),
                "offset_m": float(wall.line.d),
            },
        )

    def _hallway_proposal(self, doc: Document, h: HallwayFit) -> Proposal:
        landmarks = sorted({lid for w in h.walls for lid in w.landmarks})
        objects = tuple(landmarks) if landmarks else (f"traces@{h.d:.0f},{np.degrees(h.phi):.0f}",)
        ring = h.ring()

        def fix() -> MapCommand:
            def edit(plan: FloorMap) -> None:
                apply_hallway(doc, plan, h)

            return MapCommand(f"hallway {h.id}: {h.width:.1f} m x {h.length:.1f} m", edit)

        return Proposal(
            cue=self.id,
            code="hallway",
            kind="hallway",
            objects=objects,
            message=(
                f"Hallway {h.width:.1f} m wide and {h.length:.1f} m long at "
                f"{np.degrees(h.phi):.1f} deg, from {h.source}"
                + (f" ({', '.join(landmarks)})" if landmarks else "")
            ),
            confidence=HALLWAY_CONFIDENCE[h.source] if h.trace_points or landmarks else 0.3,
            fix=fix,
            geometry=LineString(np.vstack([ring, ring[:1]])).convex_hull,
            evidence={
                "width_m": h.width,
                "length_m": h.length,
                "source": h.source,
                "trace_points": h.trace_points,
                "walls": len(h.walls),
            },
        )


def apply_hallway(doc: Document, plan: FloorMap, h: HallwayFit) -> None:
    """Put a fitted hallway into the plan: its rectangle, its two walls (with their
    landmarks moved onto them), and no trace-made area that it explains."""
    strip = h.polygon().buffer(max(1.0, h.width / 2), cap_style="flat", join_style="mitre")
    carve_trace_area(plan, strip)
    # A hallway of an earlier run over the same strip is replaced, not doubled.
    mine = h.polygon()
    plan.hallways = [
        old
        for old in plan.hallways
        if not (
            old.straight
            and old.id != ""
            and mine.intersection(_poly(old)).area > 0.5 * min(mine.area, _poly(old).area)
        )
    ]
    lower, upper = h.side_lines()
    strays = _stray_landmarks(plan, h)
    wall_ids = []
    for k, side_line in enumerate((lower, upper)):
        landmarks = sorted(
            {lid for w in _walls_on(h, side_line) for lid in w.landmarks} | strays[k]
        )
        for lid in landmarks:
            set_landmark(plan, landmark_on_line(doc, lid, side_line))
        a, b = side_line.point(h.s0), side_line.point(h.s1)
        if landmarks:
            wall_ids.append(replace_walls(plan, landmarks, a, b))
        else:
            wid = fresh_id({w.id for w in plan.walls}, "W")
            replace_walls(plan, [], a, b, keep_id=wid)
            wall_ids.append(wid)
    axis = h.axis()
    plan.hallways.append(
        Hallway(
            id=fresh_id({x.id for x in plan.hallways}, "H"),
            polygon=h.ring(),
            walls=wall_ids,
            axis=((float(axis[0][0]), float(axis[0][1])), (float(axis[1][0]), float(axis[1][1]))),
            width=float(h.width),
        )
    )


def _stray_landmarks(plan: FloorMap, h: HallwayFit) -> tuple[set[str], set[str]]:
    """Landmarks on walls that no fitted hallway holds yet (a raw wall of one landmark, or
    a wall whose own hallway was not found) but that lie along this hallway, within a
    metre of it and turned less than 20 degrees from it: the nearer side adopts them
    (lower first), so no stray wall is left crossing a fitted hallway."""
    held = {wid for x in plan.hallways if x.straight for wid in x.walls}
    loose = {lid for w in plan.walls if w.id not in held for lid in w.landmarks}
    lower, upper = set(), set()
    zone = h.polygon().buffer(1.0)
    for e in plan.landmarks:
        if e.id not in loose or abs(angle_diff_pi(e.phi, h.phi)) > np.radians(20):
            continue
        if not zone.covers(Point(e.x, e.y)):
            continue
        off = float(offsets(e.x, e.y, h.phi)) - h.d
        (lower if off < 0 else upper).add(e.id)
    return lower, upper


def _walls_on(h: HallwayFit, side: Line) -> list[WallFit]:
    """The fitted walls of ``h`` that lie along one of its side lines."""
    found = []
    for w in h.walls:
        c = w.line.point(0.5 * (w.s0 + w.s1))
        gap = abs(float(c @ np.array([-np.sin(side.phi), np.cos(side.phi)])) - side.d)
        if gap < 0.5 * h.width:
            found.append(w)
    return found


def _poly(h: Hallway):  # noqa: ANN202 - shapely polygon
    from floored.geometry import hallway_polygon

    return hallway_polygon(h)
