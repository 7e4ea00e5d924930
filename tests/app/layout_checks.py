"""What the layout and screenshot tests measure and do, shared by the test process and
``window_probe.py`` (a process with another scale factor or screen)."""

from __future__ import annotations

import time
from types import SimpleNamespace

from PySide6.QtWidgets import QApplication

from floored.app.metrics_dock import ROWS


def fake_evaluation(scale: float) -> SimpleNamespace:
    """An evaluation with the widest values the metrics table shows."""
    stats = SimpleNamespace(p50=12.34 * scale, p90=99.99 * scale, max=99.99)
    area = SimpleNamespace(precision=1.0 * scale, recall=0.999 * scale, f_score=0.5 * scale)
    return SimpleNamespace(
        location_error_m=stats,
        orientation_error_deg=SimpleNamespace(p50=179.9 * scale, p90=180.0 * scale, max=180),
        hallway=area,
        whole_map=area,
        room_iou={"R1": 0.123 * scale},
        room_shape_accuracy=1.0 * scale,
    )


def clipped_metrics(window) -> list[str]:  # noqa: ANN001 - a MainWindow
    """Texts of the metrics table that do not fit their cell or header."""
    table = window.metrics_panel.table
    fm = table.fontMetrics()
    out = []
    for col in range(table.columnCount()):
        width = table.columnWidth(col)
        head = table.horizontalHeaderItem(col).text()
        if fm.horizontalAdvance(head) + 8 > width:
            out.append(f"header {head!r} in {width} px")
        for row in range(len(ROWS)):
            item = table.item(row, col)
            if item is not None and fm.horizontalAdvance(item.text()) + 8 > width:
                out.append(f"{item.text()!r} in {width} px")
    header = table.verticalHeader()
    for row in range(len(ROWS)):
        label = table.verticalHeaderItem(row).text()
        if fm.horizontalAdvance(label) + 6 > header.width():
            out.append(f"row {label!r} in {header.width()} px")
    return out


def layout_report(window) -> dict:  # noqa: ANN001 - a MainWindow
    """The sizes the layout tests check."""
    return {
        "window": [window.width(), window.height()],
        "canvas": [window.canvas.width(), window.canvas.height()],
        "dpr": window.devicePixelRatio(),
        "clipped": clipped_metrics(window),
        "screen": window.screen_key(),
    }


def review_like_a_person(window, app: QApplication, timeout: float = 60.0) -> None:  # noqa: ANN001
    """Open the lab, run the cues, accept the sure proposals, reject one, select one,
    and wait for the metrics: the state the screenshots show."""
    from app_helpers import sample_document

    window.open_document(sample_document(), None, "lab.floored.json")
    done: list[bool] = []
    window.runner.finished.connect(lambda _runs: done.append(True))
    window.run_cues([page.job() for page in window.cues_panel.pages.values()])
    _wait(app, lambda: bool(done), timeout)
    panel = window.proposals_panel
    sure = [p for p in panel.proposals() if p.confidence >= 0.9]
    if sure:
        window.accept(sure[: max(1, len(sure) - 2)])
    pending = [p for p in panel.proposals() if panel.state(p) == "pending"]
    if len(pending) > 2:
        window.reject(pending[-1])
        pending = pending[:-1]
    if pending:
        panel.select(pending[len(pending) // 2])
    window.flush()
    window.fit()
    _wait(
        app,
        lambda: (
            window.evaluator.idle
            and {"uncorrected", "current"} <= set(window.metrics_panel.results)
        ),
        timeout,
    )
    app.processEvents()


def _wait(app: QApplication, done, timeout: float) -> None:  # noqa: ANN001
    end = time.monotonic() + timeout
    while not done():
        if time.monotonic() > end:
            raise TimeoutError("the window did not get there in time")
        app.processEvents()
        time.sleep(0.01)
