"""The structure-cue plugin API, version 2: Cue, options, Proposal, Feedback.

A cue is shaped like a QGIS Processing algorithm: a stable id apart from its display
name, typed options (a frozen dataclass of :func:`option` fields), and one
``run(doc, options, feedback)`` returning proposals made with :meth:`Cue.propose`.
A proposal is shaped like a JOSM validator error: what was found, on which objects,
where to highlight, how sure, and a lazy fix that returns an undoable command.
The geometry a cue needs comes from :mod:`floored.cues.toolkit`.
"""

from floored.cues.api import (
    API_VERSION,
    Canceled,
    Cue,
    Feedback,
    Proposal,
)
from floored.cues.options import CueOptions, Degrees, OptionSpec, option
from floored.cues.v1 import Param

__all__ = [
    "API_VERSION",
    "Canceled",
    "Cue",
    "CueOptions",
    "Degrees",
    "Feedback",
    "OptionSpec",
    "Param",
    "Proposal",
    "option",
]
