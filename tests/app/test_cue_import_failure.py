"""A cue listed from its manifest whose code fails to import on its first run, from the
editor (cues are imported lazily, when they first run): the cue panel shows the
recorded error, the other cues run, and the editor stays usable."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from app_helpers import CornerCue, run_all

from floored.registry import Registry

PACKAGES = Path(__file__).resolve().parents[1] / "cues" / "manifest_packages"
MISSING = "No module named 'floored_test_dependency_not_installed'"


@pytest.fixture
def registry_with_a_cue_that_fails_at_import(monkeypatch: pytest.MonkeyPatch) -> Registry:
    """The test corners cue, and ``fails_at_import`` registered as an installed package's
    entry point is (from its manifest, not imported)."""
    monkeypatch.syspath_prepend(str(PACKAGES))
    for name in list(sys.modules):
        if name.split(".")[0] == "fails_at_import":
            monkeypatch.delitem(sys.modules, name)
    registry = Registry()
    assert registry.add(CornerCue, "test").loaded
    registry.add_entry_point(
        "fails-at-import", "fails_at_import.cue:FailsAtImport", "package fails-at-import", 5.0
    )
    return registry


def test_a_cue_that_fails_to_import_on_its_first_run_is_reported_and_the_editor_goes_on(
    qtbot, make_window, raw_doc, registry_with_a_cue_that_fails_at_import
):
    registry = registry_with_a_cue_that_fails_at_import
    record = next(r for r in registry.records if r.id == "fails-at-import")
    window = make_window(raw_doc, registry=registry)
    panel = window.cues_panel
    page = panel.pages["fails-at-import"]  # built from the manifest: nothing imported yet
    assert record.loaded and not record.imported
    assert "fails_at_import.cue" not in sys.modules
    assert page.result.text() == "Not run yet"

    runs = run_all(qtbot, window)  # the first run imports it, and the import fails

    assert record.status == "failed" and MISSING in record.error
    assert [r.cue_id for r in runs] == ["test-corners"]  # the other cue ran
    assert not runs[0].error
    assert page.result.text() == f"Failed to load: {record.error}"
    assert MISSING in panel.status.text()  # still said once the run has finished
    assert "error" in panel.toolbox.itemText(panel.toolbox.indexOf(page))
    assert len(window.proposals_panel.proposals()) == 3  # the corners' proposals arrived

    # the editor stays usable: run again (the failed cue is not imported again), edit, undo
    assert window.isVisible() and panel.run_all.isEnabled()
    runs = run_all(qtbot, window)
    assert [r.cue_id for r in runs] == ["test-corners"]
    assert MISSING in page.result.text() and MISSING in panel.status.text()
    rooms = len(window.session.current_map().rooms)
    window.scene.select_element("room", window.session.current_map().rooms[0].id)
    window.act_delete.trigger()
    window.flush()
    assert len(window.session.current_map().rooms) == rooms - 1
    window.act_undo.trigger()
    window.flush()
    assert len(window.session.current_map().rooms) == rooms
    page.run.click()  # its own Run button says why again, and runs nothing
    assert page.result.text() == f"Failed to load: {record.error}"
    assert not window.runner.running
