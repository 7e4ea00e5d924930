"""A georef places local (0, 0) on Earth: a plan in some other grid's coordinates (a UTM
northing) is refused by every GIS export with one line, never written beyond the pole."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from indoor_lab import GEOREF, LAB

from floored.cli import main
from floored.io.native import load_document, parse_document, save_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.rewrite import turned

UTM = (500_000.0, 5_400_000.0)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The bundled lab at a UTM easting and northing, optimised, georeferenced."""
    raw = json.loads(LAB.read_text())
    raw.pop("map", None)
    doc = parse_document(turned(raw, 0.0, UTM))
    optimize(doc, Registry.discover())
    doc.georef = dict(GEOREF)
    path = tmp_path_factory.mktemp("site") / "site.floored.json"
    save_document(doc, path)
    return path


@pytest.mark.parametrize("fmt", ["geojson", "gpkg", "imdf", "osm"])
def test_a_georeferenced_plan_in_site_coordinates_is_refused_by_name(site, tmp_path, capsys, fmt):
    out = tmp_path / f"site.{fmt}"
    assert main(["export", str(site), "--to", fmt, "-o", str(out)]) == 2
    (err,) = capsys.readouterr().err.strip().splitlines()
    assert f"{site}: georef: the plan reaches 5,4" in err and "km from local (0, 0)" in err
    assert not out.exists()


def test_the_georef_given_on_the_command_line_is_named(site, tmp_path, capsys):
    out = tmp_path / "site.osm"
    argv = ["export", str(site), "--to", "osm", "-o", str(out), "--georef", "48.1,11.5,0"]
    assert main(argv) == 2
    (err,) = capsys.readouterr().err.strip().splitlines()
    assert "--georef 48.1,11.5,0: the plan reaches" in err
    assert not out.exists()


def test_without_a_georef_site_coordinates_export_as_local_metres(site, tmp_path):
    doc = load_document(site)
    doc.georef = None
    plain = tmp_path / "plain.floored.json"
    save_document(doc, plain)
    out = tmp_path / "site.geojson"
    assert main(["export", str(plain), "--to", "geojson", "-o", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["floored:frame"] == "local-m"
    x, y = data["features"][0]["geometry"]["coordinates"][0][0]
    assert x > 499_000 and y > 5_399_000
