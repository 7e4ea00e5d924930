"""The floored document: the crowdsourced data, the current plan, and the truth."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from floored.model.elements import FloorMap, Landmark, Trace, Truth

FORMAT_NAME = "floored"
FORMAT_VERSION = 1


@dataclass
class Document:
    """One floor, as in ``*.floored.json`` (FORMAT.md section 1).

    ``map`` is None for a raw crowdsourced input; ``extra`` holds top-level keys
    that floored does not understand, written back unchanged on save.
    """

    landmarks: list[Landmark] = field(default_factory=list)
    traces: list[Trace] = field(default_factory=list)
    name: str | None = None
    georef: dict[str, float] | None = None
    map: FloorMap | None = None
    truth: Truth | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def landmark(self, landmark_id: str) -> Landmark:
        """The landmark with this id (KeyError when there is none)."""
        for lm in self.landmarks:
            if lm.id == landmark_id:
                return lm
        raise KeyError(landmark_id)

    def landmark_index(self) -> dict[str, Landmark]:
        """Landmarks by id."""
        return {lm.id: lm for lm in self.landmarks}

    def room_ids(self) -> set[str]:
        """Every room id the document knows of: from doors, traces, the plan and the truth."""
        ids = {lm.room for lm in self.landmarks if lm.room}
        ids |= {t.room for t in self.traces if t.room}
        if self.map is not None:
            ids |= {r.id for r in self.map.rooms}
        if self.truth is not None:
            ids |= {r.id for r in self.truth.rooms}
        return ids
