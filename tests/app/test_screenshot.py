"""A screenshot of the main window at 1600x1000, reviewing the bundled lab with the
built-in cues. ``FLOORED_SCREENSHOT=docs/screenshot.png pytest tests/app -k screenshot``
writes it where the README shows it; otherwise it goes to a temporary folder."""

from __future__ import annotations

import os
from pathlib import Path

from app_helpers import CornerCue, DeleteRoomsCue, make_registry, run_all, wait_metrics
from PySide6.QtGui import QImage

from floored.registry import Registry


def builtin_or_test_cues() -> Registry:
    registry = Registry.discover(entry_points_too=True)
    if {"walls", "rooms"} <= {r.id for r in registry.loaded()}:
        return registry
    return make_registry(CornerCue, DeleteRoomsCue)


def test_screenshot(qtbot, qapp, make_window, lab_doc, tmp_path):
    window = make_window(lab_doc, path=None, registry=builtin_or_test_cues(), size=(1600, 1000))
    window.session.title = "lab.floored.json"
    window.setWindowTitle("lab.floored.json[*] — floored")
    run_all(qtbot, window, timeout=30000)
    panel = window.proposals_panel
    props = panel.proposals()
    sure = [p for p in props if p.confidence >= 0.9]
    if sure:
        window.accept(sure[: max(1, len(sure) - 2)])
    corners = window.cues_panel.pages.get("corners")
    if corners is not None:  # corners need the accepted hallways: run them again
        with qtbot.waitSignal(window.runner.finished, timeout=30000):
            corners.run.click()
        window.accept([p for p in panel.proposals() if p.cue == "corners"][:-1])
    rejected = next((p for p in panel.proposals() if panel.state(p) == "pending"), None)
    if rejected is not None:
        window.reject(rejected)
    pending = [p for p in panel.proposals() if panel.state(p) == "pending"]
    if pending:
        panel.select(pending[len(pending) // 2])
    window.flush()
    window.fit()
    wait_metrics(qtbot, window, timeout=30000)
    qapp.processEvents()
    image: QImage = window.grab().toImage()
    assert (image.width(), image.height()) == (1600, 1000)
    colours = {image.pixel(x, y) for x in range(0, 1600, 7) for y in range(0, 1000, 7)}
    assert len(colours) > 100  # a drawn window, not a blank one
    target = Path(os.environ.get("FLOORED_SCREENSHOT") or tmp_path / "screenshot.png")
    target.parent.mkdir(parents=True, exist_ok=True)
    assert image.save(str(target))
