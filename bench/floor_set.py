"""The simulated floors the accuracy studies run on: every building, seeds 1..N, at a
particle count, spread over worker processes, the simulator's noise model as asked
for, the floor written the way another generator might (``floored.sim.rewrite``), and
what makes an optimised floor worse than its input. Shared by
``bench/accuracy.py``, ``bench/error_budget.py``, ``bench/frame_estimators.py``,
``bench/robustness.py`` and ``bench/trust.py``."""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

from floored.evaluate import Evaluation
from floored.sim.buildings import BUILDINGS
from floored.sim.noise import NoiseModel

ROUGH_FIELDS = (
    "pdr_scale_sd",
    "pdr_step_sd",
    "gyro_bias_sd",
    "gyro_bias_walk_sd",
    "gyro_white_sd",
    "gyro_scale_sd",
    "turn_error_sd",
    "turn_outlier_sd",
    "swing_amp",
    "sight_pos_sd",
    "sight_pos_sd_per_m",
    "sight_phi_sd",
    "sight_wall_rel_sd",
    "sight_wall_abs_sd",
)
"""The phone's and the sightings' errors (not the filter's own assumptions about them):
what ``--rough K`` multiplies, to see floors whose noise is not the one the defaults
were measured on."""


def add_floor_options(parser: argparse.ArgumentParser, workers: bool = True) -> None:
    """``--seeds``, ``--particles``, ``--buildings`` (and ``--workers``)."""
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--particles", type=int, default=500)
    parser.add_argument("--buildings", default=",".join(BUILDINGS))
    if workers:
        parser.add_argument("--workers", type=int, default=2)


def floor_jobs(args: argparse.Namespace, *extra: object) -> list[tuple]:
    """(building, seed, particles, *extra) for every building and seed asked for."""
    return [
        (b, s, args.particles, *extra)
        for b in args.buildings.split(",")
        for s in range(1, args.seeds + 1)
    ]


def add_writing_options(parser: argparse.ArgumentParser) -> None:
    """``--turn``, ``--shift``, ``--densify``, ``--thin``, ``--repeat``: the same floor
    written another way (:func:`rewritten`)."""
    parser.add_argument("--turn", type=float, default=0.0, help="degrees, about the origin")
    parser.add_argument("--shift", default="0,0", help="metres, after the turn: X,Y")
    parser.add_argument("--densify", type=int, default=1, help="walks written K times as often")
    parser.add_argument("--thin", type=int, default=1, help="every K-th walk point only")
    parser.add_argument("--repeat", type=int, default=1, help="each walk point K times")


def writing(args: argparse.Namespace) -> dict[str, Any]:
    """How to write each floor, from the options of :func:`add_writing_options`."""
    sx, sy = (float(v) for v in args.shift.split(","))
    return {
        "turn": args.turn,
        "shift": (sx, sy),
        "densify": args.densify,
        "thin": args.thin,
        "repeat": args.repeat,
    }


def written_as(how: dict[str, Any]) -> str:
    """The rewrites asked for, for a table's title ("" when none)."""
    plain = {"turn": 0.0, "shift": (0.0, 0.0), "densify": 1, "thin": 1, "repeat": 1}
    return ", ".join(f"{k} {v}" for k, v in how.items() if v != plain[k])


def rewritten(data: dict[str, Any], how: dict[str, Any]) -> dict[str, Any]:
    """The simulated document written as ``how`` says (``floored.sim.rewrite``); the
    document itself when nothing is asked (each rewrite copies it whole)."""
    from floored.sim import rewrite

    if not written_as(how):
        return data
    if how["turn"] or how["shift"] != (0.0, 0.0):
        data = rewrite.turned(data, how["turn"], how["shift"])
    data = rewrite.densified(data, how["densify"])
    data = rewrite.thinned(data, how["thin"])
    return rewrite.repeated(data, how["repeat"])


def parse_noise(text: str) -> dict[str, float]:
    """``a=1,b=2`` to a dict of NoiseModel fields (checked)."""
    names = {f.name for f in dataclasses.fields(NoiseModel)}
    out: dict[str, float] = {}
    for item in filter(None, text.split(",")):
        key, _, value = item.partition("=")
        if key not in names:
            raise SystemExit(f"--noise: unknown field {key!r} (see floored/sim/noise.py)")
        out[key] = float(value)
    return out


def noise_fields(text: str, rough: float = 1.0) -> dict[str, float]:
    """The NoiseModel fields to set: the ``ROUGH_FIELDS`` times ``rough``, then those
    named in ``text`` (``a=1,b=2``) as given."""
    base = NoiseModel()
    out = {k: rough * getattr(base, k) for k in ROUGH_FIELDS} if rough != 1.0 else {}
    out.update(parse_noise(text))
    return out


def noise_model(fields: dict[str, float]) -> NoiseModel:
    """The default noise model with ``fields`` set."""
    return dataclasses.replace(NoiseModel(), **fields)


SAME = {"loc": 0.005, "hall": 0.0005, "map": 0.0005}
"""Differences below these (m; shares) are the same figure at the tables' rounding."""


def worse(before: Evaluation, after: Evaluation) -> list[str]:
    """What got worse from the input (``before``) to the optimised map: landmark p90
    up, hallway F or whole-map F down, each by more than ``SAME``."""
    out = []
    a, b = before.location_error_m.p90, after.location_error_m.p90
    if b > a + SAME["loc"]:
        out.append(f"location p90 {a:.2f} -> {b:.2f} m")
    for key, name, a, b in (
        ("hall", "hallway F", before.hallway.f_score, after.hallway.f_score),
        ("map", "map F", before.whole_map.f_score, after.whole_map.f_score),
    ):
        if b < a - SAME[key]:
            out.append(f"{name} {100 * a:.1f} -> {100 * b:.1f}%")
    return out
