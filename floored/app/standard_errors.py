"""The solve's standard errors as short texts for the editor (the status bar and the
attributes dock): how sure the plan is of a selected wall or door."""

from __future__ import annotations

from typing import Any

from floored.model import FloorMap


def _errors(fmap: FloorMap | None) -> dict[str, Any]:
    adj = fmap.extra.get("adjustment") if fmap is not None else None
    se = adj.get("standard_errors") if isinstance(adj, dict) else None
    return se if isinstance(se, dict) else {}


def wall_error_text(fmap: FloorMap | None, wall_id: str) -> str:
    """e.g. "±0.17 m" for a hallway wall the solve placed, "" otherwise."""
    entry = _errors(fmap).get("walls", {}).get(wall_id)
    try:
        return f"±{float(entry['across_m']):.2f} m"
    except (KeyError, TypeError, ValueError):
        return ""


def landmark_error_text(fmap: FloorMap | None, landmark_id: str) -> str:
    """e.g. "±0.13 m across its wall, ±0.37 m along" for a solved landmark, "" otherwise."""
    entry = _errors(fmap).get("landmarks", {}).get(landmark_id)
    try:
        across, along = float(entry["across_m"]), float(entry["along_m"])
    except (KeyError, TypeError, ValueError):
        return ""
    return f"±{across:.2f} m across its wall, ±{along:.2f} m along"
