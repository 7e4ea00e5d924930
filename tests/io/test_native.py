"""Loading and saving *.floored.json: validation with JSON paths, round trips, atomicity."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from floored.errors import InputError
from floored.io.native import (
    document_to_dict,
    dumps_document,
    load_document,
    loads_document,
    parse_document,
    save_document,
)


def write(path: Path, data: object) -> Path:
    path.write_text(json.dumps(data))
    return path


def test_round_trip_keeps_every_value(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    out = tmp_path / "a.floored.json"
    save_document(doc, out)
    again = load_document(out)
    assert document_to_dict(again) == document_to_dict(doc)
    s = again.landmarks[0].samples
    assert np.isclose(s.weight.sum(), 1.0)
    assert ((0 <= s.phi) & (s.phi < np.pi)).all()


def test_unknown_keys_survive_load_and_save(doc_dict):
    doc_dict["pipeline"] = {"app": "jigsaw", "runs": [1, 2]}
    doc_dict["landmarks"][0]["colour"] = "red"
    doc_dict["landmarks"][0]["samples"]["confidence"] = [0.5]
    doc_dict["traces"][0]["user"] = "u7"
    doc_dict["truth"]["surveyed_by"] = "tape"
    doc_dict["truth"]["rooms"][0]["name"] = "kitchen"
    doc_dict["truth"]["landmarks"][0]["kind"] = "door"
    doc_dict["georef"] = {
        "origin_lon": 10.0,
        "origin_lat": 50.0,
        "rotation_deg": 3.0,
        "datum": "WGS84",
    }
    out = json.loads(dumps_document(parse_document(doc_dict)))
    assert out["pipeline"] == {"app": "jigsaw", "runs": [1, 2]}
    assert out["landmarks"][0]["colour"] == "red"
    assert out["landmarks"][0]["samples"]["confidence"] == [0.5]
    assert out["traces"][0]["user"] == "u7"
    assert out["truth"]["surveyed_by"] == "tape"
    assert out["truth"]["rooms"][0]["name"] == "kitchen"
    assert out["truth"]["landmarks"][0]["kind"] == "door"
    assert out["georef"]["datum"] == "WGS84"


def test_phi_is_normalised_modulo_pi_and_weights_to_one(doc_dict):
    doc_dict["landmarks"][0]["samples"]["phi"][0] = -0.5
    doc_dict["landmarks"][0]["samples"]["phi"][1] = 7.0
    doc = parse_document(doc_dict)
    phi = doc.landmarks[0].samples.phi
    assert phi[0] == pytest.approx(np.pi - 0.5)
    assert phi[1] == pytest.approx(7.0 - 2 * np.pi)
    assert doc.landmarks[0].samples.weight.sum() == pytest.approx(1.0)


def test_a_plan_or_truth_orientation_just_below_zero_reads_as_zero(doc_dict):
    # np.mod(-1e-17, pi) is pi itself, outside [0, pi): the samples were wrapped
    # right, the plan's and the truth's landmarks were not.
    doc_dict["map"] = {"landmarks": [{"id": "L1", "x": 1.0, "y": 2.0, "phi": -1e-17}]}
    doc_dict["truth"]["landmarks"][0]["phi"] = -1e-17
    doc = parse_document(doc_dict)
    assert doc.map.landmarks[0].phi == 0.0
    assert doc.truth.landmarks[0].phi == 0.0


def test_map_section_round_trips(doc_dict):
    doc_dict["map"] = {
        "source": "optimized",
        "walls": [{"id": "W1", "a": [0, 1], "b": [5, 1], "landmarks": ["L1"]}],
        "hallways": [
            {
                "id": "H1",
                "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
                "holes": [[[1, 1], [2, 1], [2, 2], [1, 2]]],
                "axis": [[0, 2], [4, 2]],
                "width": 4.0,
                "walls": ["W1"],
            }
        ],
        "rooms": [
            {
                "id": "R1",
                "shape": "circle",
                "polygon": [[1, 0], [0, 1], [-1, 0], [0, -1]],
                "door": "L1",
                "circle": {"center": [0, 0], "radius": 1.0},
            }
        ],
        "landmarks": [{"id": "L1", "x": 1.0, "y": 2.0, "phi": 0.5}],
        "corners": [
            {
                "id": "C1",
                "x": 1,
                "y": 1,
                "angle_deg": 91.0,
                "status": "accepted",
                "hallways": ["H1", "H2"],
            }
        ],
        "review": {"rejected": ["walls:merge:L1"]},
    }
    out = json.loads(dumps_document(parse_document(doc_dict)))
    assert out["map"]["rooms"][0]["circle"] == {"center": [0.0, 0.0], "radius": 1.0}
    assert out["map"]["hallways"][0]["holes"] == [[[1, 1], [2, 1], [2, 2], [1, 2]]]
    assert out["map"]["hallways"][0]["axis"] == [[0.0, 2.0], [4.0, 2.0]]
    assert out["map"]["hallways"][0]["width"] == 4.0
    assert out["map"]["corners"][0]["status"] == "accepted"
    assert out["map"]["review"] == {"rejected": ["walls:merge:L1"]}
    assert out["map"]["source"] == "optimized"


def _set(d: dict, path: list, value: object) -> None:
    for key in path[:-1]:
        d = d[key]
    d[path[-1]] = value


def _delete(d: dict, path: list) -> None:
    for key in path[:-1]:
        d = d[key]
    del d[path[-1]]


BAD_VALUES = [
    (
        ["landmarks", 1, "samples", "phi", 7],
        float("nan"),
        "landmarks[1].samples.phi[7]",
        "not a finite number",
    ),
    (
        ["landmarks", 0, "samples", "x", 3],
        float("inf"),
        "landmarks[0].samples.x[3]",
        "not a finite number",
    ),
    (["landmarks", 0, "samples", "y", 2], "1.5", "landmarks[0].samples.y[2]", "expected a number"),
    (["landmarks", 0, "samples", "wl", 0], True, "landmarks[0].samples.wl[0]", "expected a number"),
    (["landmarks", 0, "samples", "wr", 4], -1.0, "landmarks[0].samples.wr[4]", ">= 0"),
    (["landmarks", 0, "samples", "x"], [], "landmarks[0].samples.x", "at least one sample"),
    (
        ["landmarks", 0, "samples", "weight"],
        [0.0] * 20,
        "landmarks[0].samples.weight",
        "positive sum",
    ),
    (
        ["landmarks", 0, "samples", "phi"],
        [0.0] * 19,
        "landmarks[0].samples.phi",
        "19 samples but x has 20",
    ),
    (["landmarks", 1, "id"], "L1", "landmarks[1].id", "duplicate id 'L1'"),
    (["landmarks", 0, "kind"], "window", "landmarks[0].kind", "expected one of"),
    (["landmarks", 0, "samples"], [1, 2], "landmarks[0].samples", "expected an object"),
    (["traces", 1, "door"], "L9", "traces[1].door", "unknown door 'L9'"),
    (["traces", 1, "room"], "R9", "traces[1].room", "differs from the room of door"),
    (["traces", 0, "points"], [[0, 0]], "traces[0].points", "at least 2 points"),
    (["traces", 0, "points", 1], [1, 2, 3], "traces[0].points[1]", "expected [x, y]"),
    (["traces", 0, "kind"], "lift", "traces[0].kind", "expected one of"),
    (["version"], 2, "version", "newer than this floored reads"),
    (["version"], "1", "version", "expected an integer"),
    (["format"], "floorplan", "format", "expected the string 'floored'"),
    (["units"], "ft", "units", "metres"),
    (["landmarks"], {}, "landmarks", "expected a list"),
    (["truth", "rooms", 0, "door"], "L7", "truth.rooms[0].door", "not a truth landmark"),
    (
        ["truth", "hallways", 0, "polygon"],
        [[0, 0], [1, 1]],
        "truth.hallways[0].polygon",
        "at least 3 points",
    ),
    (["georef"], {"origin_lon": 500, "origin_lat": 0}, "georef.origin_lon", "longitude"),
]


@pytest.mark.parametrize(
    ("path", "value", "where", "message"), BAD_VALUES, ids=[w for _, _, w, _ in BAD_VALUES]
)
def test_bad_value_is_named_by_its_json_path(doc_dict, tmp_path, path, value, where, message):
    _set(doc_dict, path, value)
    file = tmp_path / "bad.floored.json"
    file.write_text(json.dumps(doc_dict))  # json writes NaN/Infinity literals as Python does
    with pytest.raises(InputError) as info:
        load_document(file)
    text = str(info.value)
    assert text.startswith(f"{file}: {where}: "), text
    assert message in text
    assert "\n" not in text


def test_a_room_trace_needs_a_door_for_its_door(doc_dict):
    doc_dict["traces"][1]["door"] = "L2"  # a poster
    with pytest.raises(InputError, match=r"traces\[1\]\.door: landmark 'L2' is a poster"):
        parse_document(doc_dict)


def test_rooms_named_only_by_their_traces_are_fine(doc_dict):
    # FORMAT.md: a door's room is optional, so a raw input may name rooms only in traces.
    doc_dict["landmarks"][0].pop("room")
    doc_dict.pop("truth")
    doc = parse_document(doc_dict)
    assert doc.traces[1].room == "R1"


@pytest.mark.parametrize("key", ["format", "version", "units", "landmarks", "traces"])
def test_missing_required_key(doc_dict, key):
    _delete(doc_dict, [key])
    with pytest.raises(InputError, match=f"missing required key '{key}'"):
        parse_document(doc_dict)


def test_malformed_json_names_line_and_column(tmp_path):
    file = tmp_path / "broken.json"
    file.write_text('{"format": "floored",\n "version": 1,,}')
    with pytest.raises(InputError, match=r"broken.json: line 2 column 15: malformed JSON"):
        load_document(file)


def test_not_utf8_and_not_an_object(tmp_path):
    file = tmp_path / "latin1.json"
    file.write_bytes(b'{"name": "caf\xe9"}')
    with pytest.raises(InputError, match="not UTF-8"):
        load_document(file)
    with pytest.raises(InputError, match="top level: expected an object"):
        loads_document("[1, 2]")


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="nope.json: cannot read: No such file"):
        load_document(tmp_path / "nope.json")


def test_save_is_atomic_and_leaves_nothing_on_failure(doc_dict, tmp_path, monkeypatch):
    doc = parse_document(doc_dict)
    out = tmp_path / "out.floored.json"
    out.write_text("previous contents")

    def boom(*args: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", boom)
    with pytest.raises(InputError, match="No space left on device"):
        save_document(doc, out)
    assert out.read_text() == "previous contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.floored.json"]


def test_unwritable_folder_is_an_input_error(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    with pytest.raises(InputError, match="cannot write"):
        save_document(doc, tmp_path / "no" / "such" / "dir" / "out.json")


def test_save_keeps_the_usual_file_permissions(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    fresh = tmp_path / "fresh.floored.json"
    save_document(doc, fresh)
    umask = os.umask(0)
    os.umask(umask)
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~umask
    fresh.chmod(0o640)
    save_document(doc, fresh)
    assert fresh.stat().st_mode & 0o777 == 0o640


def test_wrapping_phi_keeps_the_wall_segment(doc_dict):
    s = doc_dict["landmarks"][0]["samples"]
    s["phi"][0], s["wl"][0], s["wr"][0] = -0.1, 1.0, 3.0  # u points slightly below +x
    s["phi"][1], s["wl"][1], s["wr"][1] = 2 * np.pi + 0.2, 1.0, 3.0  # even turn: no swap
    lm = parse_document(doc_dict).landmarks[0].samples
    assert lm.phi[0] == pytest.approx(np.pi - 0.1)
    assert (lm.wl[0], lm.wr[0]) == (3.0, 1.0)  # u turned around: left and right swap
    assert (lm.wl[1], lm.wr[1]) == (1.0, 3.0)
    p = np.array([lm.x[0], lm.y[0]])
    u_new = np.array([np.cos(lm.phi[0]), np.sin(lm.phi[0])])
    u_old = np.array([np.cos(-0.1), np.sin(-0.1)])
    ends_new = {tuple(np.round(p - lm.wl[0] * u_new, 9)), tuple(np.round(p + lm.wr[0] * u_new, 9))}
    ends_old = {tuple(np.round(p - 1.0 * u_old, 9)), tuple(np.round(p + 3.0 * u_old, 9))}
    assert ends_new == ends_old


def test_nan_in_a_kept_unknown_key_is_refused_with_its_path(doc_dict):
    doc_dict["traces"][0]["quality"] = {"scores": [1.0, float("nan")]}
    with pytest.raises(InputError, match=r"traces\[0\]\.quality\.scores\[1\]: not a finite"):
        loads_document(json.dumps(doc_dict))
