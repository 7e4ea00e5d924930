"""The proposals panel, like JOSM's validator: proposals grouped by cue and kind, with
confidence and sentence; Accept, Reject, Accept all above a confidence; next/previous.

The panel only shows and asks: the review states come from the session (undo stack
and document) through :meth:`ProposalsPanel.refresh`, and accept or reject requests go
out by signal, so undo and redo move the states exactly.
"""

from __future__ import annotations

import html

from PySide6.QtCore import QItemSelectionModel, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QCheckBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from floored.app.leaf_steps import LeafSteps
from floored.app.settings import ACCEPT_ALL_DEFAULT
from floored.app.style import details_label
from floored.cues.api import Proposal

ROLE = Qt.ItemDataRole.UserRole
STATE_TEXT = {
    "pending": "",
    "accepted": "✓",
    "rejected": "✗",
    "stale": "⚠",
}
"""A symbol, so the sentence gets the width; the colour, the strike-through of a
rejected one and the row's tooltip say the state in words."""
STATE_COLOUR = {
    "pending": QColor(40, 40, 40),
    "accepted": QColor(46, 125, 50),
    "rejected": QColor(179, 38, 30),
    "stale": QColor(138, 94, 0),
}
STALE_HINT = "Its objects changed after the cue ran: run the cue again to accept it."


def _kind_title(kind: str) -> str:
    return kind.replace("_", " ").strip().capitalize() or "Other"


def proposal_tooltip(p: Proposal, state: str) -> str:
    """A list row's tooltip: the whole sentence (the row may cut it), wrapped, then its
    state and where it comes from in grey."""
    return (
        f"<p style='white-space:pre-wrap'>{html.escape(p.message)}</p>"
        f"<p style='color:#666'>{state} · {html.escape(p.cue)} · {html.escape(p.kind)} · "
        f"confidence {p.confidence:.2f}<br>{html.escape(p.key)}</p>"
    )


class ProposalsPanel(LeafSteps, QWidget):
    """Proposals of the last run of each cue, with their review state."""

    selected = Signal(object)
    """The current Proposal, or None."""
    acceptRequested = Signal(list)
    """Proposals to accept, as one step."""
    rejectRequested = Signal(list)
    """Proposals to reject, as one step."""
    selectedMany = Signal(list)
    """Several proposals are selected (a rubber band, Shift- or Ctrl-click)."""
    reviewable = Signal(bool, bool, bool)
    """Whether Accept, Reject and Accept all have something to act on now."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self._runs: dict[str, tuple[str, list[Proposal]]] = {}
        self._states: dict[str, str] = {}
        self._leaves: list[QTreeWidgetItem] = []
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.summary = QLabel("Run cues to get proposals.")
        self.summary.setStyleSheet("color: #555")
        layout.addWidget(self.summary)
        self.tree = QTreeWidget()
        self.tree.setObjectName("proposals")
        self.tree.setColumnCount(3)
        self.tree.setHeaderLabels(["Proposal", "Conf.", ""])
        self.tree.headerItem().setToolTip(2, "State: ✓ accepted, ✗ rejected, ⚠ stale")
        self.tree.setUniformRowHeights(True)
        self.tree.setIndentation(12)
        self.tree.setAlternatingRowColors(True)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        header = self.tree.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        self.tree.currentItemChanged.connect(self._current_changed)
        self.tree.itemSelectionChanged.connect(self._selection_changed)
        layout.addWidget(self.tree, 1)
        self.details = details_label("proposal_details", 52)
        layout.addWidget(self.details)

        row = QHBoxLayout()
        self.accept_button = QPushButton("Accept")
        self.accept_button.setObjectName("accept")
        self.accept_button.setToolTip("Accept the selected proposal (A)")
        self.accept_button.clicked.connect(self.accept_current)
        self.reject_button = QPushButton("Reject")
        self.reject_button.setObjectName("reject")
        self.reject_button.setToolTip("Reject it: the cue will not propose it again (R)")
        self.reject_button.clicked.connect(self.reject_current)
        previous = QPushButton("◀")
        previous.setToolTip("Previous proposal (P, Up)")
        previous.clicked.connect(self.previous)
        following = QPushButton("▶")
        following.setToolTip("Next proposal (N, Down)")
        following.clicked.connect(self.next)
        for b in (previous, following):
            b.setFixedWidth(34)
        row.addWidget(self.accept_button)
        row.addWidget(self.reject_button)
        row.addStretch(1)
        row.addWidget(previous)
        row.addWidget(following)
        layout.addLayout(row)

        row = QHBoxLayout()
        self.threshold = QDoubleSpinBox()
        self.threshold.setRange(0.0, 1.0)
        self.threshold.setSingleStep(0.05)
        self.threshold.setDecimals(2)
        self.threshold.setValue(ACCEPT_ALL_DEFAULT)
        self.threshold.setToolTip("Confidence from which 'Accept all' accepts")
        self.accept_all_button = QPushButton("Accept all ≥")
        self.accept_all_button.setObjectName("accept_all")
        self.accept_all_button.setToolTip(
            "Accept every pending proposal at least this sure, as one undo step"
        )
        self.accept_all_button.clicked.connect(self.accept_all)
        self.hide_done = QCheckBox("Hide reviewed")
        self.hide_done.toggled.connect(lambda _on: self._rebuild())
        row.addWidget(self.accept_all_button)
        row.addWidget(self.threshold)
        row.addStretch(1)
        row.addWidget(self.hide_done)
        layout.addLayout(row)
        self._update_buttons()

    # -- content

    def set_run(self, cue_id: str, cue_name: str, proposals: list[Proposal]) -> None:
        """Replace one cue's proposals with its newest run's."""
        self._runs[cue_id] = (cue_name, list(proposals))
        self._rebuild()

    def clear(self) -> None:
        """Forget every run and review state (another document was opened)."""
        self._runs.clear()
        self._states = {}
        self._rebuild()

    def proposals(self) -> list[Proposal]:
        """Every listed proposal, in panel order."""
        return [p for _name, props in self._runs.values() for p in props]

    def refresh(self, states: dict[str, str]) -> None:
        """New review states (key -> pending, accepted or rejected)."""
        self._states = dict(states)
        if self.hide_done.isChecked():
            self._rebuild()
            return
        for item in self._leaves:
            self._paint(item)
        self._update_summary()
        self._update_buttons()
        self._show_details(self.current())

    def state(self, p: Proposal) -> str:
        return self._states.get(p.key, "pending")

    def _rebuild(self) -> None:
        current = self.current()
        self.tree.blockSignals(True)
        self.tree.clear()
        self._leaves = []
        bold = QFont()
        bold.setBold(True)
        keep: QTreeWidgetItem | None = None
        for _cue_id, (name, props) in self._runs.items():
            shown = [
                p for p in props if not (self.hide_done.isChecked() and self.state(p) != "pending")
            ]
            top = QTreeWidgetItem([f"{name} ({len(shown)})", "", ""])
            top.setFont(0, bold)
            top.setFlags(top.flags() & ~Qt.ItemFlag.ItemIsSelectable)
            self.tree.addTopLevelItem(top)
            kinds: dict[str, list[Proposal]] = {}
            for p in shown:
                kinds.setdefault(p.kind, []).append(p)
            for kind, group in kinds.items():
                node = QTreeWidgetItem([f"{_kind_title(kind)} ({len(group)})", "", ""])
                node.setFlags(node.flags() & ~Qt.ItemFlag.ItemIsSelectable)
                top.addChild(node)
                for p in sorted(group, key=lambda q: -q.confidence):
                    leaf = QTreeWidgetItem([p.message, f"{p.confidence:.2f}", ""])
                    leaf.setData(0, ROLE, p)
                    leaf.setTextAlignment(
                        1, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
                    )
                    node.addChild(leaf)
                    self._paint(leaf)
                    self._leaves.append(leaf)
                    if current is not None and p is current:
                        keep = leaf
            top.setExpanded(True)
            for i in range(top.childCount()):
                top.child(i).setExpanded(True)
        self.tree.blockSignals(False)
        if keep is not None:
            self.tree.setCurrentItem(keep)
        else:
            self.selected.emit(None)
        self._update_summary()
        self._update_buttons()
        self._show_details(self.current())

    def _paint(self, item: QTreeWidgetItem) -> None:
        p: Proposal = item.data(0, ROLE)
        state = self.state(p)
        item.setText(2, STATE_TEXT[state])
        tip = proposal_tooltip(p, state)
        for col in range(3):
            item.setToolTip(col, tip)
        brush = QBrush(STATE_COLOUR[state])
        for col in range(3):
            item.setForeground(col, brush if state != "pending" or col == 2 else QBrush())
        font = item.font(0)
        font.setStrikeOut(state == "rejected")
        item.setFont(0, font)

    def _update_summary(self) -> None:
        props = self.proposals()
        if not props:
            self.summary.setText("Run cues to get proposals.")
            return
        counts = {"pending": 0, "accepted": 0, "rejected": 0, "stale": 0}
        for p in props:
            counts[self.state(p)] += 1
        self.summary.setText(
            f"{counts['pending']} to review · {counts['accepted']} accepted · "
            f"{counts['rejected']} rejected"
            + (f" · {counts['stale']} stale" if counts["stale"] else "")
        )

    def selected_proposals(self) -> list[Proposal]:
        """The selected proposals in panel order (the current one when none is)."""
        chosen = [leaf.data(0, ROLE) for leaf in self._leaves if leaf.isSelected()]
        if not chosen and self.current() is not None:
            chosen = [self.current()]
        return chosen

    def _targets(self, *states: str) -> list[Proposal]:
        return [p for p in self.selected_proposals() if self.state(p) in states]

    def _update_buttons(self) -> None:
        accept, reject = self._targets("pending"), self._targets("pending", "stale")
        self.accept_button.setEnabled(bool(accept))
        self.reject_button.setEnabled(bool(reject))
        self.accept_button.setText(f"Accept {len(accept)}" if len(accept) > 1 else "Accept")
        self.reject_button.setText(f"Reject {len(reject)}" if len(reject) > 1 else "Reject")
        any_pending = any(self.state(q) == "pending" for q in self.proposals())
        self.accept_all_button.setEnabled(any_pending)
        self.reviewable.emit(bool(accept), bool(reject), any_pending)

    # -- selection and navigation

    def current(self) -> Proposal | None:
        item = self.tree.currentItem()
        return item.data(0, ROLE) if item is not None else None

    def select(self, proposal: Proposal) -> bool:
        for leaf in self._leaves:
            if leaf.data(0, ROLE) is proposal:
                self.step_to(leaf)
                return True
        return False

    def select_many(self, proposals: list[Proposal], add: bool = False) -> int:
        """Select these proposals (added to the selection with ``add``) without moving
        the view; returns how many are selected."""
        wanted = {id(p) for p in proposals}
        self.tree.blockSignals(True)
        if not add:
            self.tree.clearSelection()
        first = None
        for leaf in self._leaves:
            if id(leaf.data(0, ROLE)) in wanted:
                leaf.setSelected(True)
                first = first or leaf
        if first is not None and not add:
            self.tree.setCurrentItem(first, 0, QItemSelectionModel.SelectionFlag.NoUpdate)
            self.tree.scrollToItem(first)
        self.tree.blockSignals(False)
        self._selection_changed()
        return len(self.selected_proposals())

    def _selection_changed(self) -> None:
        self._update_buttons()
        chosen = self.selected_proposals()
        if len(chosen) > 1:
            self._show_many(chosen)
            self.selectedMany.emit(chosen)
        else:
            self._show_details(self.current())

    def _show_many(self, chosen: list[Proposal]) -> None:
        counts: dict[str, int] = {}
        for p in chosen:
            counts[self.state(p)] = counts.get(self.state(p), 0) + 1
        states = " · ".join(f"{n} {state}" for state, n in counts.items())
        self.details.setText(
            f"<b>{len(chosen)} proposals selected</b><br>"
            f"<span style='color:#666'>{states}</span><br>"
            "<span style='color:#888'>Accept or Reject acts on all of them, as one step.</span>"
        )

    def _current_changed(self, item: QTreeWidgetItem | None, _old: object) -> None:
        p = item.data(0, ROLE) if item is not None else None
        self._update_buttons()
        self._show_details(p)
        self.selected.emit(p)

    def _show_details(self, p: Proposal | None) -> None:
        if p is None:
            self.details.setText(
                "<span style='color:#888'>Select a proposal to see it on the map.</span>"
            )
            return
        state = self.state(p)
        colour = STATE_COLOUR[state].name()
        self.details.setText(
            f"<b>{html.escape(p.message)}</b><br>"
            f"<span style='color:#666'>{html.escape(p.cue)} · {html.escape(p.kind)} · "
            f"confidence {p.confidence:.2f} · </span>"
            f"<span style='color:{colour}'>{state}</span><br>"
            f"<span style='color:#888'>on {html.escape(', '.join(p.objects))}</span>"
            + (f"<br><span style='color:{colour}'>{STALE_HINT}</span>" if state == "stale" else "")
        )

    def next_pending(self) -> None:
        """Move on to the next proposal still to review, after the current one."""
        i = self._index()
        order = self._leaves[i + 1 :] + self._leaves[: max(i, 0)]
        for leaf in order:
            if self.state(leaf.data(0, ROLE)) == "pending":
                self.step_to(leaf)
                return

    # -- review

    def accept_current(self) -> None:
        """Accept the selected pending proposals (the current one), as one step."""
        chosen = self._targets("pending")
        if chosen:
            self.acceptRequested.emit(chosen)

    def reject_current(self) -> None:
        """Reject the selected proposals still to review (the current one), as one step."""
        chosen = self._targets("pending", "stale")
        if chosen:
            self.rejectRequested.emit(chosen)

    def accept_all(self) -> None:
        """Accept every pending proposal with confidence at least the threshold."""
        level = self.threshold.value()
        chosen = [
            p
            for p in self.proposals()
            if self.state(p) == "pending" and p.confidence >= level - 1e-12
        ]
        if chosen:
            self.acceptRequested.emit(chosen)
