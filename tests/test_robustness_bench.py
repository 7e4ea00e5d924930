"""The benches' judgement of "worse than the input", and the noise settings they
simulate with (``bench/floor_set.py``, shared by ``bench/accuracy.py`` and
``bench/robustness.py``)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from floored.sim.noise import NoiseModel

BENCH = Path(__file__).resolve().parent.parent / "bench"


@pytest.fixture(scope="module")
def bench():  # noqa: ANN201 - the bench modules
    sys.path.insert(0, str(BENCH))
    try:
        yield importlib.import_module("robustness"), importlib.import_module("floor_set")
    finally:
        sys.path.remove(str(BENCH))


def _ev(loc: float, hall: float, whole: float) -> SimpleNamespace:
    """The three figures of an Evaluation that ``worse`` reads."""
    return SimpleNamespace(
        location_error_m=SimpleNamespace(p90=loc),
        hallway=SimpleNamespace(f_score=hall),
        whole_map=SimpleNamespace(f_score=whole),
    )


def test_a_floor_is_worse_only_beyond_the_tables_rounding(bench):
    _, floor_set = bench
    worse = floor_set.worse
    before = _ev(2.0, 0.60, 0.90)
    assert worse(before, _ev(2.0, 0.60, 0.90)) == []
    assert worse(before, _ev(1.5, 0.7, 0.95)) == []
    assert worse(before, _ev(2.004, 0.60, 0.90)) == []
    (loc,) = worse(before, _ev(2.01, 0.60, 0.90))
    assert loc.startswith("location p90 2.00 -> 2.01")
    both = worse(before, _ev(2.0, 0.59, 0.8999))
    assert [w.split()[0] for w in both] == ["hallway"]
    assert worse(before, _ev(2.0, 0.60, 0.899)) == ["map F 90.0 -> 89.9%"]


def test_rough_noise_multiplies_the_phones_errors_only(bench):
    _, floor_set = bench
    base = NoiseModel()
    assert floor_set.noise_fields("") == {}
    twice = floor_set.noise_model(floor_set.noise_fields("", 2.0))
    for name in floor_set.ROUGH_FIELDS:
        assert getattr(twice, name) == pytest.approx(2 * getattr(base, name))
    assert twice.pf_heading_sd == base.pf_heading_sd  # the filter's own model is kept
    assert twice.step_length_m == base.step_length_m
    named = floor_set.noise_fields("gyro_white_sd=0.5", 2.0)
    assert named["gyro_white_sd"] == 0.5
    with pytest.raises(SystemExit, match="unknown field 'nope'"):
        floor_set.noise_fields("nope=1")


def test_the_benches_write_each_floor_as_asked(bench):
    _, floor_set = bench
    data = {
        "landmarks": [],
        "traces": [{"id": "T1", "kind": "hallway", "points": [[0.0, 0.0], [1.0, 0.0]]}],
    }
    plain = {"turn": 0.0, "shift": (0.0, 0.0), "densify": 1, "thin": 1, "repeat": 1}
    assert floor_set.rewritten(data, plain) == data
    how = {**plain, "turn": 90.0, "shift": (10.0, 0.0), "densify": 2}
    points = floor_set.rewritten(data, how)["traces"][0]["points"]
    assert np.allclose(points, [[10.0, 0.0], [10.0, 0.5], [10.0, 1.0]])
    assert floor_set.written_as(how) == "turn 90.0, shift (10.0, 0.0), densify 2"
    assert floor_set.written_as(plain) == ""
