"""Every modal question the editor asks, in one place (tests replace these functions).

Messages are one line of text, never a traceback.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QLabel,
    QMessageBox,
    QWidget,
)

DOCUMENT_FILTER = "floored documents (*.floored.json *.json);;All files (*)"


def error(parent: QWidget | None, title: str, text: str) -> None:
    """Show an error."""
    QMessageBox.critical(parent, title, text)


def save_changes_box(parent: QWidget | None, name: str) -> QMessageBox:
    """The unsaved-changes question, with a mnemonic on every button."""
    box = QMessageBox(
        QMessageBox.Icon.Warning,
        "Unsaved changes",
        f"Save the changes to {name} before closing?",
        QMessageBox.StandardButton.Save
        | QMessageBox.StandardButton.Discard
        | QMessageBox.StandardButton.Cancel,
        parent,
    )
    box.setInformativeText("Your changes will be lost if you don't save them.")
    box.setDefaultButton(QMessageBox.StandardButton.Save)
    for button, text in (
        (QMessageBox.StandardButton.Save, "&Save"),
        (QMessageBox.StandardButton.Discard, "Do&n't Save"),
        (QMessageBox.StandardButton.Cancel, "&Cancel"),
    ):
        box.button(button).setText(text)
    return box


def ask_save_changes(parent: QWidget | None, name: str) -> str:
    """'save', 'discard' or 'cancel' for a document with unsaved changes."""
    box = save_changes_box(parent, name)
    answer = box.exec()
    return {
        QMessageBox.StandardButton.Save: "save",
        QMessageBox.StandardButton.Discard: "discard",
    }.get(QMessageBox.StandardButton(answer), "cancel")


def ask_restore(parent: QWidget | None, name: str, when: str) -> bool:
    """Whether to restore a recovery copy left by a crash (False discards it)."""
    answer = QMessageBox.question(
        parent,
        "Recover unsaved changes",
        f"floored found unsaved changes to {name} from {when}, left when the editor "
        "stopped unexpectedly.\n\nRestore them? (No discards the recovery copy.)",
        QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
        QMessageBox.StandardButton.Yes,
    )
    return answer == QMessageBox.StandardButton.Yes


def confirm(parent: QWidget | None, title: str, text: str, action: str) -> bool:
    """Whether to go on with something that cannot be had otherwise (``action`` names
    the button that goes on; Cancel is the default)."""
    box = QMessageBox(
        QMessageBox.Icon.Warning, title, text, QMessageBox.StandardButton.NoButton, parent
    )
    go = box.addButton(action, QMessageBox.ButtonRole.AcceptRole)
    cancel = box.addButton(QMessageBox.StandardButton.Cancel)
    cancel.setText("&Cancel")
    box.setDefaultButton(cancel)
    box.exec()
    return box.clickedButton() is go


def ask_despite_errors(parent: QWidget | None, action: str, errors: list[str]) -> bool:
    """Whether to ``action`` ("Save", "Export") a plan the validator finds errors in;
    Cancel is the default."""
    n = len(errors)
    shown = "\n".join(f"• {e}" for e in errors[:5]) + (f"\n… and {n - 5} more" if n > 5 else "")
    box = QMessageBox(
        QMessageBox.Icon.Warning,
        f"{action} with errors",
        f"The validator finds {n} error{'s' * (n != 1)} in this plan. {action} it anyway?",
        QMessageBox.StandardButton.NoButton,
        parent,
    )
    box.setInformativeText(shown + "\n\nThe Validator panel lists them all and frames each.")
    go = box.addButton(f"&{action} anyway", QMessageBox.ButtonRole.AcceptRole)
    cancel = box.addButton(QMessageBox.StandardButton.Cancel)
    cancel.setText("&Cancel")
    box.setDefaultButton(cancel)
    box.exec()
    return box.clickedButton() is go


def open_path(parent: QWidget | None, folder: str) -> str | None:
    """A document to open, or None."""
    path, _ = QFileDialog.getOpenFileName(parent, "Open document", folder, DOCUMENT_FILTER)
    return path or None


def save_path(
    parent: QWidget | None, title: str, suggested: str, filters: str = DOCUMENT_FILTER
) -> str | None:
    """Where to save, or None."""
    path, _ = QFileDialog.getSaveFileName(parent, title, suggested, filters)
    return path or None


def info(parent: QWidget | None, title: str, text: str) -> None:
    """Show a message."""
    QMessageBox.information(parent, title, text)


def _spin(suffix: str, limit: float, decimals: int, step: float) -> QDoubleSpinBox:
    spin = QDoubleSpinBox()
    spin.setRange(-limit, limit)
    spin.setDecimals(decimals)
    spin.setSingleStep(step)
    spin.setSuffix(suffix)
    spin.setValue(0.0)
    spin.setMinimumWidth(130)
    spin.setAlignment(Qt.AlignmentFlag.AlignRight)
    return spin


class NumberDialog(QDialog):
    """A small form of spin boxes with OK and Cancel (OK is the default)."""

    def __init__(self, parent: QWidget | None, title: str, note: str):
        super().__init__(parent)
        self.setWindowTitle(title)
        self.form = QFormLayout(self)
        hint = QLabel(note)
        hint.setWordWrap(True)
        self.form.addRow(hint)
        self.buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)

    def finish(self) -> None:
        """Add the buttons under the rows added so far."""
        self.form.addRow(self.buttons)


class MoveDialog(NumberDialog):
    """Edit > Move selection: dx and dy in metres (y up, as the canvas shows it)."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(
            parent, "Move selection", "Move the selected rooms and walls by (metres, y up):"
        )
        self.dx = _spin(" m", 10_000.0, 3, 0.1)
        self.dy = _spin(" m", 10_000.0, 3, 0.1)
        self.form.addRow("&Δx:", self.dx)
        self.form.addRow("&Δy:", self.dy)
        self.finish()

    def values(self) -> tuple[float, float]:
        return self.dx.value(), self.dy.value()


class RotateDialog(NumberDialog):
    """Edit > Rotate selection: degrees counter-clockwise about the centroid."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(
            parent,
            "Rotate selection",
            "Turn the selected rooms and walls about their centroid (positive: counter-clockwise):",
        )
        self.angle = _spin("°", 360.0, 2, 1.0)
        self.form.addRow("&Angle:", self.angle)
        self.finish()

    def value(self) -> float:
        return self.angle.value()


def ask_move(parent: QWidget | None) -> tuple[float, float] | None:
    """(dx, dy) in metres to move the selection by, or None (canceled)."""
    dialog = MoveDialog(parent)
    dialog.dx.selectAll()
    return dialog.values() if dialog.exec() == QDialog.DialogCode.Accepted else None


def ask_rotate(parent: QWidget | None) -> float | None:
    """Degrees counter-clockwise to turn the selection by, or None (canceled)."""
    dialog = RotateDialog(parent)
    dialog.angle.selectAll()
    return dialog.value() if dialog.exec() == QDialog.DialogCode.Accepted else None


def ask_georef(
    parent: QWidget | None, current: dict[str, float] | None
) -> tuple[bool, dict[str, float] | None]:
    """(changed, georef): the document's new georeference (None: remove it), or
    (False, None) when canceled."""
    from floored.app.georef_dialog import GeorefDialog
    from floored.errors import InputError

    dialog = GeorefDialog(current, parent)
    while dialog.exec() == QDialog.DialogCode.Accepted:
        try:
            return True, dialog.georef()
        except InputError as exc:
            error(parent, "Georeference", str(exc))
    return False, None
