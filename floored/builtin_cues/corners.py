"""Cue 2, right-angle corners (paper section IV-B): square the hallways that meet at
nearly 90 degrees onto the axes of the longest hallway."""

from __future__ import annotations

from typing import Any

from shapely.geometry import Point

from floored.commands import MapCommand
from floored.cues import Cue, Feedback, Param, Proposal
from floored.mapping import current_map
from floored.model import Corner, Document, FloorMap
from floored.structure.corners import CornerFit, find_corners, square_accepted
from floored.structure.plan_edits import fresh_id


class RightAngleCorners(Cue):
    """Right-angle corners under the Manhattan-world assumption."""

    id = "corners"
    name = "Right-angle corners"
    version = "1.0"
    order = 20
    description = (
        "Finds where straight hallways meet; a corner within the tolerance of "
        "90 degrees is squared by turning the hallways beyond it (with their "
        "landmarks and rooms) about the corner onto the longest hallway's axes."
    )
    params = (
        Param(
            "tolerance_deg",
            "float",
            5.0,
            "how far from 90 degrees a right angle may be",
            minimum=0.0,
            maximum=45.0,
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
        Param(
            "anchor",
            "choice",
            "shift",
            "after squaring, move the floor back onto its landmarks' earlier places by a "
            "shift (the longest hallway keeps its orientation) or a rigid motion",
            choices=("shift", "rigid"),
        ),
        Param(
            "axes",
            "choice",
            "longest",
            "the building's axes: the longest hallway's "
            "(the paper) or the length-weighted consensus of all hallways",
            choices=("longest", "consensus"),
        ),
    )

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        plan = current_map(doc)
        corners = find_corners(plan, reach=params["reach_m"])
        proposals = []
        for c in corners:
            off = abs(c.angle_deg - 90.0)
            if off > params["tolerance_deg"]:
                continue
            proposals.append(self._proposal(c, off, params))
        feedback.progress(1.0)
        return proposals

    def _proposal(self, c: CornerFit, off: float, params: dict[str, Any]) -> Proposal:
        reach, axes, anchor = params["reach_m"], params["axes"], params["anchor"]

        def fix() -> MapCommand:
            def edit(plan: FloorMap) -> None:
                record_corner(plan, c, "accepted")
                square_accepted(plan, reach, axes, anchor)

            return MapCommand(f"square the corner of {c.a} and {c.b}", edit)

        return Proposal(
            cue=self.id,
            code="right-angle",
            kind="corner",
            objects=c.key_ids,
            message=(
                f"Hallways {c.a} and {c.b} meet at {c.angle_deg:.1f} deg: a right "
                f"angle {off:.1f} deg off; square it"
            ),
            # Sure when near 90: 1 at 90 degrees, falling linearly to 0.5 at the tolerance.
            confidence=1.0 - 0.5 * off / max(params["tolerance_deg"], 1e-9),
            fix=fix,
            geometry=Point(c.point).buffer(1.0),
            evidence={"angle_deg": c.angle_deg, "hallways": list(c.key_ids)},
        )


def record_corner(plan: FloorMap, c: CornerFit, status: str) -> None:
    """Set (or add) the plan's corner between the two hallways."""
    for corner in plan.corners:
        if sorted(corner.hallways) == list(c.key_ids):
            corner.status, corner.angle_deg = status, c.angle_deg
            return
    plan.corners.append(
        Corner(
            id=fresh_id({k.id for k in plan.corners}, "C"),
            x=float(c.point[0]),
            y=float(c.point[1]),
            angle_deg=float(c.angle_deg),
            status=status,
            hallways=list(c.key_ids),
        )
    )
