"""Cue 1, collinear wall segments (paper section IV-A): hallways and their walls.

The hallway network comes from the traces (:mod:`floored.adjust.network`); each straight
segment is proposed as a straight hallway, and the landmarks along it, assigned to its
sides afterwards, as its walls, voted over all their particle samples
(:mod:`floored.adjust.assign`). Landmarks that no hallway takes are clustered into free
walls as the paper does (DBSCAN on orientation, then offset). Two hallways that continue
one another end to end are proposed as one corridor (:mod:`floored.adjust.through`), and
two that the network cut apart at a jog (:mod:`floored.adjust.jogs`) as parallel (an
angle of 0, their offset kept: no corner). Accepting a proposal adds its constraint to
the global adjustment (:mod:`floored.adjust.solver`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.cues import Cue, CueOptions, Degrees, Feedback, Proposal, option
from floored.cues.toolkit import (
    PENDING,
    Angle,
    HallwayEvidence,
    HallwayStraight,
    JogLink,
    NetworkParams,
    SideWall,
    Strip,
    Through,
    ThroughPair,
    WallLine,
    assign_landmarks,
    best_position,
    free_walls,
    hallway_evidence,
    network_of,
    through_pairs,
)
from floored.model import Document

JOG_CONFIDENCE = 0.75
"""How sure two hallways the network cut apart at a jog are parallel: as sure as a
hallway with a wall of landmarks on one side. Every walk that passes steps across by the
same amount there (:mod:`floored.adjust.jogs`); the building's walls on either side run
on, offset, not turned (two hallways meeting at an angle meet at a junction)."""
HALLWAY_CONFIDENCE = {"walls": 0.9, "wall+traces": 0.75, "traces": 0.6}
"""How sure a straight hallway is, by its evidence: walls of landmarks on both sides,
on one side, or traces alone."""
SHORT_HALLWAY_M = 10.0
"""A segment shorter than this is less sure to be a hallway (a wide turn, a lobby)."""
SHORT_HALLWAY_FACTOR = 0.6
"""... and its confidence is scaled by this."""
THROUGH_CONFIDENCE = 0.6
"""How sure two hallways that continue one another are one corridor, at best (as sure
as a hallway seen in traces alone): when one's line crosses the other's, so that a
turn of a few degrees explains the jog between them where they meet, however large
that jog (a 4.7 m jog on wing45 seed 5 is a 4.4 degree skew over the arm's 68 m).
Less the further apart the lines stay (to nothing at ``merge_offset_m``) and the more
degrees the skew takes (to half at ``merge_angle_deg``)."""
WALL_BEYOND_M = 1.0
"""A proposed wall is drawn this far past its outermost landmarks (a landmark is rarely
at the very end of its wall)."""


@dataclass(frozen=True)
class WallOptions(CueOptions):
    """Options of the collinear walls cue. The vote's bins, spread and smoothing are
    constants of :mod:`floored.structure.voting`, not options: no one tunes them."""

    orientation_eps_deg: Degrees = option(
        10.0, "DBSCAN radius for the orientations of walls along no hallway", min=0.5, max=45.0
    )
    offset_eps_m: float = option(
        1.2,
        "DBSCAN radius for the offsets (eq. 2) of walls along no hallway",
        unit="m",
        min=0.1,
        max=10.0,
    )
    min_confidence: float = option(
        0.3, "the default policy accepts proposals at least this sure", min=0.0, max=1.0
    )


def hallway_confidence(e: HallwayEvidence) -> float:
    """How sure a straight hallway is: by its evidence (:data:`HALLWAY_CONFIDENCE`),
    less for a segment shorter than :data:`SHORT_HALLWAY_M`."""
    short = 1.0 if e.segment.length >= SHORT_HALLWAY_M else SHORT_HALLWAY_FACTOR
    return HALLWAY_CONFIDENCE[e.source] * short


def wall_confidence(w: SideWall, along_hallway: bool) -> float:
    """How sure a wall is: a wall along a walked hallway is likely (its landmarks face
    the walk), more so the more of its samples the vote's peak gathers and the more
    landmarks agree; a free wall of two landmarks is a guess."""
    support = float(w.vote.support)
    many = min(1.0, len(w.landmarks) / 3)
    if along_hallway:
        return 0.5 + 0.25 * support + 0.25 * many
    return 0.2 + 0.3 * support * many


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
    Options = WallOptions

    def run(self, doc: Document, options: WallOptions, feedback: Feedback) -> list[Proposal]:
        net = network_of(doc)
        feedback.progress(0.3)
        assigned = assign_landmarks(doc, net)
        evidence = hallway_evidence(doc, net, assigned)
        feedback.check()
        feedback.progress(0.7)
        proposals = [self._hallway(e) for e in evidence]
        for e in evidence:
            proposals += [self._wall(doc, w, e) for w in e.walls]
        by_id = {e.segment.id: e for e in evidence}
        for pair in through_pairs(net):
            if pair.a in by_id and pair.b in by_id:
                proposals.append(self._through(pair, by_id[pair.a], by_id[pair.b]))
        for jog in net.jogs:
            if jog.a in by_id and jog.b in by_id:
                proposals.append(self._jog(jog, by_id[jog.a].segment, by_id[jog.b].segment))
        eps = (options.orientation_eps_deg, options.offset_eps_m)
        for w in free_walls(doc, assigned, *eps):
            proposals.append(self._wall(doc, w, None))
        feedback.progress(1.0)
        return proposals

    def _hallway(self, e: HallwayEvidence) -> Proposal:
        s = e.segment
        landmarks = sorted({lid for w in e.walls for lid in w.landmarks})
        return self.propose(
            "hallway",
            (s.id,),
            (
                f"Hallway {s.id} is straight: {s.length:.1f} m walked at "
                f"{np.degrees(s.phi):.1f} deg, {e.width:.1f} m wide from {e.source}"
                + (f" ({', '.join(landmarks)})" if landmarks else "")
            ),
            hallway_confidence(e),
            HallwayStraight(PENDING, s.id, float(e.width), float(e.width_sd)),
            label=f"hallway {s.id} straight",
            geometry=s.centreline().buffer(0.5 * e.width),
            evidence={
                "length_m": s.length,
                "width_m": e.width,
                "source": e.source,
                "landmarks": landmarks,
                "trace_points": len(s.points),
            },
        )

    def _through(self, p: ThroughPair, a: HallwayEvidence, b: HallwayEvidence) -> Proposal:
        params = NetworkParams()
        apart = min(1.0, p.closest_m / params.merge_offset_m)
        skew = min(1.0, p.angle_deg / params.merge_angle_deg)
        confidence = THROUGH_CONFIDENCE * (1.0 - apart) * (1.0 - 0.5 * skew)
        along = f"{p.gap_m:.1f} m apart" if p.gap_m >= 0 else f"overlapping {-p.gap_m:.1f} m"
        return self.propose(
            "through",
            (p.a, p.b),
            (
                f"Hallways {p.a} and {p.b} are one corridor: end to end ({along}), "
                f"{p.angle_deg:.1f} deg from parallel, {p.offset_m:.1f} m across where "
                "they meet"
            ),
            confidence,
            Through(PENDING, p.a, p.b, p.point),
            label=f"hallways {p.a}, {p.b} one corridor",
            geometry=a.segment.centreline().union(b.segment.centreline()),
            evidence={
                "angle_deg": p.angle_deg,
                "gap_m": p.gap_m,
                "offset_m": p.offset_m,
                "closest_m": p.closest_m,
            },
        )

    def _jog(self, jog: JogLink, a: Strip, b: Strip) -> Proposal:
        turn = float(np.degrees(a.angle_to(b)))
        return self.propose(
            "jog",
            (jog.a, jog.b),
            (
                f"Hallways {jog.a} and {jog.b} are parallel, side by side at a jog: the "
                f"{jog.walks} walks that pass it step {abs(jog.step_m):.1f} m across there; "
                f"walked {turn:.1f} deg apart"
            ),
            JOG_CONFIDENCE,
            Angle(PENDING, jog.a, jog.b, 180.0, 0.0, jog.point),
            kind="hallway",  # about two hallways, as a corridor is: not a corner
            label=f"hallways {jog.a}, {jog.b} parallel at a jog",
            geometry=a.centreline().union(b.centreline()),
            evidence={"step_m": abs(jog.step_m), "walks": jog.walks, "angle_deg": turn},
        )

    def _wall(self, doc: Document, w: SideWall, e: HallwayEvidence | None) -> Proposal:
        line = w.vote.line
        n = len(w.landmarks)
        where = (
            f"the {'left' if w.side > 0 else 'right'} wall of hallway {w.segment}"
            if e is not None
            else "one wall along no walked hallway"
        )
        wall = Strip.on_line(line, np.array([best_position(doc, lid)[:2] for lid in w.landmarks]))
        constraint = WallLine(
            PENDING, tuple(w.landmarks), float(line.phi), float(line.d), w.segment, w.side
        )
        return self.propose(
            "wall",
            tuple(w.landmarks),
            (
                f"{n} landmark{'s' if n > 1 else ''} ({', '.join(w.landmarks)}) on {where}, "
                f"at {np.degrees(line.phi):.1f} deg, supported by "
                f"{w.vote.supporting_samples} of {w.vote.samples} samples"
            ),
            wall_confidence(w, e is not None),
            constraint,
            label=f"wall of {', '.join(w.landmarks)}",
            geometry=wall.centreline(WALL_BEYOND_M),
            evidence={
                "landmarks": n,
                "samples": w.vote.samples,
                "supporting_samples": w.vote.supporting_samples,
                "orientation_deg": float(np.degrees(line.phi)),
                "offset_m": float(line.d),
                "hallway": w.segment,
            },
        )
