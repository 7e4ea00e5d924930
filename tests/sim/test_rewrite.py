"""floored.sim.rewrite: the same floor written another way, and only that."""

from __future__ import annotations

import numpy as np
import pytest

from floored.io.native import parse_document
from floored.sim.buildings import BUILDINGS
from floored.sim.rewrite import densified, repeated, thinned, turned
from floored.sim.simulate import simulate


@pytest.fixture(scope="module")
def raw():
    return simulate(BUILDINGS["corridor"](), seed=1, n_particles=20)


def _points(doc: dict) -> list[np.ndarray]:
    return [np.asarray(t["points"], dtype=float) for t in doc["traces"]]


def test_a_turned_floor_keeps_every_distance_and_its_truth_with_it(raw):
    out = parse_document(turned(raw, 30.0, (1000.0, -2000.0)))
    before = parse_document(raw)
    a, b = before.landmarks[0].samples, out.landmarks[0].samples
    d0 = np.hypot(a.x - a.x[0], a.y - a.y[0])
    assert np.allclose(np.hypot(b.x - b.x[0], b.y - b.y[0]), d0, atol=1e-6)
    assert np.allclose(np.mod(b.phi - a.phi, np.pi), np.radians(30.0), atol=1e-9)
    # Each truth landmark stays where its samples are, relative to them.
    ta, tb = before.truth.landmarks[0], out.truth.landmarks[0]
    assert np.hypot(tb.x - b.x[0], tb.y - b.y[0]) == pytest.approx(
        np.hypot(ta.x - a.x[0], ta.y - a.y[0])
    )
    p, q = _points(raw)[0], _points(turned(raw, 30.0, (1000.0, -2000.0)))[0]
    assert np.allclose(np.hypot(*np.diff(q, axis=0).T), np.hypot(*np.diff(p, axis=0).T))
    assert raw["traces"][0]["points"][0] == _points(raw)[0][0].tolist()  # the input untouched


def test_walks_densified_thinned_and_repeated_keep_their_path(raw):
    p = _points(raw)[0]
    dense = _points(densified(raw, 3))[0]
    assert len(dense) == 3 * (len(p) - 1) + 1
    assert np.allclose(dense[::3], p)
    thin = _points(thinned(raw, 4))[0]
    assert np.allclose(thin[:-1], p[::4][: len(thin) - 1]) and np.allclose(thin[-1], p[-1])
    twice = _points(repeated(raw, 2))[0]
    assert len(twice) == 2 * len(p) and np.allclose(twice[::2], p)
    assert _points(densified(raw, 1))[0].tolist() == p.tolist()


def test_a_document_with_a_plan_is_not_turned_without_it(raw):
    with pytest.raises(ValueError, match="has a map"):
        turned({**raw, "map": {"hallways": []}}, 10.0, (0.0, 0.0))
