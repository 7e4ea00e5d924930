"""The Export menu and dialog: every format of ``floored export``, with its options,
remembered per document, through the same exporters as the command line.

The menu has the dialog (Export…, every format and its options) and one quick entry per
format, which asks only for the file and uses the options last chosen for that format.
Both are built from :data:`floored.app.export_formats.EXPORT_FORMATS`.

Remembered per document in QSettings, keyed by the document's resolved path (a hash of
it), not in the document's ``extra``: exporting then never changes the document (no
unsaved-changes mark, no undo step, a saved file stays as it was saved), and output
paths belong to this machine, not to a file that travels. An untitled document's
choices are kept for as long as it is open.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtGui import QAction, QGuiApplication, QKeySequence
from PySide6.QtWidgets import QDialog, QMenu, QWidget

from floored.app import dialogs
from floored.app.export_formats import BY_KEY, EXPORT_FORMATS, ExportFormat, run_export
from floored.app.session import Session
from floored.app.settings import Settings
from floored.errors import InputError, one_line_error

FORMATS: tuple[tuple[str, str, str, str], ...] = tuple(
    (f.to, f.style, f.text, f.filter) for f in EXPORT_FORMATS if not f.georef_required
)
"""(format, style, menu text, file filter) of the entries any document can be written in
(IMDF and OSM also need a georef), derived from EXPORT_FORMATS for older callers."""
SETTINGS_GROUP = "exports"


def _format(to: str, style: str = "plan") -> ExportFormat:
    return BY_KEY[to if style == "plan" else f"{to}-{style}"]


def export(
    session: Session,
    to: str,
    path: str | Path,
    style: str = "plan",
    options: dict[str, Any] | None = None,
) -> list[Path]:
    """Export the session's document; raises InputError for bad input."""
    return run_export(session.doc, _format(to, style), path, options or {})


class ExportMemory:
    """The export choices per document (see the module docstring for where and why)."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.untitled: dict[int, dict[str, Any]] = {}

    @staticmethod
    def key(path: Path) -> str:
        digest = hashlib.sha1(str(path.resolve()).encode("utf-8", "surrogatepass")).hexdigest()
        return f"{SETTINGS_GROUP}/{digest[:20]}"

    def get(self, session: Session) -> dict[str, Any]:
        if session.path is None:
            return self.untitled.get(id(session.doc), {})
        raw = self.settings.qsettings.value(self.key(session.path), "")
        try:
            value = json.loads(str(raw)) if raw else {}
        except ValueError:
            return {}
        return value if isinstance(value, dict) else {}

    def put(self, session: Session, value: dict[str, Any]) -> None:
        if session.path is None:
            self.untitled[id(session.doc)] = value
            return
        self.settings.qsettings.setValue(self.key(session.path), json.dumps(value))

    def update(self, session: Session, fmt: ExportFormat, path: str, options: dict) -> None:
        old = self.get(session)
        self.put(
            session,
            {
                "format": fmt.key,
                "paths": {**(old.get("paths") or {}), fmt.key: path},
                "options": {**(old.get("options") or {}), fmt.key: options},
            },
        )


class ExportMenu(QObject):
    """Builds the Export submenu and runs the exports it offers."""

    message = Signal(str)

    def __init__(self, session: Session, settings: Settings, parent: QWidget):
        super().__init__(parent)
        self.session = session
        self.settings = settings
        self.widget = parent
        self.memory = ExportMemory(settings)
        self.actions: dict[tuple[str, str], QAction] = {}
        self.dialog_action: QAction | None = None
        self.guard: Callable[[str], bool] | None = None
        """Asked before an export ("Export"): False stops it (see FileController.guard)."""
        self._folder: tuple[int, Path] | None = None
        """(document generation, folder) of the last export of the open document."""
        self.last_dialog: QDialog | None = None
        """The dialog last shown (tests read it)."""

    def folder(self) -> Path:
        """Where the export dialog opens: where this document was last exported, else
        beside the document, else the last folder of any file dialog."""
        if self._folder is not None and self._folder[0] == self.session.generation:
            return self._folder[1]
        if self.session.path is not None:
            return self.session.path.resolve().parent
        return Path(self.settings.last_dir())

    def base(self) -> str:
        """The file name stem exports suggest: the document's, else its name."""
        if self.session.path:
            return self.session.path.name.split(".")[0]
        return self.session.doc.name or "floor"

    def fill(self, menu: QMenu) -> None:
        self.dialog_action = menu.addAction("&Export…")
        self.dialog_action.setShortcut(QKeySequence("Ctrl+E"))
        self.dialog_action.setToolTip("Every format with its options, remembered per document")
        self.dialog_action.triggered.connect(lambda _=False: self.ask_in_dialog())
        for fmt in EXPORT_FORMATS:
            action = menu.addAction(fmt.text)
            action.triggered.connect(
                lambda _=False, t=fmt.to, s=fmt.style: self.ask_and_export(t, s)
            )
            if fmt.to != "geojson" and not _exporters_available():
                action.setEnabled(False)
                action.setToolTip("floored.export is not installed")
            self.actions[(fmt.to, fmt.style)] = action

    def make_dialog(self):  # noqa: ANN201 - ExportDialog, imported when first shown
        """The export dialog for the open document, filled from what was remembered."""
        from floored.app.export_dialog import ExportDialog

        georef = self.session.doc.georef
        note = (
            "The document's georef: {:.6f}, {:.6f}, {:g}°.".format(
                georef.get("origin_lat", 0.0),
                georef.get("origin_lon", 0.0),
                georef.get("rotation_deg", 0.0),
            )
            if georef
            else "The document has none."
        )
        dialog = ExportDialog(
            self.widget, self.folder() / self.base(), self.memory.get(self.session), note
        )
        self.last_dialog = dialog
        return dialog

    def ask_in_dialog(self) -> list[Path]:
        """Show the export dialog; export what it chose and remember it."""
        if self.guard is not None and not self.guard("Export"):
            return []
        dialog = self.make_dialog()
        if dialog.exec() != QDialog.DialogCode.Accepted:
            return []
        return self.export_from(dialog)

    def export_from(self, dialog) -> list[Path]:  # noqa: ANN001 - an ExportDialog
        """Run the dialog's choice, remembering it for the document whatever the outcome."""
        fmt, path, options = dialog.choice()
        self.memory.put(self.session, dialog.remembered())
        return self._run(fmt, path, options)

    def ask_and_export(self, to: str, style: str = "plan") -> list[Path]:
        """Ask for a file name, then export with the options last chosen for the format;
        errors are one line in a message box."""
        if self.guard is not None and not self.guard("Export"):
            return []
        fmt = _format(to, style)
        remembered = self.memory.get(self.session)
        options = (remembered.get("options") or {}).get(fmt.key) or {}
        suffix = "-occupancy" if style == "occupancy" else ""
        suggested = (remembered.get("paths") or {}).get(fmt.key) or str(
            self.folder() / f"{self.base()}{suffix}.{to}"
        )
        path = dialogs.save_path(self.widget, f"Export {to.upper()}", suggested, fmt.filter)
        if not path:
            return []
        self.memory.update(self.session, fmt, path, options)
        return self._run(fmt, path, options)

    def _run(self, fmt: ExportFormat, path: str, options: dict[str, Any]) -> list[Path]:
        QGuiApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            written = run_export(self.session.doc, fmt, path, options)
        except InputError as exc:
            dialogs.error(self.widget, "Export failed", str(exc))
            return []
        except Exception as exc:  # noqa: BLE001 - one line, never a traceback
            dialogs.error(self.widget, "Export failed", one_line_error(exc))
            return []
        finally:
            QGuiApplication.restoreOverrideCursor()
        self._folder = (self.session.generation, Path(path).resolve().parent)
        self.settings.set_last_dir(self._folder[1])
        self.message.emit("Exported " + ", ".join(str(p) for p in written))
        return written


def _exporters_available() -> bool:
    try:
        import floored.export  # noqa: F401
    except ImportError:
        return False
    return True
