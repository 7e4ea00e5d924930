"""An API-2 cue whose option has a type no widget shows (a list): a declaration error,
recorded at discovery, that leaves the other plugins loading."""

from dataclasses import dataclass

from floored.cues import Cue, CueOptions, option


@dataclass(frozen=True)
class BadOptions(CueOptions):
    ids: list = option((), "a list is not an option kind")


class BadOptionType(Cue):
    id = "bad-option-type"
    name = "Option of a wrong type"
    Options = BadOptions

    def run(self, doc, options, feedback):
        return []
