"""State that belongs to a document: reset on open, proposals made stale by edits, and
the plan's source after accepting (issue 9, bugs 1-3)."""

from __future__ import annotations

import copy

import pytest
from app_helpers import run_all
from PySide6.QtCore import Qt

from floored.io.native import load_document
from floored.mapping import current_map
from floored.registry import Registry

ROLE = Qt.ItemDataRole.UserRole


def proposal_on(window, object_id):
    return next(p for p in window.proposals_panel.proposals() if object_id in p.objects)


def test_opening_a_document_resets_everything_of_the_old_one(qtbot, window, raw_doc, tmp_path):
    run_all(qtbot, window)
    window.proposals_panel.next_pending()
    assert window.scene.roots["proposals"].childItems()
    assert window.scene.highlight.childItems()
    assert window.layers_panel.items["proposals"].text(1) == "9"
    page = window.cues_panel.pages["test-delete-rooms"]
    assert page.result.text() != "Not run yet"

    other = copy.deepcopy(raw_doc)
    other.name = "office"
    path = tmp_path / "office.floored.json"
    from floored.io.native import save_document

    save_document(other, path)
    assert window.files.open_path(path)  # what File > Open does once a file is chosen
    window.flush()

    assert window.proposals_panel.proposals() == []
    assert window.scene.roots["proposals"].childItems() == []
    assert window.scene.highlight.childItems() == []
    assert window.scene.counts["proposals"] == 0
    assert window.layers_panel.items["proposals"].text(1) == "0"
    assert "Select a proposal" in window.proposals_panel.details.text()
    assert window.proposals_panel.summary.text() == "Run cues to get proposals."
    assert page.result.text() == "Not run yet"
    index = window.cues_panel.toolbox.indexOf(page)
    assert window.cues_panel.toolbox.itemText(index) == page.record.name
    assert window.cues_panel.status.text() == "Ready"
    assert window.cues_panel.progress.value() == 0
    assert not window.proposals_panel.accept_button.isEnabled()
    assert window.selection_label.text() == ""


def test_a_proposal_on_a_deleted_room_is_stale_and_cannot_be_accepted(qtbot, window):
    run_all(qtbot, window)
    panel = window.proposals_panel
    target = proposal_on(window, "R2")
    other = proposal_on(window, "R3")
    window.scene.select_element("room", "R2")
    window.delete_selected()
    assert not any(r.id == "R2" for r in window.session.current_map().rooms)
    assert panel.state(target) == "stale" and panel.state(other) == "pending"

    panel.select(target)
    assert not panel.accept_button.isEnabled()
    assert "cue again" in panel.details.text()
    steps = window.session.stack.count()
    assert window.accept([target]) == 0  # refused, with a reason
    assert window.session.stack.count() == steps
    assert "stale" in window.last_error or "stale" in window.statusBar().currentMessage()
    panel.threshold.setValue(0.0)
    panel.accept_all()  # accepts the others, never the stale one
    assert panel.state(target) == "stale"
    assert panel.state(other) == "accepted"
    assert not any(r.id == "R2" for r in window.session.current_map().rooms)

    window.act_undo.trigger()  # the batch
    window.act_undo.trigger()  # the delete: the room is as the cue saw it again
    assert panel.state(target) == "pending"


def test_moving_an_object_makes_its_proposals_stale_until_the_cue_runs_again(qtbot, window):
    run_all(qtbot, window)
    panel = window.proposals_panel
    assert window.editor.move_room("R4", 1.5, 0.0)
    assert panel.state(proposal_on(window, "R4")) == "stale"
    assert panel.state(proposal_on(window, "R5")) == "pending"
    moved = proposal_on(window, "R4")
    leaf = next(leaf for leaf in panel._leaves if leaf.data(0, ROLE) is moved)
    assert leaf.text(2) == "⚠" and "stale ·" in leaf.toolTip(0)
    run_all(qtbot, window)  # proposed again on the moved room: pending
    assert panel.state(proposal_on(window, "R4")) == "pending"
    assert window.accept([proposal_on(window, "R4")]) == 1


def test_builtin_rooms_cue_deleted_room_comes_back_no_more(qtbot, make_window, raw_doc):
    registry = Registry.discover()
    if "rooms" not in {r.id for r in registry.loaded()}:
        pytest.skip("the built-in cues are not installed")
    window = make_window(raw_doc, registry=registry)
    run_all(qtbot, window, timeout=30000)
    shape = next(
        p for p in window.proposals_panel.proposals() if p.cue == "rooms" and p.objects == ("R6",)
    )
    window.scene.select_element("room", "R6")
    window.delete_selected()
    assert window.accept([shape]) == 0
    assert not any(r.id == "R6" for r in window.session.current_map().rooms)


def test_accepting_proposals_makes_the_saved_plan_optimized(qtbot, window, tmp_path):
    run_all(qtbot, window)
    panel = window.proposals_panel
    assert window.accept([proposal_on(window, "R2")]) == 1  # a plain map edit as its fix
    assert window.session.doc.map.source == "optimized"
    path = tmp_path / "saved.floored.json"
    assert window.files.write(path)
    assert current_map(load_document(path)).source == "optimized"
    assert "optimized" in window.mode_label.text()
    window.act_undo.trigger()
    assert window.session.doc.map is None  # undo takes the whole step back
    window.act_redo.trigger()
    assert window.session.doc.map.source == "optimized"
    assert panel.state(proposal_on(window, "R2")) == "accepted"


def test_a_hand_edit_alone_leaves_the_plan_uncorrected(window):
    assert window.editor.move_room("R3", 0.5, 0.0)
    assert window.session.doc.map.source == "uncorrected"


def test_a_direct_edit_survives_accepting_and_rejecting_proposals(
    qtbot, make_window, raw_doc, dialog
):
    """A solve builds the plan anew from the evidence, then makes the edits done
    before it again (floored.adjust.engine.ConstraintCommand.keep_edits): nothing asks,
    nothing is lost, and undo steps back through both."""
    registry = Registry.discover()
    if "walls" not in {r.id for r in registry.loaded()}:
        pytest.skip("the built-in cues are not installed")
    window = make_window(raw_doc, registry=registry)
    run_all(qtbot, window, timeout=30000)
    walls = [p for p in window.proposals_panel.proposals() if p.cue == "walls"]
    window.scene.select_element("room", "R6")
    window.delete_selected()
    asked = len(dialog.asked)
    assert window.accept([walls[0]]) == 1
    assert len(dialog.asked) == asked, "no question: the edit is kept"
    assert not any(r.id == "R6" for r in window.session.current_map().rooms)
    assert window.session.doc.map.source == "optimized"
    assert window.reject(walls[0])  # taken back: solved again, still without R6
    assert not any(r.id == "R6" for r in window.session.current_map().rooms)
    window.act_undo.trigger()  # the reject
    window.act_undo.trigger()  # the accept
    assert not any(r.id == "R6" for r in window.session.current_map().rooms)
    window.act_undo.trigger()  # the delete
    assert any(r.id == "R6" for r in window.session.current_map().rooms)
