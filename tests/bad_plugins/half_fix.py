"""A cue whose fix changes the plan (drops every wall) and then raises."""

from floored.commands import Command
from floored.cues import Cue, Proposal
from floored.mapping import current_map


class _DropWallsThenFail(Command):
    text = "drop every wall, then fail"

    def do(self, doc):
        doc.map = current_map(doc).clone()
        doc.map.walls.clear()
        raise RuntimeError("failed halfway")

    def undo(self, doc):
        pass


class HalfFix(Cue):
    id = "half-fix"
    name = "Fix fails halfway"

    def run(self, doc, params, feedback):
        return [Proposal(self.id, "x", "wall", ("L1",), "half a fix", 0.9, _DropWallsThenFail)]
