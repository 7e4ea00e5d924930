"""How long loading and saving a large document takes (issue: 2,000 landmarks x 500 samples).

Run: ``python bench/io_speed.py [--landmarks N] [--samples M]``. Prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from floored.io.native import load_document, save_document


def synthetic_document(n_landmarks: int, n_samples: int, seed: int = 0) -> dict:
    """A valid document with realistic-looking float samples (4 decimals, as simulated)."""
    rng = np.random.default_rng(seed)
    landmarks = []
    for i in range(n_landmarks):
        cx, cy = rng.uniform(0, 500, 2)
        landmarks.append(
            {
                "id": f"L{i}",
                "kind": "poster",
                "samples": {
                    "x": (cx + rng.normal(0, 1, n_samples)).round(4).tolist(),
                    "y": (cy + rng.normal(0, 1, n_samples)).round(4).tolist(),
                    "phi": rng.uniform(0, np.pi, n_samples).round(4).tolist(),
                    "wl": rng.uniform(0, 3, n_samples).round(4).tolist(),
                    "wr": rng.uniform(0, 3, n_samples).round(4).tolist(),
                    "weight": rng.uniform(0, 1, n_samples).round(6).tolist(),
                },
            }
        )
    return {"format": "floored", "version": 1, "units": "m", "landmarks": landmarks, "traces": []}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--landmarks", type=int, default=2000)
    parser.add_argument("--samples", type=int, default=500)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "big.floored.json"
        src.write_text(json.dumps(synthetic_document(args.landmarks, args.samples)))
        t0 = time.perf_counter()
        doc = load_document(src)
        t1 = time.perf_counter()
        out = Path(tmp) / "saved.floored.json"
        save_document(doc, out)
        t2 = time.perf_counter()
        size = src.stat().st_size / 1e6
        saved = out.stat().st_size / 1e6
    print(
        f"| document | file size | load | save (atomic) |\n|---|---|---|---|\n"
        f"| {args.landmarks} landmarks x {args.samples} samples | {size:.0f} MB read, "
        f"{saved:.0f} MB written | {t1 - t0:.2f} s | {t2 - t1:.2f} s |"
    )


if __name__ == "__main__":
    main()
