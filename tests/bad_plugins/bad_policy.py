"""A cue whose default policy (accepts) raises."""

from floored.commands import MapCommand
from floored.cues import Cue, Proposal


class BadPolicy(Cue):
    id = "bad-policy"
    name = "Policy raises"

    def run(self, doc, params, feedback):
        fix = lambda: MapCommand("nothing", lambda plan: None)  # noqa: E731
        return [Proposal(self.id, "x", "wall", ("L1",), "fine", 0.9, fix)]

    def accepts(self, proposal, params):
        raise KeyError("min_confidence_typo")
