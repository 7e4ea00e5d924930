"""Room and door attributes: set, validated, saved, and kept through a re-solve."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from floored.adjust.engine import ConstraintCommand, accepted_constraints
from floored.io.native import dumps_document, load_document, loads_document
from floored.model.attributes import (
    DEFAULT_DOOR_WIDTH,
    door_type,
    door_width,
    room_attributes,
    set_door_attributes,
    set_room_attribute,
)
from floored.pipeline import optimize
from floored.registry import Registry

LAB = Path(__file__).parents[2] / "resources" / "lab.floored.json"


@pytest.fixture(scope="module")
def optimised():
    doc = load_document(LAB)
    optimize(doc, Registry.discover())
    return doc


def test_room_attributes_are_saved_and_survive_taking_back_a_constraint(optimised):
    doc = copy.deepcopy(optimised)
    room = doc.map.rooms[0]
    set_room_attribute(room, "name", "Seminar")
    set_room_attribute(room, "number", "1.07")
    set_room_attribute(room, "use", "classroom")
    back = loads_document(dumps_document(doc))
    assert room_attributes(next(r for r in back.map.rooms if r.id == room.id)) == {
        "name": "Seminar",
        "number": "1.07",
        "use": "classroom",
    }
    corner = next(c for c in accepted_constraints(doc) if type(c).__name__ == "Angle")
    ConstraintCommand("take back", [corner], remove=True).do(doc)
    again = next(r for r in doc.map.rooms if r.id == room.id)
    assert room_attributes(again)["name"] == "Seminar"


def test_clearing_and_unknown_keys():
    doc = load_document(LAB)
    from floored.mapping import build_uncorrected_map

    room = build_uncorrected_map(doc).rooms[0]
    set_room_attribute(room, "name", "A")
    set_room_attribute(room, "name", "")
    assert room_attributes(room) == {}
    with pytest.raises(ValueError, match="unknown room attribute"):
        set_room_attribute(room, "colour", "red")


def test_door_width_and_type_are_validated_and_defaulted():
    doc = load_document(LAB)
    door = next(lm for lm in doc.landmarks if lm.kind == "door")
    assert door_width(door) == DEFAULT_DOOR_WIDTH and door_type(door) is None
    set_door_attributes(door, width=1.8, kind="sliding")
    assert door_width(door) == 1.8 and door_type(door) == "sliding"
    with pytest.raises(ValueError, match="door width"):
        set_door_attributes(door, width=0.0)
    with pytest.raises(ValueError, match="door type"):
        set_door_attributes(door, kind="trapdoor")
    door.extra["door_width"] = "wide"  # a hand-edited file: fall back, never crash
    assert door_width(door) == DEFAULT_DOOR_WIDTH
    back = loads_document(dumps_document(doc))
    assert door_type(next(lm for lm in back.landmarks if lm.id == door.id)) == "sliding"
