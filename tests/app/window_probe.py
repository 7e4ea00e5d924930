"""Opens the main window in a process of its own (for a scale factor or screen the test
process cannot have), then prints what the layout tests measure as one JSON line.

``python window_probe.py SETTINGS_DIR [--size W H] [--close] [--shot PNG]``: with
``--close`` the window is closed (which saves its layout); with ``--shot`` it reviews
the bundled lab as the screenshot test does and saves the window as PNG.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
sys.path.insert(0, str(Path(__file__).resolve().parent))


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("settings")
    parser.add_argument("--size", nargs=2, type=int)
    parser.add_argument("--close", action="store_true")
    parser.add_argument("--shot")
    args = parser.parse_args()

    from floored.app import settings

    settings.use_directory(args.settings)
    from floored.app.launch import application

    app = application()
    from layout_checks import fake_evaluation, layout_report, review_like_a_person
    from PySide6.QtTest import QTest

    from floored.app.main_window import MainWindow

    window = MainWindow(registry=_registry(bool(args.shot)), autosave_ms=3_600_000)
    if args.size:
        window.resize(*args.size)
        window.default_layout()
    window.show()
    QTest.qWaitForWindowExposed(window)
    QTest.qWait(50)
    if args.shot:
        review_like_a_person(window, app)
    else:
        window.metrics_panel.show_result("uncorrected", fake_evaluation(1.0), 0.1)
        window.metrics_panel.show_result("current", fake_evaluation(0.5), 0.1)
    app.processEvents()
    report = layout_report(window)
    if args.shot:
        image = window.grab().toImage()
        report["image"] = [image.width(), image.height()]
        report["saved"] = image.save(args.shot)
    if args.close:
        window.close()
    print(json.dumps(report))
    return 0


def _registry(builtin: bool):  # noqa: ANN202 - a Registry
    from floored.registry import Registry

    return Registry.discover() if builtin else Registry()


if __name__ == "__main__":
    sys.exit(main())
