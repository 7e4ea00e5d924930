"""Size limits: refused at load with exit 2 and the limit named, raised by options."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from floored.cli import main
from floored.errors import InputError
from floored.io.limits import Limits, check_limits, using_limits
from floored.io.native import load_document, parse_document


def test_defaults_accept_the_sample_document(doc_dict):
    check_limits(parse_document(doc_dict))


def test_extent_beyond_the_limit_is_refused_naming_the_far_point(doc_dict):
    doc_dict["traces"][0]["points"][2] = [20_000.0, 0.0]
    doc = parse_document(doc_dict)
    with pytest.raises(InputError, match="beyond the extent limit of 5000 m") as err:
        check_limits(doc)
    assert "--max-extent" in str(err.value)
    assert err.value.where == "traces[0].points[2][0]"
    check_limits(doc, Limits(max_extent=30_000))


@pytest.mark.parametrize(
    ("mutate", "where"),
    [
        (
            lambda d: d["landmarks"][1]["samples"]["y"].__setitem__(3, -9000.0),
            "landmarks[1].samples.y[3]",
        ),
        (
            lambda d: d["truth"]["rooms"][0]["polygon"].__setitem__(1, [9000.0, 1.2]),
            "truth.rooms[0].polygon[1][0]",
        ),
        (lambda d: d["truth"]["landmarks"][0].__setitem__("x", 7000.0), "truth.landmarks[0].x"),
    ],
)
def test_every_part_of_the_document_counts_for_the_extent(doc_dict, mutate, where):
    mutate(doc_dict)
    with pytest.raises(InputError, match="extent limit") as err:
        check_limits(parse_document(doc_dict))
    assert err.value.where == where


def test_a_wall_length_beyond_the_extent_is_refused(doc_dict):
    doc_dict["landmarks"][0]["samples"]["wl"][5] = 1e9
    doc_dict["landmarks"][0]["samples"]["phi"][5] = 0.1  # no wrap, so wl stays wl
    with pytest.raises(InputError, match="wall length of 1e.09 m") as err:
        check_limits(parse_document(doc_dict))
    assert err.value.where == "landmarks[0].samples.wl[5]"


def test_a_coordinate_far_from_the_origin_is_refused_whatever_the_extent(doc_dict):
    doc_dict["traces"][0]["points"] = [[1e300, 0.0], [1e300, 1.0]]
    with pytest.raises(InputError, match="farther than 1e\\+09 m") as err:
        check_limits(parse_document(doc_dict), Limits(max_extent=1e308))
    assert err.value.where == "traces[0].points[0][0]"


def test_sample_and_trace_point_counts(doc_dict):
    doc = parse_document(doc_dict)
    n_samples = sum(len(lm.samples) for lm in doc.landmarks)
    n_points = sum(len(t.points) for t in doc.traces)
    with pytest.raises(InputError, match=f"{n_samples} samples in all, beyond the limit of 39"):
        check_limits(doc, Limits(max_samples=39))
    with pytest.raises(InputError, match="--max-trace-points") as err:
        check_limits(doc, Limits(max_trace_points=n_points - 1))
    assert err.value.where == "traces"
    check_limits(doc, Limits(max_samples=n_samples, max_trace_points=n_points))


def test_active_limits_apply_to_load_document(doc_dict, tmp_path):
    path = tmp_path / "d.json"
    path.write_text(json.dumps(doc_dict))
    with using_limits(Limits(max_samples=10)), pytest.raises(InputError) as err:
        load_document(path)
    assert err.value.file == str(path)
    load_document(path)  # the defaults again outside the block


def _scaled(doc_dict, k):
    for lm in doc_dict["landmarks"]:
        for key in ("x", "y"):
            lm["samples"][key] = [v * k for v in lm["samples"][key]]
    for t in doc_dict["traces"]:
        t["points"] = [[x * k, y * k] for x, y in t["points"]]
    return doc_dict


def test_coordinates_scaled_by_a_million_are_refused_quickly_by_every_command(
    doc_dict, tmp_path, capsys
):
    src = tmp_path / "big.json"
    src.write_text(json.dumps(_scaled(doc_dict, 1e6)))
    for args in (
        ["optimize", str(src), "-o", str(tmp_path / "o.json")],
        ["evaluate", str(src)],
        ["export", str(src), "--to", "png", "-o", str(tmp_path / "o.png")],
    ):
        start = time.perf_counter()
        assert main(args) == 2
        assert time.perf_counter() - start < 10  # imports included; the check is < 0.1 s
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "extent limit of 5000 m" in err and str(src) in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.json"]


def test_options_raise_the_limits(doc_dict, tmp_path, capsys):
    src = tmp_path / "wide.json"
    _scaled(doc_dict, 500.0)  # a 10 km floor
    src.write_text(json.dumps(doc_dict))
    out = tmp_path / "wide.geojson"
    assert main(["export", str(src), "--to", "geojson", "-o", str(out)]) == 2
    assert "--max-extent" in capsys.readouterr().err
    assert (
        main(["export", str(src), "--to", "geojson", "-o", str(out), "--max-extent", "20000"]) == 0
    )
    assert json.loads(out.read_text())["type"] == "FeatureCollection"
    args = ["evaluate", str(src), "--max-extent", "20000", "--max-samples", "5", "--json"]
    assert main(args) == 2
    assert "--max-samples" in capsys.readouterr().err
    assert main(["evaluate", str(src), "--max-extent", "-1"]) == 2
    assert "--max-extent must be > 0" in capsys.readouterr().err


def test_alignment_raster_is_bounded_for_a_large_floor(monkeypatch):
    from shapely.geometry import box

    from floored import alignment

    assert alignment.raster_resolution(80, 50) == alignment.RESOLUTION
    res = alignment.raster_resolution(5000, 5000)
    assert (5000 / res) ** 2 <= alignment.MAX_PIXELS
    # The same bound, made small so that the test is quick: a 1 km floor in 40,000 pixels.
    monkeypatch.setattr(alignment, "MAX_PIXELS", 40_000)
    shapes: list[tuple[int, int]] = []
    rasterise = alignment.rasterise
    monkeypatch.setattr(
        alignment,
        "rasterise",
        lambda g, x0, y0, shape, r: shapes.append(shape) or rasterise(g, x0, y0, shape, r),
    )
    truth = box(0, 0, 1000, 30).union(box(0, 0, 30, 1000))
    built = truth.buffer(0)
    pose = alignment.best_rigid_alignment(built, truth)
    assert max(h * w for h, w in shapes) <= 40_000
    assert abs(pose["rotation_deg"]) < 0.2 and np.hypot(pose["dx"], pose["dy"]) < 0.5
