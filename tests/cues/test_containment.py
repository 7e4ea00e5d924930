"""Plugins are contained (issue 12, item 6): every bad cue of ``tests/bad_plugins`` is
reported, the run goes on without it, and the document is as it was before that cue."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import pytest

from floored.adjust.engine import network_of
from floored.commands import MapCommand
from floored.cues import Cue, Feedback, Proposal
from floored.cues.contain import contained, differences, snapshot
from floored.io.native import parse_document
from floored.model import Document
from floored.pipeline import CueRun, Report, optimize, plan_problem, propose
from floored.registry import Registry

BAD = Path(__file__).parents[1] / "bad_plugins"
TIMEOUT = 1.0


@pytest.fixture(scope="module")
def registry() -> Registry:
    """The built-in cues and every bad cue (loaded once: two imports take the limit)."""
    return Registry.discover([BAD], import_timeout=TIMEOUT)


@pytest.fixture(scope="module")
def lab() -> Document:
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    return parse_document(simulate(BUILDINGS["lab"](), seed=1, n_particles=60))


@pytest.fixture
def doc(lab: Document) -> Document:
    return snapshot(lab)


def by_id(registry: Registry) -> dict[str, Any]:
    return {r.id: r for r in registry.records}


def test_import_failures_are_records_within_the_time_limit():
    start = time.perf_counter()
    reg = Registry.discover([BAD], entry_points_too=False, import_timeout=TIMEOUT)
    assert time.perf_counter() - start < TIMEOUT + 3  # one hung import waited for, once
    recs = by_id(reg)
    assert recs["exit_at_import"].status == "failed"
    assert recs["exit_at_import"].error == "called sys.exit(3) at import"
    assert recs["sleeps_at_import"].status == "failed"
    assert "import did not finish within 1 s" in recs["sleeps_at_import"].error
    assert {"raises", "hijack", "sleeper", "chatty", "half-fix"} <= {r.id for r in reg.loaded()}
    assert recs["bad-option-type"].status == "failed"
    assert "option ids: type 'list' is not one of float" in recs["bad-option-type"].error


@pytest.mark.parametrize(
    ("cue_id", "says", "rolled_back"),
    [
        ("raises", "run raised ValueError: the cue fell over", False),
        ("wrong-type", "run returned garbage: a dict, not a list of Proposal", False),
        ("bad-proposal", "proposals[0].confidence is 'high', not a finite number", False),
        ("hijack", "run changed the document it was given (landmarks: 24 -> 0 items", False),
        ("exit-in-run", "run called sys.exit(0)", False),
        ("sleeper", "run did not finish within 1 s", False),
        ("fix-raises", "the fix of fix-raises:x:L1 raised RuntimeError: no command today", True),
        ("fix-none", "returned NoneType, not a floored Command", True),
        ("bad-constraint", "AttributeError: 'str' object has no attribute 'key'", True),
        ("half-fix", "RuntimeError: failed halfway", True),
        ("nan-plan", "map.walls[0].a[0]: not a finite number", True),
        ("string-plan", "the plan is a str, not a FloorMap", True),
        ("fix-sleeps", "accepting: did not finish within 1 s", True),
        ("bad-policy", "judging bad-policy:x:L1: KeyError: 'min_confidence_typo'", True),
    ],
)
def test_each_bad_cue_is_reported_and_leaves_the_document_as_it_was(
    registry: Registry, doc: Document, cue_id: str, says: str, rolled_back: bool
):
    before = snapshot(doc)
    report = optimize(doc, registry, cue_ids=[cue_id], timeout=TIMEOUT)
    (run,) = report.runs
    assert says in run.error
    assert run.rolled_back is rolled_back
    assert run.accepted == 0
    assert not report.ok
    assert differences(before, doc) == []
    assert cue_id in report.table() and says in report.table()


def test_a_document_changed_in_run_is_refused_not_saved(registry: Registry, doc: Document):
    run = optimize(doc, registry, cue_ids=["hijack"], timeout=TIMEOUT).runs[0]
    assert "name: 'lab' -> 'HIJACKED'" in run.error
    assert doc.name == "lab" and len(doc.landmarks) == 24


def test_the_editor_gets_the_same_containment_from_propose(registry: Registry, doc: Document):
    run = propose(doc, registry.get("hijack"))
    assert "its proposals were refused" in run.error and doc.name == "lab"
    run = propose(doc, registry.get("sleeper"), timeout=0.2)
    assert run.timed_out and "did not finish within 0.2 s" in run.error


def test_a_rolled_back_fix_keeps_the_earlier_cues_plan(
    registry: Registry, lab: Document, doc: Document
):
    walls_only = snapshot(lab)
    optimize(walls_only, registry, cue_ids=["walls"], timeout=TIMEOUT)
    assert walls_only.map is not None and len(walls_only.map.walls) > 0
    report = optimize(doc, registry, cue_ids=["walls", "half-fix", "nan-plan"], timeout=TIMEOUT)
    assert [r.rolled_back for r in report.runs] == [False, True, True]
    assert differences(walls_only, doc) == []  # walls' plan whole, the rest taken back


class _LateCue(Cue):
    """A well-behaved cue that runs after every bad one."""

    id = "late"
    name = "Late"
    order = 1000

    def run(self, doc: Document, params: dict[str, Any], feedback: Feedback) -> list[Proposal]:
        def mark(plan: Any) -> None:
            plan.extra["late"] = True

        return [
            Proposal(self.id, "x", "other", ("L1",), "mark", 0.9, lambda: MapCommand("m", mark))
        ]


def test_the_run_goes_on_without_the_bad_cues(registry: Registry, doc: Document):
    reg = Registry()
    reg.records = list(registry.records)
    assert reg.add(_LateCue, "test").loaded
    bad = ["raises", "hijack", "exit-in-run", "sleeper", "half-fix", "string-plan"]
    report = optimize(doc, reg, cue_ids=["walls", *bad, "late"], timeout=TIMEOUT)
    runs = {r.cue_id: r for r in report.runs}
    assert all(runs[c].error for c in bad)
    assert runs["walls"].accepted > 0 and not runs["walls"].error
    assert runs["late"].accepted == 1 and not runs["late"].error
    assert doc.map is not None and doc.map.extra["late"] is True and len(doc.map.walls) > 0
    assert plan_problem(doc.map) is None


def test_plugin_output_is_captured_and_shown_under_the_cue(
    registry: Registry, doc: Document, capsys: pytest.CaptureFixture[str]
):
    report = optimize(doc, registry, cue_ids=["chatty"], timeout=TIMEOUT)
    captured = capsys.readouterr()
    assert "hello from chatty" not in captured.out and "warning" not in captured.err
    assert report.ok  # printing is allowed, only not onto the report
    assert "hello from chatty" in report.runs[0].output
    table = report.table()
    assert "output of chatty (3 lines, captured):\n  | hello from chatty\n" in table
    assert "\\x1b[31m" in table and "\x1b" not in table  # control characters escaped
    assert "  | and a warning" in table


def test_a_timed_out_cue_is_cancelled_and_its_output_kept():
    seen = threading.Event()
    feedback = Feedback()

    def cooperative() -> None:
        print("started")
        while True:
            time.sleep(0.01)
            if feedback.is_canceled:
                seen.set()
                return

    outcome = contained(cooperative, 0.2, on_timeout=feedback.cancel)
    assert outcome.timed_out and outcome.value is None
    assert outcome.output == "started\n"
    assert seen.wait(2.0)  # the worker saw the cancel and ended


def test_contained_turns_exits_into_errors():
    assert contained(lambda: 7, None).value == 7

    def leave() -> None:
        raise SystemExit(5)

    outcome = contained(leave, 1.0)
    assert outcome.error == "called sys.exit(5)" and isinstance(outcome.exception, SystemExit)


def test_snapshot_is_equal_independent_and_keeps_the_network(lab: Document):
    net = network_of(lab)
    snap = snapshot(lab)
    assert differences(lab, snap) == []
    assert snap.landmarks[0].samples.x is not lab.landmarks[0].samples.x
    snap.landmarks[0].samples.x[0] += 1.0
    assert differences(lab, snap) == ["landmarks[0].samples.x: values changed"]
    assert network_of(snap) is not net  # a copy, found in the snapshot's own cache
    assert network_of(snap) is snap.__dict__["_network"][1]
    assert len(network_of(snap).nodes) == len(net.nodes)


def test_a_report_of_bad_cues_fails_ok_and_a_clean_one_passes():
    assert Report(runs=[CueRun("a", "A")]).ok
    assert not Report(runs=[CueRun("a", "A", error="x")]).ok
    assert not Report(runs=[CueRun("a", "A")], not_run=["b (failed: x)"]).ok


def test_a_plugin_cannot_close_or_replace_standard_output(capsys: pytest.CaptureFixture[str]):
    import io
    import sys

    def rude() -> None:
        print("mine")
        sys.stdout.close()
        sys.stdout = io.StringIO()

    outcome = contained(rude, 1.0)
    assert outcome.ok and outcome.output == "mine\n"
    print("still here")
    assert capsys.readouterr().out == "still here\n"


def test_differences_find_a_change_deep_in_an_extra_and_ignore_nans(lab: Document):
    """Containers are compared in C first (the common case: nothing changed); a change
    below still gets its path, and a NaN copied is no change."""
    lab.extra["survey"] = {"runs": [[1, 0.5, 2.0], [2, float("nan"), 3.0]], "by": "A"}
    snap = snapshot(lab)
    assert snap.extra["survey"] is not lab.extra["survey"]
    assert differences(lab, snap) == []
    snap.extra["survey"]["runs"][1][2] = 3.5
    assert differences(lab, snap) == ["extra.survey.runs[1][2]: 3.0 -> 3.5"]
    snap.extra["survey"]["by"] = "B"
    assert differences(lab, snap, limit=5)[1] == "extra.survey.by: 'A' -> 'B'"
