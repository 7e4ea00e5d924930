"""GeoJSON export per FORMAT.md section 2."""

from __future__ import annotations

import json
import math

import pytest
from shapely.geometry import shape

from floored.io.geojson import export_geojson, map_feature_collection
from floored.io.native import parse_document


def test_layers_and_properties_in_local_metres(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    out = tmp_path / "tiny.geojson"
    export_geojson(doc, out)
    fc = json.loads(out.read_text())
    assert fc["type"] == "FeatureCollection" and fc["floored:frame"] == "local-m"
    layers = {}
    for f in fc["features"]:
        layers.setdefault(f["properties"]["layer"], []).append(f)
        assert f["properties"]["id"]
    assert set(layers) == {"hallway", "room", "wall", "landmark", "trace"}
    (room,) = layers["room"]
    assert room["properties"] == {"layer": "room", "id": "R1", "shape": "polygon", "door": "L1"}
    assert {f["properties"]["id"] for f in layers["landmark"]} == {"L1", "L2"}
    kinds = {f["properties"]["id"]: f["properties"]["kind"] for f in layers["landmark"]}
    assert kinds == {"L1": "door", "L2": "poster"}
    assert all(0 <= f["properties"]["phi"] < math.pi for f in layers["landmark"])
    assert layers["wall"][0]["properties"]["landmarks"] == ["L1"]
    for f in layers["hallway"] + layers["room"]:
        ring = f["geometry"]["coordinates"][0]
        assert ring[0] == ring[-1]
        assert shape(f["geometry"]).exterior.is_ccw  # RFC 7946 right-hand rule


def test_georef_gives_wgs84_degrees(doc_dict):
    doc_dict["georef"] = {"origin_lon": 13.4, "origin_lat": 52.5, "rotation_deg": 90.0}
    fc = map_feature_collection(parse_document(doc_dict))
    assert "floored:frame" not in fc
    lm = next(f for f in fc["features"] if f["properties"]["id"] == "L2")
    lon, lat = lm["geometry"]["coordinates"]
    x, y = parse_document(doc_dict).landmarks[1].samples.best()[:2]
    # Local +y turned 90 degrees clockwise from north points east: x goes south.
    assert (lon - 13.4) * 111412.84 * math.cos(math.radians(52.5)) == pytest.approx(y, abs=0.1)
    assert (lat - 52.5) * 111_250 == pytest.approx(-x, abs=0.1)


def test_circle_room_has_at_least_64_vertices(doc_dict):
    doc_dict["map"] = {
        "rooms": [
            {
                "id": "R1",
                "shape": "circle",
                "door": "L1",
                "polygon": [[1, 0], [0, 1], [-1, 0], [0, -1]],
                "circle": {"center": [0, 0], "radius": 2.0},
            }
        ],
    }
    fc = map_feature_collection(parse_document(doc_dict))
    (room,) = [f for f in fc["features"] if f["properties"]["layer"] == "room"]
    assert len(room["geometry"]["coordinates"][0]) >= 65
    assert room["properties"]["shape"] == "circle"
