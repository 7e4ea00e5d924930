"""A person's edits survive accepting and rejecting proposals: a solve builds the plan
anew from the evidence and the accepted constraints, then makes the edits again."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from floored.adjust.engine import ConstraintCommand, accepted_constraints
from floored.commands import History, MacroCommand, MapCommand
from floored.io.native import load_document
from floored.pipeline import optimize
from floored.registry import Registry


def delete_room(room_id: str) -> MapCommand:
    """As the editor's (floored/app/edits.py, which imports with the Qt package)."""

    def edit(plan):
        plan.rooms.remove(next(r for r in plan.rooms if r.id == room_id))

    return MapCommand(f"Delete room {room_id}", edit)


def move_room(room_id: str, dx: float, dy: float) -> MapCommand:
    def edit(plan):
        room = next((r for r in plan.rooms if r.id == room_id), None)
        if room is None:
            raise KeyError(f"no room {room_id!r} in the plan")
        room.polygon = np.asarray(room.polygon, dtype=np.float64) + (dx, dy)

    return MapCommand(f"Move room {room_id}", edit)


@pytest.fixture(scope="module")
def optimised():
    doc = load_document(Path(__file__).parents[2] / "resources" / "lab.floored.json")
    optimize(doc, Registry.discover())
    return doc


def _room(doc, room_id):
    return next((r for r in doc.map.rooms if r.id == room_id), None)


def test_deleted_and_moved_rooms_stay_so_when_a_corner_is_taken_back_and_accepted_again(
    optimised,
):
    import copy

    doc = copy.deepcopy(optimised)
    history = History(doc)
    rooms = sorted(r.id for r in doc.map.rooms)
    gone, moved = rooms[0], rooms[1]
    before = np.asarray(_room(doc, moved).polygon).copy()
    history.push(delete_room(gone))
    history.push(move_room(moved, 1.5, -0.5))
    corner = next(
        c
        for c in sorted(accepted_constraints(doc), key=lambda c: c.key)
        if type(c).__name__ == "Angle"
    )
    history.push(ConstraintCommand("take back", [corner], remove=True))
    assert _room(doc, gone) is None, "a deleted room came back with the solve"
    assert _room(doc, moved) is not None
    history.push(MacroCommand("accept again", [ConstraintCommand("accept", [corner])]))
    assert _room(doc, gone) is None
    # The move is made again on the solved room (relative: 1.5, -0.5 from where the
    # solve puts it), so the room is where it was moved to, as before the take-back.
    np.testing.assert_allclose(
        np.asarray(_room(doc, moved).polygon), before + (1.5, -0.5), atol=1e-6
    )
    # Undo all the way: the optimised plan, exactly.
    while history.undo() is not None:
        pass
    assert sorted(r.id for r in doc.map.rooms) == rooms
    np.testing.assert_allclose(np.asarray(_room(doc, moved).polygon), before)


def test_an_edit_whose_room_is_gone_is_reported_not_raised(optimised):
    import copy

    doc = copy.deepcopy(optimised)
    history = History(doc)
    room = sorted(r.id for r in doc.map.rooms)[0]
    history.push(delete_room(room))
    corner = next(c for c in accepted_constraints(doc) if type(c).__name__ == "Angle")
    # A move of the deleted room cannot be made again: it is reported.
    cmd = ConstraintCommand("take back", [corner], remove=True)
    cmd.keep_edits([delete_room(room), move_room(room, 1.0, 0.0)])
    cmd.do(doc)
    assert len(cmd.lost_edits) == 1 and room in cmd.lost_edits[0]
