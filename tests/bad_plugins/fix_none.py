"""A cue whose proposal's fix returns None instead of a command."""

from floored.cues import Cue, Proposal


class FixNone(Cue):
    id = "fix-none"
    name = "Fix returns None"

    def run(self, doc, params, feedback):
        return [Proposal(self.id, "x", "wall", ("L1",), "a fix of nothing", 0.9, lambda: None)]
