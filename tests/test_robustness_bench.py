"""The robustness sweep's judgement of "worse than the input", and the noise settings it
and the other benches simulate with (``bench/robustness.py``, ``bench/floor_set.py``)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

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


def test_a_floor_is_worse_only_beyond_the_tables_rounding(bench):
    robustness, _ = bench
    before = {"loc": 2.0, "hall": 0.60, "map": 0.90}
    assert robustness.worse(before, dict(before)) == []
    assert robustness.worse(before, {"loc": 1.5, "hall": 0.7, "map": 0.95}) == []
    assert robustness.worse(before, {**before, "loc": 2.004}) == []
    (loc,) = robustness.worse(before, {**before, "loc": 2.01})
    assert loc.startswith("landmark p90 2.00 -> 2.01")
    both = robustness.worse(before, {**before, "hall": 0.59, "map": 0.8999})
    assert [w.split()[0] for w in both] == ["hallway"]
    assert robustness.worse(before, {**before, "map": 0.899}) == ["map F 90.0 -> 89.9%"]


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
