"""A cue whose run returns a dict instead of a list of proposals."""

from floored.cues import Cue


class ReturnsWrongType(Cue):
    id = "wrong-type"
    name = "Returns a dict"

    def run(self, doc, params, feedback):
        return {"proposals": "none"}
