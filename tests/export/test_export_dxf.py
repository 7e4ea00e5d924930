"""The DXF export, read back by ezdxf, GDAL's ogrinfo and (when installed) LibreCAD."""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
from collections import Counter
from pathlib import Path

import cv2
import ezdxf
import numpy as np
import pytest

from floored.export import export_document
from floored.export import layers as L
from floored.export.dxf_backend import APPID
from floored.export.dxf_plot import choose_sheet
from floored.model import Document

MM = 1e-3


@pytest.fixture
def dxf_path(floor: Document, tmp_path: Path) -> Path:
    (path,) = export_document(floor, "dxf", tmp_path / "floor.dxf")
    return path


def _source(entity) -> str:
    return entity.get_xdata(APPID)[0].value


def _xy(v) -> tuple[float, float]:
    return (float(v[0]), float(v[1]))


def _unescape(text: str) -> str:
    return re.sub(r"\\U\+([0-9A-Fa-f]{4})", lambda m: chr(int(m.group(1), 16)), text)


def _ring_close(got: np.ndarray, want: np.ndarray) -> bool:
    return got.shape == np.asarray(want).shape and bool(np.all(np.abs(got - want) <= MM))


def test_header_units_and_version(dxf_path):
    doc = ezdxf.readfile(dxf_path)
    assert doc.dxfversion == "AC1024"  # R2010
    assert doc.header["$INSUNITS"] == 6
    assert doc.header["$MEASUREMENT"] == 1
    assert doc.header["$LUNITS"] == 2


def test_audit_finds_no_errors(dxf_path):
    auditor = ezdxf.readfile(dxf_path).audit()
    assert not auditor.has_errors, [e.message for e in auditor.errors]
    assert not auditor.fixes, [f.message for f in auditor.fixes]


def test_layers_have_colour_line_type_and_state(dxf_path):
    doc = ezdxf.readfile(dxf_path)
    for spec in L.LAYERS.values():
        layer = doc.layers.get(spec.name)
        assert layer.color == spec.aci
        assert layer.dxf.linetype == spec.linetype
        assert layer.is_on() == spec.on
    assert doc.layers.get(L.TRACE).is_off()


def test_every_vertex_matches_the_map_to_a_millimetre(floor, dxf_path):
    doc = ezdxf.readfile(dxf_path)
    msp = doc.modelspace()
    m = floor.map
    want_rings: dict[str, list[np.ndarray]] = {h.id: [h.polygon, *h.holes] for h in m.hallways}
    want_rings.update({r.id: [r.polygon] for r in m.rooms if r.circle is None})
    got_rings: dict[str, list[np.ndarray]] = {}
    for e in msp.query("LWPOLYLINE"):
        if e.dxf.layer in (L.HALL, L.ROOM):
            assert e.closed
            got_rings.setdefault(_source(e), []).append(np.asarray(e.get_points("xy")))
    assert got_rings.keys() == want_rings.keys()
    for key, rings in want_rings.items():
        assert len(got_rings[key]) == len(rings)
        for got, want in zip(got_rings[key], rings, strict=True):
            assert _ring_close(got, want), key
    walls = {w.id: w for w in m.walls}
    lines = msp.query(f"LINE[layer=='{L.WALL_CNTR}']")  # the plan's walls, unplotted
    assert len(lines) == len(walls)
    for e in lines:
        w = walls[_source(e)]
        assert _ring_close(np.array([_xy(e.dxf.start), _xy(e.dxf.end)]), np.array([w.a, w.b]))
    (circle,) = msp.query("CIRCLE")
    c = m.rooms[2].circle
    assert _source(circle) == "R3" and circle.dxf.layer == L.ROOM
    assert _ring_close(
        np.array([*_xy(circle.dxf.center), circle.dxf.radius]), np.array([c.cx, c.cy, c.r])
    )


def test_doors_are_rotated_inserts_of_the_door_block(floor, dxf_path):
    doc = ezdxf.readfile(dxf_path)
    assert "DOOR" in doc.blocks
    inserts = {_source(e): e for e in doc.modelspace().query("INSERT[name=='DOOR']")}
    estimates = {e.id: e for e in floor.map.landmarks}
    assert set(inserts) == {"L1", "L2", "L3"}
    for lid, ins in inserts.items():
        est = estimates[lid]
        assert ins.dxf.name == "DOOR" and ins.dxf.layer == L.DOOR
        assert _ring_close(np.array(_xy(ins.dxf.insert)), np.array([est.x, est.y]))
        assert ins.dxf.rotation % 180 == pytest.approx(math.degrees(est.phi) % 180, abs=1e-6)
    assert inserts["L2"].dxf.rotation == pytest.approx(180.0)  # R2 lies below its wall


def test_posters_are_points_and_labels_are_mtext(floor, dxf_path):
    msp = ezdxf.readfile(dxf_path).modelspace()
    points = {_source(p): _xy(p.dxf.location) for p in msp.query("POINT")}
    assert points == {"L4": pytest.approx((20.0, 0.0)), "L5": pytest.approx((28.0, 3.0))}
    labels = {_source(t): t for t in msp.query("MTEXT")}
    assert set(labels) == {"R1", "R2", "R3"}
    assert _unescape(labels["R1"].plain_text()).split("\n") == ["R1", "30.0 m²"]
    assert _xy(labels["R1"].dxf.insert) == pytest.approx((5.0, 5.5))
    assert labels["R1"].dxf.attachment_point == 5  # middle centre
    assert all(t.dxf.layer == L.TEXT for t in labels.values())


def test_paper_layout_plots_at_a_standard_scale(dxf_path):
    doc = ezdxf.readfile(dxf_path)
    (layout,) = [lay for lay in doc.layouts if not lay.is_modelspace]
    assert layout.name == "Plan 1-100"
    viewport = next(v for v in layout.viewports() if v.dxf.id != 1)
    assert viewport.dxf.height / viewport.dxf.view_height == pytest.approx(0.01)
    assert viewport.dxf.layer == L.NOPLOT and not doc.layers.get(L.NOPLOT).dxf.plot
    setup = layout.dxf_layout.dxf
    assert (setup.scale_numerator, setup.scale_denominator) == (1, pytest.approx(0.001))
    # LibreCAD prints model space from these, in drawing units (metres).
    (x0, y0), (x1, y1) = (doc.header["$PLIMMIN"], doc.header["$PLIMMAX"])
    assert (x1 - x0, y1 - y0) == pytest.approx((setup.paper_width * MM, setup.paper_height * MM))
    assert doc.header["$PSVPSCALE"] == pytest.approx(0.01)


@pytest.mark.parametrize(
    ("size", "want"),
    [
        ((44, 15), ("A2", 100)),
        ((30, 20), ("A3", 100)),
        ((100, 60), ("A2", 200)),
        ((120, 80), ("A1", 200)),
        ((15, 44), ("A2", 100)),
        ((3000, 10), ("A1", 5000)),
    ],
)
def test_choose_sheet(size, want):
    sheet = choose_sheet(*size)
    assert (sheet.name, sheet.denominator) == want
    assert (sheet.width_mm > sheet.height_mm) == (size[0] >= size[1])


def _ogrinfo(*args: str) -> str:
    exe = shutil.which("ogrinfo")
    assert exe, "ogrinfo (Debian package gdal-bin) is required for the DXF tests"
    return subprocess.run(
        [exe, *args],
        check=True,
        capture_output=True,
        text=True,
        env={**os.environ, "DXF_INLINE_BLOCKS": "FALSE"},
    ).stdout


def test_ogrinfo_reads_every_layer_and_entity(floor, dxf_path):
    summary = _ogrinfo("-ro", "-al", "-so", str(dxf_path))
    counts = dict(re.findall(r"Layer name: (\S+)\s.*?Feature Count: (\d+)", summary, re.S))
    m = floor.map
    dxf = ezdxf.readfile(dxf_path).modelspace()
    runs = len(dxf.query(f"HATCH[layer=='{L.WALL_PATT}']"))
    assert runs >= 1
    want = Counter(
        {
            L.HALL: sum(1 + len(h.holes) for h in m.hallways),
            L.ROOM: len(m.rooms),
            L.WALL: len(dxf.query(f"LWPOLYLINE[layer=='{L.WALL}']")),  # run outlines
            L.WALL_PATT: runs,
            L.WALL_CNTR: len(m.walls),
            L.DOOR: 3,
            L.LANDMARK: 2,
            L.TEXT: len(m.rooms),
            L.ROOM_TAG: len(m.rooms),
            L.TITLE: 1,
            L.TRACE: len(floor.traces),
        }
    )
    assert int(counts["entities"]) == sum(want.values())
    full = _ogrinfo("-ro", "-q", str(dxf_path), "entities")
    got = Counter(re.findall(r"^\s+Layer \(String\) = (\S+)$", full, re.M))
    assert got == want
    # GDAL decodes the MTEXT's \\U+00B2 escape: the label reads as it should.
    assert re.findall(r"^\s+Text \(String\) = (R\d)\n([\d.]+ m²)$", full, re.M) == [
        ("R1", "30.0 m²"),
        ("R2", "40.0 m²"),
        ("R3", f"{math.pi * 9:.1f} m²"),
    ]
    # GDAL reads the room tags' ATTRIBs: the room schedule, as a GIS sees it.
    tags = re.findall(r"^\s+BlockAttributes \(StringList\) = \(4:(.*)\)$", full, re.M)
    assert sorted(tags) == [
        "NUMBER R1,NAME ,USE ,AREA 30.0",
        "NUMBER R2,NAME ,USE ,AREA 40.0",
        f"NUMBER R3,NAME ,USE ,AREA {math.pi * 9:.1f}",
    ]


def _print(dxf_path: Path, folder: Path) -> Path:
    """``librecad dxf2pdf`` of the drawing: the PDF's path."""
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    # LibreCAD 2.2 ignores -o; -t names the folder for <name>.pdf.
    subprocess.run(
        ["librecad", "dxf2pdf", "-t", str(folder), str(dxf_path)],
        check=True,
        capture_output=True,
        env=env,
        timeout=120,
    )
    return folder / f"{dxf_path.stem}.pdf"


def _page(pdf: Path, dpi: int, crop: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The PDF's first page rendered by poppler's pdftoppm, grey, ``dpi`` pixels per inch;
    ``crop`` (x, y, width, height in pixels from the top left) renders only that part."""
    area = [a for k, v in zip("xyWH", crop or ()) for a in (f"-{k}", str(v))]
    out = pdf.with_name(f"{pdf.stem}-{dpi}")
    subprocess.run(
        ["pdftoppm", "-r", str(dpi), "-gray", "-png", "-singlefile", *area, str(pdf), str(out)],
        check=True,
        timeout=60,
    )
    return cv2.imread(str(out.with_suffix(".png")), cv2.IMREAD_GRAYSCALE)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True in a 1-D mask."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2] - 1))


needs_librecad = pytest.mark.skipif(
    shutil.which("librecad") is None or shutil.which("pdftoppm") is None,
    reason="LibreCAD and poppler-utils (scripts/system-packages.txt) are not installed",
)


@needs_librecad
def test_librecad_prints_the_drawing_on_paper_not_at_1_to_1(dxf_path, tmp_path):
    pdf = _print(dxf_path, tmp_path).read_bytes()
    box = re.search(rb"/MediaBox\s*\[\s*([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)", pdf)
    assert box is not None
    width_mm = (float(box.group(3)) - float(box.group(1))) / 72 * 25.4
    height_mm = (float(box.group(4)) - float(box.group(2))) / 72 * 25.4
    # The 44 m x 15 m floor fits A2 at 1:100; without the plot variables the page was
    # 594 m x 420 m and the floor printed at 1:1.
    assert (width_mm, height_mm) == (pytest.approx(594, abs=1), pytest.approx(420, abs=1))
    page = _page(tmp_path / "floor.pdf", 127)
    px_per_mm = 127 / 25.4
    ys, xs = np.nonzero(page < 200)
    # The sheet frame, 10 mm in from the paper's edges.
    assert (xs.max() - xs.min()) / px_per_mm == pytest.approx(574, abs=1)
    assert (ys.max() - ys.min()) / px_per_mm == pytest.approx(400, abs=1)
    # The floor inside it, above the title band: 44 m x 15 m at 1:100, plus half a
    # 0.15 m wall on each side.
    inner = page[
        int(15 * px_per_mm) : int((420 - 55) * px_per_mm),
        int(15 * px_per_mm) : -int(15 * px_per_mm),
    ]
    ys, xs = np.nonzero(inner < 200)
    assert (xs.max() - xs.min()) / px_per_mm == pytest.approx(441.5, abs=1.5)
    assert (ys.max() - ys.min()) / px_per_mm == pytest.approx(151.5, abs=1.5)


@needs_librecad
@pytest.mark.parametrize("scale", ["1:100", "1:50"])
def test_printed_room_tags_are_2_5_mm_high(floor, tmp_path, scale):
    """Measured on LibreCAD's PDF rendered at 1200 dpi: LibreCAD draws text as strokes
    of its own vector font (``pdftotext -bbox`` finds no words), so the height is the
    first tag line's ("R1": capitals and a digit, no descenders) ink, less one stroke
    width (half a stroke of ink above and below the glyphs' centre lines)."""
    (dxf_path,) = export_document(floor, "dxf", tmp_path / "tags.dxf", scale=scale)
    dpi = 1200
    px_per_mm = dpi / 25.4
    doc = ezdxf.readfile(dxf_path)
    (title,) = doc.modelspace().query("INSERT[name=='TITLE']")
    origin, k = title.dxf.insert, title.dxf.xscale  # the sheet's corner, metres per mm
    sheet_h = doc.layouts.get(f"Plan 1-{scale[2:]}").dxf_layout.dxf.paper_height
    label = next(t for t in doc.modelspace().query("MTEXT") if _source(t) == "R1")
    x_mm = (label.dxf.insert.x - origin.x) / k
    y_mm = sheet_h - (label.dxf.insert.y - origin.y) / k  # from the page's top
    crop = (round((x_mm - 12) * px_per_mm), round((y_mm - 8) * px_per_mm), 0, 0)
    crop = (*crop[:2], round(24 * px_per_mm), round(16 * px_per_mm))
    window = _page(_print(dxf_path, tmp_path), dpi, crop) < 128
    lines = _runs(window.any(axis=1))
    assert len(lines) == 2, lines  # "R1" and "30.0 m²"
    first, last = lines[0]
    ink = last - first + 1
    stroke = min(b - a + 1 for a, b in _runs(window[(first + last) // 2]))
    height_mm = (ink - stroke) / px_per_mm
    print(
        f"{scale}: room tag text {height_mm:.3f} mm high on paper (stroke {stroke / px_per_mm:.3f} mm)"
    )
    assert height_mm == pytest.approx(2.5, rel=0.10)
