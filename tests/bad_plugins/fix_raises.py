"""A cue whose proposal's fix raises when called."""

from floored.cues import Cue, Proposal


def _boom():
    raise RuntimeError("no command today")


class FixRaises(Cue):
    id = "fix-raises"
    name = "Fix raises"

    def run(self, doc, params, feedback):
        return [Proposal(self.id, "x", "wall", ("L1",), "a fix that raises", 0.9, _boom)]
