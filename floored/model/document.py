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
        """The landmark with this id (KeyError when there is none).

        Looked up in an index that is rebuilt whenever the landmark list is not the one it
        was built from (another list, another length, or an entry whose id changed), so
        the cues' many look-ups on floors of thousands of landmarks stay cheap.
        """
        index = self.__dict__.get("_index")
        lm = (
            index[1].get(landmark_id)
            if index and index[0] == (id(self.landmarks), len(self.landmarks))
            else None
        )
        if lm is None or lm.id != landmark_id:
            index = ((id(self.landmarks), len(self.landmarks)), self.landmark_index())
            self.__dict__["_index"] = index
            lm = index[1].get(landmark_id)
        if lm is None:
            raise KeyError(landmark_id)
        return lm

    def landmark_index(self) -> dict[str, Landmark]:
        """Landmarks by id."""
        return {lm.id: lm for lm in self.landmarks}
