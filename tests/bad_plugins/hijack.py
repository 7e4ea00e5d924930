"""A cue that changes the document inside run: no landmarks, and a new name."""

from floored.cues import Cue


class Hijack(Cue):
    id = "hijack"
    name = "Changes the document in run"

    def run(self, doc, params, feedback):
        doc.landmarks.clear()
        doc.name = "HIJACKED"
        return []
