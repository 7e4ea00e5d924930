"""Fixtures for the editor tests: private settings, a sample floor, a window.

Every test gets its own QSettings and application-data folder (never the user's), and
modal dialogs are replaced by recorders, so the suite runs unattended and offscreen.
"""

from __future__ import annotations

import copy
import os
import tempfile

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from app_helpers import (  # noqa: E402
    CornerCue,
    DeleteRoomsCue,
    DialogRecorder,
    make_registry,
    sample_document,
)

from floored.app import settings  # noqa: E402
from floored.model import Document  # noqa: E402
from floored.registry import Registry  # noqa: E402

settings.use_directory(tempfile.mkdtemp(prefix="floored-test-"))  # before any QSettings


# ---------------------------------------------------------------- fixtures


@pytest.fixture(autouse=True)
def private_settings(tmp_path, qapp):
    """Settings and recovery copies under tmp_path, never the user's."""
    settings.set_identity()
    settings.use_directory(tmp_path / "app")
    yield


@pytest.fixture
def dialog(monkeypatch) -> DialogRecorder:
    recorder = DialogRecorder()
    recorder.install(monkeypatch)
    return recorder


_CACHE: dict[str, Document] = {}


@pytest.fixture
def lab_doc() -> Document:
    """The simulated lab with its truth (the bundled sample, or simulated)."""
    if "lab" not in _CACHE:
        _CACHE["lab"] = sample_document()
    return copy.deepcopy(_CACHE["lab"])


@pytest.fixture
def raw_doc(lab_doc) -> Document:
    """The lab without its truth: no evaluation runs in the background."""
    lab_doc.truth = None
    return lab_doc


@pytest.fixture
def registry() -> Registry:
    return make_registry(CornerCue, DeleteRoomsCue)


@pytest.fixture
def make_window(qtbot, dialog):
    """Make a shown main window on a document."""
    from floored.app.main_window import MainWindow

    def make(
        doc: Document | None = None, path=None, registry: Registry | None = None, size=(1400, 900)
    ):
        window = MainWindow(
            registry=registry or make_registry(CornerCue, DeleteRoomsCue), autosave_ms=3_600_000
        )
        qtbot.addWidget(window)
        if not window.layout_restored:
            window.resize(*size)
            window.default_layout()
        window.show()
        qtbot.waitExposed(window)
        if doc is not None:
            window.open_document(doc, path)
        window.activateWindow()
        window.fit()
        return window

    return make


@pytest.fixture
def window(make_window, raw_doc):
    return make_window(raw_doc)
