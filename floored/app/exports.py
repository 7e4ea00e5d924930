"""The Export menu: the current map as DXF, a PNG plan or occupancy map, SVG or GeoJSON,
through the same exporters as ``floored export``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtGui import QAction, QGuiApplication
from PySide6.QtWidgets import QMenu, QWidget

from floored.app import dialogs
from floored.app.session import Session
from floored.app.settings import Settings
from floored.errors import InputError, one_line_error

FORMATS: tuple[tuple[str, str, str, str], ...] = (
    ("dxf", "plan", "&DXF drawing…", "DXF drawings (*.dxf)"),
    ("png", "plan", "&PNG plan…", "PNG images (*.png)"),
    ("png", "occupancy", "PNG &occupancy map…", "PNG images (*.png)"),
    ("svg", "plan", "&SVG plan…", "SVG drawings (*.svg)"),
    ("geojson", "plan", "&GeoJSON…", "GeoJSON (*.geojson *.json)"),
)
"""(format, style, menu text, file filter)."""


def export(session: Session, to: str, path: str | Path, style: str = "plan") -> list[Path]:
    """Export the session's document; raises InputError for bad input."""
    if to == "geojson":
        from floored.io.geojson import export_geojson

        export_geojson(session.doc, path)
        return [Path(path)]
    from floored.export import export_document

    return export_document(session.doc, to, path, style=style)


class ExportMenu(QObject):
    """Builds the Export submenu and runs the exports it offers."""

    message = Signal(str)

    def __init__(self, session: Session, settings: Settings, parent: QWidget):
        super().__init__(parent)
        self.session = session
        self.settings = settings
        self.widget = parent
        self.actions: dict[tuple[str, str], QAction] = {}
        self.guard: Callable[[str], bool] | None = None
        """Asked before an export ("Export"): False stops it (see FileController.guard)."""
        self._folder: tuple[int, Path] | None = None
        """(document generation, folder) of the last export of the open document."""

    def folder(self) -> Path:
        """Where the export dialog opens: where this document was last exported, else
        beside the document, else the last folder of any file dialog."""
        if self._folder is not None and self._folder[0] == self.session.generation:
            return self._folder[1]
        if self.session.path is not None:
            return self.session.path.resolve().parent
        return Path(self.settings.last_dir())

    def fill(self, menu: QMenu) -> None:
        for to, style, text, _filter in FORMATS:
            action = menu.addAction(text)
            action.triggered.connect(lambda _=False, t=to, s=style: self.ask_and_export(t, s))
            if to != "geojson" and not _exporters_available():
                action.setEnabled(False)
                action.setToolTip("floored.export is not installed")
            self.actions[(to, style)] = action

    def ask_and_export(self, to: str, style: str = "plan") -> list[Path]:
        """Ask for a file name, then export; errors are one line in a message box."""
        if self.guard is not None and not self.guard("Export"):
            return []
        filters = next(f for t, s, _x, f in FORMATS if (t, s) == (to, style))
        base = (
            self.session.path.name.split(".")[0]
            if self.session.path
            else self.session.doc.name or "floor"
        )
        suffix = "-occupancy" if style == "occupancy" else ""
        suggested = str(self.folder() / f"{base}{suffix}.{to}")
        path = dialogs.save_path(self.widget, f"Export {to.upper()}", suggested, filters)
        if not path:
            return []
        QGuiApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            written = export(self.session, to, path, style)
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
