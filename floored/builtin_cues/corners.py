"""Cue 2, right-angle corners (paper section IV-B): hallways that meet at nearly 90
degrees are made to meet at exactly 90.

Corners are the junctions of the hallway network (:mod:`floored.adjust.network`), with
the angle between the two segments' walked directions; within ``tolerance_deg`` of 90 a
proposal. Accepting one adds an angle constraint to the global adjustment, which turns
the hallways (and everything bound to them) as little as it can: there is no pivot on
the longest hallway, a loop of squared corners closes, and the order of accepting does
not matter. The constraint waits until both hallways are accepted as straight.

Choice beyond the paper: the default tolerance is 10 degrees, not the paper's 5. In the
paper a corner squared by mistake turns everything beyond it; here the adjustment is
robust and holds every hallway to its walls and walks, and the simulated inputs have
turns 5-6 degrees off (a bad gyroscope turn) that 5 degrees would leave skewed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from shapely.geometry import Point

from floored.adjust.constraints import Angle
from floored.adjust.engine import ConstraintCommand, network_of
from floored.adjust.network import HallwayNetwork, Junction
from floored.cues import Cue, Feedback, Param, Proposal
from floored.model import Document


def turn_to(net: HallwayNetwork, j: Junction, angle_deg: float) -> float:
    """The signed turn from segment a to b (orientation of b minus a, mod 180) nearest
    to the input's that makes their lines meet at ``angle_deg``."""
    a, b = net.segment(j.segments[0]), net.segment(j.segments[1])
    diff = float(np.degrees(np.mod(b.phi - a.phi + np.pi / 2, np.pi) - np.pi / 2))
    candidates = [angle_deg, -angle_deg, 180.0 - angle_deg, angle_deg - 180.0]
    return min(candidates, key=lambda t: abs(diff - t))


def angle_proposal(
    cue: Cue, code: str, net: HallwayNetwork, j: Junction, target: float, tolerance: float
) -> Proposal:
    """A proposal that junction ``j`` meets at ``target`` degrees (confidence 1 at the
    target, falling linearly to 0.5 at the tolerance)."""
    a, b = j.segments
    off = abs(j.angle_deg - (target if target <= 90 else 180 - target))
    key = f"{cue.id}:{code}:{','.join(sorted((a, b)))}"
    c = Angle(
        key, a, b, float(target), turn_to(net, j, target), (float(j.point[0]), float(j.point[1]))
    )
    return Proposal(
        cue=cue.id,
        code=code,
        kind="corner",
        objects=(a, b),
        message=(
            f"Hallways {a} and {b} meet at {j.angle_deg:.1f} deg ({j.kind} junction): "
            f"{off:.1f} deg off {target:.0f}; make it exact"
        ),
        confidence=1.0 - 0.5 * off / max(tolerance, 1e-9),
        fix=lambda: ConstraintCommand(f"corner of {a} and {b} at {target:.0f} deg", [c]),
        geometry=Point(j.point).buffer(1.0),
        evidence={"angle_deg": j.angle_deg, "junction": j.kind, "hallways": [a, b]},
    )


class RightAngleCorners(Cue):
    """Right-angle corners under the Manhattan-world assumption."""

    id = "corners"
    name = "Right-angle corners"
    version = "2.0"
    order = 20
    description = (
        "Finds where walked hallways meet; a junction within the tolerance of 90 "
        "degrees becomes a right-angle constraint of the global adjustment."
    )
    params = (
        Param(
            "tolerance_deg",
            "float",
            10.0,
            "how far from 90 degrees a right angle may be",
            minimum=0.0,
            maximum=45.0,
            unit="deg",
        ),
    )

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        net = network_of(doc)
        tol = params["tolerance_deg"]
        proposals = [
            angle_proposal(self, "right-angle", net, j, 90.0, tol)
            for j in net.junctions
            if abs(j.angle_deg - 90.0) <= tol
        ]
        feedback.progress(1.0)
        return proposals
