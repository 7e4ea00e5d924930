"""Layouts that hold at any size and scale (issue 9, bug 6): the canvas keeps 60% of a
1024 x 700 window, saved layouts that do not fit the screen are dropped, and the
metrics stay readable at 1.5x."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from layout_checks import clipped_metrics, fake_evaluation
from PySide6.QtCore import Qt

from floored.app.main_window import MainWindow
from floored.app.settings import Settings

PROBE = Path(__file__).with_name("window_probe.py")
SCREEN = {
    "screens": [
        {
            "name": "probe",
            "x": 0,
            "y": 0,
            "width": 1920,
            "height": 1080,
            "logicalDpi": 96,
            "logicalBaseDpi": 96,
            "dpr": 1,
        }
    ]
}
"""A 1920 x 1080 screen for the probe (offscreen's own is 800 x 800)."""


def probe(tmp_path: Path, scale: float, *args: str) -> dict:
    """Run window_probe.py at ``scale`` on a 1920 x 1080 screen."""
    config = tmp_path / "screen.json"
    config.write_text(json.dumps(SCREEN))
    env = dict(
        os.environ,
        QT_QPA_PLATFORM=f"offscreen:configfile={config}",
        QT_SCALE_FACTOR=f"{scale:g}",
    )
    done = subprocess.run(
        [sys.executable, str(PROBE), str(tmp_path / "probe-app"), *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def fill_metrics(window: MainWindow) -> None:
    window.metrics_panel.show_result("uncorrected", fake_evaluation(1.0), 0.1)
    window.metrics_panel.show_result("current", fake_evaluation(0.5), 0.1)


def test_the_canvas_keeps_most_of_a_small_window(qtbot, qapp, make_window, raw_doc):
    window = make_window(raw_doc, size=(1024, 700))
    fill_metrics(window)
    qapp.processEvents()
    assert window.canvas.width() >= 0.6 * window.width()
    assert window.canvas.height() >= 0.8 * window.height()
    assert clipped_metrics(window) == []
    for key in ("proposals", "metrics", "cues", "layers"):  # every panel still there
        assert not window.docks[key].isHidden()


def test_the_canvas_keeps_most_of_a_large_window(qtbot, qapp, make_window, raw_doc):
    window = make_window(raw_doc, size=(1600, 1000))
    fill_metrics(window)
    qapp.processEvents()
    assert window.canvas.width() >= 0.58 * window.width()
    assert clipped_metrics(window) == []


def test_a_layout_that_does_not_fit_the_screen_is_dropped(qtbot, make_window):
    big = make_window(size=(780, 760))
    big.resizeDocks([big.docks["proposals"]], [560], Qt.Orientation.Horizontal)
    big.close()  # saves its layout, for this screen
    saved = Settings()
    assert saved.window_state()[0] is not None and saved.window_screen() == big.screen_key()
    saved.set_window_state(*saved.window_state(), "2560x1400@1")  # saved on another screen
    window = MainWindow(autosave_ms=3_600_000)
    qtbot.addWidget(window)
    assert Settings().window_state() == (None, None)  # dropped
    screen = window.screen().availableGeometry()
    assert window.width() <= screen.width() and window.height() <= screen.height()


def test_a_saved_layout_that_squeezes_the_canvas_gives_way(qtbot, qapp):
    first = MainWindow(autosave_ms=3_600_000)
    qtbot.addWidget(first)
    first.show()
    qtbot.waitExposed(first)
    qapp.processEvents()
    first.resizeDocks(
        [first.docks["proposals"]], [int(first.width() * 0.7)], Qt.Orientation.Horizontal
    )
    qapp.processEvents()
    squeezed = first.canvas.width()
    assert squeezed < 0.3 * first.width()  # what a user made, or another dpi
    first.close()
    window = MainWindow(autosave_ms=3_600_000)
    qtbot.addWidget(window)
    assert Settings().window_state()[1] is not None  # it fits the screen: restored
    window.show()
    qtbot.waitExposed(window)
    qtbot.waitUntil(lambda: window.canvas.width() > 1.5 * squeezed, timeout=2000)
    assert window.canvas.width() >= 0.45 * window.width()  # a 736 px window on this screen


def test_at_one_and_a_half_times_a_layout_saved_at_1x_is_dropped_and_all_reads(tmp_path):
    saved = probe(tmp_path, 1.0, "--size", "1600", "1000", "--close")
    assert saved["canvas"][0] >= 0.58 * saved["window"][0]
    scaled = probe(tmp_path, 1.5)  # the same settings, at 1.5x: a 1280 x 720 screen
    assert scaled["dpr"] == 1.5 and scaled["screen"] != saved["screen"]
    width, height = scaled["window"]
    assert width <= 1280 and height <= 720
    assert scaled["canvas"][0] >= 0.6 * width
    assert scaled["clipped"] == []  # 1024 x 700 at 1.5x: test_screenshot_at_one_and_a_half_times


def test_the_default_layout_twice_is_the_layout_once(qtbot, qapp, make_window):
    from PySide6.QtWidgets import QTabBar

    window = make_window(size=(1600, 1000))
    window.resize(1024, 700)
    window.default_layout()
    window.resize(1600, 1000)
    window.default_layout()
    qapp.processEvents()
    bars = [  # Qt parks the tab bars it no longer uses outside the window or under others
        b
        for b in window.findChildren(QTabBar)
        if b.isVisible()
        and b.count()
        and isinstance(window.childAt(b.geometry().center()), QTabBar)
    ]
    assert [[b.tabText(i) for i in range(b.count())] for b in bars] == [
        ["Metrics", "Attributes", "History"]
    ]
    assert window.canvas.width() >= 0.58 * window.width()


def test_a_change_too_small_to_show_has_no_colour(window):
    from layout_checks import fake_evaluation

    panel = window.metrics_panel
    before, after = fake_evaluation(1.0), fake_evaluation(1.0)
    after.orientation_error_deg.p90 = before.orientation_error_deg.p90 + 0.01
    panel.show_result("uncorrected", before, 0.1)
    panel.show_result("current", after, 0.1)
    item = panel.table.item(3, 2)  # orientation p90: 180.0° both, as shown
    assert item.text() == "±0.0°" and not item.font().bold()


def test_no_tab_bar_of_an_earlier_layout_is_left_over_the_canvas(qtbot, qapp):
    from PySide6.QtWidgets import QTabBar

    from floored.registry import Registry

    window = MainWindow(registry=Registry(), autosave_ms=3_600_000)  # first start: 736 px
    qtbot.addWidget(window)
    window.resize(1600, 1000)
    window.default_layout()
    window.show()
    qapp.processEvents()
    over = [
        [b.tabText(i) for i in range(b.count())]
        for b in window.findChildren(QTabBar)
        if b.isVisible() and b.count() and window.canvas.geometry().intersects(b.geometry())
    ]
    assert over == []
    assert window.mode_label.text().startswith("After")


def test_a_new_layout_keeps_the_selected_proposal_in_view(qtbot, qapp, make_window, raw_doc):
    from app_helpers import run_all

    window = make_window(raw_doc, size=(1600, 1000))
    run_all(qtbot, window)
    panel = window.proposals_panel
    panel.select(panel.proposals()[-1])
    window.resize(1024, 700)
    window.default_layout()
    qtbot.wait(30)
    tree = panel.tree
    rect = tree.visualItemRect(tree.currentItem())
    assert tree.viewport().rect().contains(rect)
