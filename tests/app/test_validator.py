"""The validator dock (issue 9, "A validator dock, as in JOSM"): the problems of
floored.checks for the current plan, refreshed after every change, framed on selection,
and asked about before a save or an export."""

from __future__ import annotations

from app_helpers import run_all, wait_validated
from PySide6.QtCore import QRectF

from floored.app.edit_items import RoomItem
from floored.app.main_window import in_front
from floored.app.paths import geometry_rect
from floored.checks import ERROR
from floored.model import Document

PLANTED = ("R9", "R10")
"""R9 moved 6 m right lies on R10 (the lab's rooms R9 and R10 only touch)."""


def planted(window):
    """The problem of the planted overlap, or None."""
    return next((p for p in window.validator_panel.problems() if p.objects == PLANTED), None)


def plant_overlap(qtbot, window):
    assert window.editor.move_room("R9", 6.0, 0.0)
    wait_validated(qtbot, window)
    problem = planted(window)
    assert problem is not None
    return problem


def test_a_planted_overlap_is_an_error_and_selecting_it_frames_it(qtbot, window):
    result = wait_validated(qtbot, window)
    assert planted(window) is None and result.errors  # the raw lab has overlaps of its own
    before_errors = len(result.errors)
    problem = plant_overlap(qtbot, window)
    assert problem.code == "room-overlap" and problem.severity == ERROR
    panel = window.validator_panel
    errors = panel.counts()[0]
    assert errors > before_errors  # (R9 moved may also block its door)
    assert f"<b>{errors}</b> errors" in panel.summary.text()
    top = panel.tree.topLevelItem(0)
    assert top.text(0) == f"Errors ({errors})"
    assert window.docks["validator"].windowTitle().startswith("Validator (")

    window.fit()
    floor = window.scene.content_rect()
    assert panel.select(problem)
    visible = window.canvas.visible_rect()
    bounds = geometry_rect(problem.geometry)
    assert visible.contains(bounds)
    assert not visible.contains(floor)  # zoomed in on it, not the whole floor
    assert visible.width() * visible.height() < 0.5 * floor.width() * floor.height()
    selected = {i.room_id for i in window.scene.selectedItems() if isinstance(i, RoomItem)}
    assert selected == set(PLANTED)
    assert window.scene.problem.childItems()  # highlighted
    assert "overlap" in panel.details.text()


def test_undoing_the_edit_that_made_it_clears_it(qtbot, window):
    problem = plant_overlap(qtbot, window)
    window.validator_panel.select(problem)
    window.act_undo.trigger()
    wait_validated(qtbot, window)
    assert planted(window) is None
    assert window.validator_panel.current() is None
    assert not window.scene.problem.childItems()  # its highlight went with it
    window.act_redo.trigger()
    wait_validated(qtbot, window)
    assert planted(window) is not None


def test_the_dock_refreshes_after_an_accept(qtbot, window):
    wait_validated(qtbot, window)
    assert any("R1" in p.objects for p in window.validator_panel.problems())
    run_all(qtbot, window)
    delete_r1 = next(
        p for p in window.proposals_panel.proposals() if p.objects == ("R1",) and p.code == "delete"
    )
    assert window.accept([delete_r1]) == 1
    result = wait_validated(qtbot, window)
    assert result.revision == window.session.revision
    assert not any("R1" in p.objects for p in window.validator_panel.problems())


def test_changes_in_a_row_are_checked_once_off_the_gui_thread(qtbot, window):
    wait_validated(qtbot, window)
    results = []
    window.validator.validated.connect(results.append)
    for _ in range(5):
        assert window.editor.move_room("R3", 0.2, 0.0)
    assert not window.validator.idle  # nothing checked yet: it waits for quiet
    wait_validated(qtbot, window)
    assert len(results) == 1 and results[0].revision == window.session.revision
    assert "Checked in" in window.validator_panel.status.text()


def test_saving_with_errors_asks_first(qtbot, window, dialog, tmp_path):
    plant_overlap(qtbot, window)
    target = tmp_path / "with-errors.floored.json"
    dialog.save_path_answer = str(target)
    dialog.despite_errors_answer = False
    window.docks["validator"].close()
    assert not window.files.save()  # untitled: Save As, asked before the file dialog
    assert not target.exists()
    action, errors = dialog.despite_errors[-1]
    assert action == "Save" and any("R9 and R10" in e for e in errors)
    assert in_front(window.docks["validator"])  # shown, to fix them
    assert window.session.modified

    assert window.exports.ask_and_export("geojson") == []
    assert dialog.despite_errors[-1][0] == "Export"
    assert not list(tmp_path.glob("*.geojson"))

    dialog.despite_errors_answer = True
    assert window.files.save()
    assert target.is_file() and not window.session.modified
    dialog.despite_errors_answer = False
    window.editor.move_room("R9", 0.1, 0.0)  # asked again on a plain Save, at once
    assert not window.files.save()
    assert len(dialog.despite_errors) == 4


def test_a_plan_without_errors_saves_without_asking(qtbot, window, dialog, tmp_path):
    window.open_document(Document(name="empty"))
    result = wait_validated(qtbot, window)
    assert result.problems == []
    assert "No problems" in window.validator_panel.summary.text()
    dialog.save_path_answer = str(tmp_path / "empty.floored.json")
    assert window.files.save()
    assert dialog.despite_errors == []


def test_the_view_menu_toggles_the_dock(qtbot, window):
    dock = window.docks["validator"]
    assert window.act_validator in window.menuBar().actions()[2].menu().actions()
    assert not in_front(dock)  # tabbed behind the metrics at 1400 px
    window.act_validator.trigger()  # to the front
    assert in_front(dock) and window.act_validator.isChecked()
    window.act_validator.trigger()
    assert dock.isHidden() and not window.act_validator.isChecked()
    window.act_validator.trigger()
    assert in_front(dock) and window.act_validator.isChecked()


def test_the_dock_fits_both_default_layouts(qtbot, qapp, make_window, raw_doc):
    window = make_window(raw_doc, size=(1024, 700))
    qapp.processEvents()
    assert not window.docks["validator"].isHidden()  # a tab in the right-hand column
    assert window.canvas.width() >= 0.6 * window.width()
    window.resize(1600, 1000)
    window.default_layout()
    qapp.processEvents()
    dock = window.docks["validator"]
    assert in_front(dock) and dock.height() >= 200
    assert window.canvas.width() >= 0.58 * window.width()
    assert not QRectF(dock.geometry()).intersects(QRectF(window.canvas.geometry()))
