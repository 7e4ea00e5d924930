"""Review by keyboard and by button, then undo and redo back to the very same bytes."""

from __future__ import annotations

from app_helpers import run_all
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from floored.io.native import dumps_document


def leaves(window):
    return window.proposals_panel._leaves


def test_run_all_lists_proposals_grouped_by_cue_and_kind(qtbot, window):
    runs = run_all(qtbot, window)
    assert [r.cue_id for r in runs] == ["test-corners", "test-delete-rooms"]
    tree = window.proposals_panel.tree
    assert tree.topLevelItemCount() == 2
    corners, rooms = tree.topLevelItem(0), tree.topLevelItem(1)
    assert corners.text(0) == "Corners (3)" and rooms.text(0) == "Delete rooms (6)"
    assert rooms.child(0).text(0) == "Spurious room (6)"
    assert rooms.child(0).child(0).text(1) == "0.95"
    assert len(window.scene.roots["proposals"].childItems()) == 9
    # the first pending proposal is selected, highlighted and framed on the canvas
    current = window.proposals_panel.current()
    assert current is not None and current.cue == "test-corners"
    assert window.scene.highlight.childItems()
    x, y = current.geometry.x, current.geometry.y
    assert window.canvas.visible_rect().contains(x, y)


def test_keyboard_and_buttons_then_undo_redo_is_byte_identical(qtbot, window, tmp_path):
    session = window.session
    before = dumps_document(session.doc)
    window.files.write(tmp_path / "before.floored.json")
    run_all(qtbot, window)
    panel = window.proposals_panel
    tree = panel.tree
    tree.setFocus()
    panel.select(leaves(window)[3].data(0, Qt.ItemDataRole.UserRole))  # first room proposal

    QTest.keyClick(tree, Qt.Key.Key_A)  # accept by keyboard: R? deleted, moves on
    assert session.stack.count() == 1
    first = leaves(window)[3].data(0, Qt.ItemDataRole.UserRole)
    assert panel.state(first) == "accepted"
    assert leaves(window)[3].text(2) == "✓"
    assert "accepted ·" in leaves(window)[3].toolTip(0)
    assert panel.current() is leaves(window)[4].data(0, Qt.ItemDataRole.UserRole)

    QTest.keyClick(tree, Qt.Key.Key_R)  # reject by keyboard
    rejected = leaves(window)[4].data(0, Qt.ItemDataRole.UserRole)
    assert panel.state(rejected) == "rejected"
    assert rejected.key in session.doc.extra["review"]["rejected"]

    QTest.keyClick(tree, Qt.Key.Key_P)  # previous, then next twice
    assert panel.current() is rejected
    QTest.keyClick(tree, Qt.Key.Key_N)
    QTest.keyClick(tree, Qt.Key.Key_Down)
    assert panel.current() is leaves(window)[6].data(0, Qt.ItemDataRole.UserRole)
    QTest.keyClick(tree, Qt.Key.Key_Up)
    assert panel.current() is leaves(window)[5].data(0, Qt.ItemDataRole.UserRole)

    panel.accept_button.click()  # accept by button
    panel.reject_button.click()  # reject by button
    assert session.stack.count() == 4
    panel.threshold.setValue(0.65)
    panel.accept_all_button.click()  # the three corners (0.7), one undo step
    assert session.stack.count() == 5
    assert len(session.doc.map.corners) == 3
    window.flush()
    assert len(window.scene.roots["corners"].childItems()) == 3
    assert session.modified and window.isWindowModified()

    after = dumps_document(session.doc)
    assert after != before
    for _ in range(5):  # undo everything from the keyboard
        QTest.keyClick(tree, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert session.stack.index() == 0
    assert not session.modified
    assert all(panel.state(p) == "pending" for p in panel.proposals())
    assert dumps_document(session.doc) == before
    window.files.write(tmp_path / "after.floored.json")
    assert (tmp_path / "after.floored.json").read_bytes() == (
        tmp_path / "before.floored.json"
    ).read_bytes()

    for _ in range(5):  # and redo it all
        QTest.keyClick(
            tree,
            Qt.Key.Key_Z,
            Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier,
        )
    assert dumps_document(session.doc) == after
    assert panel.state(first) == "accepted" and panel.state(rejected) == "rejected"
    window.act_undo.trigger()
    assert len(session.doc.map.corners) == 0


def test_rejected_proposals_are_not_proposed_again(qtbot, window):
    run_all(qtbot, window)
    panel = window.proposals_panel
    p = leaves(window)[0].data(0, Qt.ItemDataRole.UserRole)
    window.reject(p)
    runs = run_all(qtbot, window)
    assert runs[0].skipped_rejected == 1
    assert p.key not in {q.key for q in panel.proposals()}


def test_a_fix_that_fails_is_reported_and_changes_nothing(qtbot, window):
    run_all(qtbot, window)
    p = leaves(window)[3].data(0, Qt.ItemDataRole.UserRole)

    def broken():
        raise ValueError("the fix is broken")

    p.fix = broken
    assert window.accept([p]) == 0
    assert window.session.stack.count() == 0
    assert "the fix is broken" in window.last_error
    assert window.isVisible()


def test_review_states_show_on_the_canvas(qtbot, window):
    from floored.app import style

    run_all(qtbot, window)
    panel = window.proposals_panel
    panel.select(leaves(window)[3].data(0, Qt.ItemDataRole.UserRole))
    panel.accept_current()
    colours = {
        item.pen().color().rgba()
        for item in window.scene.roots["proposals"].childItems()
        if hasattr(item, "pen")
    }
    assert style.STATE_COLOURS["accepted"].rgba() in colours
    assert style.STATE_COLOURS["pending"].rgba() in colours


def test_the_history_view_lists_and_moves_through_the_steps(qtbot, window):
    from floored.io.native import dumps_document as dumps

    original = dumps(window.session.doc)
    run_all(qtbot, window)
    panel = window.proposals_panel
    for leaf in leaves(window)[3:6]:
        panel.select(leaf.data(0, Qt.ItemDataRole.UserRole))
        panel.accept_current()
    model = window.undo_view.model()
    assert model.rowCount() == 4  # "<opened>" and three steps
    assert model.index(1, 0).data().startswith("Accept: Room")
    window.undo_view.setCurrentIndex(model.index(0, 0))  # click the first row
    assert window.session.stack.index() == 0
    assert dumps(window.session.doc) == original
    edit = next(a for a in window.menuBar().actions() if a.text() == "&Edit").menu()
    assert window.act_undo in edit.actions() and window.act_redo in edit.actions()
    assert window.act_redo.isEnabled() and not window.act_undo.isEnabled()


def test_typing_in_a_parameter_box_does_not_review(qtbot, window):
    run_all(qtbot, window)
    window.proposals_panel.next_pending()
    box = window.cues_panel.pages["test-delete-rooms"].form.widgets["margin"]
    box.setFocus()
    for key in (Qt.Key.Key_A, Qt.Key.Key_R, Qt.Key.Key_F, Qt.Key.Key_Delete):
        QTest.keyClick(box, key)
    assert window.session.stack.count() == 0
    window.proposals_panel.tree.setFocus()
    QTest.keyClick(window.proposals_panel.tree, Qt.Key.Key_A)
    assert window.session.stack.count() == 1


def test_builtin_cues_accept_everything_then_undo_is_byte_identical(qtbot, make_window, raw_doc):
    import pytest

    from floored.adjust.engine import accepted_keys_of
    from floored.registry import Registry

    registry = Registry.discover()
    if not {"walls", "corners", "rooms"} <= {r.id for r in registry.loaded()}:
        pytest.skip("the built-in cues are not installed")
    window = make_window(raw_doc, registry=registry)
    before = dumps_document(window.session.doc)
    run_all(qtbot, window, timeout=30000)
    panel = window.proposals_panel
    assert panel.proposals()
    panel.threshold.setValue(0.0)
    panel.accept_all_button.click()  # one merged constraint step: one solve
    assert window.session.stack.count() == 1
    assert not window.last_error
    after = dumps_document(window.session.doc)
    assert after != before
    assert accepted_keys_of(window.session.doc) == {p.key for p in panel.proposals()}
    assert all(panel.state(p) == "accepted" for p in panel.proposals())
    window.act_undo.trigger()
    assert dumps_document(window.session.doc) == before
    assert all(panel.state(p) == "pending" for p in panel.proposals())
    window.act_redo.trigger()
    assert dumps_document(window.session.doc) == after
    assert all(panel.state(p) == "accepted" for p in panel.proposals())


def test_accept_all_at_its_default_gives_a_plan_better_than_the_input(qtbot, make_window, lab_doc):
    # Where Accept all starts is the batch's default policy (the cues' min_confidence):
    # at 0.80 it left out the lab's lower corners and walls, and the plan's landmarks
    # came out worse than the input's (p90 1.64 -> 1.75 m, the metrics dock red).
    import pytest

    from floored.cues.options import CueOptions
    from floored.evaluate import evaluate_map
    from floored.mapping import build_uncorrected_map
    from floored.registry import Registry

    registry = Registry.discover()
    if not {"walls", "corners", "rooms"} <= {r.id for r in registry.loaded()}:
        pytest.skip("the built-in cues are not installed")
    truth = lab_doc.truth
    lab_doc.truth = None  # no evaluation in the background
    window = make_window(lab_doc, registry=registry)
    panel = window.proposals_panel
    assert panel.threshold.value() == CueOptions().min_confidence
    run_all(qtbot, window, timeout=30000)
    panel.accept_all_button.click()
    assert not window.last_error
    doc = window.session.doc
    before = evaluate_map(build_uncorrected_map(doc), truth)
    after = evaluate_map(doc.map, truth)
    assert after.location_error_m.p90 < before.location_error_m.p90
    assert after.hallway.f_score > before.hallway.f_score
