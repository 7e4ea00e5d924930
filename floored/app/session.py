"""The open document: its file, its undo stack and the derived state the views read.

Every change goes through :meth:`Session.push`, which runs a model Command and puts it
on the QUndoStack. Views listen to :attr:`Session.changed` (the document changed) and
:attr:`Session.replaced` (another document was opened) and never edit the model.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from pathlib import Path

from PySide6.QtCore import QObject, Signal, Slot
from PySide6.QtGui import QUndoStack

from floored.app.undo import ModelUndoCommand, accepted_keys
from floored.commands import Command, MacroCommand, RejectCommand, rejected_keys
from floored.cues.api import Proposal
from floored.errors import one_line_error
from floored.mapping import build_uncorrected_map
from floored.model import Document, FloorMap


class Session(QObject):
    """One open document with its undo stack."""

    changed = Signal()
    """The document changed (a command was done, undone or redone)."""
    replaced = Signal()
    """A different document is now open."""
    modifiedChanged = Signal(bool)
    error = Signal(str)
    """A command failed; the document is as it was before it."""

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self.doc = Document()
        self.path: Path | None = None
        self.title = "untitled"
        self.stack = QUndoStack(self)
        self.revision = 0
        """Grows with every change and every newly opened document."""
        self.generation = 0
        """Grows with every newly opened document (results for an older one are stale)."""
        self._restored_dirty = False
        self._uncorrected: FloorMap | None = None
        self.stack.indexChanged.connect(self._on_index)
        self.stack.cleanChanged.connect(self._on_clean)

    # -- the document

    def set_document(
        self,
        doc: Document,
        path: str | Path | None = None,
        title: str | None = None,
        modified: bool = False,
    ) -> None:
        """Open ``doc`` (from ``path``), with an empty history."""
        self.stack.clear()
        self.doc = doc
        self.path = Path(path) if path is not None else None
        self.title = title or (self.path.name if self.path else (doc.name or "untitled"))
        self._uncorrected = None
        self._restored_dirty = modified
        self.revision += 1
        self.generation += 1
        self.stack.setClean()
        self.replaced.emit()
        self.modifiedChanged.emit(self.modified)

    @property
    def modified(self) -> bool:
        """Whether there are changes not saved to :attr:`path`."""
        return self._restored_dirty or not self.stack.isClean()

    def mark_saved(self, path: str | Path) -> None:
        """The document was written to ``path``: that is now its clean state."""
        self.path = Path(path)
        self.title = self.path.name
        self._restored_dirty = False
        self.stack.setClean()
        self.modifiedChanged.emit(False)

    def uncorrected_map(self) -> FloorMap:
        """The map the data implies before any cue (built once per document)."""
        if self._uncorrected is None:
            self._uncorrected = build_uncorrected_map(self.doc)
        return self._uncorrected

    def current_map(self) -> FloorMap:
        """The document's plan, or the uncorrected map for a raw input."""
        return self.doc.map if self.doc.map is not None else self.uncorrected_map()

    def snapshot(self) -> Document:
        """A private copy of the document for a worker thread, which never sees edits."""
        return copy.deepcopy(self.doc)

    # -- changing it

    def push(self, command: Command, accepted: Iterable[str] = ()) -> bool:
        """Run ``command`` and make it the newest undo step; False (and :attr:`error`)
        when it raised, leaving the document as it was."""
        try:
            command.do(self.doc)
        except Exception as exc:  # noqa: BLE001 - a failing fix must not take the editor down
            self.error.emit(f"{command.text}: {one_line_error(exc)}")
            return False
        self.stack.push(
            ModelUndoCommand(
                self.doc, command, done=True, accepted=accepted, on_error=self.error.emit
            )
        )
        return True

    def accept(self, proposals: list[Proposal], text: str | None = None) -> int:
        """Accept proposals as one undo step, each fix seeing the ones before it.

        Fixes that raise are skipped and reported; returns how many were accepted.
        """
        done: list[Command] = []
        accepted: list[Proposal] = []
        for p in proposals:
            try:
                command = p.fix()
                command.do(self.doc)
            except Exception as exc:  # noqa: BLE001 - reported, the others go on
                self.error.emit(f"accepting {p.key}: {one_line_error(exc)}")
                continue
            done.append(command)
            accepted.append(p)
        if not done:
            return 0
        if len(done) == 1:
            step: Command = done[0]
            label = text or f"Accept: {accepted[0].message}"
        else:
            label = text or f"Accept {len(done)} proposals"
            step = MacroCommand(label, done)
        self.stack.push(
            ModelUndoCommand(
                self.doc,
                step,
                done=True,
                text=label,
                accepted=[p.key for p in accepted],
                on_error=self.error.emit,
            )
        )
        return len(done)

    def reject(self, proposal: Proposal) -> bool:
        """Remember that ``proposal`` was rejected, as one undo step."""
        return self.push(RejectCommand(proposal.key, text=f"Reject: {proposal.message}"))

    # -- review state

    def proposal_state(self, key: str) -> str:
        """``"accepted"``, ``"rejected"`` or ``"pending"``, from the undo stack and the
        document, so undo and redo move the states exactly."""
        if key in rejected_keys(self.doc):
            return "rejected"
        if key in accepted_keys(self.stack):
            return "accepted"
        return "pending"

    def review_states(self) -> tuple[set[str], set[str]]:
        """(accepted keys, rejected keys), for views that colour many proposals."""
        return accepted_keys(self.stack), rejected_keys(self.doc)

    @Slot(bool)
    def _on_clean(self, _clean: bool) -> None:
        self.modifiedChanged.emit(self.modified)

    @Slot(int)
    def _on_index(self, _index: int) -> None:
        self.revision += 1
        self.changed.emit()
