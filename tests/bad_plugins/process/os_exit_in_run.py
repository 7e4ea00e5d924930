"""A cue whose run ends the process it runs in with os._exit(0) (no exception, no
clean-up): only a child process contains it."""

import os

from floored.cues import Cue


class OsExitInRun(Cue):
    id = "os-exit"
    name = "os._exit in run"

    def run(self, doc, params, feedback):
        os._exit(0)
