"""Fixtures for the export tests: the hand-built test floor and a headless Qt."""

from __future__ import annotations

import os

import pytest
from export_floor import make_floor

from floored.model import Document

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


@pytest.fixture
def floor() -> Document:
    """A fresh copy of the test floor."""
    return make_floor()


@pytest.fixture(autouse=True)
def _qt_application(qapp):
    """A QApplication from pytest-qt before any plan is drawn, as the editor would have:
    the exporter then reuses it instead of creating a QGuiApplication of its own."""
    return qapp
