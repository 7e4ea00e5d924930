"""Simulated crowdsourced inputs: truth buildings, walks, PDR and the landmark particle filter.

``simulate(truth_doc, seed)`` turns any FORMAT.md truth document into a raw input
document; ``office_truth()`` and ``lab_truth()`` are the paper's two buildings, and
``BUILDINGS`` names every built-in floor. These are imported lazily so that ``python -m
floored.sim.buildings`` runs cleanly.
"""

from __future__ import annotations

import importlib
from typing import Any

from floored.sim.noise import NoiseModel
from floored.sim.simulate import simulate

__all__ = ["BUILDINGS", "NoiseModel", "lab_truth", "office_truth", "simulate"]


def __getattr__(name: str) -> Any:
    """Import the building constructors on first use."""
    if name in ("BUILDINGS", "lab_truth", "office_truth"):
        return getattr(importlib.import_module("floored.sim.buildings"), name)
    raise AttributeError(f"module 'floored.sim' has no attribute {name!r}")
