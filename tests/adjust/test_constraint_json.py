"""Constraints go to JSON and back unchanged (the review record saved in documents)."""

import dataclasses
import json

from floored.adjust.constraints import (
    Angle,
    HallwayStraight,
    RoomRow,
    RoomShape,
    Through,
    WallLine,
    from_json,
    to_json,
)

EXAMPLES = [
    HallwayStraight("h:1", "S1", 2.4, 0.3),
    WallLine("w:1", ("L1", "L2"), 0.5, 3.0, "S1", -1),
    WallLine("w:2", ("L3",), 1.5, -2.0),
    Angle("a:1", "S1", "S2", 90.0, 90.0, (1.0, 2.0)),
    Through("t:1", "S1", "S3", (31.0, 23.5)),
    RoomShape(
        "r:1", "R1", "L1", "rect", ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0)), (0.5, 0.0), 0.2, 10.0
    ),
    RoomShape(
        "r:2", "R2", "L2", "circle", ((0.0, 0.0),), (0.0, 1.0), center=(0.0, 0.0), radius=2.0
    ),
    RoomRow("rr:1", ("R1", "R2"), "S1", 1, 4.0, 3.0),
]


def test_every_kind_round_trips_through_json_text() -> None:
    for c in EXAMPLES:
        data = json.loads(json.dumps(to_json(c)))
        assert from_json(data) == c


def test_json_form_has_every_field_as_plain_lists() -> None:
    for c in EXAMPLES:
        data = to_json(c)
        assert set(data) == {f.name for f in dataclasses.fields(c)}
        assert data == json.loads(json.dumps(dataclasses.asdict(c)))
        assert not any(isinstance(v, tuple) for v in data.values())
