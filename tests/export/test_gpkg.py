"""The GeoPackage export, read back by GDAL's ogrinfo (Debian's GDAL 3.6, not the GDAL
that pyogrio bundles and wrote it with)."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from export_floor import make_floor

from floored.cli import main
from floored.errors import InputError, OutputError
from floored.export import export_document, gpkg
from floored.io.native import save_document

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "io"))
from test_geojson_georef import expected_lat_lon  # noqa: E402  (the independent WGS 84 sums)

LAYERS = ("hallway", "room", "wall", "landmark", "corner", "trace")
M_PER_DEG = 111_320.0  # metres per degree of latitude, near enough to compare at 1 cm


def _ogrinfo(*args: str) -> str:
    exe = shutil.which("ogrinfo")
    assert exe, "ogrinfo (Debian package gdal-bin) is required for the GeoPackage tests"
    return subprocess.run([exe, "-ro", *args], check=True, capture_output=True, text=True).stdout


def _counts(doc) -> dict[str, int]:
    m = doc.map
    return {
        "hallway": len(m.hallways),
        "room": len(m.rooms),
        "wall": len(m.walls),
        "landmark": len(m.landmarks),
        "corner": len(m.corners),
        "trace": len(doc.traces),
    }


def test_every_layer_is_in_local_metres_without_georef(floor, tmp_path):
    (path,) = export_document(floor, "gpkg", tmp_path / "floor.gpkg")
    listing = _ogrinfo("-q", str(path))
    assert re.findall(r"^\d+: (\w+)", listing, re.M) == list(LAYERS)
    for layer, count in _counts(floor).items():
        summary = _ogrinfo("-so", str(path), layer)
        assert f"Feature Count: {count}\n" in summary, layer
        assert 'LENGTHUNIT["metre",1]' in summary, layer
        assert "degree" not in summary.lower() and "4326" not in summary, layer
    extent = re.search(
        r"Extent: \(([-\d.]+), ([-\d.]+)\) - \(([-\d.]+), ([-\d.]+)\)",
        _ogrinfo("-so", str(path), "hallway"),
    )
    assert [float(v) for v in extent.groups()] == [0.0, -6.0, 44.0, 9.0]


def test_with_georef_every_layer_is_wgs84_and_a_known_point_is_right_to_1_cm(tmp_path):
    doc = make_floor(rotation_deg=30.0)  # origin 48 N, 11 E
    (path,) = export_document(doc, "gpkg", tmp_path / "floor.gpkg")
    for layer in LAYERS:
        summary = _ogrinfo("-so", str(path), layer)
        assert 'ID["EPSG",4326]' in summary, layer
    # The poster L4 at plan (20, 0).
    text = _ogrinfo("-q", "-where", "id = 'L4'", str(path), "landmark")
    lon, lat = (float(v) for v in re.search(r"POINT \(([-\d.]+) ([-\d.]+)\)", text).groups())
    want_lat, want_lon = expected_lat_lon(20.0, 0.0, 48.0, 11.0, 30.0)
    assert abs(lat - want_lat) * M_PER_DEG < 0.01
    assert abs(lon - want_lon) * M_PER_DEG * math.cos(math.radians(48.0)) < 0.01


def test_properties_are_the_geojson_ones(floor, tmp_path):
    from floored.model.attributes import set_door_attributes, set_room_attribute

    set_room_attribute(floor.map.rooms[0], "name", "Büro")
    set_door_attributes(floor.landmarks[0], width=1.2, kind="sliding")
    (path,) = export_document(floor, "gpkg", tmp_path / "floor.gpkg")
    room = _ogrinfo("-q", "-where", "id = 'R1'", str(path), "room")
    assert "name (String) = Büro" in room and "shape (String) = rectangle" in room
    door = _ogrinfo("-q", "-where", "id = 'L1'", str(path), "landmark")
    assert "door_width (Real) = 1.2" in door and "door_type (String) = sliding" in door
    wall = _ogrinfo("-q", "-where", "id = 'W1'", str(path), "wall")
    assert 'landmarks (String) = ["L2", "L4"]' in wall


def test_the_cli_writes_it(tmp_path, capsys):
    doc = tmp_path / "floor.floored.json"
    save_document(make_floor(), doc)
    out = tmp_path / "floor.gpkg"
    assert main(["export", str(doc), "--to", "gpkg", "-o", str(out)]) == 0
    assert "Feature Count: 3" in _ogrinfo("-so", str(out), "room")
    out84 = tmp_path / "floor84.gpkg"
    assert main(["export", str(doc), "--to", "gpkg", "--georef", "48,11,0", "-o", str(out84)]) == 0
    assert 'ID["EPSG",4326]' in _ogrinfo("-so", str(out84), "room")


def test_a_failed_read_back_keeps_the_old_file_and_leaves_no_temporary(
    floor, tmp_path, monkeypatch
):
    target = tmp_path / "floor.gpkg"
    target.write_bytes(b"old")

    def broken(*_args, **_kwargs):
        raise OutputError("the GeoPackage has layers []")

    monkeypatch.setattr(gpkg, "check_gpkg", broken)
    with pytest.raises(OutputError) as info:
        export_document(floor, "gpkg", target)
    assert info.value.file == str(target)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["floor.gpkg"]


def test_an_unwritable_target_is_an_input_error_and_no_file(floor, tmp_path):
    with pytest.raises(InputError):
        export_document(floor, "gpkg", tmp_path / "missing" / "floor.gpkg")
    assert not (tmp_path / "missing").exists()
