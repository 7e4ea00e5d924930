"""Small valid documents built in code, so every test states its data."""

from __future__ import annotations

from typing import Any

import numpy as np


def make_doc_dict(n_samples: int = 20, seed: int = 0) -> dict[str, Any]:
    """A small valid floor: one 20 m hallway along y=0 (walls at y=+-1.2), one room
    above it entered by door L1, a poster L2 on the lower wall, and the truth."""
    rng = np.random.default_rng(seed)

    def samples(x: float, y: float, phi: float) -> dict[str, list[float]]:
        return {
            "x": (x + rng.normal(0, 0.3, n_samples)).round(4).tolist(),
            "y": (y + rng.normal(0, 0.3, n_samples)).round(4).tolist(),
            "phi": (phi + rng.normal(0, 0.03, n_samples)).round(5).tolist(),
            "wl": np.full(n_samples, 1.0).tolist(),
            "wr": np.full(n_samples, 1.5).tolist(),
            "weight": rng.uniform(0.5, 1.0, n_samples).round(4).tolist(),
        }

    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": "tiny",
        "landmarks": [
            {"id": "L1", "kind": "door", "room": "R1", "samples": samples(5.0, 1.2, 0.0)},
            {"id": "L2", "kind": "poster", "samples": samples(12.0, -1.2, 0.0)},
        ],
        "traces": [
            {"id": "T1", "kind": "hallway", "points": [[0.0, 0.1], [10.0, -0.1], [20.0, 0.0]]},
            {
                "id": "T2",
                "kind": "room",
                "room": "R1",
                "door": "L1",
                "points": [[5.0, 1.6], [8.5, 1.6], [8.5, 5.5], [3.5, 5.5], [3.5, 1.6]],
            },
        ],
        "truth": {
            "landmarks": [
                {"id": "L1", "x": 5.0, "y": 1.2, "phi": 0.0},
                {"id": "L2", "x": 12.0, "y": -1.2, "phi": 0.0},
            ],
            "hallways": [{"id": "H1", "polygon": [[0, -1.2], [20, -1.2], [20, 1.2], [0, 1.2]]}],
            "rooms": [
                {
                    "id": "R1",
                    "polygon": [[3, 1.2], [9, 1.2], [9, 6], [3, 6]],
                    "door": "L1",
                    "shape": "rectangle",
                }
            ],
        },
    }
