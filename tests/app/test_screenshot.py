"""Screenshots of the main window reviewing the bundled lab with the built-in cues: at
1600 x 1000, at 1024 x 700, and at 1.5x scale (in a process of its own, see
``window_probe.py``). ``FLOORED_SCREENSHOT=docs/screenshot.png`` writes the 1600 x 1000
one where the README shows it; ``FLOORED_SCREENSHOTS=DIR`` writes all three into DIR;
otherwise they go to a temporary folder."""

from __future__ import annotations

import os
from pathlib import Path

from app_helpers import CornerCue, DeleteRoomsCue, make_registry
from layout_checks import clipped_metrics, review_like_a_person
from PySide6.QtGui import QImage
from test_layout import probe

from floored.registry import Registry


def builtin_or_test_cues() -> Registry:
    registry = Registry.discover(entry_points_too=True)
    if {"walls", "rooms"} <= {r.id for r in registry.loaded()}:
        return registry
    return make_registry(CornerCue, DeleteRoomsCue)


def target(tmp_path: Path, name: str) -> Path:
    folder = os.environ.get("FLOORED_SCREENSHOTS")
    path = Path(folder) / name if folder else tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def check_drawn(image: QImage, size: tuple[int, int]) -> None:
    assert (image.width(), image.height()) == size
    colours = {image.pixel(x, y) for x in range(0, size[0], 7) for y in range(0, size[1], 7)}
    assert len(colours) > 100  # a drawn window, not a blank one


def test_screenshots(qtbot, qapp, make_window, tmp_path):
    window = make_window(None, registry=builtin_or_test_cues(), size=(1600, 1000))
    review_like_a_person(window, qapp)
    window.setWindowTitle("lab.floored.json[*] — floored")
    image = window.grab().toImage()
    check_drawn(image, (1600, 1000))
    assert clipped_metrics(window) == []
    readme = os.environ.get("FLOORED_SCREENSHOT")
    assert image.save(str(Path(readme) if readme else target(tmp_path, "screenshot-1600x1000.png")))
    if readme:
        assert image.save(str(target(tmp_path, "screenshot-1600x1000.png")))

    window.resize(1024, 700)
    window.default_layout()
    qapp.processEvents()
    window.fit()
    qapp.processEvents()
    image = window.grab().toImage()
    check_drawn(image, (1024, 700))
    assert window.canvas.width() >= 0.6 * 1024
    assert clipped_metrics(window) == []
    assert image.save(str(target(tmp_path, "screenshot-1024x700.png")))


def test_screenshot_at_one_and_a_half_times(tmp_path):
    shot = target(tmp_path, "screenshot-1.5x.png")
    report = probe(tmp_path, 1.5, "--size", "1024", "700", "--shot", str(shot))
    assert report["saved"] and report["image"] == [1536, 1050]
    assert report["clipped"] == []
    assert report["canvas"][0] >= 0.6 * 1024
    check_drawn(QImage(str(shot)), (1536, 1050))
