"""Text is data: ids and names with control characters or of any length export to files
that independent readers parse (ezdxf, xml.etree, Pillow)."""

from __future__ import annotations

import io
import json
from xml.etree import ElementTree

import ezdxf
import numpy as np
import pytest
from PIL import Image

from floored.export import export_document
from floored.export.text import DXF_STRING_LIMIT, LABEL_LIMIT, display_text, dxf_string
from floored.io.geojson import export_geojson
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.model import Room

NASTY = ["\n", "\x00", "a\r\nb", "<&>\"'", "^J", "\x7f\x85", "{\\P}", "x" * 5000]


def test_display_text_shows_control_characters_and_cuts_long_text():
    assert display_text("a\nb\x00") == "a\u240ab\u2400"
    assert display_text("\x7f\x85\ud800") == "\u2421\ufffd\ufffd"
    long = display_text("y" * 10_000)
    assert len(long) == LABEL_LIMIT and long.endswith("\u2026")
    assert display_text("R1 m²") == "R1 m²"


def test_dxf_string_uses_caret_notation_and_keeps_long_ids_distinct():
    assert dxf_string("a\nb") == "a^Jb" and dxf_string("\x00") == "^@"
    assert dxf_string("^J") == "^ J"  # a caret itself, so that "^J" is not a newline
    a, b = dxf_string("z" * 300 + "1"), dxf_string("z" * 300 + "2")
    assert len(a) == len(b) == DXF_STRING_LIMIT and a != b


def _nasty_floor(floor):
    floor.name = "".join(NASTY[:7]) + "n" * 3_000_000  # a 3 MB name: Pillow reads 1 MB
    m = floor.map
    for room, new_id in zip(m.rooms, NASTY, strict=False):
        room.id = new_id
    for wall, new_id in zip(m.walls, NASTY[3:], strict=False):
        wall.id = new_id
    return floor


def test_dxf_with_control_characters_in_ids_reads_back(floor, tmp_path):
    _nasty_floor(floor)
    out = tmp_path / "n.dxf"
    export_document(floor, "dxf", out)
    doc = ezdxf.readfile(out)  # no DXFStructureError: Invalid group code
    ids = {e.get_xdata("FLOORED")[0].value for e in doc.modelspace() if e.has_xdata("FLOORED")}
    assert {"^J", "^@", "a^M^Jb"} <= ids
    texts = [e.text for e in doc.modelspace().query("MTEXT")]
    assert any("\\U+240A" in t for t in texts)
    assert all(len(i) <= DXF_STRING_LIMIT for i in ids)


def test_svg_with_control_characters_parses_as_xml(floor, tmp_path):
    _nasty_floor(floor)
    out = tmp_path / "n.svg"
    export_document(floor, "svg", out)
    root = ElementTree.parse(out).getroot()
    assert root.tag.endswith("svg")
    title = root.find("{http://www.w3.org/2000/svg}title")
    assert title is not None and title.text is not None and len(title.text) <= LABEL_LIMIT
    assert title.text.startswith("\u240a\u2400a\u240d\u240ab<&>")


def test_png_title_of_a_huge_name_is_bounded_and_pillow_reads_it(floor, tmp_path):
    _nasty_floor(floor)
    out = tmp_path / "n.png"
    export_document(floor, "png", out)
    image = Image.open(out)
    image.load()
    assert len(image.text["Title"]) <= LABEL_LIMIT


def test_geojson_keeps_ids_exactly(floor, tmp_path):
    _nasty_floor(floor)
    out = tmp_path / "n.geojson"
    export_geojson(floor, out)
    ids = {f["properties"]["id"] for f in json.loads(out.read_text())["features"]}
    assert {"\n", "\x00", "a\r\nb"} <= ids


def test_a_room_trace_that_backtracks_onto_itself_exports_everywhere(doc_dict, tmp_path):
    pts = doc_dict["traces"][1]["points"]
    doc_dict["traces"][1]["points"] = pts[:3] + pts[:3][::-1]  # out and back: no area
    doc = parse_document(doc_dict)
    plan = build_uncorrected_map(doc)
    assert "R1" not in {r.id for r in plan.rooms}  # the raw map leaves it out ...
    # ... but a plan may still hold such an outline (hand-made, or an older floored's).
    plan.rooms.insert(0, Room("R1", np.asarray(pts[:3] + pts[:3][::-1], dtype=float)))
    doc.map = plan
    for to, style in (("dxf", "plan"), ("svg", "plan"), ("png", "plan"), ("png", "occupancy")):
        export_document(doc, to, tmp_path / f"b-{style}.{to}", style=style)
    ezdxf.readfile(tmp_path / "b-plan.dxf")
    export_geojson(doc, tmp_path / "b.geojson")
    rooms = [
        f
        for f in json.loads((tmp_path / "b.geojson").read_text())["features"]
        if f["properties"]["layer"] == "room"
    ]
    assert rooms[0]["properties"]["id"] == "R1" and rooms[0]["geometry"] is None


@pytest.mark.parametrize("to", ["dxf", "svg"])
def test_ids_beyond_every_limit_still_export(floor, tmp_path, to):
    for i, room in enumerate(floor.map.rooms):
        room.id = f"{i}" + "\u00e9" * 100_000
    out = tmp_path / f"long.{to}"
    export_document(floor, to, out)
    data = out.read_bytes()
    if to == "dxf":
        ezdxf.read(io.StringIO(data.decode("utf-8")))
    else:
        ElementTree.fromstring(data)
    assert len(data) < 2_000_000
