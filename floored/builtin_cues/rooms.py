"""Cue 3, room shapes (paper section IV-C): rectangles, circles or polygons fitted to
room traces, each placed at its door.

A proposal's constraint holds the fitted outline in the walk's frame; the plan places
it at the door's solved position, turned with the door's wall, and then arranges all
rooms as a set so that none overlaps another or a hallway. Its confidence is
:func:`shape_confidence`.
"""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry import Polygon

from floored.cues import Cue, CueOptions, Feedback, Proposal, option
from floored.cues.toolkit import (
    PENDING,
    RoomShape,
    ShapeFit,
    fit_room_shape,
    room_walks,
)
from floored.model import Document, Trace


@dataclass(frozen=True)
class RoomOptions(CueOptions):
    """Options of the room shapes cue."""

    threshold: float = option(
        0.9, "area ratio above which a room is a rectangle (or circle)", min=0.5, max=1.0
    )
    inset_m: float = option(
        0.4,
        "how far inside the walls people walk: the outline is grown by this much "
        "(0: the paper's outline as walked)",
        unit="m",
        min=0.0,
        max=2.0,
    )


def shape_confidence(fit: ShapeFit) -> float:
    """How sure a room shape is: how much of its rectangle or circle the walk fills."""
    return float(max(fit.r_rec, fit.r_cir))


class RoomShapes(Cue):
    """Room shape detection, reshaping and arrangement."""

    id = "rooms"
    name = "Room shapes"
    version = "2.0"
    order = 30
    description = (
        "Fits each room's trace with its minimum-area rectangle or smallest "
        "enclosing circle when they fill more than the threshold, else a "
        "polygon of its strongest turning points, and places it at its door."
    )
    Options = RoomOptions

    def run(self, doc: Document, options: RoomOptions, feedback: Feedback) -> list[Proposal]:
        known = {lm.id for lm in doc.landmarks}
        traces = {r: t for r, t in room_walks(doc).items() if t.door in known}
        proposals = []
        for k, (room_id, trace) in enumerate(sorted(traces.items())):
            feedback.check()
            proposals.append(self._proposal(room_id, trace, options))
            feedback.progress((k + 1) / len(traces))
        return proposals

    def _proposal(self, room_id: str, trace: Trace, options: RoomOptions) -> Proposal:
        fit = fit_room_shape(trace.points, options.threshold)
        constraint = RoomShape(
            PENDING,
            room_id,
            str(trace.door),
            fit.shape,
            tuple((float(x), float(y)) for x, y in fit.ring),
            (float(trace.points[0][0]), float(trace.points[0][1])),
            float(options.inset_m),
            float(fit.angle_deg),
            (float(fit.center[0]), float(fit.center[1])) if fit.center else None,
            float(fit.radius) if fit.radius is not None else None,
        )
        return self.propose(
            "shape",
            (room_id,),
            (
                f"Room {room_id} is a {fit.shape} (fills {100 * fit.r_rec:.0f}% of its "
                f"bounding rectangle, {100 * fit.r_cir:.0f}% of its circle); placed at "
                f"door {trace.door}"
            ),
            shape_confidence(fit),
            constraint,
            label=f"reshape {room_id} as a {fit.shape}",
            geometry=Polygon(fit.ring),
            evidence={"shape": fit.shape, "r_rec": fit.r_rec, "r_cir": fit.r_cir},
        )
