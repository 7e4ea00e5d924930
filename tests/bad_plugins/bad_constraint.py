"""A cue whose fix is a constraint command holding something that is no constraint."""

from floored.adjust.engine import ConstraintCommand
from floored.cues import Cue, Proposal


class BadConstraint(Cue):
    id = "bad-constraint"
    name = "Constraint that is garbage"

    def run(self, doc, params, feedback):
        return [
            Proposal(
                self.id,
                "x",
                "wall",
                ("L1",),
                "a constraint that is a string",
                0.9,
                lambda: ConstraintCommand("garbage", ["not a constraint"]),
            )
        ]
