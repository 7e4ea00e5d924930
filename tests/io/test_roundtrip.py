"""Whatever floored writes, floored reads back: the checks before every save."""

from __future__ import annotations

import json

import numpy as np
import pytest

from floored.errors import InputError, OutputError
from floored.io.native import (
    checked_document_bytes,
    dumps_document,
    load_document,
    loads_document,
    parse_document,
    save_document,
)
from floored.mapping import build_uncorrected_map
from floored.model import Hallway, Room


def test_huge_weights_are_normalised_by_their_maximum(doc_dict, tmp_path):
    n = len(doc_dict["landmarks"][1]["samples"]["weight"])
    doc_dict["landmarks"][1]["samples"]["weight"] = [1e308] * (n - 1) + [5e307]
    doc = parse_document(doc_dict)
    w = doc.landmarks[1].samples.weight
    assert np.isfinite(w).all() and abs(w.sum() - 1) < 1e-12
    assert w[-1] == pytest.approx(w[0] / 2)
    save_document(doc, tmp_path / "w.json")
    again = load_document(tmp_path / "w.json")
    assert np.allclose(again.landmarks[1].samples.weight, w)


def test_tiny_weights_are_not_lost(doc_dict):
    n = len(doc_dict["landmarks"][0]["samples"]["weight"])
    doc_dict["landmarks"][0]["samples"]["weight"] = [5e-324] * n
    w = parse_document(doc_dict).landmarks[0].samples.weight
    assert np.allclose(w, 1 / n)


def test_zero_weights_are_still_refused(doc_dict):
    n = len(doc_dict["landmarks"][0]["samples"]["weight"])
    doc_dict["landmarks"][0]["samples"]["weight"] = [0.0] * n
    with pytest.raises(InputError, match="positive sum") as err:
        parse_document(doc_dict)
    assert err.value.where == "landmarks[0].samples.weight"


def _with_lone_surrogate(doc_dict: dict, place: str) -> bytes:
    if place == "id":
        doc_dict["landmarks"][1]["id"] = "P\ud800"
    elif place == "unknown key":
        doc_dict["traces"][0]["note"] = "x\udfff"
    elif place == "unknown key name":
        doc_dict["traces"][0]["n\ud800"] = 1
    else:
        doc_dict["name"] = "\ud800"
    return json.dumps(doc_dict).encode("ascii")  # "\ud800" as JSON writes it: legal syntax


@pytest.mark.parametrize(
    ("place", "where"),
    [
        ("id", "landmarks[1].id"),
        ("unknown key", "traces[0].note"),
        ("unknown key name", "traces[0].'n\\ud800'"),
        ("name", "name"),
    ],
)
def test_lone_surrogates_are_refused_at_load_with_their_path(doc_dict, place, where):
    raw = _with_lone_surrogate(doc_dict, place)
    with pytest.raises(InputError, match="not valid Unicode: a lone surrogate") as err:
        loads_document(raw)
    assert err.value.where == where
    str(err.value).encode("utf-8")  # the message itself prints on any terminal


def test_a_surrogate_pair_is_fine(doc_dict):
    doc_dict["name"] = "\U0001f600"
    raw = json.dumps(doc_dict).encode("ascii")  # written as "\ud83d\ude00"
    assert loads_document(raw).name == "\U0001f600"


def test_control_characters_are_data_and_round_trip(doc_dict):
    doc_dict["landmarks"][1]["id"] = "P\n\x00"
    doc_dict["name"] = "a\tb\x1b"
    doc = parse_document(doc_dict)
    again = loads_document(dumps_document(doc))
    assert again.landmarks[1].id == "P\n\x00" and again.name == "a\tb\x1b"


def test_an_error_path_with_a_newline_key_stays_one_line(doc_dict):
    doc_dict["traces"][0]["a\nb"] = float("nan")
    with pytest.raises(InputError) as err:
        parse_document(doc_dict)
    assert "\n" not in str(err.value) and err.value.where == "traces[0].'a\\nb'"


def _saved_raw(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    doc.map = build_uncorrected_map(doc)
    out = tmp_path / "out.floored.json"
    out.write_text("old contents")
    return doc, out


def test_a_plan_with_an_empty_room_polygon_is_not_saved(doc_dict, tmp_path):
    doc, out = _saved_raw(doc_dict, tmp_path)
    doc.map.rooms[0] = Room(id="R1", polygon=np.zeros((0, 2)), shape="polygon", door="L1")
    with pytest.raises(OutputError, match=r"map\.rooms\[0\]\.polygon: needs at least 3") as err:
        save_document(doc, out)
    assert err.value.file == str(out) and "would not read back" in str(err.value)
    assert out.read_text() == "old contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.floored.json"]


def test_a_plan_with_a_duplicate_hallway_id_is_not_saved(doc_dict, tmp_path):
    doc, out = _saved_raw(doc_dict, tmp_path)
    h = doc.map.hallways[0]
    doc.map.hallways.append(Hallway(id=h.id, polygon=h.polygon.copy()))
    with pytest.raises(OutputError, match=r"map\.hallways\[1\]\.id: duplicate id 'H1'"):
        save_document(doc, out)
    assert out.read_text() == "old contents"


def test_a_nan_in_the_plan_or_a_surrogate_put_in_later_is_not_saved(doc_dict, tmp_path):
    doc, out = _saved_raw(doc_dict, tmp_path)
    doc.map.landmarks[0].x = float("nan")
    with pytest.raises(OutputError, match="cannot be written as JSON"):
        save_document(doc, out)
    doc, out = _saved_raw(doc_dict, tmp_path)
    doc.extra["note"] = "\ud800"
    with pytest.raises(OutputError, match="cannot be written as JSON"):
        save_document(doc, out)
    assert out.read_text() == "old contents"


def test_checked_bytes_are_the_saved_bytes(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    save_document(doc, tmp_path / "a.json")
    assert (tmp_path / "a.json").read_bytes() == checked_document_bytes(doc)
