"""The export dialog: every format of ``floored export`` with its options, remembered per
document, and what it writes."""

from __future__ import annotations

import json
from pathlib import Path

import ezdxf
import pytest
from PySide6.QtWidgets import QComboBox, QDoubleSpinBox, QLineEdit

from floored.app.export_formats import BY_KEY, EXPORT_FORMATS, OPTIONS
from floored.cli import build_parser
from floored.io.native import save_document

SHOTS = Path(__file__).resolve().parents[2] / "out"
"""Where the dialog's picture goes (git-ignored), to look at after the run."""


def _cli_formats() -> set[str]:
    parser = build_parser()
    export = parser._subparsers._group_actions[0].choices["export"]  # noqa: SLF001
    (to,) = [a for a in export._actions if "--to" in a.option_strings]  # noqa: SLF001
    return set(to.choices)


def _cli_options() -> set[str]:
    parser = build_parser()
    export = parser._subparsers._group_actions[0].choices["export"]  # noqa: SLF001
    return {a.dest for a in export._actions}  # noqa: SLF001


def test_the_dialog_offers_every_format_and_option_of_floored_export():
    assert {f.to for f in EXPORT_FORMATS} == _cli_formats()
    assert set(OPTIONS) <= _cli_options()  # every option is a command-line option too
    assert {f.key for f in EXPORT_FORMATS if f.to == "png"} == {"png", "png-occupancy"}


def _choose(dialog, key: str, **values) -> None:
    dialog.format_box.setCurrentIndex(dialog.format_box.findData(key))
    for name, value in values.items():
        widget = dialog.widgets[name]
        if isinstance(widget, QDoubleSpinBox):
            widget.setValue(value)
        elif isinstance(widget, QComboBox):
            widget.setCurrentText(value)
        elif isinstance(widget, QLineEdit):
            widget.setText(value)


def _shown(dialog) -> set[str]:
    return {n for n, w in dialog.widgets.items() if dialog.form.isRowVisible(w)}


@pytest.fixture
def saved_window(make_window, raw_doc, tmp_path):
    path = tmp_path / "lab.floored.json"
    save_document(raw_doc, path)
    return make_window(raw_doc, path)


def test_each_format_shows_only_its_options(saved_window):
    dialog = saved_window.exports.make_dialog()
    for fmt in EXPORT_FORMATS:
        _choose(dialog, fmt.key)
        assert _shown(dialog) == set(fmt.options), fmt.key
        assert dialog.path_edit.text().endswith(fmt.suffix)
    _choose(dialog, "dxf")
    assert dialog.widgets["wall_thickness"].value() == pytest.approx(0.15)
    assert dialog.widgets["scale"].currentText() == "auto"


def test_the_dialog_writes_with_its_options_and_remembers_them_per_document(
    saved_window, make_window, raw_doc, tmp_path
):
    window = saved_window
    dialog = window.exports.make_dialog()
    target = tmp_path / "plan.dxf"
    _choose(dialog, "dxf", scale="1:200", wall_thickness=0.3)
    dialog.path_edit.setText(str(target))
    _choose(dialog, "png-occupancy", robot_radius=0.2)  # kept while another is shown
    _choose(dialog, "dxf")
    assert dialog.widgets["wall_thickness"].value() == pytest.approx(0.3)
    dialog.accept()
    written = window.exports.export_from(dialog)
    assert written == [target]
    drawing = ezdxf.readfile(target)
    assert [lay.name for lay in drawing.layouts if not lay.is_modelspace] == ["Plan 1-200"]
    (tag,) = drawing.modelspace().query("INSERT[name=='ROOM']")[:1]
    assert tag.dxf.xscale == pytest.approx(0.2)  # 2.5 mm tags at 1:200
    assert "Exported" in window.statusBar().currentMessage()

    again = window.exports.make_dialog()  # the same document: as it was left
    assert again.fmt().key == "dxf" and again.path_edit.text() == str(target)
    assert again.widgets["scale"].currentText() == "1:200"
    _choose(again, "png-occupancy")
    assert again.widgets["robot_radius"].value() == pytest.approx(0.2)

    other_path = tmp_path / "other.floored.json"
    save_document(raw_doc, other_path)
    other = make_window(raw_doc, other_path).exports.make_dialog()  # another document
    assert other.fmt().key == "dxf" and other.widgets["scale"].currentText() == "auto"
    assert other.path_edit.text().endswith("other.dxf")
    # The memory is in the settings, not the document: the file is as it was saved.
    assert "floored:export" not in json.loads((tmp_path / "lab.floored.json").read_text())


def test_a_bad_option_keeps_the_dialog_open_with_one_line(saved_window, tmp_path):
    dialog = saved_window.exports.make_dialog()
    _choose(dialog, "geojson", georef="95,10,0")
    dialog.path_edit.setText(str(tmp_path / "x.geojson"))
    dialog.accept()
    assert dialog.result() == 0 and "latitude" in dialog.error.text()
    assert "\n" not in dialog.error.text()
    _choose(dialog, "dxf", scale="1:0")
    dialog.accept()
    assert "scale" in dialog.error.text()
    assert not (tmp_path / "x.geojson").exists()


def test_a_georef_in_the_dialog_is_for_that_export_only(saved_window, tmp_path):
    window = saved_window
    dialog = window.exports.make_dialog()
    target = tmp_path / "plan.geojson"
    _choose(dialog, "geojson", georef="48,11,0")
    dialog.path_edit.setText(str(target))
    dialog.accept()
    assert window.exports.export_from(dialog) == [target]
    collection = json.loads(target.read_text())
    assert "floored:frame" not in collection  # WGS 84, not local metres
    assert window.session.doc.georef is None


def test_an_export_that_fails_says_so_in_one_line(saved_window, dialog, tmp_path):
    window = saved_window
    box = window.exports.make_dialog()
    _choose(box, "imdf", georef="")
    box.path_edit.setText(str(tmp_path / "lab.zip"))
    box.accept()
    assert window.exports.export_from(box) == []
    assert dialog.errors and "\n" not in dialog.errors[-1][1]
    assert not (tmp_path / "lab.zip").exists()


def test_the_quick_menu_entry_uses_the_remembered_options(saved_window, dialog, tmp_path):
    window = saved_window
    box = window.exports.make_dialog()
    _choose(box, "dxf", scale="1:500")
    box.path_edit.setText(str(tmp_path / "first.dxf"))
    box.accept()
    window.exports.export_from(box)
    dialog.save_path_answer = str(tmp_path / "quick.dxf")
    window.exports.actions[("dxf", "plan")].trigger()
    drawing = ezdxf.readfile(tmp_path / "quick.dxf")
    assert [lay.name for lay in drawing.layouts if not lay.is_modelspace] == ["Plan 1-500"]
    assert window.exports.dialog_action in window.export_menu.actions()
    assert BY_KEY["dxf"].text == window.exports.actions[("dxf", "plan")].text()


def test_screenshot_of_the_dialog(saved_window, qtbot):
    dialog = saved_window.exports.make_dialog()
    _choose(dialog, "dxf")
    dialog.show()
    qtbot.waitExposed(dialog)
    SHOTS.mkdir(exist_ok=True)
    assert dialog.grab().save(str(SHOTS / "export-dialog.png"))
    dialog.close()
