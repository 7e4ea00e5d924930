"""Rooms' name, number and use and doors' width and type travel into the GeoJSON (and so
the GeoPackage) as properties, only when they are set."""

from __future__ import annotations

import json

from floored.io.geojson import export_geojson
from floored.io.native import parse_document
from floored.mapping import current_map
from floored.model.attributes import set_door_attributes, set_room_attribute


def _props(collection, layer: str) -> dict[str, dict]:
    return {
        f["properties"]["id"]: f["properties"]
        for f in collection["features"]
        if f["properties"]["layer"] == layer
    }


def test_room_and_door_attributes_are_properties(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    doc.map = current_map(doc)  # the plan a surveyor edits (a raw input has none)
    (room,) = doc.map.rooms
    for key, value in (("name", "Labor Süd"), ("number", "2.14"), ("use", "laboratory")):
        set_room_attribute(room, key, value)
    door = next(lm for lm in doc.landmarks if lm.id == "L1")
    set_door_attributes(door, width=1.25, kind="sliding")
    out = tmp_path / "plan.geojson"
    export_geojson(doc, out)
    fc = json.loads(out.read_text(encoding="utf-8"))
    assert _props(fc, "room")["R1"] == {
        "layer": "room",
        "id": "R1",
        "shape": "polygon",
        "door": "L1",
        "name": "Labor Süd",
        "number": "2.14",
        "use": "laboratory",
    }
    landmarks = _props(fc, "landmark")
    assert landmarks["L1"]["door_width"] == 1.25 and landmarks["L1"]["door_type"] == "sliding"
    assert "door_width" not in landmarks["L2"] and "door_type" not in landmarks["L2"]  # a poster


def test_unset_or_invalid_attributes_are_left_out(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    door = next(lm for lm in doc.landmarks if lm.id == "L1")
    door.extra["door_width"] = 12.0  # beyond the limits: the model falls back to 0.9 m
    door.extra["door_type"] = "trapdoor"  # not an IMDF door type
    out = tmp_path / "plan.geojson"
    export_geojson(doc, out)
    fc = json.loads(out.read_text(encoding="utf-8"))
    assert set(_props(fc, "room")["R1"]) == {"layer", "id", "shape", "door"}
    assert not {"door_width", "door_type"} & set(_props(fc, "landmark")["L1"])
