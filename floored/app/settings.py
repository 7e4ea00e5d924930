"""Where the editor keeps its settings and recovery copies.

Everything goes through :class:`Settings` (an INI-format QSettings) and
:func:`data_dir`, so that tests and benchmarks can move both to a temporary folder with
:func:`use_directory` and never touch the user's own.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QByteArray, QCoreApplication, QSettings, QStandardPaths

from floored.cues.options import CueOptions

ORGANIZATION = "floored"
APPLICATION = "floored"
MAX_RECENT = 10

_data_override: Path | None = None

ACCEPT_ALL_DEFAULT = CueOptions().min_confidence
"""Where 'Accept all' starts: the confidence from which ``floored optimize``'s default
policy accepts (0.5, the cues' ``min_confidence``), so that one click gives the plan
the batch gives. At 0.80 (until session 13) it left out the corners and walls between,
and the plan came out worse than the batch's and than its input: on the lab, seed 1,
landmark p90 1.64 -> 1.75 m (the batch: 1.23), on wing45 seed 1 3.37 -> 3.39 m (1.19)."""


def set_identity() -> None:
    """Name the application, which QSettings and QStandardPaths use for their paths."""
    QCoreApplication.setOrganizationName(ORGANIZATION)
    QCoreApplication.setApplicationName(APPLICATION)


def use_directory(folder: str | Path) -> None:
    """Keep settings and application data under ``folder`` (for tests and benchmarks)."""
    global _data_override
    folder = Path(folder)
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(
        QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(folder / "settings")
    )
    _data_override = folder / "data"


def data_dir() -> Path:
    """The application data folder, ``floored`` in the user's data folder
    (``~/.local/share/floored``), unless moved. Not AppDataLocation: that is
    organisation/application, ``floored/floored``."""
    if _data_override is not None:
        return _data_override
    location = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.GenericDataLocation)
    return Path(location) / APPLICATION if location else Path.home() / ".floored"


class Settings:
    """Typed access to the editor's QSettings: recent files, layout, layers, folders."""

    def __init__(self) -> None:
        self.qsettings = QSettings(
            QSettings.Format.IniFormat, QSettings.Scope.UserScope, ORGANIZATION, APPLICATION
        )

    # -- recent files

    def recent_files(self) -> list[str]:
        """Recently opened documents, newest first."""
        value = self.qsettings.value("files/recent", [])
        if isinstance(value, str):
            value = [value] if value else []
        return [str(v) for v in (value or [])]

    def add_recent(self, path: str | Path) -> None:
        """Put ``path`` first in the recent files."""
        path = str(Path(path).resolve())
        items = [p for p in self.recent_files() if p != path]
        self.qsettings.setValue("files/recent", [path, *items][:MAX_RECENT])

    def remove_recent(self, path: str) -> None:
        """Forget ``path`` (e.g. it no longer opens)."""
        self.qsettings.setValue("files/recent", [p for p in self.recent_files() if p != path])

    def last_dir(self) -> str:
        """The folder of the last file dialog."""
        return str(self.qsettings.value("files/last_dir", str(Path.home())))

    def set_last_dir(self, folder: str | Path) -> None:
        self.qsettings.setValue("files/last_dir", str(folder))

    # -- window layout

    def window_state(self) -> tuple[QByteArray | None, QByteArray | None]:
        """The saved (geometry, dock state) of the main window, when there are any."""
        geometry = self.qsettings.value("window/geometry")
        state = self.qsettings.value("window/state")
        return (
            geometry if isinstance(geometry, QByteArray) else None,
            state if isinstance(state, QByteArray) else None,
        )

    def window_screen(self) -> str:
        """The screen (logical size and pixel ratio) the layout was saved on."""
        return str(self.qsettings.value("window/screen", ""))

    def set_window_state(self, geometry: QByteArray, state: QByteArray, screen: str = "") -> None:
        self.qsettings.setValue("window/geometry", geometry)
        self.qsettings.setValue("window/state", state)
        self.qsettings.setValue("window/screen", screen)

    def clear_window_state(self) -> None:
        """Forget the saved layout (it does not fit the screen)."""
        for key in ("window/geometry", "window/state", "window/screen"):
            self.qsettings.remove(key)

    # -- layers and review

    def layer_visible(self, key: str, default: bool) -> bool:
        """Whether a canvas layer was left visible."""
        return _as_bool(self.qsettings.value(f"layers/{key}", default))

    def set_layer_visible(self, key: str, visible: bool) -> None:
        self.qsettings.setValue(f"layers/{key}", visible)

    def accept_threshold(self) -> float:
        """The confidence of 'Accept all above' (``ACCEPT_ALL_DEFAULT`` until changed)."""
        try:
            return float(self.qsettings.value("review/accept_threshold", ACCEPT_ALL_DEFAULT))
        except (TypeError, ValueError):
            return ACCEPT_ALL_DEFAULT

    def set_accept_threshold(self, value: float) -> None:
        self.qsettings.setValue("review/accept_threshold", float(value))

    def choice(self, key: str, default: str) -> str:
        """A remembered editor choice (``editor/KEY``): snapping, how proposals show."""
        return str(self.qsettings.value(f"editor/{key}", default))

    def set_choice(self, key: str, value: str) -> None:
        self.qsettings.setValue(f"editor/{key}", str(value))

    def sync(self) -> None:
        """Write pending changes to disk."""
        self.qsettings.sync()


def _as_bool(value: object) -> bool:
    if isinstance(value, str):
        return value.lower() in ("1", "true", "yes", "on")
    return bool(value)
