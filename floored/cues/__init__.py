"""The structure-cue plugin API (versioned): Cue, Param, Proposal, Feedback.

A cue is shaped like a QGIS Processing algorithm: a stable id apart from its display
name, declared parameters, and one ``run(doc, params, feedback)`` returning proposals.
A proposal is shaped like a JOSM validator error: what was found, on which objects,
where to highlight, how sure, and a lazy fix that returns an undoable command.
"""

from floored.cues.api import (
    API_VERSION,
    Canceled,
    Cue,
    Feedback,
    Param,
    Proposal,
)

__all__ = ["API_VERSION", "Canceled", "Cue", "Feedback", "Param", "Proposal"]
