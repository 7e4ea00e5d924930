"""A cue that calls sys.exit(0) in run."""

import sys

from floored.cues import Cue


class ExitInRun(Cue):
    id = "exit-in-run"
    name = "Exits in run"

    def run(self, doc, params, feedback):
        sys.exit(0)
