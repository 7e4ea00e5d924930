"""The plugins dialog: what ``floored plugins`` lists, as a table (id, name, version,
origin, status, error or note), loaded cues first. Read from the registry's records
(the cues' manifests): opening it imports no cue code."""

from __future__ import annotations

from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QLabel,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from floored.registry import Registry

COLUMNS = ("id", "name", "version", "origin", "status", "error")
STATUS_COLOUR = {
    "loaded": QColor(46, 125, 50),
    "disabled": QColor(120, 120, 120),
    "failed": QColor(179, 38, 30),
    "incompatible": QColor(170, 110, 0),
}


class PluginsDialog(QDialog):
    """Every registry record, loaded or not, with why not."""

    def __init__(self, registry: Registry, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Plugins")
        self.resize(860, 360)
        layout = QVBoxLayout(self)
        records = sorted(registry.records, key=lambda r: (not r.loaded, r.id))
        loaded = sum(r.loaded for r in records)
        layout.addWidget(
            QLabel(
                f"{loaded} of {len(records)} registered cues loaded. "
                "Cues come from the 'floored.cues' entry points and the "
                "folders in FLOORED_PLUGIN_PATH."
            )
        )
        self.table = QTableWidget(len(records), len(COLUMNS))
        self.table.setObjectName("plugins")
        self.table.setHorizontalHeaderLabels([c.capitalize() for c in COLUMNS])
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setAlternatingRowColors(True)
        for row, r in enumerate(records):
            for col, value in enumerate(
                (r.id, r.name, r.version, r.origin, r.status, r.error or r.note)
            ):
                item = QTableWidgetItem(value)
                item.setToolTip(value)
                if col == 4:
                    item.setForeground(QBrush(STATUS_COLOUR.get(r.status, QColor(0, 0, 0))))
                self.table.setItem(row, col, item)
        header = self.table.horizontalHeader()
        for col in range(len(COLUMNS) - 1):
            header.setSectionResizeMode(col, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(len(COLUMNS) - 1, QHeaderView.ResizeMode.Stretch)
        layout.addWidget(self.table, 1)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        buttons.accepted.connect(self.accept)
        layout.addWidget(buttons)

    def rows(self) -> list[tuple[str, ...]]:
        """The table's text, row by row (for tests)."""
        return [
            tuple(self.table.item(r, c).text() for c in range(len(COLUMNS)))
            for r in range(self.table.rowCount())
        ]
