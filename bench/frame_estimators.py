"""Can the floor's frame be read off the input? Frame estimators against the truth.

Run: ``python bench/frame_estimators.py [--seeds 5] [--particles 500]``.

The structure cues square a floor to one frame; the accepted corners fix every hallway's
turn relative to the others, but not the frame's own turn, which the input alone must
give. The solve keeps the length-weighted median of the walked hallways' directions
(the gauge, ``adjust/solver.py``). This bench asks whether any other estimator from the
same input does better: for each simulated floor it builds the hallway network and
measures, against the truth's frame (its hallways at multiples of 45 degrees), the
error of

- *median*: the length-weighted median of the segments' directions (the gauge);
- *mean*: their length-weighted mean;
- *first runs*: the median over only the walks' first straight runs (a walk's heading
  is surest at its start, where it got its fix);
- *turn-weighted*: each run weighted by 1 / (1 + turns before it in its walk)^2;
- *mode*: the densest direction (a kernel density of 1 degree);

and prints the mean absolute error, the worst, and the floors off by more than 2
degrees. An error here turns the whole optimised floor by as much: at 50 m from the
floor's middle, 2 degrees is 1.7 m.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np
from floor_set import add_floor_options, floor_jobs

from floored.adjust.network import NetworkParams, build_network, rdp_indices, walk_runs
from floored.io.native import parse_document
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

ESTIMATORS = ("median", "mean", "first runs", "turn-weighted", "mode")
BASE = np.pi / 4  # the simulated buildings' hallways lie at multiples of 45 degrees
TURN_RAD = np.radians(30.0)


def deviation(phi: np.ndarray) -> np.ndarray:
    """Directions as their offset from the nearest multiple of 45 degrees."""
    return np.mod(np.asarray(phi) + BASE / 2, BASE) - BASE / 2


def weighted_median(x: np.ndarray, w: np.ndarray) -> float:
    o = np.argsort(x)
    c = np.cumsum(w[o])
    return float(x[o][np.searchsorted(c, c[-1] / 2)])


def mode(x: np.ndarray, w: np.ndarray, bandwidth: float = np.radians(1.0)) -> float:
    grid = np.linspace(x.min(), x.max(), 2001)
    density = (w[None] * np.exp(-0.5 * ((grid[:, None] - x[None]) / bandwidth) ** 2)).sum(1)
    return float(grid[np.argmax(density)])


def turns_before(doc, params: NetworkParams) -> dict[tuple[int, int, int], int]:
    """For every walk run (trace, i, j): how many turns its walk made before it."""
    out = {}
    for run in walk_runs(doc, params)[0]:
        ti, i, _ = run.walk
        pts = np.asarray(doc.traces[ti].points, dtype=float)
        cut = [c for c in rdp_indices(pts, params.simplify_m) if c <= i]
        d = np.diff(pts[cut], axis=0)
        d = d[np.hypot(*d.T) >= params.min_run_m] if len(d) else d
        ang = np.arctan2(d[:, 1], d[:, 0]) if len(d) else np.zeros(0)
        out[run.walk] = int((np.abs(np.angle(np.exp(1j * np.diff(ang)))) > TURN_RAD).sum())
    return out


def one(job: tuple[str, int, int]) -> tuple[str, int, dict[str, float]]:
    building, seed, particles = job
    doc = parse_document(simulate(BUILDINGS[building](), seed, particles))
    params = NetworkParams()
    net = build_network(doc, params)
    ranks = turns_before(doc, params)
    x, w, wt, first = [], [], [], []
    for s in net.segments:
        for run in s.runs:
            n = run[2] - run[1] + 1
            k = ranks.get(tuple(run), 9)
            x.append(float(deviation(s.phi)))
            w.append(n)
            wt.append(n / (1 + k) ** 2)
            first.append(n if k == 0 else 1e-9)
    x_a, w_a = np.array(x), np.array(w, dtype=float)
    est = {
        "median": weighted_median(x_a, w_a),
        "mean": float(np.average(x_a, weights=w_a)),
        "first runs": weighted_median(x_a, np.array(first)),
        "turn-weighted": weighted_median(x_a, np.array(wt)),
        "mode": mode(x_a, w_a),
    }
    return building, seed, {k: float(np.degrees(abs(v))) for k, v in est.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_floor_options(ap)
    args = ap.parse_args()
    jobs = floor_jobs(args)
    with Pool(args.workers) as pool:
        rows = pool.map(one, jobs)
    print(f"## Frame error of estimators from the input, degrees ({len(rows)} floors)\n")
    print("| estimator | mean | worst | floors > 2 deg |")
    print("|---|---|---|---|")
    for k in ESTIMATORS:
        v = np.array([r[2][k] for r in rows])
        print(f"| {k} | {v.mean():.2f} | {v.max():.2f} | {int((v > 2).sum())} |")
    print("\n| floor | " + " | ".join(ESTIMATORS) + " |")
    print("|---|" + "---|" * len(ESTIMATORS))
    for b, s, e in rows:
        print(f"| {b} {s} | " + " | ".join(f"{e[k]:.2f}" for k in ESTIMATORS) + " |")


if __name__ == "__main__":
    main()
