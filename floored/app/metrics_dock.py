"""The metrics dock: the paper's metrics of the current map against the document's truth,
beside those of the uncorrected map, refreshed (off the GUI thread) after every change."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QFont, QShowEvent
from PySide6.QtWidgets import (
    QHeaderView,
    QLabel,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from floored.evaluate import Evaluation

Row = tuple[str, Callable[[Evaluation], float], str, bool]
"""(label, value, format, higher is better)."""

ROWS: tuple[Row, ...] = (
    ("Landmark error p50", lambda e: e.location_error_m.p50, "{:.2f} m", False),
    ("Landmark error p90", lambda e: e.location_error_m.p90, "{:.2f} m", False),
    ("Orientation error p50", lambda e: e.orientation_error_deg.p50, "{:.1f}°", False),
    ("Orientation error p90", lambda e: e.orientation_error_deg.p90, "{:.1f}°", False),
    ("Hallway precision", lambda e: e.hallway.precision, "{:.1%}", True),
    ("Hallway recall", lambda e: e.hallway.recall, "{:.1%}", True),
    ("Hallway F-score", lambda e: e.hallway.f_score, "{:.1%}", True),
    ("Whole map precision", lambda e: e.whole_map.precision, "{:.1%}", True),
    ("Whole map recall", lambda e: e.whole_map.recall, "{:.1%}", True),
    ("Whole map F-score", lambda e: e.whole_map.f_score, "{:.1%}", True),
    (
        "Room IoU (mean)",
        lambda e: float(np.mean(list(e.room_iou.values()))) if e.room_iou else math.nan,
        "{:.3f}",
        True,
    ),
    ("Room shapes right", lambda e: e.room_shape_accuracy, "{:.0%}", True),
)
"""The rows of the table, in the order of the paper's tables."""

SHORT = {
    "Landmark error p50": "Landmark p50",
    "Landmark error p90": "Landmark p90",
    "Orientation error p50": "Orientation p50",
    "Orientation error p90": "Orientation p90",
    "Whole map precision": "Map precision",
    "Whole map recall": "Map recall",
    "Whole map F-score": "Map F-score",
    "Room IoU (mean)": "Room IoU",
}
"""Row labels that fit a narrow dock; the full name is the tooltip."""
HEADERS = ("Before", "After", "Change")
"""The uncorrected map, the current one (as the Before/After switch names them)."""
WIDEST = ("−100.0%", "−99.99 m", "−180.0°", "0.000")
"""The widest texts a value column shows."""


def _text(value: float, fmt: str) -> str:
    return "—" if value is None or not math.isfinite(value) else fmt.format(value)


class MetricsPanel(QWidget):
    """A table of metrics: uncorrected map, current map, and the change."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.table = QTableWidget(len(ROWS), 3)
        self.table.setObjectName("metrics")
        self.table.setHorizontalHeaderLabels(list(HEADERS))
        header = self.table.horizontalHeaderItem(0)
        header.setToolTip("The uncorrected map: what the data implies before any cue")
        self.table.horizontalHeaderItem(1).setToolTip("The current map")
        self.table.horizontalHeaderItem(2).setToolTip("After minus before, green when better")
        self.table.setVerticalHeaderLabels([SHORT.get(r[0], r[0]) for r in ROWS])
        for row, (name, *_rest) in enumerate(ROWS):
            self.table.verticalHeaderItem(row).setToolTip(name)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setSelectionMode(QTableWidget.SelectionMode.NoSelection)
        self.table.setAlternatingRowColors(True)
        self.table.setWordWrap(False)
        fm = self.table.fontMetrics()
        self.table.verticalHeader().setDefaultSectionSize(fm.height() + 6)
        self.table.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        columns = self.table.horizontalHeader()
        columns.setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.column_width = max(fm.horizontalAdvance(t) for t in (*WIDEST, *HEADERS)) + 14
        """The narrowest a value column may be and still show every value whole."""
        columns.setMinimumSectionSize(self.column_width)
        layout.addWidget(self.table, 1)
        self.status = QLabel("")
        self.status.setStyleSheet("color: #666")
        self.status.setWordWrap(True)
        layout.addWidget(self.status)
        self.results: dict[str, Evaluation] = {}
        self.set_available(False)

    def showEvent(self, event: QShowEvent) -> None:
        super().showEvent(event)
        self._fit_width()

    def _fit_width(self) -> None:
        """Never narrower than the row labels and three whole value columns."""
        labels = self.table.verticalHeader().sizeHint().width()
        scroll = self.table.verticalScrollBar().sizeHint().width()
        frame = 2 * self.table.frameWidth() + 8
        self.table.setMinimumWidth(labels + 3 * self.column_width + scroll + frame)

    def set_available(self, has_truth: bool) -> None:
        """A document without a truth has nothing to compare with."""
        self.results.clear()
        self.table.setEnabled(has_truth)
        for row in range(len(ROWS)):
            for col in range(3):
                self.table.setItem(row, col, QTableWidgetItem(""))
        self.status.setText(
            "Evaluating…" if has_truth else "This document has no ground truth to compare with."
        )

    def set_busy(self, busy: bool) -> None:
        if busy:
            self.status.setText("Evaluating…")

    def show_result(self, label: str, result: Evaluation, seconds: float) -> None:
        """Show the evaluation of ``label`` ("uncorrected" or "current")."""
        self.results[label] = result
        col = 0 if label == "uncorrected" else 1
        for row, (_name, get, fmt, _better) in enumerate(ROWS):
            item = QTableWidgetItem(_text(get(result), fmt))
            item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            self.table.setItem(row, col, item)
        self._changes()
        self.status.setText(f"Evaluated in {seconds:.2f} s against the document's truth.")

    def _changes(self) -> None:
        before, after = self.results.get("uncorrected"), self.results.get("current")
        if before is None or after is None:
            return
        bold = QFont()
        bold.setBold(True)
        for row, (_name, get, fmt, better) in enumerate(ROWS):
            a, b = get(before), get(after)
            item = QTableWidgetItem("")
            if math.isfinite(a) and math.isfinite(b) and abs(b - a) > 1e-12:
                d = b - a
                text = fmt.format(abs(d))
                if text == fmt.format(0.0):  # a change too small to show: no colour
                    item.setText("±" + text)
                    item.setForeground(QBrush(QColor(120, 120, 120)))
                else:
                    item.setText(("+" if d > 0 else "−") + text.lstrip("-"))
                    good = (d > 0) == better
                    colour = QColor(46, 125, 50) if good else QColor(179, 38, 30)
                    item.setForeground(QBrush(colour))
                    item.setFont(bold)
            item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            self.table.setItem(row, 2, item)

    def value(self, label: str, row_name: str) -> str:
        """The text shown for a metric (for tests)."""
        col = 0 if label == "uncorrected" else 1
        row = [r[0] for r in ROWS].index(row_name)
        item = self.table.item(row, col)
        return item.text() if item is not None else ""
