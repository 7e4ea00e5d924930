"""A cue whose run raises."""

from floored.cues import Cue


class RaisesInRun(Cue):
    id = "raises"
    name = "Raises in run"

    def run(self, doc, params, feedback):
        raise ValueError("the cue fell over")
