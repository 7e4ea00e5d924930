"""A cue whose run never returns (it sleeps for a day, ignoring its feedback)."""

import time

from floored.cues import Cue


class SleepsInRun(Cue):
    id = "sleeper"
    name = "Sleeps in run"

    def run(self, doc, params, feedback):
        time.sleep(86400)
        return []
