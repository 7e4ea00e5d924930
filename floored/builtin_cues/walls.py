"""Cue 1, collinear wall segments (paper section IV-A): hallways and their walls.

The hallway network comes from the traces (:mod:`floored.adjust.network`); each straight
segment is proposed as a straight hallway, and the landmarks along it, assigned to its
sides afterwards, as its walls, voted over all their particle samples
(:mod:`floored.adjust.assign`). Landmarks that no hallway takes are clustered into free
walls as the paper does (DBSCAN on orientation, then offset). Accepting a proposal adds
its constraint to the global adjustment (:mod:`floored.adjust.solver`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from shapely.geometry import LineString

from floored.adjust.assign import (
    HallwayEvidence,
    SideWall,
    assign_landmarks,
    free_walls,
    hallway_evidence,
)
from floored.adjust.constraints import HallwayStraight, WallLine
from floored.adjust.engine import ConstraintCommand, network_of
from floored.cues import Cue, Feedback, Param, Proposal
from floored.model import Document

HALLWAY_CONFIDENCE = {"walls": 0.9, "wall+traces": 0.75, "traces": 0.6}
"""How sure a straight hallway is, by its evidence: walls of landmarks on both sides,
on one side, or traces alone."""
SHORT_HALLWAY_M = 10.0
"""A segment shorter than this is less sure to be a hallway (a wide turn, a lobby)."""


class CollinearWalls(Cue):
    """Collinear wall segments: straight hallways from traces, walls voted from samples."""

    id = "walls"
    name = "Collinear wall segments"
    version = "2.0"
    order = 10
    description = (
        "Finds the straight hallways people walked, assigns the landmarks along them "
        "to their walls, and fits each wall by majority voting over all particle "
        "samples; other landmarks are grouped into walls by DBSCAN."
    )
    params = (
        Param(
            "orientation_eps_deg",
            "float",
            10.0,
            "DBSCAN radius for the orientations of walls along no hallway",
            minimum=0.5,
            maximum=45.0,
            unit="deg",
        ),
        Param(
            "offset_eps_m",
            "float",
            1.2,
            "DBSCAN radius for the offsets (eq. 2) of walls along no hallway",
            minimum=0.1,
            maximum=10.0,
            unit="m",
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
        net = network_of(doc)
        feedback.progress(0.3)
        assigned = assign_landmarks(doc, net)
        evidence = hallway_evidence(doc, net, assigned)
        feedback.check()
        feedback.progress(0.7)
        proposals = [self._hallway(e) for e in evidence]
        for e in evidence:
            proposals += [self._wall(doc, w, e) for w in e.walls]
        for w in free_walls(doc, assigned, params["orientation_eps_deg"], params["offset_eps_m"]):
            proposals.append(self._wall(doc, w, None))
        feedback.progress(1.0)
        return proposals

    def _hallway(self, e: HallwayEvidence) -> Proposal:
        s = e.segment
        key = f"{self.id}:hallway:{s.id}"
        c = HallwayStraight(key, s.id, float(e.width), float(e.width_sd))
        confidence = HALLWAY_CONFIDENCE[e.source] * (1.0 if s.length >= SHORT_HALLWAY_M else 0.6)
        landmarks = sorted({lid for w in e.walls for lid in w.landmarks})
        return Proposal(
            cue=self.id,
            code="hallway",
            kind="hallway",
            objects=(s.id,),
            message=(
                f"Hallway {s.id} is straight: {s.length:.1f} m walked at "
                f"{np.degrees(s.phi):.1f} deg, {e.width:.1f} m wide from {e.source}"
                + (f" ({', '.join(landmarks)})" if landmarks else "")
            ),
            confidence=confidence,
            fix=lambda: ConstraintCommand(f"hallway {s.id} straight", [c]),
            geometry=LineString([s.point(s.s0), s.point(s.s1)]).buffer(0.5 * e.width),
            evidence={
                "length_m": s.length,
                "width_m": e.width,
                "source": e.source,
                "landmarks": landmarks,
                "trace_points": len(s.points),
            },
        )

    def _wall(self, doc: Document, w: SideWall, e: HallwayEvidence | None) -> Proposal:
        key = f"{self.id}:wall:{','.join(sorted(w.landmarks))}"
        line = w.vote.line
        c = WallLine(key, tuple(w.landmarks), float(line.phi), float(line.d), w.segment, w.side)
        n = len(w.landmarks)
        where = (
            f"the {'left' if w.side > 0 else 'right'} wall of hallway {w.segment}"
            if e is not None
            else "one wall along no walked hallway"
        )
        feet = line.project(np.array([doc.landmark(lid).samples.best()[:2] for lid in w.landmarks]))
        u = np.array([np.cos(line.phi), np.sin(line.phi)])
        s = feet @ u
        pts = np.array([feet[int(np.argmin(s))] - u, feet[int(np.argmax(s))] + u])
        return Proposal(
            cue=self.id,
            code="wall",
            kind="wall",
            objects=tuple(w.landmarks),
            message=(
                f"{n} landmark{'s' if n > 1 else ''} ({', '.join(w.landmarks)}) on {where}, "
                f"at {np.degrees(line.phi):.1f} deg, supported by "
                f"{w.vote.supporting_samples} of {w.vote.samples} samples"
            ),
            confidence=_wall_confidence(w, e is not None),
            fix=lambda: ConstraintCommand(f"wall of {', '.join(w.landmarks)}", [c]),
            geometry=LineString(pts),
            evidence={
                "landmarks": n,
                "samples": w.vote.samples,
                "supporting_samples": w.vote.supporting_samples,
                "orientation_deg": float(np.degrees(line.phi)),
                "offset_m": float(line.d),
                "hallway": w.segment,
            },
        )


def _wall_confidence(w: SideWall, along_hallway: bool) -> float:
    """How sure a wall is: a wall along a walked hallway is likely (its landmarks face
    the walk), more so the more of its samples the vote's peak gathers and the more
    landmarks agree; a free wall of two landmarks is a guess."""
    support = float(w.vote.support)
    many = min(1.0, len(w.landmarks) / 3)
    if along_hallway:
        return 0.5 + 0.25 * support + 0.25 * many
    return 0.2 + 0.3 * support * many
