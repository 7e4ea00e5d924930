"""Reviewing the built-in cues' proposals in the editor: an accepted proposal is a
constraint of the document and the plan is the solution of all of them, so a batch is
one solve and one undo step, and rejecting an accepted proposal solves the plan again
without it."""

from __future__ import annotations

import numpy as np
import pytest
from golden_floors import l_floor

from floored.adjust import engine
from floored.adjust.engine import accepted_constraints, accepted_keys_of, solve_document
from floored.app.session import Session
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import map_to_dict, parse_document
from floored.pipeline import propose


def plan_json(doc) -> dict:
    return map_to_dict(doc.map)


def corner_deg(doc) -> float:
    """The angle between the lines of the plan's two straight hallways, in [0, 90]."""
    phis = [
        np.arctan2(h.axis[1][1] - h.axis[0][1], h.axis[1][0] - h.axis[0][0])
        for h in doc.map.hallways
        if h.axis is not None
    ]
    assert len(phis) == 2
    d = float(np.degrees(phis[1] - phis[0]) % 180.0)
    return min(d, 180.0 - d)


@pytest.fixture
def session(qapp) -> Session:
    s = Session()
    s.set_document(parse_document(l_floor(93.0)))
    return s


def count_solves(monkeypatch) -> list[int]:
    calls: list[int] = []
    real = engine.solve_document

    def counted(doc, constraints=None):
        calls.append(len(constraints or []))
        return real(doc, constraints)

    monkeypatch.setattr(engine, "solve_document", counted)
    return calls


def test_a_batch_is_one_solve_and_one_undo_step(session, monkeypatch):
    doc = session.doc
    walls = propose(doc, CollinearWalls).proposals
    hallways = [p for p in walls if p.code == "hallway"]
    sides = [p for p in walls if p.code == "wall"]
    assert len(hallways) == 2 and len(sides) == 4
    assert session.accept(sides) == 4
    earlier_plan, earlier_keys = doc.map, accepted_keys_of(doc)
    earlier_json = plan_json(doc)

    solves = count_solves(monkeypatch)
    assert session.accept(hallways) == 2  # the two in one batch
    assert solves == [6]  # one solve, with all six constraints
    assert session.stack.count() == 2
    assert accepted_keys_of(doc) == earlier_keys | {p.key for p in hallways}
    assert all(session.proposal_state(p.key) == "accepted" for p in walls)
    after = plan_json(doc)
    assert after != earlier_json

    session.stack.undo()  # once: both hallways go
    assert doc.map is earlier_plan and plan_json(doc) == earlier_json
    assert accepted_keys_of(doc) == earlier_keys
    assert [session.proposal_state(p.key) for p in hallways] == ["pending"] * 2
    assert all(session.proposal_state(p.key) == "accepted" for p in sides)

    session.stack.redo()
    assert plan_json(doc) == after
    assert accepted_keys_of(doc) == earlier_keys | {p.key for p in hallways}
    assert solves == [6]  # redo gives the first solution back, no solve again


def test_rejecting_an_accepted_proposal_takes_its_constraint_out(session):
    doc = session.doc
    assert session.accept(propose(doc, CollinearWalls).proposals) == 6
    straight = plan_json(doc)
    assert corner_deg(doc) == pytest.approx(87.0, abs=0.7)
    (corner,) = propose(doc, RightAngleCorners).proposals
    assert session.accept([corner]) == 1
    squared_plan, squared = doc.map, plan_json(doc)
    assert corner_deg(doc) == pytest.approx(90.0, abs=0.1)
    assert session.proposal_state(corner.key) == "accepted"

    assert session.reject(corner)
    assert session.stack.count() == 3  # the reject is one step
    assert corner.key not in accepted_keys_of(doc)
    assert corner.key in doc.extra["review"]["rejected"]
    assert session.proposal_state(corner.key) == "rejected"
    assert session.review_states() == (accepted_keys_of(doc), {corner.key})
    # solved again without it: the plan of the other six constraints
    assert plan_json(doc) == straight
    assert map_to_dict(solve_document(doc, accepted_constraints(doc)).plan) == straight
    assert corner_deg(doc) == pytest.approx(87.0, abs=0.7)

    session.stack.undo()
    assert doc.map is squared_plan and plan_json(doc) == squared
    assert corner.key in accepted_keys_of(doc)
    assert session.proposal_state(corner.key) == "accepted"
    assert "review" not in doc.extra or "rejected" not in doc.extra["review"]

    session.stack.redo()
    assert plan_json(doc) == straight and session.proposal_state(corner.key) == "rejected"


def test_rejecting_a_pending_proposal_leaves_the_plan_alone(session):
    doc = session.doc
    walls = propose(doc, CollinearWalls).proposals
    session.accept(walls[:-1])
    before = doc.map
    assert session.reject(walls[-1])
    assert doc.map is before
    assert session.proposal_state(walls[-1].key) == "rejected"


def test_a_batch_whose_solve_fails_is_accepted_one_fix_at_a_time(session, monkeypatch):
    """One bad constraint must not stop the rest: the batch falls back to one solve
    per fix, and the one that fails is reported."""
    doc = session.doc
    walls = propose(doc, CollinearWalls).proposals
    bad = walls[0].key
    real = engine.solve_document

    def failing(d, constraints=None):
        if constraints is not None and any(c.key == bad for c in constraints):
            raise RuntimeError("the solver gave up")
        return real(d, constraints)

    monkeypatch.setattr(engine, "solve_document", failing)
    errors: list[str] = []
    session.error.connect(errors.append)
    assert session.accept(walls) == len(walls) - 1
    assert session.stack.count() == 1
    assert accepted_keys_of(doc) == {p.key for p in walls[1:]}
    assert len(errors) == 1 and bad in errors[0] and "the solver gave up" in errors[0]
    session.stack.undo()
    assert doc.map is None and accepted_keys_of(doc) == set()


def trace_points(window) -> list[np.ndarray]:
    """The points of the trace layer's items, in drawing order."""
    out = []
    for item in window.scene.roots["traces"].childItems():
        path = item.path()
        out.append(
            np.array(
                [[path.elementAt(i).x, path.elementAt(i).y] for i in range(path.elementCount())]
            )
        )
    return out


def test_the_traces_are_drawn_in_the_plans_frame(qtbot, make_window):
    from floored.adjust.plan import plan_traces

    window = make_window(parse_document(l_floor(93.0)))
    doc = window.session.doc
    raw = [np.asarray(t.points) for t in doc.traces]
    drawn = trace_points(window)
    assert len(drawn) == len(raw)
    assert all(np.allclose(d, r) for d, r in zip(drawn, raw))  # a raw input: as walked

    window.accept(propose(doc, CollinearWalls).proposals)
    window.accept(propose(doc, RightAngleCorners).proposals)
    window.flush()
    warped = plan_traces(doc, doc.map)
    drawn = trace_points(window)
    assert all(np.allclose(d, w) for d, w in zip(drawn, warped))
    moved = max(float(np.abs(d - r).max()) for d, r in zip(drawn, raw))
    assert moved > 0.2  # the squared hallway's walk turned with it

    window.set_before(True)  # the uncorrected map: the walks as walked
    assert all(np.allclose(d, r) for d, r in zip(trace_points(window), raw))
    window.set_before(False)
    assert all(np.allclose(d, w) for d, w in zip(trace_points(window), warped))
    window.act_undo.trigger()  # the corner goes: the walk turns back
    window.flush()
    again = plan_traces(doc, doc.map)
    assert all(np.allclose(d, w) for d, w in zip(trace_points(window), again))
    assert not all(np.allclose(a, w) for a, w in zip(again, warped))
