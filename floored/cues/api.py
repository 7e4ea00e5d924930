"""The cue API, version 1. Plugins name the version they need in ``Cue.api_version``.

Compatibility promise: within one API version, names here are only ever added to.
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

from shapely.geometry.base import BaseGeometry

from floored.commands import Command
from floored.errors import InputError
from floored.model import Document

API_VERSION = 1

PARAM_TYPES = ("float", "int", "bool", "choice")


@dataclass(frozen=True)
class Param:
    """A declared cue parameter; the editor builds its form from these, the CLI's --set
    parses them, and plugin authors write no widgets."""

    name: str
    type: str
    default: Any
    help: str
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] = ()
    unit: str = ""

    def coerce(self, value: Any, where: str = "") -> Any:
        """``value`` (a string from the command line, or a Python value) checked and typed."""
        where = where or self.name
        try:
            if self.type == "bool":
                if isinstance(value, str):
                    if value.lower() not in ("1", "0", "true", "false", "yes", "no", "on", "off"):
                        raise ValueError(value)
                    out: Any = value.lower() in ("1", "true", "yes", "on")
                else:
                    out = bool(value)
            elif self.type == "int":
                out = int(value)
            elif self.type == "float":
                out = float(value)
            else:
                out = str(value)
        except (TypeError, ValueError):
            raise InputError(f"expected a {self.type}, got {value!r}", where=where) from None
        if self.type == "choice" and out not in self.choices:
            raise InputError(f"expected one of {', '.join(self.choices)}, got {out!r}", where=where)
        if self.type in ("int", "float"):
            if out != out:  # NaN
                raise InputError("not a number", where=where)
            if self.minimum is not None and out < self.minimum:
                raise InputError(f"must be >= {self.minimum}", where=where)
            if self.maximum is not None and out > self.maximum:
                raise InputError(f"must be <= {self.maximum}", where=where)
        return out


MIN_CONFIDENCE = Param(
    "min_confidence",
    "float",
    0.5,
    "the default policy accepts proposals at least this sure",
    minimum=0.0,
    maximum=1.0,
)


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


@dataclass
class Proposal:
    """One finding of a cue, for a person (or the default policy) to accept or reject."""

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
        return f"{self.cue}:{self.code}:{','.join(sorted(self.objects))}"


class Cue(ABC):
    """A structure cue. Subclass it, declare the class attributes, implement ``run``.

    A fresh instance is made for every run, so a cue may keep state on ``self``.
    """

    id: ClassVar[str]
    name: ClassVar[str]
    version: ClassVar[str] = "1.0"
    api_version: ClassVar[int] = API_VERSION
    order: ClassVar[int] = 100
    """Where the pipeline runs it: walls 10, corners 20, rooms 30, plugins 100 by default."""
    description: ClassVar[str] = ""
    params: ClassVar[tuple[Param, ...]] = ()

    @classmethod
    def all_params(cls) -> tuple[Param, ...]:
        """The cue's own parameters and the common ``min_confidence``."""
        own = tuple(cls.params)
        return own if any(p.name == MIN_CONFIDENCE.name for p in own) else (*own, MIN_CONFIDENCE)

    @classmethod
    def resolve_params(cls, values: dict[str, Any] | None = None) -> dict[str, Any]:
        """Defaults overlaid with ``values``, each checked against its declaration."""
        declared = {p.name: p for p in cls.all_params()}
        out = {name: p.default for name, p in declared.items()}
        for name, value in (values or {}).items():
            if name not in declared:
                known = ", ".join(sorted(declared))
                raise InputError(f"unknown parameter (known: {known})", where=f"{cls.id}.{name}")
            out[name] = declared[name].coerce(value, where=f"{cls.id}.{name}")
        return out

    @abstractmethod
    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        """Find this cue's structure in ``doc`` and propose fixes. Must not change ``doc``:
        it is a snapshot, and a cue that changes it has its proposals refused
        (:mod:`floored.cues.contain`)."""

    def accepts(self, proposal: Proposal, params: dict[str, Any]) -> bool:
        """The default policy of a headless run: sure enough."""
        return proposal.confidence >= params[MIN_CONFIDENCE.name]
