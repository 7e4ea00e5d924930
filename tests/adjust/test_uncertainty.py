"""The solve's standard errors: the covariance blocks are those of the inverse, a wall
held by few landmarks is less sure than one held by many, and the editor and report
show them."""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import LOOP, walked_floor
from scipy import sparse

from floored.adjust.uncertainty import covariance_blocks, line_sd, sample_spread
from floored.app.standard_errors import landmark_error_text, wall_error_text
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import dumps_document, loads_document, parse_document
from floored.pipeline import optimize
from floored.registry import Registry


def _optimised(data: dict):
    doc = parse_document(data)
    reg = Registry()
    for cue in (CollinearWalls, RightAngleCorners):
        reg.add(cue, "test")
    report = optimize(doc, reg)
    return doc, report


def test_covariance_blocks_are_the_blocks_of_the_inverse():
    j = sparse.random(80, 30, density=0.2, random_state=2, format="csr") + sparse.eye(80, 30)
    blocks = [np.array([0, 4, 7]), np.array([4, 9]), np.array([29])]
    cols = np.unique(np.concatenate(blocks))
    js = j.toarray()[:, cols]
    inv = np.linalg.inv(js.T @ js)
    pos = {c: k for k, c in enumerate(cols)}
    for b, got in zip(blocks, covariance_blocks(j, blocks), strict=True):
        idx = [pos[c] for c in b]
        np.testing.assert_allclose(got, inv[np.ix_(idx, idx)], rtol=1e-6, atol=1e-9)
    # More than one chunk of columns gives the same.
    many = [np.array([k]) for k in range(30)]
    import floored.adjust.uncertainty as u

    old, u.CHUNK = u.CHUNK, 4
    try:
        diag = [c[0, 0] for c in covariance_blocks(j, many)]
    finally:
        u.CHUNK = old
    full = np.linalg.inv(j.toarray().T @ j.toarray())
    np.testing.assert_allclose(diag, np.diag(full), rtol=1e-6)


def test_line_and_sample_spreads():
    cov = np.diag([0.01, 0.04, 0.09])
    assert line_sd(cov, np.array([0.0, 1.0, 0.5])) == pytest.approx(np.sqrt(0.04 + 0.25 * 0.09))
    x = np.array([-1.0, 1.0, -1.0, 1.0])
    y = np.array([-0.1, -0.1, 0.1, 0.1])
    across, along = sample_spread(x, y, np.ones(4), 0.0)
    assert across == pytest.approx(0.1) and along == pytest.approx(1.0)
    assert sample_spread(x, y, np.zeros(4), 0.0) == (0.0, 0.0)


def test_a_wall_held_by_few_landmarks_is_less_sure_than_one_held_by_many():
    data = walked_floor(LOOP, spacing=3.0)
    # The bottom hallway (index 0) keeps one poster a side.
    data["landmarks"] = [
        lm
        for lm in data["landmarks"]
        if not lm["id"].startswith("L0.") or lm["id"] in ("L0.3a", "L0.3b")
    ]
    doc, report = _optimised(data)
    se = doc.map.extra["adjustment"]["standard_errors"]
    straight = {h.id: h for h in doc.map.hallways if h.straight}
    assert len(straight) == 4 and set(se["hallways"]) == set(straight)
    bottom = min(straight, key=lambda k: max(p[1] for p in straight[k].axis))
    across = {k: v["across_m"] for k, v in se["walls"].items()}
    thin = max(across[f"W{bottom}L"], across[f"W{bottom}R"])
    others = [v for k, v in across.items() if not k.startswith(f"W{bottom}")]
    assert thin > 1.3 * max(others), across
    assert all(0 < v < 1.0 for v in across.values())
    held = {lid for w in doc.map.walls for lid in w.landmarks}
    assert held and all(se["landmarks"][lid]["across_m"] > 0 for lid in held)
    # Shown in the editor's texts and in the report; kept through a save.
    wall = f"W{bottom}L"
    assert wall_error_text(doc.map, wall) == f"±{across[wall]:.2f} m"
    lid = sorted(held)[0]
    assert landmark_error_text(doc.map, lid).startswith("±")
    assert wall_error_text(doc.map, "nope") == "" and wall_error_text(None, wall) == ""
    assert "standard errors of the plan" in report.table()
    again = loads_document(dumps_document(doc))
    assert again.map.extra["adjustment"]["standard_errors"] == se
