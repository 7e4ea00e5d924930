"""Do the plan's standard errors say which landmarks to trust? Calibration against truth.

Run: ``python bench/trust.py [--seeds 5] [--particles 500] [--buildings office,lab]``.

For each simulated floor it optimises the input (every loaded cue at its defaults), fits
the plan's landmarks onto the truth by the best rotation and shift (the frame is not in
the standard errors, see :mod:`floored.adjust.uncertainty`), and splits each landmark's
error across and along its true wall. It prints, over all floors: the medians of the
reported standard errors and of the actual errors, their rank correlation (Spearman),
and the actual error in bands of the reported one. A useful trust score ranks: the
landmarks it calls less sure should be the ones that are off.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np
from error_budget import procrustes
from floor_set import add_floor_options, floor_jobs
from scipy.stats import spearmanr

from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

BANDS = {"across": (0.0, 0.1, 0.2, 0.4, np.inf), "along": (0.0, 0.3, 0.6, 1.0, np.inf)}


def one(job: tuple[str, int, int]) -> np.ndarray:
    """(reported across, actual across, reported along, actual along) per landmark."""
    building, seed, particles = job
    doc = parse_document(simulate(BUILDINGS[building](), seed, particles))
    optimize(doc, Registry.discover())
    se = doc.map.extra.get("adjustment", {}).get("standard_errors", {}).get("landmarks", {})
    true = {t.id: t for t in doc.truth.landmarks}
    est = [e for e in doc.map.landmarks if e.id in true and e.id in se]
    if len(est) < 3:
        return np.zeros((0, 4))
    p = np.array([[e.x, e.y] for e in est])
    q = np.array([[true[e.id].x, true[e.id].y] for e in est])
    phi = np.array([true[e.id].phi for e in est])
    d = procrustes(p, q)[0] - q
    u = np.column_stack([np.cos(phi), np.sin(phi)])
    along = np.abs((d * u).sum(axis=1))
    across = np.abs(d[:, 1] * u[:, 0] - d[:, 0] * u[:, 1])
    rep_across = np.array([se[e.id]["across_m"] for e in est])
    rep_along = np.array([se[e.id]["along_m"] for e in est])
    return np.column_stack([rep_across, across, rep_along, along])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_floor_options(ap)
    args = ap.parse_args()
    jobs = floor_jobs(args)
    with Pool(args.workers) as pool:
        rows = np.vstack(pool.map(one, jobs))
    print(f"## Standard errors against actual errors ({len(jobs)} floors, {len(rows)} landmarks)\n")
    print("| part | reported median m | actual median m | Spearman |")
    print("|---|---|---|---|")
    for name, k in (("across", 0), ("along", 2)):
        rho = spearmanr(rows[:, k], rows[:, k + 1])[0]
        print(
            f"| {name} | {np.median(rows[:, k]):.2f} | {np.median(rows[:, k + 1]):.2f} | {rho:.2f} |"
        )
    for name, k in (("across", 0), ("along", 2)):
        print(f"\n| reported {name} m | landmarks | actual median m | actual p90 m |")
        print("|---|---|---|---|")
        edges = BANDS[name]
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = (rows[:, k] >= lo) & (rows[:, k] < hi)
            if m.any():
                act = rows[m, k + 1]
                print(
                    f"| {lo:.1f}-{hi:.1f} | {m.sum()} | {np.median(act):.2f} | {np.percentile(act, 90):.2f} |"
                )


if __name__ == "__main__":
    main()
