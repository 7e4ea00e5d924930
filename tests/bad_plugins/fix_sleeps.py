"""A cue whose fix never finishes: its plan edit sleeps for a day."""

import time

from floored.commands import MapCommand
from floored.cues import Cue, Proposal


def _sleep(plan):
    plan.walls.clear()
    time.sleep(86400)


class FixSleeps(Cue):
    id = "fix-sleeps"
    name = "Fix sleeps"

    def run(self, doc, params, feedback):
        fix = lambda: MapCommand("sleep", _sleep)  # noqa: E731
        return [Proposal(self.id, "x", "wall", ("L1",), "a fix that hangs", 0.9, fix)]
