"""The cue API, version 2. Plugins name the version they need in ``Cue.api_version``.

Compatibility promise: within one API version, names here and in
:mod:`floored.cues.toolkit` are only ever added to. Version-1 cues (``params`` tuples of
:class:`~floored.cues.v1.Param`, ``run(doc, params: dict, feedback)``) keep loading
through the adapter in :mod:`floored.cues.v1`.
"""

from __future__ import annotations

import dataclasses
import threading
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

from shapely.geometry.base import BaseGeometry

from floored.commands import Command
from floored.cues.options import CueOptions, OptionSpec, fill, specs_of
from floored.model import Document

API_VERSION = 2

SUPPORTED_API_VERSIONS = (1, 2)
"""Cue API versions this floored loads: 2 natively, 1 through :mod:`floored.cues.v1`."""

KIND_OF_CONSTRAINT = {
    "hallway": "hallway",
    "wall": "wall",
    "angle": "corner",
    "through": "hallway",
    "room": "room",
    "room_row": "room",
}
"""The proposal kind :meth:`Cue.propose` gives each kind of solver constraint."""


class Canceled(Exception):
    """Raised inside a cue (by :meth:`Feedback.check`) when the user cancelled the run."""


class Feedback:
    """Progress, messages and cancellation between a running cue and whoever runs it.

    Thread-safe: the editor runs cues off the GUI thread and cancels from it.
    """

    def __init__(
        self,
        on_progress: Callable[[float], None] | None = None,
        on_message: Callable[[str], None] | None = None,
    ):
        self._canceled = threading.Event()
        self._on_progress = on_progress
        self._on_message = on_message
        self.messages: list[str] = []

    @property
    def is_canceled(self) -> bool:
        """Whether the user asked the run to stop."""
        return self._canceled.is_set()

    def cancel(self) -> None:
        """Ask the run to stop at its next check."""
        self._canceled.set()

    def check(self) -> None:
        """Raise :class:`Canceled` if the run was cancelled."""
        if self._canceled.is_set():
            raise Canceled()

    def progress(self, fraction: float) -> None:
        """Report progress in [0, 1]."""
        if self._on_progress is not None:
            self._on_progress(min(1.0, max(0.0, float(fraction))))

    def info(self, message: str) -> None:
        """Report a message for a person."""
        self.messages.append(message)
        if self._on_message is not None:
            self._on_message(message)


def proposal_key(cue_id: str, code: str, objects: Sequence[str]) -> str:
    """The stable identity of a proposal: cue id, code and the sorted ids it touches."""
    return f"{cue_id}:{code}:{','.join(sorted(objects))}"


@dataclass
class Proposal:
    """One finding of a cue, for a person (or the default policy) to accept or reject.

    Cues make them with :meth:`Cue.propose`, which fills in the cue and the key."""

    cue: str
    code: str
    kind: str
    objects: tuple[str, ...]
    message: str
    confidence: float
    fix: Callable[[], Command]
    geometry: BaseGeometry | None = None
    evidence: dict[str, Any] = field(default_factory=dict)

    @property
    def key(self) -> str:
        """Stable identity across runs: cue id, code and the sorted ids it touches."""
        return proposal_key(self.cue, self.code, self.objects)


class Cue(ABC):
    """A structure cue. Subclass it, declare the class attributes and ``Options``,
    implement ``run``.

    A fresh instance is made for every run, so a cue may keep state on ``self``.
    """

    id: ClassVar[str]
    name: ClassVar[str]
    version: ClassVar[str] = "1.0"
    api_version: ClassVar[int] = API_VERSION
    order: ClassVar[int] = 100
    """Where the pipeline runs it: walls 10, corners 20, rooms 30, plugins 100 by default."""
    description: ClassVar[str] = ""
    Options: ClassVar[type[CueOptions]] = CueOptions
    """The cue's options: a frozen dataclass subclassing :class:`CueOptions`, each field
    declared with :func:`floored.cues.option`."""

    @classmethod
    def option_specs(cls) -> tuple[OptionSpec, ...]:
        """The cue's options as the form and ``--set`` see them (its own, then the
        common ``min_confidence``)."""
        return specs_of(cls.Options)

    @classmethod
    def options(cls, values: CueOptions | dict[str, Any] | None = None) -> CueOptions:
        """The filled options: the defaults overlaid with ``values``, each checked."""
        return fill(cls.Options, values, cls.id)

    @abstractmethod
    def run(self, doc: Document, options: Any, feedback: Feedback) -> list[Proposal]:
        """Find this cue's structure in ``doc`` and propose fixes. Must not change ``doc``:
        it is a snapshot, and a cue that changes it has its proposals refused
        (:mod:`floored.cues.contain`). ``options`` is a filled instance of ``Options``."""

    def accepts(self, proposal: Proposal, options: Any) -> bool:
        """The default policy of a headless run: sure enough."""
        return proposal.confidence >= options.min_confidence

    def key(self, code: str, objects: Sequence[str]) -> str:
        """The stable key of this cue's proposal ``code`` on ``objects``."""
        return proposal_key(self.id, code, objects)

    def propose(
        self,
        code: str,
        objects: Sequence[str],
        message: str,
        confidence: float,
        constraint: Any = None,
        *,
        kind: str | None = None,
        label: str | None = None,
        fix: Callable[[], Command] | None = None,
        geometry: BaseGeometry | None = None,
        evidence: dict[str, Any] | None = None,
    ) -> Proposal:
        """A proposal of this cue, with its identity and stable key filled in.

        ``constraint`` is a solver constraint (:mod:`floored.cues.toolkit`: Angle,
        WallLine, ...) or a list of them, built with any key (``toolkit.PENDING``):
        its key is set to the proposal's, and accepting it adds it to the global
        adjustment. ``kind`` defaults to the constraint's (hallway, wall, corner,
        room); ``label`` names the undo step. A cue whose fix is not a constraint
        passes ``fix`` (a callable returning a floored Command) instead.
        """
        objects = tuple(objects)
        key = self.key(code, objects)
        if constraint is not None:
            if fix is not None:
                raise TypeError("propose() takes a constraint or a fix, not both")
            many = list(constraint) if isinstance(constraint, list | tuple) else [constraint]
            keyed = [dataclasses.replace(c, key=key) for c in many]
            kind = kind or KIND_OF_CONSTRAINT.get(getattr(keyed[0], "kind", ""), "structure")
            text = label or f"{self.name}: {message}"
            fix = _constraint_fix(text, keyed)
        if fix is None:
            raise TypeError("propose() needs a constraint or a fix")
        return Proposal(
            cue=self.id,
            code=code,
            kind=kind or code,
            objects=objects,
            message=message,
            confidence=float(confidence),
            fix=fix,
            geometry=geometry,
            evidence=dict(evidence or {}),
        )


def _constraint_fix(text: str, constraints: list[Any]) -> Callable[[], Command]:
    """A proposal's fix that adds ``constraints`` to the adjustment when accepted."""

    def fix() -> Command:
        from floored.adjust.engine import ConstraintCommand

        return ConstraintCommand(text, constraints)

    return fix
