"""Cue 3, room shapes (paper section IV-C): rectangles, circles or polygons fitted to
room traces, each placed at its door.

A proposal's constraint holds the fitted outline in the walk's frame; the plan places
it at the door's solved position, turned with the door's wall
(:func:`floored.structure.rooms.place_room`), and then arranges all rooms as a set so
that none overlaps another or a hallway (:mod:`floored.structure.room_set`).
"""

from __future__ import annotations

from typing import Any

from shapely.geometry import Polygon

from floored.adjust.constraints import RoomShape
from floored.adjust.engine import ConstraintCommand
from floored.cues import Cue, Feedback, Param, Proposal
from floored.mapping.uncorrected import room_walks
from floored.model import Document, Trace
from floored.structure.shapes import fit_room_shape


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
    params = (
        Param(
            "threshold",
            "float",
            0.9,
            "area ratio above which a room is a rectangle (or circle)",
            minimum=0.5,
            maximum=1.0,
        ),
        Param(
            "inset_m",
            "float",
            0.4,
            "how far inside the walls people walk: the outline "
            "is grown by this much (0: the paper's outline as walked)",
            minimum=0.0,
            maximum=2.0,
            unit="m",
        ),
    )

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        known = {lm.id for lm in doc.landmarks}
        traces = {r: t for r, t in room_walks(doc).items() if t.door in known}
        proposals = []
        for k, (room_id, trace) in enumerate(sorted(traces.items())):
            feedback.check()
            proposals.append(self._proposal(room_id, trace, params))
            feedback.progress((k + 1) / len(traces))
        return proposals

    def _proposal(self, room_id: str, trace: Trace, params: dict[str, Any]) -> Proposal:
        fit = fit_room_shape(trace.points, params["threshold"])
        key = f"{self.id}:shape:{room_id}"
        c = RoomShape(
            key,
            room_id,
            str(trace.door),
            fit.shape,
            tuple((float(x), float(y)) for x, y in fit.ring),
            (float(trace.points[0][0]), float(trace.points[0][1])),
            float(params["inset_m"]),
            float(fit.angle_deg),
            (float(fit.center[0]), float(fit.center[1])) if fit.center else None,
            float(fit.radius) if fit.radius is not None else None,
        )
        return Proposal(
            cue=self.id,
            code="shape",
            kind="room",
            objects=(room_id,),
            message=(
                f"Room {room_id} is a {fit.shape} (fills {100 * fit.r_rec:.0f}% of its "
                f"bounding rectangle, {100 * fit.r_cir:.0f}% of its circle); placed at "
                f"door {trace.door}"
            ),
            confidence=float(max(fit.r_rec, fit.r_cir)),
            fix=lambda: ConstraintCommand(f"reshape {room_id} as a {fit.shape}", [c]),
            geometry=Polygon(fit.ring),
            evidence={"shape": fit.shape, "r_rec": fit.r_rec, "r_cir": fit.r_cir},
        )
