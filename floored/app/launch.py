"""Starting the editor: the application object, the bundled sample, the first document."""

from __future__ import annotations

import sys
from pathlib import Path

from floored.model import Document
from floored.registry import Registry

SAMPLE = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"
"""The bundled sample: a simulated crowdsourced lab with its truth."""
BUNDLED_DIRS = (SAMPLE.parent, Path(__file__).resolve().parents[1])
"""Folders shipped with floored (the resources, the package): never saved over."""


def is_bundled(path: str | Path) -> bool:
    """Whether ``path`` is a file shipped with floored (a sample, a package resource)."""
    resolved = Path(path).resolve()
    return any(resolved.is_relative_to(folder) for folder in BUNDLED_DIRS)


def place_of(path: str | Path | None, title: str | None) -> tuple[Path | None, str | None]:
    """Where a document opened from ``path`` is saved, and its title: a bundled file
    opens as an untitled copy, so that Save asks where to save it."""
    if path is None or not is_bundled(path):
        return (Path(path) if path is not None else None), title
    name = Path(path).name.removesuffix(".json").removesuffix(".floored")
    return None, f"{name} (sample copy)"


def load_sample() -> tuple[Document, Path | None, str]:
    """The bundled sample (document, path, title); simulated when it is not installed."""
    from floored.io.native import load_document

    if SAMPLE.is_file():
        return load_document(SAMPLE), SAMPLE, SAMPLE.name
    from floored.io.native import parse_document
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    doc = parse_document(simulate(BUILDINGS["lab"](), seed=1, n_particles=500))
    return doc, None, "lab (simulated)"


def application():  # noqa: ANN201 - QApplication, imported lazily
    """The QApplication, made once, named so QSettings and QStandardPaths find it."""
    from PySide6.QtWidgets import QApplication

    from floored.app.settings import set_identity

    app = QApplication.instance() or QApplication(sys.argv[:1])
    set_identity()
    app.setApplicationDisplayName("floored")
    if "Fusion" in _styles():
        app.setStyle("Fusion")
    return app


def _styles() -> list[str]:
    from PySide6.QtWidgets import QStyleFactory

    return list(QStyleFactory.keys())


def run_gui(
    doc: Document | None = None,
    path: str | Path | None = None,
    title: str | None = None,
    registry: Registry | None = None,
) -> int:
    """Open the editor on ``doc`` (from ``path``), or on the bundled sample; returns
    the exit status when the window closes. ``registry`` defaults to the entry points
    and the FLOORED_PLUGIN_PATH folders."""
    app = application()
    from PySide6.QtCore import QTimer

    from floored.app.main_window import MainWindow

    window = MainWindow(registry=registry)
    if doc is None:
        doc, path, title = load_sample()
    elif path is not None:
        window.settings.add_recent(path)
        window.files.recentChanged.emit()
    window.open_document(doc, path, title)
    window.show()
    QTimer.singleShot(0, window.files.offer_recovery)
    QTimer.singleShot(0, window.fit)
    return int(app.exec())
