"""A cue whose module needs a dependency that is not installed: importing it raises
ModuleNotFoundError, which happens only when the cue first runs."""

from dataclasses import dataclass

import floored_test_dependency_not_installed  # noqa: F401 - the failure under test

from floored.cues import Cue, CueOptions, option


@dataclass(frozen=True)
class FailsOptions(CueOptions):
    reach_m: float = option(2.0, "how far to look", unit="m", min=0.0, max=10.0)


class FailsAtImport(Cue):
    id = "fails-at-import"
    name = "Fails at import"
    version = "1.0"
    order = 40
    description = "Listed from its manifest; its module cannot be imported."
    Options = FailsOptions

    def run(self, doc, options, feedback):
        return []
