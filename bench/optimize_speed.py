"""How long ``floored optimize`` takes, per cue, on the lab and on a large floor.

Run: ``python bench/optimize_speed.py [--landmarks 2000] [--samples 500]``. The large
floor is a grid of straight 2.5 m hallways (every 20 m both ways) with landmarks on both
walls (each a cloud of particle samples) and a walk down every hallway; the lab is the
bundled simulated one. Prints a markdown table of seconds per cue.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from floored.io.native import load_document, parse_document
from floored.pipeline import optimize
from floored.registry import Registry

ROOT = Path(__file__).resolve().parent.parent


def grid_floor(n_landmarks: int, n_samples: int, seed: int = 0) -> dict:
    """A grid of hallways holding about ``n_landmarks`` landmarks, with its truth: the
    hallways (2.5 m wide, one along every walk, over the walk's length) and each
    landmark's place before the noise (``bench/scale.py`` evaluates it)."""
    rng = np.random.default_rng(seed)
    spacing, half, step = 20.0, 1.25, 4.0
    per_hallway = 2 * int(spacing * 5 / step)  # both walls of a 100 m hallway
    n_lines = max(2, int(np.ceil(n_landmarks / per_hallway / 2)))
    length = spacing * n_lines
    landmarks, traces, truth_landmarks, hallways = [], [], [], []
    for axis in (0, 1):
        for k in range(n_lines):
            c = k * spacing
            lo, hi = -half, length - 2.0 + half  # the walk's first and last steps
            ring = [[lo, c - half], [hi, c - half], [hi, c + half], [lo, c + half]]
            hallways.append(
                {"id": f"H{axis}-{k}", "polygon": [r[::-1] for r in ring] if axis else ring}
            )
            pts = np.array([[s, c] if axis == 0 else [c, s] for s in np.arange(0, length, 2.0)])
            traces.append(
                {
                    "id": f"T{axis}-{k}",
                    "kind": "hallway",
                    "points": (pts + rng.normal(0, 0.1, pts.shape)).tolist(),
                }
            )
            for s in np.arange(step / 2, length, step):
                for side in (-half, half):
                    if len(landmarks) >= n_landmarks:
                        break
                    x, y = (s, c + side) if axis == 0 else (c + side, s)
                    phi = 0.0 if axis == 0 else np.pi / 2
                    truth_landmarks.append(
                        {"id": f"L{len(landmarks)}", "x": float(x), "y": float(y), "phi": phi}
                    )
                    landmarks.append(
                        {
                            "id": f"L{len(landmarks)}",
                            "kind": "poster",
                            "samples": {
                                "x": (x + rng.normal(0, 0.4, n_samples)).tolist(),
                                "y": (y + rng.normal(0, 0.4, n_samples)).tolist(),
                                "phi": (phi + rng.normal(0, 0.04, n_samples)).tolist(),
                                "wl": np.full(n_samples, 2.0).tolist(),
                                "wr": np.full(n_samples, 2.0).tolist(),
                                "weight": rng.uniform(0.5, 1, n_samples).tolist(),
                            },
                        }
                    )
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": "grid",
        "landmarks": landmarks,
        "traces": traces,
        "truth": {"landmarks": truth_landmarks, "hallways": hallways, "rooms": []},
    }


def timed(doc, registry: Registry) -> tuple[dict[str, float], float]:  # noqa: ANN001
    start = time.perf_counter()
    report = optimize(doc, registry)
    total = time.perf_counter() - start
    return {r.cue_id: r.seconds for r in report.runs}, total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--landmarks", type=int, default=2000)
    parser.add_argument("--samples", type=int, default=500)
    args = parser.parse_args()
    registry = Registry.discover()
    floors = {"lab (bundled, 24 x 500)": load_document(ROOT / "resources/lab.floored.json")}
    big = parse_document(grid_floor(args.landmarks, args.samples))
    floors[f"grid ({len(big.landmarks)} x {args.samples})"] = big
    cues = [r.id for r in registry.loaded()]
    print("| floor | " + " | ".join(cues) + " | total |")
    print("|---|" + "---|" * (len(cues) + 1))
    for name, doc in floors.items():
        per_cue, total = timed(doc, registry)
        cells = " | ".join(f"{per_cue.get(c, 0.0):.2f} s" for c in cues)
        print(f"| {name} | {cells} | {total:.2f} s |")


if __name__ == "__main__":
    main()
