"""Cue 3, room shapes (paper section IV-C): rectangles, circles or polygons fitted to
room traces, each placed at its door."""

from __future__ import annotations

from typing import Any

import numpy as np

from floored.commands import MapCommand
from floored.cues import Cue, Feedback, Param, Proposal
from floored.geometry import hallway_polygon, room_polygon, union
from floored.mapping import current_map
from floored.model import Document, FloorMap, Trace
from floored.structure.lines import angle_diff_pi
from floored.structure.rooms import Placement, place_room
from floored.structure.shapes import fit_room_shape


class RoomShapes(Cue):
    """Room shape detection, reshaping and arrangement."""

    id = "rooms"
    name = "Room shapes"
    version = "1.0"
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
        plan = current_map(doc)
        estimates = {e.id: e for e in plan.landmarks}
        traces: dict[str, Trace] = {}
        for t in doc.traces:
            if (
                t.kind == "room"
                and t.room
                and (t.room not in traces or len(t.points) > len(traces[t.room].points))
            ):
                traces[t.room] = t
        hallways = union(hallway_polygon(h) for h in plan.hallways)
        proposals = []
        for k, (room_id, trace) in enumerate(sorted(traces.items())):
            feedback.check()
            door = estimates.get(trace.door or "")
            if door is None:
                continue
            fit = fit_room_shape(trace.points, params["threshold"])
            others = union(room_polygon(r) for r in plan.rooms if r.id != room_id)
            raw_phi = doc.landmark(door.id).samples.best()[2]
            placement = place_room(
                room_id,
                trace.door,
                fit,
                trace.points[0],
                np.array([door.x, door.y]),
                float(angle_diff_pi(door.phi, raw_phi)),
                door.phi,
                hallways,
                others,
                params["inset_m"],
            )
            proposals.append(
                self._proposal(room_id, trace, fit.shape, fit.r_rec, fit.r_cir, placement)
            )
            feedback.progress((k + 1) / len(traces))
        return proposals

    def _proposal(
        self,
        room_id: str,
        trace: Trace,
        shape: str,
        r_rec: float,
        r_cir: float,
        placement: Placement,
    ) -> Proposal:
        room = placement.room

        def fix() -> MapCommand:
            def edit(plan: FloorMap) -> None:
                plan.rooms = [r for r in plan.rooms if r.id != room_id] + [room]

            return MapCommand(f"reshape {room_id} as a {shape}", edit)

        return Proposal(
            cue=self.id,
            code="shape",
            kind="room",
            objects=(room_id,),
            message=(
                f"Room {room_id} is a {shape} (fills {100 * r_rec:.0f}% of its "
                f"bounding rectangle, {100 * r_cir:.0f}% of its circle); placed at "
                f"door {trace.door}, turned {placement.rotation_deg:+.1f} deg"
            ),
            confidence=float(max(r_rec, r_cir)),
            fix=fix,
            geometry=room_polygon(room),
            evidence={
                "shape": shape,
                "r_rec": r_rec,
                "r_cir": r_cir,
                "rotation_deg": placement.rotation_deg,
                "overlap_m2": placement.overlap_m2,
            },
        )
