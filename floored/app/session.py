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

from floored.adjust.engine import (
    ConstraintCommand,
    accepted_constraints,
    accepted_keys_of,
    merged,
)
from floored.app.staleness import touched_ids
from floored.app.undo import ModelUndoCommand, accepted_keys, done_edits
from floored.commands import (
    Command,
    MacroCommand,
    MapCommand,
    RejectCommand,
    map_edits,
    rejected_keys,
)
from floored.cues.api import Proposal
from floored.errors import one_line_error
from floored.mapping import build_uncorrected_map
from floored.model import Document, FloorMap


class MarkOptimized(Command):
    """Set the plan's source to ``"optimized"``: a plan changed by accepted proposals is
    optimised however its fixes changed it (a constraint solve does this itself, see
    :func:`floored.adjust.plan.build_plan`; plain map edits keep the source they copy)."""

    text = "mark the plan optimized"

    def __init__(self) -> None:
        self._before: str | None = None

    def do(self, doc: Document) -> None:
        if doc.map is not None:
            self._before = doc.map.source
            doc.map.source = "optimized"

    def undo(self, doc: Document) -> None:
        if doc.map is not None and self._before is not None:
            doc.map.source = self._before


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
        self._touched: dict[int, frozenset[str]] = {}
        """serial -> ids, of every direct edit made on this document (done or not)."""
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
        self._touched = {}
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

    def push(self, command: Command, accepted: Iterable[str] = (), *, edit: bool = True) -> bool:
        """Run ``command`` and make it the newest undo step; False (and :attr:`error`)
        when it raised, leaving the document as it was. An ``edit`` records the plan
        elements it changed, which makes proposals on them stale (:meth:`changed_since`)."""
        before = self.current_map() if edit else None
        self._keep_edits(command)
        try:
            command.do(self.doc)
        except Exception as exc:  # noqa: BLE001 - a failing fix must not take the editor down
            self.error.emit(f"{command.text}: {one_line_error(exc)}")
            return False
        self._report_lost_edits(command)
        touched = touched_ids(before, self.current_map()) if edit else frozenset()
        step = ModelUndoCommand(
            self.doc,
            command,
            done=True,
            accepted=accepted,
            touched=touched,
            on_error=self.error.emit,
        )
        if touched:
            self._touched[step.serial] = touched
        self.stack.push(step)
        return True

    def done_map_edits(self) -> list[MapCommand]:
        """The map edits that are done now (below the stack's index), in order."""
        commands = []
        for i in range(self.stack.index()):
            step = self.stack.command(i)
            if isinstance(step, ModelUndoCommand):
                commands.append(step.command)
        return map_edits(commands)

    def _keep_edits(self, command: Command, also: Iterable[Command] = ()) -> None:
        """Give a command that solves the plan anew the edits to make again on it (the
        done ones, then ``also``): accepting or rejecting never throws edits away."""
        keep = getattr(command, "keep_edits", None)
        if callable(keep):
            keep(self.done_map_edits() + map_edits(list(also)))

    def _report_lost_edits(self, command: Command) -> None:
        """Say which kept edits a solve could not make again (what they edit is gone)."""
        lost = list(getattr(command, "lost_edits", []))
        for c in getattr(command, "commands", []):
            lost += getattr(c, "lost_edits", [])
        if lost:
            n = len(lost)
            self.error.emit(
                f"{n} edit{'s' * (n != 1)} no longer apply to the solved plan: "
                + "; ".join(lost[:3])
            )

    def done_edits(self) -> frozenset[int]:
        """The direct edits that are done now (a baseline for :meth:`changed_since`)."""
        return frozenset(done_edits(self.stack))

    def changed_since(self, baseline: frozenset[int]) -> set[str]:
        """Ids of the plan elements that differ from when ``baseline`` was taken: touched
        by an edit done since, or by one undone since."""
        now = self.done_edits()
        ids: set[str] = set()
        for serial in now ^ baseline:
            ids |= self._touched.get(serial, frozenset())
        return ids

    def accept(self, proposals: list[Proposal], text: str | None = None) -> int:
        """Accept proposals as one undo step.

        Every fix is built first. When they are all constraint commands they are merged
        into one (:func:`floored.adjust.engine.merged`): the plan is solved once for the
        whole batch. Otherwise (or when that one solve fails) each fix is done in turn,
        each seeing the ones before it. Fixes that raise are skipped and reported;
        returns how many were accepted.
        """
        built: list[tuple[Proposal, Command]] = []
        for p in proposals:
            try:
                built.append((p, p.fix()))
            except Exception as exc:  # noqa: BLE001 - reported, the others go on
                self.error.emit(f"accepting {p.key}: {one_line_error(exc)}")
        if not built:
            return 0
        label = text or (
            f"Accept: {built[0][0].message}"
            if len(built) == 1
            else f"Accept {len(built)} proposals"
        )
        step = merged([c for _, c in built], label)
        if step is not None:
            self._keep_edits(step)
            try:
                step.do(self.doc)
            except Exception as exc:  # noqa: BLE001 - retried one fix at a time below
                if len(built) == 1:
                    self.error.emit(f"accepting {built[0][0].key}: {one_line_error(exc)}")
                    return 0
            else:
                self._report_lost_edits(step)
                self._push_done(self._optimized(step, label), label, [p for p, _ in built])
                return len(built)
        done: list[Command] = []
        accepted: list[Proposal] = []
        for p, command in built:
            self._keep_edits(command, done)
            try:
                command.do(self.doc)
            except Exception as exc:  # noqa: BLE001 - reported, the others go on
                self.error.emit(f"accepting {p.key}: {one_line_error(exc)}")
                continue
            done.append(command)
            accepted.append(p)
        if not done:
            return 0
        if len(done) == 1:
            step = done[0]
            label = text or f"Accept: {accepted[0].message}"
        else:
            label = text or f"Accept {len(done)} proposals"
            step = MacroCommand(label, done)
        self._push_done(self._optimized(step, label), label, accepted)
        return len(done)

    def _optimized(self, step: Command, label: str) -> Command:
        """``step`` (done), and the plan marked optimised with it when it is not yet."""
        if self.doc.map is None or self.doc.map.source == "optimized":
            return step
        mark = MarkOptimized()
        mark.do(self.doc)
        return MacroCommand(label, [step, mark])

    def _push_done(self, step: Command, label: str, accepted: list[Proposal]) -> None:
        """Put a step that is already done on the stack. Proposals accepted as
        constraints are accepted in the document itself; only the others are recorded
        with the step (see :meth:`proposal_state`)."""
        in_doc = accepted_keys_of(self.doc)
        self.stack.push(
            ModelUndoCommand(
                self.doc,
                step,
                done=True,
                text=label,
                accepted=[p.key for p in accepted if p.key not in in_doc],
                on_error=self.error.emit,
            )
        )

    def reject(self, proposal: Proposal) -> bool:
        """Remember that ``proposal`` was rejected, as one undo step; an accepted
        proposal's constraint is taken out of the plan in the same step (re-solved
        without it)."""
        text = f"Reject: {proposal.message}"
        reject = RejectCommand(proposal.key, text=text)
        taken = [c for c in accepted_constraints(self.doc) if c.key == proposal.key]
        if not taken:
            return self.push(reject, edit=False)
        remove = ConstraintCommand(f"take back {proposal.key}", taken, remove=True)
        return self.push(MacroCommand(text, [remove, reject]), edit=False)

    def reject_many(self, proposals: list[Proposal]) -> int:
        """Reject several proposals as one undo step (accepted ones are taken out of the
        plan in the same step, with one solve); returns how many."""
        unique = list({p.key: p for p in proposals}.values())
        if len(unique) <= 1:
            return int(self.reject(unique[0])) if unique else 0
        keys = {p.key for p in unique}
        text = f"Reject {len(unique)} proposals"
        commands: list[Command] = []
        taken = [c for c in accepted_constraints(self.doc) if c.key in keys]
        if taken:
            commands.append(ConstraintCommand(f"take back {len(taken)}", taken, remove=True))
        commands += [RejectCommand(p.key, text=f"Reject: {p.message}") for p in unique]
        return len(unique) if self.push(MacroCommand(text, commands), edit=False) else 0

    # -- review state

    def proposal_state(self, key: str) -> str:
        """``"accepted"``, ``"rejected"`` or ``"pending"``, from the document (its
        accepted constraints and rejected keys) and, for fixes that are not
        constraints, the undo stack, so undo and redo move the states exactly."""
        if key in rejected_keys(self.doc):
            return "rejected"
        if key in self._accepted_keys():
            return "accepted"
        return "pending"

    def review_states(self) -> tuple[set[str], set[str]]:
        """(accepted keys, rejected keys), for views that colour many proposals."""
        return self._accepted_keys(), rejected_keys(self.doc)

    def _accepted_keys(self) -> set[str]:
        return accepted_keys_of(self.doc) | accepted_keys(self.stack)

    @Slot(bool)
    def _on_clean(self, _clean: bool) -> None:
        self.modifiedChanged.emit(self.modified)

    @Slot(int)
    def _on_index(self, _index: int) -> None:
        self.revision += 1
        self.changed.emit()
