"""A good API-2 cue, listed from its manifest and imported only when it runs."""

from dataclasses import dataclass

from floored.cues import Cue, CueOptions, Degrees, option


@dataclass(frozen=True)
class LazyOptions(CueOptions):
    reach_m: float = option(2.0, "how far to look", unit="m", min=0.0, max=10.0)
    turn_deg: Degrees = option(45.0, "an angle", min=0.0, max=90.0)


class LazyCue(Cue):
    id = "lazy"
    name = "Lazy"
    version = "1.0"
    order = 50
    description = "Listed without being imported."
    Options = LazyOptions

    def run(self, doc, options, feedback):
        return []
