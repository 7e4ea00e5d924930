"""The CAD-grade DXF: walls with thickness and door openings, text sized by the plot
scale, room tags whose ATTRIBs make a room schedule, and the sheet's title block."""

from __future__ import annotations

import math
import re
from pathlib import Path

import ezdxf
import numpy as np
import pytest
from shapely.geometry import Point
from shapely.geometry import Polygon as ShapelyPolygon

from floored.cli import main
from floored.errors import InputError
from floored.export import export_document
from floored.export import layers as L
from floored.export.dxf_backend import APPID, text_escape
from floored.export.dxf_title import scale_bar_metres
from floored.export.sheet import choose_sheet, parse_scale
from floored.model.attributes import set_door_attributes, set_room_attribute


def _unescape(text: str) -> str:
    return re.sub(r"\\U\+([0-9A-Fa-f]{4})", lambda m: chr(int(m.group(1), 16)), text)


def _export(doc, tmp_path: Path, **options) -> ezdxf.document.Drawing:
    (path,) = export_document(doc, "dxf", tmp_path / "plan.dxf", **options)
    return ezdxf.readfile(path)


def _walls(dxf) -> list[ShapelyPolygon]:
    """Each wall run as a polygon: its outline polylines (exterior, then holes) by source."""
    rings: dict[str, list[np.ndarray]] = {}
    for e in dxf.modelspace().query(f"LWPOLYLINE[layer=='{L.WALL}']"):
        assert e.closed
        rings.setdefault(e.get_xdata(APPID)[0].value, []).append(np.array(e.get_points("xy")))
    return [ShapelyPolygon(r[0], r[1:]) for r in rings.values()]


def _covered(walls: list[ShapelyPolygon], x: float, y: float) -> bool:
    return any(w.covers(Point(x, y)) for w in walls)


def test_walls_are_outlines_with_a_solid_hatch_opened_at_each_door(floor, tmp_path):
    dxf = _export(floor, tmp_path)
    walls = _walls(dxf)
    hatches = dxf.modelspace().query(f"HATCH[layer=='{L.WALL_PATT}']")
    assert len(hatches) == len(walls) >= 1
    assert all(h.dxf.solid_fill == 1 for h in hatches)
    # The hatch fills exactly the outline: its paths are the run's rings.
    assert sum(len(h.paths) for h in hatches) == sum(1 + len(w.interiors) for w in walls)
    # 0.15 m thick, centred on the free space's boundary: R1's west wall at x = 2.
    assert _covered(walls, 1.93, 6.0) and _covered(walls, 2.07, 6.0)
    assert not _covered(walls, 1.9, 6.0) and not _covered(walls, 2.1, 6.0)
    # Doors L1 (5, 3), L2 (14, 0), L3 (24, 3) open their walls 0.9 m wide; the wall
    # beside each opening stands.
    for x, y in ((5.0, 3.0), (14.0, 0.0), (24.0, 3.0)):
        assert not _covered(walls, x, y) and not _covered(walls, x + 0.4, y)
        assert _covered(walls, x + 0.55, y) and _covered(walls, x - 0.55, y)
    # No wall across the junction of H1 and H2 at x = 30.
    assert not _covered(walls, 30.0, 1.5)
    auditor = dxf.audit()
    assert not auditor.has_errors and not auditor.fixes


def test_wall_thickness_and_door_width_are_the_options_and_the_attributes(floor, tmp_path):
    door = next(lm for lm in floor.landmarks if lm.id == "L1")
    set_door_attributes(door, width=1.4)
    walls = _walls(_export(floor, tmp_path, wall_thickness=0.3))
    assert _covered(walls, 1.86, 6.0) and _covered(walls, 2.14, 6.0)
    assert not _covered(walls, 5.65, 3.0) and _covered(walls, 5.8, 3.0)  # 1.4 m wide
    dxf = ezdxf.readfile(tmp_path / "plan.dxf")
    (insert,) = [
        e
        for e in dxf.modelspace().query("INSERT[name=='DOOR']")
        if e.get_xdata(APPID)[0].value == "L1"
    ]
    assert insert.dxf.xscale == pytest.approx(1.4 / 0.9)


@pytest.mark.parametrize("bad", [0, -0.1, math.nan, math.inf, 2.5, "0.2", True])
def test_a_bad_wall_thickness_is_refused_and_writes_nothing(floor, tmp_path, bad):
    with pytest.raises(InputError, match="wall thickness"):
        export_document(floor, "dxf", tmp_path / "plan.dxf", wall_thickness=bad)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--wall-thickness", "0"),
        ("--wall-thickness", "-1"),
        ("--scale", "1:0"),
        ("--scale", "100:1"),
        ("--scale", "1:20"),
    ],
)
def test_bad_dxf_options_exit_2_with_one_line_and_no_file(tmp_path, capsys, option, value):
    from export_floor import make_floor

    from floored.io.native import save_document

    doc = tmp_path / "floor.floored.json"
    save_document(make_floor(), doc)
    out = tmp_path / "plan.dxf"
    assert main(["export", str(doc), "--to", "dxf", option, value, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("floored: ")
    assert not out.exists()


def test_parse_scale():
    assert (
        parse_scale("1:200") == 200 and parse_scale(" 1 : 50 ") == 50 and parse_scale("500") == 500
    )
    assert parse_scale(None) is None and parse_scale("auto") is None
    for bad in ("1:0", "2:100", "1:-5", "1:1e3", "1:1000000", "x"):
        with pytest.raises(InputError, match="scale"):
            parse_scale(bad)


@pytest.mark.parametrize("n", [50, 100, 200])
def test_text_heights_follow_the_plot_scale(floor, tmp_path, n):
    dxf = _export(floor, tmp_path, scale=f"1:{n}")
    msp = dxf.modelspace()
    m_per_mm = n / 1000
    labels = msp.query(f"MTEXT[layer=='{L.TEXT}']")
    assert [t.dxf.char_height for t in labels] == [pytest.approx(2.5 * m_per_mm)] * 3
    for tag in msp.query("INSERT[name=='ROOM']"):
        assert [a.dxf.height for a in tag.attribs] == [pytest.approx(2.5 * m_per_mm)] * 4
    # The title block is drawn in paper millimetres and inserted at the scale.
    (title,) = msp.query("INSERT[name=='TITLE']")
    assert title.dxf.xscale == pytest.approx(m_per_mm) and title.dxf.layer == L.TITLE
    heights = sorted({t.dxf.char_height for t in dxf.blocks.get("TITLE").query("MTEXT")})
    assert heights == [pytest.approx(2.5), pytest.approx(3.5)]
    (layout,) = [lay for lay in dxf.layouts if not lay.is_modelspace]
    assert layout.name == f"Plan 1-{n}"
    viewport = next(v for v in layout.viewports() if v.dxf.id != 1)
    assert viewport.dxf.height / viewport.dxf.view_height == pytest.approx(1 / n)
    assert dxf.header["$PSVPSCALE"] == pytest.approx(1 / n)


def test_room_tags_carry_the_schedule_attributes(floor, tmp_path):
    r1 = floor.map.rooms[0]
    _set_room(r1, number="1.01", name="Büro {Nord}\n2", use="office")
    dxf = _export(floor, tmp_path)
    block = dxf.blocks.get("ROOM")
    assert [d.dxf.tag for d in block.query("ATTDEF")] == ["NUMBER", "NAME", "USE", "AREA"]
    tags = {t.get_xdata(APPID)[0].value: t for t in dxf.modelspace().query("INSERT[name=='ROOM']")}
    assert set(tags) == {"R1", "R2", "R3"}
    values = {rid: {a.dxf.tag: _unescape(a.dxf.text) for a in t.attribs} for rid, t in tags.items()}
    assert values["R1"] == {
        "NUMBER": "1.01",
        "NAME": "Büro {Nord}␊2",
        "USE": "office",
        "AREA": "30.0",
    }
    assert values["R2"] == {"NUMBER": "R2", "NAME": "", "USE": "", "AREA": "40.0"}
    assert values["R3"]["AREA"] == f"{math.pi * 9:.1f}"
    assert all(tag.dxf.layer == L.ROOM_TAG for tag in tags.values())
    r1_label = next(
        t for t in dxf.modelspace().query("MTEXT") if t.get_xdata(APPID)[0].value == "R1"
    )
    assert _unescape(r1_label.plain_text()).split("\n") == ["1.01", "Büro {Nord}␊2", "30.0 m²"]
    # Every attribute value is one line of ASCII (the escapes), as DXF group values must be.
    for tag in tags.values():
        for a in tag.attribs:
            assert a.dxf.text.isascii() and a.dxf.text.isprintable()


def _set_room(room, **values) -> None:
    for key, value in values.items():
        set_room_attribute(room, key, value)


def test_text_escape_keeps_text_literal():
    assert text_escape("50%% off \\ Straße") == "50%\\U+0025 off \\U+005C Stra\\U+00DFe"


def test_title_block_has_name_scale_date_version_and_a_turned_north_arrow(monkeypatch, tmp_path):
    from export_floor import make_floor

    import floored

    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")  # 2023-11-14
    dxf = _export(make_floor(rotation_deg=30.0), tmp_path)
    block = dxf.blocks.get("TITLE")
    texts = [_unescape(t.plain_text()) for t in block.query("MTEXT")]
    assert "test floor" in texts
    assert "Scale 1:100    Sheet ISO A2" in texts
    assert "Date 2023-11-14" in texts
    assert f"floored {floored.__version__}" in texts
    assert "N" in texts
    # The north arrow: a 20 mm kite from its tail to its tip, turned 30 degrees
    # anticlockwise (the plan's +y is 30 degrees east of north).
    (arrow,) = [p for p in block.query("LWPOLYLINE") if len(p) == 4 and _kite(p)]
    tip, _left, tail, _right = np.array(arrow.get_points("xy"))
    direction = math.degrees(math.atan2(*(tip - tail)[::-1]))
    assert direction == pytest.approx(90 + 30)
    # The scale bar: five boxes over 10 m, 100 mm at 1:100.
    boxes = [p for p in block.query("LWPOLYLINE") if len(p) == 4 and not _kite(p)]
    bar = [b for b in boxes if _size(b) == pytest.approx((20.0, 3.0))]
    assert len(bar) == 5
    assert scale_bar_metres(100) == 10 and scale_bar_metres(200) == 20 and scale_bar_metres(50) == 5


def _kite(p) -> bool:
    pts = np.array(p.get_points("xy"))
    return bool(abs(np.linalg.norm(pts[0] - pts[2]) - 20.0) < 1e-6)


def _size(p) -> tuple[float, float]:
    pts = np.array(p.get_points("xy"))
    return tuple(pts.max(axis=0) - pts.min(axis=0))


def test_the_sheet_holds_the_map_above_the_title_band(floor, tmp_path):
    dxf = _export(floor, tmp_path)
    (title,) = dxf.modelspace().query("INSERT[name=='TITLE']")
    ox, oy = title.dxf.insert.x, title.dxf.insert.y
    k = title.dxf.xscale
    for wall in _walls(dxf):
        xmin, ymin, xmax, ymax = wall.bounds
        assert (xmin - ox) / k >= 10 and (xmax - ox) / k <= 594 - 10
        assert (ymin - oy) / k >= 50 and (ymax - oy) / k <= 420 - 10


@pytest.mark.parametrize(
    ("size", "n", "want"),
    [((44, 15), 100, "A2"), ((44, 15), 50, "A0"), ((30, 20), 200, "A3")],
)
def test_choose_sheet_at_a_given_scale(size, n, want):
    assert choose_sheet(*size, n).name == want


def test_a_scale_too_fine_for_a0_names_one_that_fits():
    with pytest.raises(InputError, match=r"use 1:200 or coarser"):
        choose_sheet(100, 60, 20)


def test_the_walk_adds_wall_runs_and_sized_text_only_for_cad(floor):
    from floored.export.backend import RecordingBackend
    from floored.export.drawing import CadOptions, build_scene, render
    from floored.export.primitives import Line, Polygon, Text

    plain = RecordingBackend()
    render(build_scene(floor), plain)
    assert len(plain.of(Line, L.WALL)) == 5 and not plain.of(Polygon, L.WALL)
    assert {t.height for t in plain.of(Text)} == {0.25}
    cad = RecordingBackend()
    scene = build_scene(floor, cad=CadOptions(wall_thickness=0.2, scale=200))
    render(scene, cad)
    assert scene.sheet is not None and scene.sheet.denominator == 200
    assert cad.of(Polygon, L.WALL) and len(cad.of(Line, L.WALL_CNTR)) == 5
    assert not cad.of(Line, L.WALL)
    assert [t.height for t in cad.of(Text)] == [pytest.approx(0.5)] * 3
    (r1,) = [t for t in cad.of(Text) if t.source == "R1"]
    assert dict(r1.fields) == {"NUMBER": "R1", "NAME": "", "USE": "", "AREA": "30.0"}
