"""The cues panel: forms from declarations, runs off the GUI thread on a snapshot,
progress and cancel, and a cue that raises shows its error without closing anything."""

from __future__ import annotations

import dataclasses

from app_helpers import CornerCue, DeleteRoomsCue, RaisingCue, SlowCue, make_registry, run_all
from PySide6.QtWidgets import QCheckBox, QComboBox, QDoubleSpinBox, QSpinBox

from floored.app.param_form import ParamForm
from floored.cues.v1 import as_v2


def test_forms_are_built_from_the_declarations(qapp):
    cue = as_v2(DeleteRoomsCue)  # an API-1 cue, through the adapter
    form = ParamForm(cue.option_specs())
    limit, margin = form.widgets["limit"], form.widgets["margin"]
    assert isinstance(limit, QSpinBox) and (limit.minimum(), limit.maximum()) == (1, 50)
    assert isinstance(margin, QDoubleSpinBox) and margin.maximum() == 5.0
    assert margin.suffix() == " m" and margin.value() == 0.25
    assert isinstance(form.widgets["strict"], QCheckBox)
    combo = form.widgets["mode"]
    assert isinstance(combo, QComboBox) and [combo.itemText(i) for i in range(2)] == [
        "all",
        "large",
    ]
    assert form.widgets["min_confidence"].value() == 0.5  # the common parameter
    assert limit.toolTip() == "how many rooms at most"
    assert "(m)" in margin.toolTip()
    limit.setValue(2)
    combo.setCurrentText("large")
    form.widgets["strict"].setChecked(True)
    values = form.values()
    assert values == {
        "limit": 2,
        "margin": 0.25,
        "strict": True,
        "mode": "large",
        "min_confidence": 0.5,
    }
    assert dataclasses.asdict(cue.options(values)) == values
    form.reset()
    assert form.values()["limit"] == 6


def test_run_one_cue_with_its_parameters(qtbot, window):
    page = window.cues_panel.pages["test-delete-rooms"]
    page.form.widgets["limit"].setValue(2)
    with qtbot.waitSignal(window.runner.finished, timeout=5000):
        page.run.click()
    assert len(window.proposals_panel.proposals()) == 2
    assert "2 proposals" in page.result.text()
    assert window.cues_panel.toolbox.itemText(1) == "Delete rooms — 2"


def test_a_cue_that_raises_shows_its_error(qtbot, make_window, raw_doc):
    window = make_window(raw_doc, registry=make_registry(CornerCue, RaisingCue))
    runs = run_all(qtbot, window)
    assert "RuntimeError: boom in the cue" in runs[1].error  # the pipeline words it
    panel = window.cues_panel
    assert "boom in the cue" in panel.status.text()
    assert "boom in the cue" in panel.pages["test-raises"].result.text()
    assert "boom in the cue" in window.statusBar().currentMessage()
    assert window.isVisible()
    assert len(window.proposals_panel.proposals()) == 3  # the other cue's still arrive
    assert panel.run_all.isEnabled()


def test_cancel_a_running_cue(qtbot, make_window, raw_doc):
    window = make_window(raw_doc, registry=make_registry(SlowCue))
    window.cues_panel.run_all.click()
    assert window.runner.running and window.cues_panel.cancel.isEnabled()
    assert not window.cues_panel.run_all.isEnabled()
    # the window keeps working while the cue runs: edits go on the live document
    window.flush()
    window.scene.select_element("room", "R1")
    window.act_delete.trigger()
    with qtbot.waitSignal(window.runner.finished, timeout=3000) as blocker:
        window.cues_panel.cancel.click()
    assert blocker.args[0][0].canceled
    assert "Canceled" in window.cues_panel.status.text()
    assert SlowCue.seen[-1] != id(window.session.doc)  # it ran on a snapshot
    assert window.cues_panel.run_all.isEnabled()


def test_progress_reaches_the_bar(qtbot, window):
    values = []
    window.runner.progress.connect(values.append)
    run_all(qtbot, window)
    assert values and values[-1] == 1.0
    assert window.cues_panel.progress.value() == 1000


def test_no_cues_loaded(make_window, raw_doc):
    from floored.registry import Registry

    window = make_window(raw_doc, registry=Registry())
    assert not window.cues_panel.run_all.isEnabled()
    assert window.cues_panel.toolbox.itemText(0) == "No cues"


def test_results_for_a_closed_document_are_dropped(qtbot, make_window, raw_doc, lab_doc):
    window = make_window(raw_doc, registry=make_registry(SlowCue))
    with qtbot.waitSignal(window.runner.finished, timeout=3000):
        window.cues_panel.run_all.click()
        window.open_document(lab_doc)  # cancels the run; its results are for raw_doc
    assert window.proposals_panel.proposals() == []
    assert window.cues_panel.run_all.isEnabled()
