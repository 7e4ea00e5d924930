"""`floored` and `floored gui DOC` open the editor; a bad DOC is one line and exit 2."""

from __future__ import annotations

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from floored import cli
from floored.app import launch
from floored.app.main_window import MainWindow


def _close_soon(seen: list) -> None:
    def close() -> None:
        for widget in QApplication.topLevelWidgets():
            if isinstance(widget, MainWindow) and widget.isVisible():
                seen.append(
                    (
                        widget.session.title,
                        len(widget.session.doc.landmarks),
                        widget.canvas.viewport().width(),
                    )
                )
                widget.session.stack.setClean()
                widget.close()

    QTimer.singleShot(300, close)


def test_floored_without_a_command_opens_the_sample(qapp, dialog):
    seen: list = []
    _close_soon(seen)
    assert cli.main([]) == 0
    title, landmarks, canvas_width = seen[0]
    assert landmarks > 0 and canvas_width >= 250  # on the small offscreen screen too
    assert title in ("lab (sample copy)", "lab (simulated)")


def test_floored_gui_doc(qapp, dialog, raw_doc, tmp_path):
    from floored.io.native import save_document

    path = tmp_path / "mine.floored.json"
    save_document(raw_doc, path)
    seen: list = []
    _close_soon(seen)
    assert cli.main(["gui", str(path)]) == 0
    assert seen[0][0] == "mine.floored.json"


def test_floored_gui_bad_doc_is_one_line(qapp, tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("[]")
    assert cli.main(["gui", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(bad) in err


def test_the_sample_loads(qapp):
    doc, path, title = launch.load_sample()
    assert doc.landmarks and doc.truth is not None
    assert title
    assert path is None or path.name == "lab.floored.json"
