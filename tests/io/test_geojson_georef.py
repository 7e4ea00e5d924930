"""`floored export --to geojson --georef LAT,LON,BEARING` and what GDAL makes of the file.

The expected latitude and longitude of a known point are computed here independently of
floored's conversion: the plan's metres become east/north metres on the tangent plane
at the origin, then ECEF on the WGS 84 ellipsoid, then geodetic latitude and longitude by
Bowring's iteration.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from floored.cli import main

WGS84_A = 6378137.0
WGS84_F = 1 / 298.257223563
WGS84_E2 = WGS84_F * (2 - WGS84_F)

KNOWN = (60.0, 80.0)  # a trace vertex in plan metres, 100 m from the origin
LAT, LON, BEARING = 52.520008, 13.404954, 30.0  # Berlin; the plan's +y 30 deg east of north


def _ecef(lat: float, lon: float) -> tuple[float, float, float]:
    phi, lam = math.radians(lat), math.radians(lon)
    n = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(phi) ** 2)
    return (
        n * math.cos(phi) * math.cos(lam),
        n * math.cos(phi) * math.sin(lam),
        n * (1 - WGS84_E2) * math.sin(phi),
    )


def _geodetic(x: float, y: float, z: float) -> tuple[float, float]:
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    phi = math.atan2(z, p * (1 - WGS84_E2))
    for _ in range(10):
        n = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(phi) ** 2)
        phi = math.atan2(z + WGS84_E2 * n * math.sin(phi), p)
    return math.degrees(phi), math.degrees(lon)


def expected_lat_lon(
    x: float, y: float, lat0: float, lon0: float, bearing: float
) -> tuple[float, float]:
    """Plan metres (x, y) with +y at ``bearing`` degrees clockwise from north, placed on
    the tangent plane at (lat0, lon0): the geodetic latitude and longitude below it."""
    dist, azimuth = math.hypot(x, y), bearing + math.degrees(math.atan2(x, y))
    east = dist * math.sin(math.radians(azimuth))
    north = dist * math.cos(math.radians(azimuth))
    phi, lam = math.radians(lat0), math.radians(lon0)
    x0, y0, z0 = _ecef(lat0, lon0)
    dx = -math.sin(lam) * east - math.sin(phi) * math.cos(lam) * north
    dy = math.cos(lam) * east - math.sin(phi) * math.sin(lam) * north
    dz = math.cos(phi) * north
    return _geodetic(x0 + dx, y0 + dy, z0 + dz)


def _ground_error_m(lat: float, lon: float, lat_e: float, lon_e: float) -> tuple[float, float]:
    """North and east differences in metres (spherical, plenty for centimetres)."""
    r = WGS84_A
    return (
        math.radians(lat - lat_e) * r,
        math.radians(lon - lon_e) * r * math.cos(math.radians(lat_e)),
    )


def _write_doc(doc_dict: dict[str, Any], path: Path) -> Path:
    doc_dict["traces"].append({"id": "T9", "kind": "hallway", "points": [[0.0, 0.0], list(KNOWN)]})
    path.write_text(json.dumps(doc_dict))
    return path


def _known_point(out: Path) -> tuple[float, float]:
    fc = json.loads(out.read_text())
    (trace,) = [f for f in fc["features"] if f["properties"]["id"] == "T9"]
    lon, lat = trace["geometry"]["coordinates"][1]
    return lat, lon


def test_the_expectation_is_right_on_its_own():
    # 100 m due north, and due east: a degree of latitude at 52.52 N is 111 258 m.
    lat, lon = expected_lat_lon(0.0, 100.0, LAT, LON, 0.0)
    assert (lat - LAT) * 111_258.0 == pytest.approx(100.0, abs=0.05)
    assert lon == pytest.approx(LON, abs=1e-12)
    lat, lon = expected_lat_lon(0.0, 100.0, LAT, LON, 90.0)
    assert (lon - LON) * 111_320.0 * math.cos(math.radians(LAT)) == pytest.approx(100, abs=0.5)


def test_georef_option_places_a_known_point_to_a_centimetre(doc_dict, tmp_path, capsys):
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "out.geojson"
    georef = f"{LAT},{LON},{BEARING}"
    assert main(["export", str(src), "--to", "geojson", "--georef", georef, "-o", str(out)]) == 0
    fc = json.loads(out.read_text())
    assert "crs" not in fc and "floored:frame" not in fc  # RFC 7946: WGS 84, no crs member
    lat, lon = _known_point(out)
    d_north, d_east = _ground_error_m(lat, lon, *expected_lat_lon(*KNOWN, LAT, LON, BEARING))
    assert abs(d_north) < 0.01 and abs(d_east) < 0.01, (d_north, d_east)


def test_the_documents_own_georef_is_used_and_the_option_overrides_it(doc_dict, tmp_path):
    doc_dict["georef"] = {"origin_lat": -33.8568, "origin_lon": 151.2153, "rotation_deg": -120.0}
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "doc.geojson"
    assert main(["export", str(src), "--to", "geojson", "-o", str(out)]) == 0
    lat, lon = _known_point(out)
    d = _ground_error_m(lat, lon, *expected_lat_lon(*KNOWN, -33.8568, 151.2153, -120.0))
    assert max(map(abs, d)) < 0.01, d
    over = tmp_path / "option.geojson"
    georef = f"{LAT},{LON},{BEARING}"
    assert main(["export", str(src), "--to", "geojson", "--georef", georef, "-o", str(over)]) == 0
    lat, lon = _known_point(over)
    d = _ground_error_m(lat, lon, *expected_lat_lon(*KNOWN, LAT, LON, BEARING))
    assert max(map(abs, d)) < 0.01, d


def test_a_southern_or_western_georef_goes_after_an_equals_sign(doc_dict, tmp_path):
    # argparse takes "-33.9,..." after a space for an option; "--georef=-33.9,..." works.
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "south.geojson"
    argv = ["export", str(src), "--to", "geojson", "--georef=-33.8568,-70.5,-120", "-o", str(out)]
    assert main(argv) == 0
    lat, lon = _known_point(out)
    d = _ground_error_m(lat, lon, *expected_lat_lon(*KNOWN, -33.8568, -70.5, -120.0))
    assert max(map(abs, d)) < 0.01, d


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("91,13,0", "latitude must be within [-90, 90]"),
        ("-90.5,13,0", "latitude must be within [-90, 90]"),
        ("52,180.5,0", "longitude must be within [-180, 180]"),
        ("52,13", "expected LAT,LON,BEARING"),
        ("52,13,0,1", "expected LAT,LON,BEARING"),
        ("52,13,north", "must be numbers"),
        ("52,13,nan", "must be finite"),
    ],
)
def test_bad_georef_is_exit_2_on_one_line_and_no_file(doc_dict, tmp_path, capsys, value, message):
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "out.geojson"
    assert main(["export", str(src), "--to", "geojson", f"--georef={value}", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "--georef" in err, err
    assert not out.exists()


OGRINFO = shutil.which("ogrinfo")
needs_ogrinfo = pytest.mark.skipif(
    OGRINFO is None, reason="ogrinfo (gdal-bin, scripts/system-packages.txt) is not installed"
)


def _ogrinfo(path: Path) -> str:
    assert OGRINFO is not None
    done = subprocess.run(
        [OGRINFO, "-so", "-al", str(path)], capture_output=True, text=True, timeout=60, check=True
    )
    return done.stdout


def _extent(report: str) -> tuple[float, ...]:
    m = re.search(r"Extent: \(([-\d.]+), ([-\d.]+)\) - \(([-\d.]+), ([-\d.]+)\)", report)
    assert m, report
    return tuple(float(v) for v in m.groups())


@needs_ogrinfo
def test_gdal_reads_local_metres_as_a_local_engineering_crs_not_wgs84(doc_dict, tmp_path):
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "local.geojson"
    assert main(["export", str(src), "--to", "geojson", "-o", str(out)]) == 0
    report = _ogrinfo(out)
    assert "4326" not in report and "WGS 84" not in report, report
    assert "ENGCRS" in report or "LOCAL_CS" in report, report
    assert 'LENGTHUNIT["metre",1]' in report or 'UNIT["metre",1]' in report, report
    xmin, ymin, xmax, ymax = _extent(report)
    assert xmin <= 0.0 and ymin <= 0.0 and xmax >= KNOWN[0] and ymax >= KNOWN[1]  # metres


@needs_ogrinfo
def test_gdal_reads_the_georeferenced_export_as_wgs84_near_the_origin(doc_dict, tmp_path):
    src = _write_doc(doc_dict, tmp_path / "in.floored.json")
    out = tmp_path / "wgs84.geojson"
    georef = f"{LAT},{LON},{BEARING}"
    assert main(["export", str(src), "--to", "geojson", "--georef", georef, "-o", str(out)]) == 0
    report = _ogrinfo(out)
    assert 'ID["EPSG",4326]' in report, report
    xmin, ymin, xmax, ymax = _extent(report)
    assert LON - 0.01 < xmin < xmax < LON + 0.01 and LAT - 0.01 < ymin < ymax < LAT + 0.01
