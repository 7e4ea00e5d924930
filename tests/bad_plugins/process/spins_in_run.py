"""A cue that spins in pure Python for ever, ignoring its feedback: a thread would be
abandoned but keep a core busy; its process is killed at the time limit."""

from floored.cues import Cue


class SpinsInRun(Cue):
    id = "spinner"
    name = "Spins in run"

    def run(self, doc, params, feedback):
        while True:
            pass
