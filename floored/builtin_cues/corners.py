"""Cue 2, right-angle corners (paper section IV-B): hallways that meet at nearly 90
degrees are made to meet at exactly 90.

Corners are the junctions of the hallway network (:func:`toolkit.network_of`), with
the angle between the two segments' walked directions; within ``tolerance_deg`` of 90 a
proposal (:func:`toolkit.propose_corner`; its confidence is
:func:`toolkit.corner_confidence`). Accepting one adds an angle constraint to the global
adjustment, which turns the hallways (and everything bound to them) as little as it
can: there is no pivot on the longest hallway, a loop of squared corners closes, and
the order of accepting does not matter. The constraint waits until both hallways are
accepted as straight.

Choice beyond the paper: the default tolerance is 10 degrees, not the paper's 5. In the
paper a corner squared by mistake turns everything beyond it; here the adjustment is
robust and holds every hallway to its walls and walks, and the simulated inputs have
turns 5-6 degrees off (a bad gyroscope turn) that 5 degrees would leave skewed.
"""

from __future__ import annotations

from dataclasses import dataclass

from floored.cues import Cue, CueOptions, Degrees, Feedback, Proposal, option
from floored.cues.toolkit import (
    junctions_near,
    network_of,
    propose_corner,
)
from floored.model import Document

RIGHT_ANGLE_DEG = 90.0


@dataclass(frozen=True)
class CornerOptions(CueOptions):
    """Options of the right-angle corners cue."""

    tolerance_deg: Degrees = option(
        10.0, "how far from 90 degrees a right angle may be", min=0.0, max=45.0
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
    Options = CornerOptions

    def run(self, doc: Document, options: CornerOptions, feedback: Feedback) -> list[Proposal]:
        net = network_of(doc)
        tol = options.tolerance_deg
        proposals = [
            propose_corner(self, "right-angle", net, j, RIGHT_ANGLE_DEG, tol)
            for j in junctions_near(net, RIGHT_ANGLE_DEG, tol)
        ]
        feedback.progress(1.0)
        return proposals
