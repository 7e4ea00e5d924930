"""Proposals that do not clutter: only the selected one drawn strongly (the others faint,
hidden or in full, a remembered View setting), the whole sentence as the list's tooltip,
and framing that keeps the zoom when the selection is in view or fits."""

from __future__ import annotations

from app_helpers import run_all
from PySide6.QtCore import QRectF

from floored.app.layers import FAINT
from floored.app.paths import geometry_rect


def test_only_the_selected_proposal_is_strong(qtbot, window):
    run_all(qtbot, window)
    root = window.scene.roots["proposals"]
    assert window.proposals_panel.current() is not None  # the first one, selected
    assert root.opacity() == FAINT
    window.proposal_display_actions["hidden"].trigger()
    assert root.opacity() == 0.0
    assert window.settings.choice("proposal_display", "") == "hidden"
    window.proposal_display_actions["all"].trigger()
    assert root.opacity() == 1.0
    window.proposal_display_actions["faint"].trigger()
    window.proposals_panel.tree.clearSelection()
    window.proposals_panel.tree.setCurrentItem(None)
    assert root.opacity() == 1.0  # none selected: all drawn in full


def test_the_setting_is_remembered(qtbot, make_window, raw_doc):
    first = make_window(raw_doc)
    first.set_proposal_display("hidden")
    first.settings.sync()
    second = make_window(raw_doc)
    assert second.scene.proposal_display == "hidden"
    assert second.proposal_display_actions["hidden"].isChecked()


def test_the_tooltip_is_the_whole_sentence(qtbot, window):
    run_all(qtbot, window)
    item = window.proposals_panel.tree.currentItem()
    proposal = window.proposals_panel.current()
    for col in range(3):
        assert proposal.message in item.toolTip(col)


def test_framing_keeps_the_zoom_when_the_selection_fits(qtbot, window):
    run_all(qtbot, window)
    window.fit()
    scale = window.canvas.pixels_per_metre
    before = window.canvas.visible_rect()
    panel = window.proposals_panel
    panel.next()
    rect = geometry_rect(window.proposal_geometry(panel.current()))
    assert window.canvas.pixels_per_metre == scale  # in view: nothing moved
    assert window.canvas.visible_rect() == before
    window.canvas.set_scale(scale * 3)
    window.canvas.centerOn(rect.center().x() + 60, rect.center().y())
    window.canvas.frame(rect)
    assert window.canvas.pixels_per_metre == scale * 3  # it fits: panned, same zoom
    assert window.canvas.visible_rect().contains(rect.center())
    big = QRectF(rect.center().x() - 200, rect.center().y() - 200, 400, 400)
    window.canvas.frame(big)
    assert window.canvas.pixels_per_metre < scale * 3  # larger than the view: zoom out
    assert window.canvas.visible_rect().contains(big)
