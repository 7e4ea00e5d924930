"""The default policy's guarded accept: proposals that make the plan's own checks worse
are declined, found with few plans (the problems say which objects to suspect)."""

from __future__ import annotations

import pytest
from shapely.geometry import Point

import floored.checks
from floored.checks import Checks, Problem
from floored.commands import Command, History
from floored.cues.api import Proposal
from floored.model import Document
from floored.pipeline import CueRun, _accept_guarded


class _Switch(Command):
    """Turns one proposal 'on' in the document (what its fix would do to the plan)."""

    def __init__(self, name: str):
        self.text = name
        self.name = name

    def do(self, doc: Document) -> None:
        doc.extra.setdefault("on", []).append(self.name)

    def undo(self, doc: Document) -> None:
        doc.extra["on"].remove(self.name)


def _proposals(n: int) -> list[Proposal]:
    return [
        Proposal(
            cue="t",
            code="row",
            kind="room",
            objects=(f"R{i:02d}",),
            message="",
            confidence=1.0,
            fix=lambda i=i: _Switch(f"R{i:02d}"),
        )
        for i in range(n)
    ]


def _checks(overlapping: list[str], name_them: bool) -> Checks:
    problems = [
        Problem(
            "room-overlap",
            "warning",
            f"{room} overlaps its neighbour",
            (room, "X") if name_them else ("elsewhere",),
            Point(0, 0),
        )
        for room in overlapping
    ]
    return Checks(1.0, 1.0, 1.0, len(overlapping), 0, 1, 0, problems)


@pytest.mark.parametrize("name_them", [True, False])
def test_bad_proposals_are_declined_and_the_rest_accepted(monkeypatch, name_them):
    bad = {"R07", "R33"}
    plans = []

    def check_plan(doc: Document, plan: object) -> Checks:
        on = doc.extra.get("on", [])
        plans.append(len(on))
        return _checks(sorted(bad.intersection(on)), name_them)

    monkeypatch.setattr(floored.checks, "check_plan", check_plan)
    doc = Document(landmarks=[], traces=[])
    run = CueRun("t", "test")
    _accept_guarded(doc, History(doc), _proposals(40), run, _checks([], name_them))

    assert sorted(doc.extra["on"]) == [f"R{i:02d}" for i in range(40) if f"R{i:02d}" not in bad]
    assert run.accepted == 38
    assert [d.split(":")[2] for d in run.declined] == ["R07", "R33"]
    if name_them:  # all, the rest, then the two suspects (together, then one by one)
        assert len(plans) == 5
    else:  # halving blindly: more plans, the same outcome
        assert len(plans) > 5


def test_the_outcome_does_not_depend_on_the_cues_order(monkeypatch):
    bad = {"R03", "R04", "R11"}

    def check_plan(doc: Document, plan: object) -> Checks:
        return _checks(sorted(bad.intersection(doc.extra.get("on", []))), True)

    monkeypatch.setattr(floored.checks, "check_plan", check_plan)
    outcomes = []
    for order in (1, -1):
        doc = Document(landmarks=[], traces=[])
        run = CueRun("t", "test")
        _accept_guarded(doc, History(doc), _proposals(16)[::order], run, _checks([], True))
        outcomes.append((sorted(doc.extra["on"]), run.declined))
    assert outcomes[0] == outcomes[1]
