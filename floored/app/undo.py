"""The thin QUndoStack adapter over the model's commands (undo lives in the model).

A :class:`ModelUndoCommand` wraps one :class:`floored.commands.Command`: ``redo`` calls
``command.do(doc)`` and ``undo`` calls ``command.undo(doc)``, so the Edit menu, the
shortcuts and the QUndoView all drive the same exact do/undo the command line uses.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable

from PySide6.QtGui import QUndoCommand, QUndoStack

from floored.commands import Command
from floored.model import Document

_SERIALS = itertools.count(1)


class ModelUndoCommand(QUndoCommand):
    """One model command on the QUndoStack.

    ``done``: the command was already applied (the session runs it first so that an
    exception surfaces as an error message, not half a push), so the first ``redo``
    that QUndoStack.push makes is skipped. ``accepted`` holds the keys of the
    proposals this step accepts, from which the review states are derived;
    ``touched`` the ids of the plan elements a direct edit changed (see
    :mod:`floored.app.staleness`). ``serial`` names the step for as long as the
    process runs.
    """

    def __init__(
        self,
        doc: Document,
        command: Command,
        *,
        done: bool = False,
        text: str | None = None,
        accepted: Iterable[str] = (),
        touched: Iterable[str] = (),
        on_error: Callable[[str], None] | None = None,
    ):
        super().__init__(text or command.text)
        self.doc = doc
        self.command = command
        self.accepted = tuple(accepted)
        self.touched = frozenset(touched)
        self.serial = next(_SERIALS)
        self._skip = done
        self._on_error = on_error

    def redo(self) -> None:
        if self._skip:
            self._skip = False
            return
        self._guard(self.command.do)

    def undo(self) -> None:
        self._guard(self.command.undo)

    def _guard(self, step: Callable[[Document], None]) -> None:
        # An exception must not escape into Qt's C++ frames; report it instead.
        try:
            step(self.doc)
        except Exception as exc:  # noqa: BLE001 - shown to the user, never raised into Qt
            from floored.errors import one_line_error

            if self._on_error is not None:
                self._on_error(f"{self.text()}: {one_line_error(exc)}")


def accepted_keys(stack: QUndoStack) -> set[str]:
    """Keys of the proposals accepted by the steps that are done (below the index)."""
    keys: set[str] = set()
    for i in range(stack.index()):
        command = stack.command(i)
        if isinstance(command, ModelUndoCommand):
            keys.update(command.accepted)
    return keys


def done_edits(stack: QUndoStack) -> dict[int, frozenset[str]]:
    """serial -> touched ids of the direct edits that are done (below the index)."""
    out: dict[int, frozenset[str]] = {}
    for i in range(stack.index()):
        command = stack.command(i)
        if isinstance(command, ModelUndoCommand) and command.touched:
            out[command.serial] = command.touched
    return out
