"""The IMDF export: an archive that IMDF 1.0.0's rules accept, read back independently.

Every file is validated with ``jsonschema`` against the JSON Schemas written from the
standard (floored/export/imdf_schema), and the geometry rules that a schema cannot state
are checked with shapely in the plan's metres: units are valid polygons, each opening
lies on its unit's boundary (within 1 cm), the level contains its units, and every
reference resolves. Planted faults show that each check can fail.
"""

from __future__ import annotations

import io
import json
import uuid
import zipfile
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import jsonschema
import pytest
import shapely
from indoor_lab import optimised_lab, to_local
from referencing import Registry, Resource
from shapely.geometry import LineString, Point, Polygon

from floored.cli import main
from floored.errors import InputError, OutputError
from floored.export import export_document
from floored.export import imdf as imdf_module
from floored.export.imdf import check_imdf, imdf_archive
from floored.export.imdf_features import FEATURE_TYPES, feature_id
from floored.export.imdf_schema import FILES, schemas
from floored.io.native import save_document

TOLERANCE = 0.01
"""Metres: how far an opening may lie from its unit's boundary."""


@pytest.fixture(scope="module")
def lab():
    return optimised_lab()


@pytest.fixture(scope="module")
def archive(lab) -> dict[str, dict]:
    """The lab's archive, each member parsed."""
    return read_archive(imdf_archive(lab, "lab"))


def read_archive(data: bytes) -> dict[str, dict]:
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        return {Path(n).stem: json.loads(z.read(n).decode("utf-8")) for n in z.namelist()}


def validator(name: str) -> jsonschema.Draft202012Validator:
    every = schemas()
    registry = Registry().with_resources(
        (s["$id"], Resource.from_contents(s)) for s in every.values()
    )
    return jsonschema.Draft202012Validator(every[name], registry=registry)


def local(geometry: dict):
    """A GeoJSON geometry in WGS 84 as a shapely geometry in the plan's metres."""

    ring = to_local
    kind, coords = geometry["type"], geometry["coordinates"]
    if kind == "Polygon":
        return Polygon(ring(coords[0]), [ring(h) for h in coords[1:]])
    if kind == "MultiPolygon":
        return shapely.MultiPolygon([Polygon(ring(p[0]), [ring(h) for h in p[1:]]) for p in coords])
    if kind == "LineString":
        return LineString(ring(coords))
    return Point(ring([coords])[0])


def geometry_problems(files: dict[str, dict]) -> list[str]:
    """The geometry rules of IMDF that a JSON Schema cannot state, as problems found."""
    problems = []
    units = {f["id"]: f for f in files["unit"]["features"]}
    levels = {f["id"]: local(f["geometry"]) for f in files["level"]["features"]}
    for fid, f in units.items():
        geom = local(f["geometry"])
        coords = f["geometry"]["coordinates"]
        parts = [coords] if f["geometry"]["type"] == "Polygon" else coords
        if not all(ring[0] == ring[-1] for part in parts for ring in part):
            problems.append(f"unit {fid}: a ring is not closed")
        if not geom.is_valid or geom.area <= 0:
            problems.append(f"unit {fid}: not a valid polygonal area")
        level = levels.get(f["properties"]["level_id"])
        if level is None or not level.buffer(TOLERANCE).contains(geom):
            problems.append(f"unit {fid}: not contained by its level")
        point = local(f["properties"]["display_point"])
        if not geom.buffer(TOLERANCE).contains(point):
            problems.append(f"unit {fid}: display point outside the unit")
    boundaries = [local(u["geometry"]).boundary for u in units.values()]
    for f in files["opening"]["features"]:
        line = local(f["geometry"])
        if not any(line.hausdorff_distance(_nearest(b, line)) <= TOLERANCE for b in boundaries):
            problems.append(f"opening {f['id']}: not on a unit's boundary")
        if f["properties"]["level_id"] not in levels:
            problems.append(f"opening {f['id']}: no such level")
    return problems


def _nearest(boundary, line: LineString):
    """The part of ``boundary`` nearest each point of ``line`` (for a distance test)."""
    points = [boundary.interpolate(boundary.project(Point(p))) for p in line.coords]
    return LineString([(p.x, p.y) for p in points]) if len(points) > 1 else points[0]


# ---------------------------------------------------------------- the schemas


@pytest.mark.parametrize("name", FILES)
def test_every_file_validates_against_its_schema(archive, name):
    every = schemas()
    jsonschema.Draft202012Validator.check_schema(every[name])
    errors = [e.message for e in validator(name).iter_errors(archive[name])]
    assert errors == []


def test_the_archive_holds_the_manifest_and_one_file_per_feature_type(lab):
    with zipfile.ZipFile(io.BytesIO(imdf_archive(lab, "lab"))) as z:
        names = z.namelist()
        assert z.testzip() is None
    assert sorted(names) == sorted(["manifest.json", *(f"{k}.geojson" for k in FEATURE_TYPES)])
    assert all("/" not in n for n in names)


@pytest.mark.parametrize(
    ("name", "plant", "path"),
    [
        ("unit", lambda f: f["properties"].__setitem__("category", "bedroom"), "category"),
        ("unit", lambda f: f["properties"].pop("level_id"), "level_id"),
        ("unit", lambda f: f.__setitem__("id", "R1"), "id"),
        (
            "unit",
            lambda f: f.__setitem__("geometry", {"type": "Point", "coordinates": [13, 52]}),
            "geometry",
        ),  # fmt: skip
        (
            "opening",
            lambda f: f["properties"].__setitem__(
                "door", {"type": "trapdoor", "automatic": False, "material": None}
            ),
            "door",
        ),  # fmt: skip
        ("opening", lambda f: f["properties"].__setitem__("name", {"en": ""}), "name"),
        ("level", lambda f: f["properties"].__setitem__("ordinal", 0.5), "ordinal"),
        ("venue", lambda f: f["properties"].__setitem__("address_id", None), "address_id"),
        ("address", lambda f: f["properties"].__setitem__("country", "Germany"), "country"),
    ],
)
def test_the_schemas_catch_a_planted_fault(archive, name, plant, path):
    files = json.loads(json.dumps(archive))
    plant(files[name]["features"][0])
    errors = list(validator(name).iter_errors(files[name]))
    assert errors, f"a bad {path} passed the {name} schema"


def test_the_manifest_schema_wants_version_1_0_0(archive):
    manifest = dict(archive["manifest"], version="1.1.0")
    assert list(validator("manifest").iter_errors(manifest))
    assert archive["manifest"]["generated_by"].startswith("floored ")


# ---------------------------------------------------------------- the geometry rules


def test_the_geometry_rules_hold(archive):
    assert geometry_problems(archive) == []


def test_an_opening_planted_off_the_boundary_is_found(archive):
    files = json.loads(json.dumps(archive))
    boundaries = [local(u["geometry"]).boundary for u in files["unit"]["features"]]

    def clearance(f) -> float:
        """How far the opening is from the second nearest unit boundary (a door sits on
        two: its room's and its hallway's, which may lie a few centimetres apart)."""
        line = local(f["geometry"])
        return sorted(line.distance(b) for b in boundaries)[min(2, len(boundaries) - 1)]

    opening = max(files["opening"]["features"], key=clearance)
    # 5 cm north of where it was, about 4.5e-7 degrees of latitude
    opening["geometry"]["coordinates"] = [
        [lon, lat + 4.5e-7] for lon, lat in opening["geometry"]["coordinates"]
    ]
    assert any("not on a unit's boundary" in p for p in geometry_problems(files))


def test_a_unit_planted_outside_its_level_is_found(archive):
    files = json.loads(json.dumps(archive))
    unit = files["unit"]["features"][0]
    unit["geometry"]["coordinates"] = [
        [[lon + 0.01, lat] for lon, lat in ring] for ring in unit["geometry"]["coordinates"]
    ]
    assert any("not contained by its level" in p for p in geometry_problems(files))


def test_openings_are_as_wide_as_their_doors(lab, archive):
    by_id = {f["id"]: f for f in archive["opening"]["features"]}
    r1_door = next(r.door for r in lab.map.rooms if r.id == "R1")
    wide = local(by_id[feature_id("lab", "opening", r1_door)]["geometry"])
    assert wide.length == pytest.approx(1.2, abs=TOLERANCE)
    others = [local(f["geometry"]).length for f in by_id.values()]
    assert sorted(others)[len(others) // 2] == pytest.approx(0.9, abs=TOLERANCE)


# ---------------------------------------------------------------- content


def test_a_unit_per_room_and_hallway_and_an_opening_per_door(lab, archive):
    units = archive["unit"]["features"]
    cats = [u["properties"]["category"] for u in units]
    assert len(units) == len(lab.map.rooms) + len(lab.map.hallways)
    assert cats.count("walkway") == len(lab.map.hallways)
    doors = {r.door for r in lab.map.rooms if r.door}
    assert len(archive["opening"]["features"]) == len(doors)
    assert archive["level"]["features"][0]["properties"]["ordinal"] == 0
    assert [len(archive[k]["features"]) for k in ("address", "venue", "building", "footprint")] == [1, 1, 1, 1]  # fmt: skip


def test_room_attributes_become_names_and_categories(lab, archive):
    units = {u["id"]: u["properties"] for u in archive["unit"]["features"]}
    r1 = units[feature_id("lab", "unit", "room:R1")]
    assert r1["name"] == {"en": "Seminar & <Lab>"}
    assert r1["alt_name"] == {"en": "1.07"}
    assert r1["category"] == "classroom"
    r2 = units[feature_id("lab", "unit", "room:R2")]
    assert r2["category"] == "room"  # "bedroom" is no IMDF unit category
    assert r2["name"] == {"en": "Nap\u240aroom"}  # a line break shown as its picture
    r3 = units[feature_id("lab", "unit", "room:R3")]
    assert r3["name"] is None and r3["category"] == "room"


def test_door_types_become_imdf_doors(lab, archive):
    doors = {f["id"]: f["properties"]["door"] for f in archive["opening"]["features"]}
    rooms = {r.id: r.door for r in lab.map.rooms}
    assert doors[feature_id("lab", "opening", rooms["R1"])]["type"] == "sliding"
    assert doors[feature_id("lab", "opening", rooms["R2"])]["type"] == "swinging"
    assert doors[feature_id("lab", "opening", rooms["R3"])] is None


def test_ids_are_stable_uuids_of_the_document_and_element(lab):
    first = read_archive(imdf_archive(lab, "lab", created=datetime(2024, 1, 1, tzinfo=UTC)))
    again = read_archive(imdf_archive(lab, "lab", created=datetime(2025, 6, 1, tzinfo=UTC)))
    ids = [f["id"] for k in FEATURE_TYPES for f in first[k]["features"]]
    assert ids == [f["id"] for k in FEATURE_TYPES for f in again[k]["features"]]
    assert len(set(ids)) == len(ids) and all(uuid.UUID(i).version == 5 for i in ids)
    assert first["manifest"]["created"] != again["manifest"]["created"]
    other = replace(lab, name="another floor")
    other_ids = {f["id"] for f in read_archive(imdf_archive(other, "lab"))["unit"]["features"]}
    assert other_ids.isdisjoint(ids)


# ---------------------------------------------------------------- writing


def test_without_a_georef_it_is_an_input_error_and_no_file(lab, tmp_path):
    doc = replace(lab, georef=None)
    out = tmp_path / "lab.zip"
    with pytest.raises(InputError, match="georef"):
        export_document(doc, "imdf", out)
    assert not out.exists()


def test_the_read_back_refuses_a_broken_archive(lab):
    data = imdf_archive(lab, "lab")
    with pytest.raises(OutputError, match="ZIP"):
        check_imdf(data[: len(data) // 2])
    files = read_archive(data)
    files["opening"]["features"][0]["properties"]["level_id"] = str(uuid.uuid4())
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for stem, content in files.items():
            name = "manifest.json" if stem == "manifest" else f"{stem}.geojson"
            z.writestr(name, json.dumps(content))
    with pytest.raises(OutputError, match="reference"):
        check_imdf(buffer.getvalue())


def test_a_failed_read_back_keeps_the_old_file(lab, tmp_path, monkeypatch):
    out = tmp_path / "lab.zip"
    out.write_bytes(b"old")

    def refuse(data: bytes) -> None:
        raise OutputError("planted")

    monkeypatch.setattr(imdf_module, "check_imdf", refuse)
    with pytest.raises(OutputError, match="planted"):
        export_document(lab, "imdf", out)
    assert out.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["lab.zip"]


# ---------------------------------------------------------------- the command line


@pytest.fixture
def lab_file(lab, tmp_path) -> Path:
    """The lab saved without its georef."""
    path = tmp_path / "lab.floored.json"
    save_document(replace(lab, georef=None), path)
    return path


def test_the_cli_writes_the_archive_with_a_georef(lab_file, tmp_path, capsys):
    out = tmp_path / "lab.zip"
    argv = ["export", str(lab_file), "--to", "imdf", "-o", str(out)]
    assert main([*argv, "--georef", "52.52,13.405,30"]) == 0
    check_imdf(out.read_bytes())
    assert "wrote" in capsys.readouterr().out


def test_the_cli_without_a_georef_exits_2_with_one_line_and_no_file(lab_file, tmp_path, capsys):
    out = tmp_path / "lab.zip"
    assert main(["export", str(lab_file), "--to", "imdf", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "georef" in err and "--georef LAT,LON,BEARING" in err
    assert not out.exists()


@pytest.mark.parametrize("georef", ["91,13,0", "52,181,0", "52,13", "a,b,c", "52,13,nan"])
def test_a_bad_georef_is_one_line_and_no_file(lab_file, tmp_path, capsys, georef):
    out = tmp_path / "lab.zip"
    argv = ["export", str(lab_file), "--to", "imdf", "-o", str(out), f"--georef={georef}"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--georef" in err
    assert not out.exists()


def test_a_self_crossing_unit_is_found(archive):
    files = json.loads(json.dumps(archive))
    unit = files["unit"]["features"][0]
    (a, b, c, d, *_), *_ = unit["geometry"]["coordinates"]
    unit["geometry"] = {"type": "Polygon", "coordinates": [[a, c, b, d, a]]}  # a bow tie
    assert any("not a valid polygonal area" in p for p in geometry_problems(files))


def test_batch_takes_imdf_and_osm(tmp_path):
    from floored.batch import BatchOptions, output_paths, parse_formats

    assert parse_formats("geojson,imdf,osm") == ("geojson", "imdf", "osm")
    paths = output_paths(tmp_path / "lab.floored.json", BatchOptions(str(tmp_path), ("imdf", "osm")))  # fmt: skip
    assert [Path(p).name for p in paths] == ["lab.floored.json", "lab.imdf.zip", "lab.osm"]
