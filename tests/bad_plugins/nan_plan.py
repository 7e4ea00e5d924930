"""Two cues whose fixes leave garbage plans: NaN coordinates, and a string for a plan."""

from floored.commands import Command, MapCommand
from floored.cues import Cue, Proposal


def _nan_walls(plan):
    for wall in plan.walls:
        wall.a = (float("nan"), wall.a[1])


class NanPlan(Cue):
    id = "nan-plan"
    name = "Puts NaN into the plan"

    def run(self, doc, params, feedback):
        fix = lambda: MapCommand("NaN walls", _nan_walls)  # noqa: E731
        return [Proposal(self.id, "x", "wall", ("L1",), "NaN", 0.9, fix)]


class _StringPlan(Command):
    text = "a string for a plan"

    def do(self, doc):
        self._before, doc.map = doc.map, "HIJACKED"

    def undo(self, doc):
        doc.map = self._before


class StringPlan(Cue):
    id = "string-plan"
    name = "Replaces the plan with a string"

    def run(self, doc, params, feedback):
        return [Proposal(self.id, "x", "wall", ("L1",), "a string", 0.9, _StringPlan)]
