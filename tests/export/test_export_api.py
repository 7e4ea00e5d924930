"""export_document: its arguments, its errors, and that a failed export leaves no file."""

from __future__ import annotations

import os
import stat

import pytest

from floored.errors import InputError
from floored.export import export_document
from floored.export.frame import MAX_PIXELS


@pytest.mark.parametrize(
    ("to", "style"), [("dxf", "plan"), ("png", "plan"), ("png", "occupancy"), ("svg", "plan")]
)
def test_each_format_writes_its_files(floor, tmp_path, to, style):
    paths = export_document(floor, to, tmp_path / f"out.{to}", style=style)
    assert paths[0] == tmp_path / f"out.{to}"
    assert all(p.stat().st_size > 0 for p in paths)
    assert sorted(os.listdir(tmp_path)) == sorted(p.name for p in paths)  # no temporaries
    umask = os.umask(0)
    os.umask(umask)
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o666 & ~umask for p in paths)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"to": "pdf"}, "unknown export format"),
        ({"to": "geojson"}, "unknown export format"),
        ({"to": "png", "style": "fancy"}, "unknown style"),
        ({"to": "dxf", "style": "occupancy"}, "unknown style"),
        ({"to": "png", "resolution": 0}, "resolution"),
        ({"to": "png", "resolution": -0.05}, "resolution"),
        ({"to": "png", "resolution": float("nan")}, "resolution"),
        ({"to": "png", "margin": -1}, "margin"),
        ({"to": "png", "resolution": 1e-4}, "--resolution"),
        ({"to": "png", "style": "occupancy", "resolution": 1e-4}, "--resolution"),
    ],
)
def test_bad_arguments_raise_input_error_and_write_nothing(floor, tmp_path, kwargs, message):
    with pytest.raises(InputError, match=message.replace("-", r"\-")):
        export_document(floor, path=tmp_path / "out.png", **kwargs)
    assert os.listdir(tmp_path) == []


def test_raster_limit_is_100_megapixels():
    assert MAX_PIXELS == 100_000_000


@pytest.mark.parametrize(
    ("to", "style"), [("dxf", "plan"), ("png", "plan"), ("png", "occupancy"), ("svg", "plan")]
)
def test_unwritable_path_raises_input_error(floor, tmp_path, to, style):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(InputError, match="cannot write"):
        export_document(floor, to, blocker / f"out.{to}", style=style)
    with pytest.raises(InputError, match="cannot write"):
        export_document(floor, to, tmp_path / "missing" / f"out.{to}", style=style)
    assert os.listdir(tmp_path) == ["file"]


def test_occupancy_is_all_or_nothing(floor, tmp_path):
    (tmp_path / "occ.png").write_bytes(b"old")
    (tmp_path / "occ.yaml").mkdir()  # the last of the three files cannot be written
    with pytest.raises(InputError) as err:
        export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    assert err.value.file is not None
    assert sorted(os.listdir(tmp_path)) == ["occ.png", "occ.yaml"]
    assert (tmp_path / "occ.png").read_bytes() == b"old"  # untouched, and no .pgw


def test_occupancy_path_must_name_the_png(floor, tmp_path):
    with pytest.raises(InputError, match="beside"):
        export_document(floor, "png", tmp_path / "map.yaml", style="occupancy")


def test_format_name_is_case_insensitive(floor, tmp_path):
    assert export_document(floor, "DXF", tmp_path / "a.dxf") == [tmp_path / "a.dxf"]


def test_empty_map_still_exports(tmp_path):
    from floored.model import Document, FloorMap

    doc = Document(map=FloorMap())
    for to, style in (("dxf", "plan"), ("png", "plan"), ("png", "occupancy"), ("svg", "plan")):
        assert export_document(doc, to, tmp_path / f"e-{style}.{to}", style=style)
