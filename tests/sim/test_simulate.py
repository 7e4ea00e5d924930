"""simulate(): FORMAT.md-valid, deterministic documents with sane error statistics."""

from __future__ import annotations

import json
import math
from functools import cache

import numpy as np
import pytest

from floored.sim import NoiseModel, lab_truth, office_truth, simulate

M = 40  # enough particles for structural properties; they do not depend on 500


@cache
def _doc(building: str, seed: int, m: int = M) -> str:
    """A simulated document as JSON text (cached: simulating is the slow part)."""
    truth = {"office": office_truth, "lab": lab_truth}[building]()
    return json.dumps(simulate(truth, seed, n_particles=m))


def doc(building: str, seed: int, m: int = M) -> dict:
    """A fresh copy of a cached simulated document."""
    return json.loads(_doc(building, seed, m))


def best_errors(d: dict) -> tuple[np.ndarray, np.ndarray]:
    """Location (m) and orientation (deg) error of each landmark's best sample."""
    truth = {lm["id"]: lm for lm in d["truth"]["landmarks"]}
    loc, ori = [], []
    for lm in d["landmarks"]:
        s, t = lm["samples"], truth[lm["id"]]
        b = int(np.argmax(s["weight"]))
        loc.append(math.hypot(s["x"][b] - t["x"], s["y"][b] - t["y"]))
        ori.append(
            abs(math.degrees((s["phi"][b] - t["phi"] + math.pi / 2) % math.pi - math.pi / 2))
        )
    return np.array(loc), np.array(ori)


def test_same_seed_same_document_other_seed_different() -> None:
    a = json.dumps(simulate(lab_truth(), 7, n_particles=30))
    b = json.dumps(simulate(lab_truth(), 7, n_particles=30))
    c = json.dumps(simulate(lab_truth(), 8, n_particles=30))
    assert a == b
    assert a != c


@pytest.mark.parametrize("building", ["office", "lab"])
def test_document_header_and_truth_copied(building: str) -> None:
    d = doc(building, 1)
    assert (d["format"], d["version"], d["units"], d["name"]) == ("floored", 1, "m", building)
    truth = {"office": office_truth, "lab": lab_truth}[building]()["truth"]
    assert d["truth"] == truth


@pytest.mark.parametrize("building", ["office", "lab"])
def test_every_landmark_has_m_finite_samples(building: str) -> None:
    d = doc(building, 1)
    assert [lm["id"] for lm in d["landmarks"]] == [lm["id"] for lm in d["truth"]["landmarks"]]
    for lm in d["landmarks"]:
        s = lm["samples"]
        assert set(s) == {"x", "y", "phi", "wl", "wr", "weight"}
        assert all(len(v) == M for v in s.values())
        assert np.isfinite(np.array(list(s.values()))).all()
        assert min(s["wl"]) >= 0 and min(s["wr"]) >= 0
        assert min(s["weight"]) >= 0 and sum(s["weight"]) > 0
        assert 0 <= min(s["phi"]) and max(s["phi"]) <= math.pi + 1e-3
        assert lm["kind"] in ("door", "poster", "other")


@pytest.mark.parametrize("building", ["office", "lab"])
def test_doors_name_their_rooms(building: str) -> None:
    d = doc(building, 1)
    rooms = {r["door"]: r["id"] for r in d["truth"]["rooms"]}
    for lm in d["landmarks"]:
        if lm["id"] in rooms:
            assert (lm["kind"], lm["room"]) == ("door", rooms[lm["id"]])
        else:
            assert lm["kind"] == "poster" and "room" not in lm


@pytest.mark.parametrize("building", ["office", "lab"])
def test_traces_are_valid_and_name_existing_rooms_and_doors(building: str) -> None:
    d = doc(building, 2)
    rooms = {r["id"]: r["door"] for r in d["truth"]["rooms"]}
    ids = [t["id"] for t in d["traces"]]
    assert len(ids) == len(set(ids))
    room_traces = [t for t in d["traces"] if t["kind"] == "room"]
    assert sorted(t["room"] for t in room_traces) == sorted(rooms)
    assert any(t["kind"] == "hallway" for t in d["traces"])
    for t in d["traces"]:
        pts = np.array(t["points"])
        assert pts.ndim == 2 and pts.shape[1] == 2 and np.isfinite(pts).all()
        assert len(pts) >= (3 if t["kind"] == "room" else 2)
        if t["kind"] == "room":
            assert t["door"] == rooms[t["room"]]


@pytest.mark.parametrize("building", ["office", "lab"])
def test_room_traces_start_at_their_door_and_close(building: str) -> None:
    d = doc(building, 3)
    lms = {lm["id"]: lm["samples"] for lm in d["landmarks"]}
    for t in d["traces"]:
        if t["kind"] != "room":
            continue
        s = lms[t["door"]]
        b = int(np.argmax(s["weight"]))
        first, last = np.array(t["points"][0]), np.array(t["points"][-1])
        assert np.hypot(first[0] - s["x"][b], first[1] - s["y"][b]) < 1.5, t["id"]
        assert np.linalg.norm(last - first) < 4.0, t["id"]


def test_room_traces_are_smaller_than_their_rooms() -> None:
    d = doc("lab", 1)
    areas = {r["id"]: abs(_area(np.array(r["polygon"]))) for r in d["truth"]["rooms"]}
    ratios = [
        abs(_area(np.array(t["points"]))) / areas[t["room"]]
        for t in d["traces"]
        if t["kind"] == "room"
    ]
    assert np.median(ratios) < 0.95


def _area(p: np.ndarray) -> float:
    """Shoelace area of a ring."""
    return 0.5 * float(
        np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(np.roll(p[:, 0], -1), p[:, 1])
    )


def _tiny_floor() -> dict:
    """A user FILE: one rotated hallway, one room, landmarks without ``kind``."""
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))

    def tr(x: float, y: float) -> list[float]:
        return [c * x - s * y, s * x + c * y]

    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "landmarks": [],
        "traces": [],
        "truth": {
            "landmarks": [
                {"id": "D1", **dict(zip("xy", tr(6, 2.0))), "phi": math.radians(30)},
                {"id": "P1", **dict(zip("xy", tr(12, 0.0))), "phi": math.radians(30)},
            ],
            "hallways": [{"id": "H1", "polygon": [tr(0, 0), tr(20, 0), tr(20, 2), tr(0, 2)]}],
            "rooms": [
                {
                    "id": "R1",
                    "polygon": [tr(2, 2), tr(10, 2), tr(10, 8), tr(2, 8), tr(2, 2)],
                    "door": "D1",
                    "shape": "rectangle",
                }
            ],
        },
    }


def test_file_style_truth_simulates() -> None:
    d = simulate(_tiny_floor(), 1, n_particles=50)
    kinds = {lm["id"]: (lm["kind"], lm.get("room")) for lm in d["landmarks"]}
    assert kinds == {"D1": ("door", "R1"), "P1": ("poster", None)}
    assert d["name"] == "simulated"
    assert [t["kind"] for t in d["traces"]].count("room") == 1
    loc, _ = best_errors(d)
    assert loc.max() < 3.0


def test_landmark_off_every_walk_still_gets_samples() -> None:
    floor = _tiny_floor()
    floor["truth"]["landmarks"].append({"id": "X", "x": 40.0, "y": -30.0, "phi": 0.0})
    d = simulate(floor, 2, n_particles=20)
    x = next(lm for lm in d["landmarks"] if lm["id"] == "X")
    assert len(x["samples"]["x"]) == 20


def test_noise_free_simulation_is_exact() -> None:
    zero = [
        "pdr_scale_sd", "pdr_step_sd", "gyro_bias_sd", "gyro_bias_walk_sd", "gyro_white_sd",
        "gyro_scale_sd", "turn_error_sd", "turn_outlier_sd", "swing_amp", "swing_white_sd",
        "sight_pos_sd_per_m", "sight_wall_rel_sd", "compass_sd", "pf_scale_sd", "pf_step_sd",
        "pf_bias_sd", "pf_heading_sd", "pf_turn_sd", "prior_pos_sd", "prior_heading_sd",
        "gyro_scale_shared", "gyro_scale_shared_sd", "entrance_pos_sd", "entrance_heading_sd",
        "rough_pos_sd", "rough_heading_sd",
    ]  # fmt: skip
    tiny = {"sight_pos_sd": 1e-4, "sight_phi_sd": 1e-4, "sight_wall_abs_sd": 1e-4}
    quiet = NoiseModel(**dict.fromkeys(zero, 0.0), **tiny)
    d = simulate(office_truth(), 1, n_particles=5, noise=quiet)
    loc, ori = best_errors(d)
    assert loc.max() < 0.01 and ori.max() < 0.01


def test_error_statistics_in_a_sane_band() -> None:
    loc, ori = zip(*(best_errors(doc("lab", seed, 200)) for seed in (1, 2)))
    loc_all, ori_all = np.concatenate(loc), np.concatenate(ori)
    assert 0.5 < np.percentile(loc_all, 90) < 5.0
    assert 0.5 < np.percentile(ori_all, 90) < 15.0


def _hallway_skews(d: dict) -> list[tuple[float, float]]:
    """Per truth hallway with 3+ wall landmarks: (rotation deg, correlation) of the skew.

    The best samples' across-wall errors are regressed on the landmarks' positions along
    the hallway: a hallway rotated about a turn shows as a slope (the rotation), and the
    across-wall error then correlates with the distance along the hallway.
    """
    from floored.sim.floor import read_floor

    floor = read_floor(d["truth"])
    lm = floor.landmarks
    best = []
    for e in d["landmarks"]:
        s = e["samples"]
        b = int(np.argmax(s["weight"]))
        best.append((s["x"][b], s["y"][b]))
    err = np.array(best) - lm.xy
    out = []
    for r in floor.hallways:
        n = np.array([-r.u[1], r.u[0]])
        along, side = (lm.xy - r.center) @ r.u, (lm.xy - r.center) @ n
        parallel = np.abs(np.sin(lm.phi - math.atan2(r.u[1], r.u[0]))) < 0.1
        on = parallel & (np.abs(np.abs(side) - r.half_wid) < 0.2) & (np.abs(along) <= r.half_len)
        if on.sum() < 3:
            continue
        across = err[on] @ n
        slope = np.polyfit(along[on], across, 1)[0]
        out.append((math.degrees(math.atan(slope)), float(np.corrcoef(along[on], across)[0, 1])))
    return out


def test_hallways_skew_after_turns() -> None:
    """Errors are structured: hallways come out rotated, not randomly scattered."""
    skews = [
        sk
        for b in ("office", "lab")
        for seed in (1, 2, 3)
        for sk in _hallway_skews(doc(b, seed, 200))
    ]
    rotation = np.array([abs(r) for r, _ in skews])
    corr = np.array([abs(c) for _, c in skews])
    assert len(skews) >= 15
    assert 0.8 < np.median(rotation) < 6.0
    assert np.median(corr) > 0.7
