"""The export dialog: a format, a file and that format's options, in one window.

Built from :data:`floored.app.export_formats.EXPORT_FORMATS` and
:data:`~floored.app.export_formats.OPTIONS`: one row per option, shown only for the
formats that take it, so a new format or option needs no code here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QWidget,
)

from floored.app import dialogs
from floored.app.export_formats import (
    BY_KEY,
    EXPORT_FORMATS,
    OPTIONS,
    SCALE_CHOICES,
    ExportFormat,
    clean_options,
)
from floored.errors import InputError


class ExportDialog(QDialog):
    """Choose a format, a file and the options; :meth:`choice` reads them back.

    ``remembered`` is what :class:`floored.app.exports.ExportMemory` kept for the
    document: ``format`` (a key), ``paths`` and ``options`` by format key.
    """

    def __init__(
        self,
        parent: QWidget | None,
        base: Path,
        remembered: dict[str, Any] | None = None,
        georef_note: str = "",
    ) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export")
        self.setMinimumWidth(560)
        self.base = base
        memory = remembered or {}
        self.paths: dict[str, str] = dict(memory.get("paths") or {})
        self.options: dict[str, dict[str, Any]] = {
            k: dict(v) for k, v in (memory.get("options") or {}).items() if isinstance(v, dict)
        }
        form = QFormLayout(self)
        self.form = form
        self.format_box = QComboBox()
        for fmt in EXPORT_FORMATS:
            self.format_box.addItem(fmt.text.replace("&", "").rstrip("…"), fmt.key)
        form.addRow("&Format", self.format_box)
        self.path_edit = QLineEdit()
        browse = QPushButton("&Browse…")
        browse.clicked.connect(self.browse)
        row = QHBoxLayout()
        row.addWidget(self.path_edit, 1)
        row.addWidget(browse)
        form.addRow("File", row)
        self.widgets: dict[str, QWidget] = {}
        for opt in OPTIONS.values():
            widget = self._widget(opt.name)
            widget.setToolTip(opt.tip)
            self.widgets[opt.name] = widget
            form.addRow(opt.label, widget)
        self.georef_note = georef_note
        self.note = QLabel()
        self.note.setWordWrap(True)
        form.addRow(self.note)
        self.error = QLabel()
        self.error.setStyleSheet("color: #b00020")
        self.error.setWordWrap(True)
        form.addRow(self.error)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        buttons.button(QDialogButtonBox.StandardButton.Ok).setText("&Export")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self._shown: ExportFormat | None = None
        self.format_box.currentIndexChanged.connect(self._format_changed)
        start = memory.get("format")
        index = self.format_box.findData(start if start in BY_KEY else EXPORT_FORMATS[0].key)
        self.format_box.setCurrentIndex(index)
        self._format_changed()

    def _widget(self, name: str) -> QWidget:
        opt = OPTIONS[name]
        if opt.kind == "number":
            spin = QDoubleSpinBox()
            spin.setRange(opt.minimum, opt.maximum)
            spin.setDecimals(opt.decimals)
            spin.setSingleStep(opt.step)
            spin.setSuffix(opt.suffix)
            return spin
        if opt.kind == "scale":
            combo = QComboBox()
            combo.setEditable(True)
            combo.addItems(SCALE_CHOICES)
            return combo
        edit = QLineEdit()
        edit.setPlaceholderText("LAT,LON,BEARING (blank: the document's)")
        return edit

    def fmt(self) -> ExportFormat:
        """The format chosen."""
        return BY_KEY[self.format_box.currentData()]

    def _format_changed(self) -> None:
        """Keep the options of the format left, show the chosen one's, and its file."""
        if self._shown is not None:
            self.options[self._shown.key] = self.values(self._shown)
            if self.path_edit.text().strip():
                self.paths[self._shown.key] = self.path_edit.text().strip()
        fmt = self.fmt()
        self._shown = fmt
        values = clean_options(fmt, self.options.get(fmt.key))
        for name, widget in self.widgets.items():
            self.form.setRowVisible(widget, name in fmt.options)
            if name in values:
                self._set(name, values[name])
        suggested = self.base.with_name(
            self.base.name + ("-occupancy" if fmt.style == "occupancy" else "")
        )
        self.path_edit.setText(self.paths.get(fmt.key) or str(suggested) + fmt.suffix)
        need = "required" if fmt.georef_required else "optional"
        self.note.setText(f"Georeference {need}. {self.georef_note}".strip())
        self.note.setVisible("georef" in fmt.options)
        self.error.clear()

    def _set(self, name: str, value: Any) -> None:
        widget = self.widgets[name]
        if isinstance(widget, QDoubleSpinBox):
            widget.setValue(float(value))
        elif isinstance(widget, QComboBox):
            widget.setCurrentText(str(value))
        elif isinstance(widget, QLineEdit):
            widget.setText(str(value))

    def values(self, fmt: ExportFormat | None = None) -> dict[str, Any]:
        """``fmt``'s (by default the chosen format's) options as the widgets hold them."""
        out: dict[str, Any] = {}
        for name in (fmt or self.fmt()).options:
            widget = self.widgets[name]
            if isinstance(widget, QDoubleSpinBox):
                out[name] = widget.value()
            elif isinstance(widget, QComboBox):
                out[name] = widget.currentText().strip() or "auto"
            elif isinstance(widget, QLineEdit):
                out[name] = widget.text().strip()
        return out

    def browse(self) -> None:
        fmt = self.fmt()
        path = dialogs.save_path(
            self, f"Export {fmt.to.upper()}", self.path_edit.text(), fmt.filter
        )
        if path:
            self.path_edit.setText(path)

    def accept(self) -> None:
        """Check the options as ``floored export`` would before closing."""
        from floored.export.sheet import parse_scale
        from floored.io.geojson import parse_georef

        values = self.values()
        try:
            if not self.path_edit.text().strip():
                raise InputError("choose a file to export to")
            if values.get("scale"):
                parse_scale(values["scale"])
            if values.get("georef"):
                parse_georef(values["georef"])
        except InputError as exc:
            self.error.setText(str(exc))
            return
        super().accept()

    def choice(self) -> tuple[ExportFormat, str, dict[str, Any]]:
        """(format, file, options) as chosen."""
        return self.fmt(), self.path_edit.text().strip(), self.values()

    def remembered(self) -> dict[str, Any]:
        """What to keep for the document: the format, and every format's file and options."""
        fmt, path, values = self.choice()
        return {
            "format": fmt.key,
            "paths": {**self.paths, fmt.key: path},
            "options": {**self.options, fmt.key: values},
        }
