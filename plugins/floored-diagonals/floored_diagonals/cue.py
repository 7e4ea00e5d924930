"""Diagonal corners: hallways that meet at nearly 45 degrees are made to meet at exactly
45.

Why: floored's built-in ``corners`` cue assumes a Manhattan world and squares only the
junctions near 90 degrees. Real buildings also have 45-degree wings and chamfered
corridors (the case ArcGIS's "right angles and diagonals" regularisation covers).
Left alone, such a corner keeps the heading error of the walks that mapped it.

How: with floored's plugin toolkit (:mod:`floored.cues.toolkit`, the versioned surface
for cues), like the built-in cues. The junctions come from the document's hallway
network (``toolkit.network_of``), built from the walks. Each junction's ``angle_deg``
is the angle between the two segments' lines, in (0, 90], so an arm turn of 45 or 135
degrees is the same 45-degree junction (``toolkit.junctions_near``). A junction within
``tolerance_deg`` of 45 becomes a proposal whose fix adds an angle constraint
(``toolkit.propose_corner``, with the confidence every corner cue shares,
``toolkit.corner_confidence``). Accepting it does not edit the plan: the plan is solved
again from every accepted constraint. The hallways (and the landmarks, walls and rooms
bound to them) turn as little as they can, whatever the order of acceptance. Like a
right angle, the constraint takes effect once both hallways are accepted as straight
(the ``walls`` cue).

Junctions near 90 degrees are the built-in cue's business; they are never within the
tolerance (at most 20 degrees) of 45.
"""

from __future__ import annotations

from dataclasses import dataclass

from floored.cues import API_VERSION, Cue, CueOptions, Degrees, Feedback, Proposal, option
from floored.cues.toolkit import (
    junctions_near,
    network_of,
    propose_corner,
)
from floored.model import Document

DIAGONAL_DEG = 45.0
"""The angle between two hallways' lines that this cue makes exact (arms at 45 or 135)."""


@dataclass(frozen=True)
class DiagonalOptions(CueOptions):
    """Options of the diagonal corners cue."""

    tolerance_deg: Degrees = option(
        5.0, "how far from 45 degrees a diagonal corner may be", min=0.0, max=20.0
    )


class DiagonalCorners(Cue):
    """45-degree corners between straight hallways."""

    id = "diagonals"
    name = "Diagonal corners"
    version = "2.1"
    api_version = API_VERSION
    order = 25  # after the right-angle corners (20), before the rooms (30)
    description = (
        "Finds where walked hallways meet at nearly 45 degrees (arms at 45 or 135) and "
        "makes the angle exact: a 45-degree constraint of the global adjustment. "
        "Right angles are left to the corners cue."
    )
    Options = DiagonalOptions

    def run(self, doc: Document, options: DiagonalOptions, feedback: Feedback) -> list[Proposal]:
        net = network_of(doc)
        near = list(junctions_near(net, DIAGONAL_DEG, options.tolerance_deg))
        proposals = []
        for i, j in enumerate(near):
            feedback.check()
            feedback.progress(i / len(near))
            proposals.append(
                propose_corner(self, "diagonal", net, j, DIAGONAL_DEG, options.tolerance_deg)
            )
        feedback.progress(1.0)
        return proposals
