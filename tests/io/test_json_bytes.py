"""The document writer's JSON (orjson with a guard): what the standard library writes,
and refusing what it refuses, NaN first of all (orjson alone writes it as null)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from floored.io.native import json_bytes, non_finite_at

finite = st.floats(allow_nan=False, allow_infinity=False)
leaves = st.none() | st.booleans() | st.integers(-(2**70), 2**70) | finite | st.text()
trees = st.recursive(
    leaves,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(), inner, max_size=4),
    max_leaves=30,
)


@given(trees)
def test_the_same_json_as_the_standard_library(data):
    text = json_bytes(data)
    assert text.endswith(b"\n")
    assert json.loads(text) == json.loads(json.dumps(data, allow_nan=False))


@given(st.lists(st.lists(finite, min_size=2, max_size=2), max_size=20))
def test_arrays_are_written_as_their_lists(points):
    array = np.array(points, dtype=np.float64).reshape(-1, 2)
    assert json.loads(json_bytes({"points": array})) == {"points": array.tolist()}
    column = np.asfortranarray(array)  # not C-contiguous: the standard library's path
    assert json.loads(json_bytes({"points": column})) == {"points": array.tolist()}


@pytest.mark.parametrize(
    "data, where",
    [
        ({"a": [1.0, {"b": (2.0, math.nan)}]}, "a[1].b[1]"),
        (
            {"rooms": [{"polygon": np.array([[0.0, 1.0], [math.inf, 2.0]])}]},
            "rooms[0].polygon[1][0]",
        ),
        ({"x": np.float64("-inf")}, "x"),
        (math.nan, "the value"),
    ],
)
def test_numbers_that_are_not_finite_are_refused_with_their_path(data, where):
    assert non_finite_at(data) == where
    with pytest.raises(ValueError, match=r"is not a finite number"):
        json_bytes(data)


def test_what_the_standard_library_refuses_is_refused():
    with pytest.raises(UnicodeEncodeError):
        json_bytes({"id": "\ud800"})
    with pytest.raises(TypeError):
        json_bytes({"x": object()})
    assert json.loads(json_bytes({1: "one"})) == {"1": "one"}  # as json.dumps writes it
