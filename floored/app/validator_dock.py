"""The validator dock, like JOSM's: the problems :func:`floored.checks.check_plan` finds
in the current plan (overlapping rooms, rooms into hallways, cut hallways, unreachable
rooms and rooms without a door, landmarks far from their samples, uncovered traces),
grouped by severity and kind with counts.

:class:`Validator` re-checks after every change, debounced and latest-wins, off the GUI
thread on a copy of the plan (the evidence, samples and traces, never changes while a
document is open, so it is shared read only). :class:`ValidatorPanel` only shows the
result and says which problem is selected; the window frames it on the canvas.
"""

from __future__ import annotations

import html
import pickle
import time
from dataclasses import dataclass, field

from PySide6.QtCore import QObject, Qt, QTimer, Signal, Slot
from PySide6.QtGui import QBrush, QColor, QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from floored.app.leaf_steps import LeafSteps
from floored.app.session import Session
from floored.app.style import details_label
from floored.app.workers import Pool, Task
from floored.checks import ERROR, WARNING, Problem, check_plan
from floored.model import Document

DELAY_MS = 150
"""Quiet time after a change before the plan is checked again (a drag is one change,
but undoing several steps in a row is many)."""
ROLE = Qt.ItemDataRole.UserRole

KIND_TITLES = {
    "room-overlap": "Overlapping rooms",
    "room-in-hallway": "Rooms into hallways",
    "hallway-disconnected": "Hallway parts cut off",
    "room-unreachable": "Unreachable rooms",
    "room-left-out": "Rooms walked, not drawn",
    "landmark-moved": "Landmarks far from their samples",
    "trace-uncovered": "Walks outside the hallways",
}
"""Group titles of the problem codes of :mod:`floored.checks` (others: the code)."""
SEVERITY_TITLES = {ERROR: "Errors", WARNING: "Warnings"}
SEVERITY_COLOURS = {ERROR: QColor(179, 38, 30), WARNING: QColor(150, 100, 0)}


def problem_key(problem: Problem) -> tuple[str, tuple[str, ...]]:
    """What identifies a problem from one check to the next (its message has numbers
    that change as the plan is edited)."""
    return problem.code, problem.objects


def short_message(problem: Problem) -> str:
    """The message without the noun its group already says ("Rooms R1 and R2 overlap"
    under "Overlapping rooms" reads "R1 and R2 overlap"), for a narrow dock."""
    first, _, rest = problem.message.partition(" ")
    return rest if first in SHORTENED and rest else problem.message


SHORTENED = frozenset({"Room", "Rooms", "Hallway", "Hallways", "Landmark"})


def kind_title(code: str) -> str:
    """The group title of a problem code."""
    return KIND_TITLES.get(code, code.replace("-", " ").capitalize())


@dataclass
class Validation:
    """One check of one revision of the open document."""

    revision: int
    generation: int
    problems: list[Problem] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def errors(self) -> list[Problem]:
        """The problems of severity error (they make Save and Export ask first)."""
        return [p for p in self.problems if p.severity == ERROR]

    @property
    def warnings(self) -> list[Problem]:
        """The other problems."""
        return [p for p in self.problems if p.severity != ERROR]


def _evidence(doc: Document) -> Document:
    """A document holding ``doc``'s evidence (shared, read only) and nothing else."""
    return Document(landmarks=doc.landmarks, traces=doc.traces, name=doc.name)


class Validator(QObject):
    """Checks the session's current plan after every change, off the GUI thread.

    :meth:`request` may be called after every change: the check starts
    :data:`DELAY_MS` after the last one, one runs at a time, and a result for a revision
    that is no longer the document's is dropped (and the newest one checked).
    """

    validated = Signal(object)
    """A :class:`Validation` of the document as it is now."""
    failed = Signal(str)

    def __init__(self, session: Session, parent: QObject | None = None, delay_ms: int = DELAY_MS):
        super().__init__(parent)
        self.session = session
        self.pool = Pool(self, threads=1)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(delay_ms)
        self._timer.timeout.connect(self._start)
        self._running = False
        self._stopped = False
        self.last: Validation | None = None
        """The newest result shown (possibly of an older revision while one runs)."""

    @property
    def idle(self) -> bool:
        """Nothing pending or running, and the last result is of the document as it is."""
        return not self._running and not self._timer.isActive() and self._fresh()

    def _fresh(self) -> bool:
        last = self.last
        return last is not None and last.revision == self.session.revision

    def request(self, now: bool = False) -> None:
        """Check the plan soon (``now``: without the quiet time)."""
        if self._stopped:
            return
        if now:
            self._timer.stop()
            self._start()
        else:
            self._timer.start()

    def stop(self) -> None:
        """Start nothing more (the window is closing)."""
        self._stopped = True
        self._timer.stop()

    def current(self) -> Validation:
        """The problems of the plan as it is now: the last result when it is of this
        revision, else checked here and now (saving must not wait for the worker)."""
        if not self._fresh():
            self._timer.stop()
            self._show(self._check_now())
        assert self.last is not None
        return self.last

    def _check_now(self) -> Validation:
        s = self.session
        start = time.perf_counter()
        checks = check_plan(s.doc, s.current_map())
        return Validation(s.revision, s.generation, checks.problems, time.perf_counter() - start)

    def _start(self) -> None:
        if self._stopped:
            return
        if self._running:  # checked again when the running one ends
            return
        s = self.session
        revision, generation = s.revision, s.generation
        evidence = _evidence(s.doc)
        # Pickled here, unpickled there: a snapshot the edits cannot reach, for a
        # quarter of a deepcopy's time on the GUI thread (8 ms for 2,000 landmarks).
        frozen = pickle.dumps(s.current_map(), protocol=pickle.HIGHEST_PROTOCOL)

        def work(_task: Task) -> Validation:
            start = time.perf_counter()
            checks = check_plan(evidence, pickle.loads(frozen))
            return Validation(revision, generation, checks.problems, time.perf_counter() - start)

        self._running = True
        task = Task(work)
        task.signals.done.connect(self._on_done)
        task.signals.failed.connect(self._on_failed)
        self.pool.start(task)

    @Slot(object)
    def _on_done(self, result: object) -> None:
        self._running = False
        assert isinstance(result, Validation)
        if result.revision == self.session.revision:
            self._show(result)
        elif not self._timer.isActive() and not self._fresh():
            self._start()  # the document changed while it ran: check the newest

    @Slot(str)
    def _on_failed(self, error: str) -> None:
        self._running = False
        self.failed.emit(error)

    def _show(self, result: Validation) -> None:
        self.last = result
        self.validated.emit(result)


class ValidatorPanel(LeafSteps, QWidget):
    """Problems of the current plan: errors and warnings, by kind, with counts."""

    selected = Signal(object)
    """A person selected this Problem (or None): frame it."""
    kept = Signal(object)
    """A new check kept the selected Problem (its geometry may have changed), or
    dropped it (None: it was fixed)."""
    countsChanged = Signal(int, int)
    """(errors, warnings) of the newest result."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self._problems: list[Problem] = []
        self._leaves: list[QTreeWidgetItem] = []
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.summary = QLabel("Not checked yet")
        self.summary.setObjectName("validator_summary")
        self.summary.setTextFormat(Qt.TextFormat.RichText)
        layout.addWidget(self.summary)
        self.tree = QTreeWidget()
        self.tree.setObjectName("validator")
        self.tree.setHeaderHidden(True)
        self.tree.setColumnCount(1)
        self.tree.setUniformRowHeights(True)
        self.tree.setIndentation(12)
        self.tree.setAlternatingRowColors(True)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.tree.currentItemChanged.connect(self._current_changed)
        layout.addWidget(self.tree, 1)
        self.clean = QLabel(
            "No overlapping rooms, rooms into hallways, cut-off hallway parts, rooms "
            "without a door or a way in, walked rooms left out, landmarks far from "
            "their samples, or walks outside the hallways."
        )
        self.clean.setObjectName("validator_clean")
        self.clean.setWordWrap(True)
        self.clean.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.clean.setStyleSheet("color: #777; padding: 6px 2px;")
        self.clean.hide()
        layout.addWidget(self.clean, 1)
        self.details = details_label("problem_details", 40)
        layout.addWidget(self.details)
        row = QHBoxLayout()
        self.status = QLabel("")
        self.status.setStyleSheet("color: #666")
        self.previous_button = QPushButton("◀")
        self.previous_button.setToolTip("Previous problem")
        self.previous_button.clicked.connect(self.previous)
        self.next_button = QPushButton("▶")
        self.next_button.setToolTip("Next problem")
        self.next_button.clicked.connect(self.next)
        for b in (self.previous_button, self.next_button):
            b.setFixedWidth(34)
        row.addWidget(self.status, 1)
        row.addWidget(self.previous_button)
        row.addWidget(self.next_button)
        layout.addLayout(row)
        self._show_details(None)

    # -- content

    def show_result(self, result: Validation) -> None:
        """Show a new check; the selected problem stays selected while it is still
        there (without framing it again), else nothing is selected."""
        current = self.current()
        keep_key = problem_key(current) if current is not None else None
        self._problems = list(result.problems)
        self.tree.blockSignals(True)
        self.tree.clear()
        self._leaves = []
        bold = QFont()
        bold.setBold(True)
        keep: QTreeWidgetItem | None = None
        for severity in (ERROR, WARNING):
            group = [p for p in self._problems if (p.severity == ERROR) == (severity == ERROR)]
            if not group:
                continue
            top = QTreeWidgetItem([f"{SEVERITY_TITLES[severity]} ({len(group)})"])
            top.setFont(0, bold)
            top.setForeground(0, QBrush(SEVERITY_COLOURS[severity]))
            top.setFlags(top.flags() & ~Qt.ItemFlag.ItemIsSelectable)
            self.tree.addTopLevelItem(top)
            kinds: dict[str, list[Problem]] = {}
            for p in group:
                kinds.setdefault(p.code, []).append(p)
            for code, members in kinds.items():
                node = QTreeWidgetItem([f"{kind_title(code)} ({len(members)})"])
                node.setFlags(node.flags() & ~Qt.ItemFlag.ItemIsSelectable)
                node.setToolTip(0, code)
                top.addChild(node)
                for p in members:
                    leaf = QTreeWidgetItem([short_message(p)])
                    leaf.setData(0, ROLE, p)
                    leaf.setToolTip(0, p.message)
                    node.addChild(leaf)
                    self._leaves.append(leaf)
                    if keep is None and problem_key(p) == keep_key:
                        keep = leaf
            top.setExpanded(True)
            for i in range(top.childCount()):
                top.child(i).setExpanded(True)
        checked = result.revision >= 0
        self.tree.setVisible(bool(self._problems) or not checked)
        self.clean.setVisible(not self._problems and checked)
        self.details.setVisible(bool(self._problems))
        self.previous_button.setEnabled(bool(self._problems))
        self.next_button.setEnabled(bool(self._problems))
        if keep is not None:
            self.tree.setCurrentItem(keep)
            self.tree.scrollToItem(keep)
        self.tree.blockSignals(False)
        errors, warnings = len(result.errors), len(result.warnings)
        self._update_summary(errors, warnings)
        self.status.setText(f"Checked in {1000 * result.seconds:.0f} ms")
        self.status.setToolTip("After every change, off the editing thread")
        self._show_details(self.current())
        self.countsChanged.emit(errors, warnings)
        if keep_key is not None:
            self.kept.emit(self.current())

    def clear(self) -> None:
        """Forget the problems (another document is being opened)."""
        self.show_result(Validation(-1, -1))
        self.summary.setText("Checking…")
        self.status.setText("")

    def _update_summary(self, errors: int, warnings: int) -> None:
        if not errors and not warnings:
            self.summary.setText("<span style='color:#2e7d32'>✓ No problems found</span>")
            return
        parts = []
        for n, word, severity in ((errors, "error", ERROR), (warnings, "warning", WARNING)):
            colour = SEVERITY_COLOURS[severity].name() if n else "#666"
            parts.append(f"<span style='color:{colour}'><b>{n}</b> {word}{'s' * (n != 1)}</span>")
        self.summary.setText(" · ".join(parts))

    def problems(self) -> list[Problem]:
        """Every listed problem, errors first."""
        return [leaf.data(0, ROLE) for leaf in self._leaves]

    def counts(self) -> tuple[int, int]:
        """(errors, warnings) listed."""
        errors = sum(p.severity == ERROR for p in self._problems)
        return errors, len(self._problems) - errors

    # -- selection and navigation

    def current(self) -> Problem | None:
        """The selected problem, or None."""
        item = self.tree.currentItem()
        return item.data(0, ROLE) if item is not None else None

    def select(self, problem: Problem) -> bool:
        """Select a listed problem (which frames it)."""
        for leaf in self._leaves:
            if problem_key(leaf.data(0, ROLE)) == problem_key(problem):
                self.tree.setCurrentItem(leaf)
                return True
        return False

    def _current_changed(self, item: QTreeWidgetItem | None, _old: object) -> None:
        p = item.data(0, ROLE) if item is not None else None
        self._show_details(p)
        self.selected.emit(p)

    def _show_details(self, p: Problem | None) -> None:
        if p is None:
            self.details.setText(
                "<span style='color:#888'>Select a problem to see it on the map.</span>"
            )
            return
        colour = SEVERITY_COLOURS.get(p.severity, SEVERITY_COLOURS[WARNING]).name()
        objects = ", ".join(p.objects) if p.objects else "the plan"
        self.details.setText(
            f"<b>{html.escape(p.message)}</b><br>"
            f"<span style='color:{colour}'>{html.escape(p.severity)}</span>"
            f"<span style='color:#666'> · {html.escape(kind_title(p.code))} · "
            f"on {html.escape(objects)}</span>"
        )
