"""The metrics dock follows the edits; the Export menu writes files; the plugins dialog
lists what ``floored plugins`` lists."""

from __future__ import annotations

import textwrap

import pytest
from app_helpers import run_all, wait_metrics
from PySide6.QtCore import Qt

from floored.app.exports import FORMATS, export
from floored.app.plugins_dialog import PluginsDialog
from floored.registry import Registry


def test_metrics_update_after_accept_and_undo(qtbot, make_window, lab_doc):
    window = make_window(lab_doc)
    wait_metrics(qtbot, window)
    panel = window.metrics_panel
    before = panel.value("current", "Room IoU (mean)")
    assert before, (panel.status.text(), window.last_error, panel.results.keys())
    assert before == panel.value("uncorrected", "Room IoU (mean)")
    assert panel.value("current", "Landmark error p50").endswith(" m")
    assert panel.value("current", "Hallway F-score").endswith("%")
    assert "Evaluated" in panel.status.text()
    run_all(qtbot, window)
    proposals = window.proposals_panel.proposals()
    room = next(p for p in proposals if p.cue == "test-delete-rooms")
    window.accept([room])
    wait_metrics(qtbot, window)
    after = panel.value("current", "Room IoU (mean)")
    assert float(after) < float(before)
    assert panel.table.item(10, 2).text().startswith("−")  # the change column
    window.act_undo.trigger()
    wait_metrics(qtbot, window)
    assert panel.value("current", "Room IoU (mean)") == before


def test_no_truth_no_metrics(window):
    assert "no ground truth" in window.metrics_panel.status.text()
    assert not window.metrics_panel.table.isEnabled()


@pytest.mark.parametrize(("to", "style"), [(t, s) for t, s, _x, _f in FORMATS])
def test_every_export_writes_its_file(window, tmp_path, to, style):
    target = tmp_path / f"out.{to}"
    written = export(window.session, to, target, style)
    assert target.is_file() and target.stat().st_size > 0
    assert target in written


def test_export_menu_asks_and_writes(window, dialog, tmp_path):
    dialog.save_path_answer = str(tmp_path / "plan.dxf")
    action = window.exports.actions[("dxf", "plan")]
    assert action.isEnabled() and action in window.export_menu.actions()
    action.trigger()
    assert (tmp_path / "plan.dxf").is_file()
    assert "Exported" in window.statusBar().currentMessage()
    dialog.save_path_answer = str(tmp_path / "no-such-dir" / "x.geojson")
    window.exports.actions[("geojson", "plan")].trigger()
    assert dialog.errors and "\n" not in dialog.errors[-1][1]


def test_plugins_dialog_lists_every_record(qtbot, window, tmp_path):
    (tmp_path / "good.py").write_text(
        textwrap.dedent("""
        from floored.cues import Cue

        class Tidy(Cue):
            id = "tidy"
            name = "Tidy"
            version = "2.1"

            def run(self, doc, params, feedback):
                return []
    """)
    )
    (tmp_path / "broken.py").write_text("import no_such_module_here\n")
    registry = Registry.discover([tmp_path], entry_points_too=False)
    dialog = PluginsDialog(registry, window)
    qtbot.addWidget(dialog)
    rows = dialog.rows()
    assert rows[0][:5] == ("tidy", "Tidy", "2.1", f"folder {tmp_path / 'good.py'}", "loaded")
    assert rows[1][0] == "broken" and rows[1][4] == "failed"
    assert "no_such_module_here" in rows[1][5]
    shown = window.show_plugins()
    qtbot.addWidget(shown)
    assert shown.isVisible() and shown.table.rowCount() == len(window.registry.records)


def test_window_layout_is_kept(qtbot, make_window, raw_doc):
    window = make_window(raw_doc, size=(780, 740))  # it fits the offscreen screen
    window.docks["metrics"].hide()
    window.resize(781, 741)
    window.close()
    again = make_window(raw_doc, size=(781, 741))
    assert not again.docks["metrics"].isVisible()
    assert again.docks["proposals"].isVisible()
    assert (again.width(), again.height()) == (781, 741)


def test_shortcut_help(window, dialog):
    window.act_shortcuts.trigger()
    assert "<b>A</b>&nbsp;&nbsp;</td><td>Accept</td>" in dialog.infos[-1]  # from the action
    assert window.act_accept.shortcut().toString() == "A"
    assert window.act_redo.shortcut().toString() == "Ctrl+Shift+Z"
    assert window.act_undo.shortcut().toString() == "Ctrl+Z"
    assert (
        window.proposals_panel.tree.selectionMode()
        == window.proposals_panel.tree.SelectionMode.ExtendedSelection  # rubber band, Shift
    )
    assert Qt.Key.Key_A
