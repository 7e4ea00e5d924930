"""Where the landmark error is: the frame, along the walls, or across them.

Run: ``python bench/error_budget.py [--seeds 5] [--buildings office,lab]
[--noise pdr_scale_sd=0,pdr_step_sd=0]``.

For each simulated floor it splits the landmark location error (input and optimised)
into parts, each as a 90th percentile over the floor's landmarks:

- *raw*: in the document's frame, as ``bench/accuracy.py`` reports it;
- *rigid*: after the best rotation and shift of all landmarks onto the truth (Procrustes
  on the landmarks themselves, so it uses the truth: no truth-free placement can do
  better than this in the document's frame with the same shape);
- *along* and *across*: the rigid residual split along the landmark's true wall and
  across it;
- *turn*: the rigid fit's rotation (degrees), the frame's own error.

The structure cues make walls straight, parallel and square: they observe the across
part and the turn of each hallway against the others, not where along a wall a landmark
sits, nor where the whole floor sits. ``--noise`` sets simulator noise fields
(``floored/sim/noise.py``) to test which noise the remaining error comes from.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np
from floor_set import add_floor_options, floor_jobs, noise_model, parse_noise

from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.model import FloorMap, Truth
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

PARTS = ("raw", "rigid", "along", "across", "turn")


def procrustes(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, float]:
    """``p`` moved by the rotation and shift that fit it best onto ``q``; the angle."""
    pc, qc = p.mean(0), q.mean(0)
    u, _, vt = np.linalg.svd((p - pc).T @ (q - qc))
    r = (u @ vt).T
    if np.linalg.det(r) < 0:
        vt[-1] *= -1
        r = (u @ vt).T
    return (p - pc) @ r.T + qc, float(np.degrees(np.arctan2(r[1, 0], r[0, 0])))


def budget(plan: FloorMap, truth: Truth) -> dict[str, float]:
    """The error parts of one plan's landmarks (see the module docstring)."""
    true = {t.id: t for t in truth.landmarks}
    est = [e for e in plan.landmarks if e.id in true]
    p = np.array([[e.x, e.y] for e in est])
    q = np.array([[true[e.id].x, true[e.id].y] for e in est])
    phi = np.array([true[e.id].phi for e in est])
    fitted, turn = procrustes(p, q)
    d = fitted - q
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    along = np.abs((d * u).sum(axis=1))
    across = np.abs(d[:, 1] * u[:, 0] - d[:, 0] * u[:, 1])

    def p90(x: np.ndarray) -> float:
        return float(np.percentile(x, 90))

    return {
        "raw": p90(np.hypot(*(p - q).T)),
        "rigid": p90(np.hypot(*d.T)),
        "along": p90(along),
        "across": p90(across),
        "turn": abs(turn),
    }


def one(job: tuple[str, int, int, dict[str, float]]) -> tuple[str, int, dict, dict]:
    """Simulate, optimise and split the errors of one floor."""
    building, seed, particles, noise = job
    model = noise_model(noise)
    doc = parse_document(simulate(BUILDINGS[building](), seed, particles, model))
    before = budget(build_uncorrected_map(doc), doc.truth)
    optimize(doc, Registry.discover())
    return building, seed, before, budget(doc.map, doc.truth)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_floor_options(ap)
    ap.add_argument("--noise", default="", help="simulator noise fields, e.g. pdr_scale_sd=0")
    args = ap.parse_args()
    jobs = floor_jobs(args, parse_noise(args.noise))
    with Pool(args.workers) as pool:
        rows = sorted(pool.map(one, jobs), key=lambda r: (list(BUILDINGS).index(r[0]), r[1]))
    title = f"noise {args.noise}" if args.noise else "default noise"
    print(f"## Landmark error budget, p90 m (turn: degrees), {title}\n")
    head = " | ".join(f"{k} in | {k} opt" for k in PARTS)
    print(f"| building | {head} |")
    print("|---|" + "---|" * (2 * len(PARTS)))
    for b in dict.fromkeys(r[0] for r in rows):
        mine = [r for r in rows if r[0] == b]
        cells = []
        for k in PARTS:
            cells.append(f"{np.mean([r[2][k] for r in mine]):.2f}")
            cells.append(f"{np.mean([r[3][k] for r in mine]):.2f}")
        print(f"| {b} | " + " | ".join(cells) + " |")
    cells = []
    for k in PARTS:
        cells += [
            f"{np.mean([r[2][k] for r in rows]):.2f}",
            f"{np.mean([r[3][k] for r in rows]):.2f}",
        ]
    print("| **mean** | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
