"""Undoable edits of a document and the history that runs them (no Qt).

As in JOSM's UndoRedoHandler, every change to a document is a :class:`Command` with
``do`` and ``undo``. The editor wraps :class:`History` in a thin QUndoStack adapter;
the command line and the pipeline use it bare.

Most edits change the floor plan, which is small next to the particle samples, so
:class:`MapCommand` keeps a copy of the plan from before and restores it on undo: undo
is exact by construction, and an edit is written as a plain function on a plan.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable

from floored.mapping import build_uncorrected_map
from floored.model import Document, FloorMap


class Command(ABC):
    """One undoable change of a document."""

    text: str = "edit"

    @abstractmethod
    def do(self, doc: Document) -> None:
        """Apply the change."""

    @abstractmethod
    def undo(self, doc: Document) -> None:
        """Take the change back exactly."""


class MapCommand(Command):
    """A change of the floor plan, made by ``edit(plan)`` on a copy of it.

    A raw input has no plan yet: the first edit starts from the uncorrected map.
    """

    def __init__(self, text: str, edit: Callable[[FloorMap], None]):
        self.text = text
        self._edit = edit
        self._before: FloorMap | None = None
        self._after: FloorMap | None = None

    def do(self, doc: Document) -> None:
        if self._after is not None:  # redo: the same result as the first time
            self._before, doc.map = doc.map, self._after.clone()
            return
        self._before = doc.map
        plan = doc.map.clone() if doc.map is not None else build_uncorrected_map(doc)
        self._edit(plan)
        self._after = plan.clone()
        doc.map = plan

    def undo(self, doc: Document) -> None:
        doc.map = self._before

    def replay(self, plan: FloorMap) -> None:
        """Make the same edit on another plan (one solved anew: see
        :class:`floored.adjust.engine.ConstraintCommand`); raises when what it edits is
        not there."""
        self._edit(plan)


class RejectCommand(Command):
    """Remember that a proposal was rejected, so that no later run proposes it again."""

    def __init__(self, key: str, text: str = ""):
        self.key = key
        self.text = text or f"reject {key}"

    def do(self, doc: Document) -> None:
        rejected = doc.extra.setdefault("review", {}).setdefault("rejected", [])
        if self.key not in rejected:
            rejected.append(self.key)

    def undo(self, doc: Document) -> None:
        review = doc.extra.get("review", {})
        rejected = review.get("rejected", [])
        if self.key in rejected:
            rejected.remove(self.key)
        if not rejected:
            review.pop("rejected", None)
        if not review:
            doc.extra.pop("review", None)


class MacroCommand(Command):
    """Several commands done and undone as one (e.g. 'accept all')."""

    def __init__(self, text: str, commands: list[Command]):
        self.text = text
        self.commands = commands

    def do(self, doc: Document) -> None:
        for c in self.commands:
            c.do(doc)

    def undo(self, doc: Document) -> None:
        for c in reversed(self.commands):
            c.undo(doc)

    def keep_edits(self, edits: list[MapCommand]) -> None:
        """Pass the edits done before this step on to the steps in it that solve the
        plan anew, each also given the edits made by the steps before it here."""
        for k, c in enumerate(self.commands):
            keep = getattr(c, "keep_edits", None)
            if callable(keep):
                keep(edits + map_edits(self.commands[:k]))


def rejected_keys(doc: Document) -> set[str]:
    """Keys of the proposals a person rejected in this document."""
    review = doc.extra.get("review")
    if not isinstance(review, dict) or not isinstance(review.get("rejected"), list):
        return set()
    return {k for k in review["rejected"] if isinstance(k, str)}


def map_edits(commands: list[Command]) -> list[MapCommand]:
    """The map edits among ``commands`` (inside macros too), in order."""
    out: list[MapCommand] = []
    for c in commands:
        if isinstance(c, MapCommand):
            out.append(c)
        elif isinstance(c, MacroCommand):
            out += map_edits(c.commands)
    return out


class History:
    """The undo and redo stacks of one document."""

    def __init__(self, doc: Document, listener: Callable[[], None] | None = None):
        self.doc = doc
        self.undo_stack: list[Command] = []
        self.redo_stack: list[Command] = []
        self._listener = listener

    def push(self, command: Command) -> None:
        """Do ``command`` and make it the newest undoable step. A command that solves the
        plan anew is given the map edits done so far, to make again on its plan."""
        keep = getattr(command, "keep_edits", None)
        if callable(keep):
            keep(map_edits(self.undo_stack))
        command.do(self.doc)
        self.undo_stack.append(command)
        self.redo_stack.clear()
        self._changed()

    def undo(self) -> Command | None:
        """Undo the newest step (None when there is nothing to undo)."""
        if not self.undo_stack:
            return None
        command = self.undo_stack.pop()
        command.undo(self.doc)
        self.redo_stack.append(command)
        self._changed()
        return command

    def redo(self) -> Command | None:
        """Redo the step undone last (None when there is nothing to redo)."""
        if not self.redo_stack:
            return None
        command = self.redo_stack.pop()
        command.do(self.doc)
        self.undo_stack.append(command)
        self._changed()
        return command

    def _changed(self) -> None:
        if self._listener is not None:
            self._listener()
