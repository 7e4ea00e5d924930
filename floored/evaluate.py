"""The paper's metrics (section V): how close a floor plan is to the ground truth.

- Landmark location and orientation errors of the plan's landmark estimates
  (p50, p90, max), in the document's own frame, as in the paper's Fig. 6; location
  errors also after the whole map's alignment (below), which takes out where the floor
  as a whole sits, which no structure cue can know.
- Hallway precision, recall and F-score of area (eq. 3), in the document's frame, and
  also after the whole map's alignment (below): the paper calls Table I a *shape*
  evaluation, and a shape does not change when the whole floor is shifted, but it does
  not say whether it aligned; both are reported.
- Whole-map (hallways and rooms) P/R/F after the rigid alignment, rotation and
  translation, that maximises the overlap with the truth (the paper's Table II).
- Per-room IoU (document frame) and the share of rooms whose shape label is right.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry.base import BaseGeometry

from floored.alignment import best_rigid_alignment
from floored.errors import InputError
from floored.geometry import (
    intersection_area,
    map_area,
    map_hallway_area,
    ring_polygon,
    room_polygon,
    truth_area,
    truth_hallway_area,
)
from floored.model import Document, FloorMap, Truth


@dataclass
class ErrorStats:
    """Summary of a list of errors."""

    n: int
    p50: float
    p90: float
    max: float

    @classmethod
    def of(cls, values: np.ndarray) -> ErrorStats:
        """Percentiles of ``values`` (NaN when there are none)."""
        if len(values) == 0:
            return cls(0, float("nan"), float("nan"), float("nan"))
        return cls(
            len(values),
            float(np.percentile(values, 50)),
            float(np.percentile(values, 90)),
            float(np.max(values)),
        )


@dataclass
class AreaScore:
    """Precision, recall and F-score of a reconstructed area against the truth (eq. 3)."""

    precision: float
    recall: float
    f_score: float

    @classmethod
    def of(cls, built: BaseGeometry, truth: BaseGeometry) -> AreaScore:
        """Score ``built`` against ``truth``; zero where either is empty."""
        overlap = intersection_area(built, truth) if not built.is_empty else 0.0
        p = overlap / built.area if built.area > 0 else 0.0
        r = overlap / truth.area if truth.area > 0 else 0.0
        f = 2 * p * r / (p + r) if p + r > 0 else 0.0
        return cls(p, r, f)


@dataclass
class Evaluation:
    """Every metric of one plan against one truth."""

    location_error_m: ErrorStats
    location_error_aligned_m: ErrorStats
    orientation_error_deg: ErrorStats
    hallway: AreaScore
    whole_map: AreaScore
    hallway_aligned: AreaScore
    alignment: dict[str, float]
    room_iou: dict[str, float] = field(default_factory=dict)
    room_shape_accuracy: float = float("nan")
    location_errors: list[float] = field(default_factory=list)
    orientation_errors: list[float] = field(default_factory=list)
    missing_landmarks: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dictionary (NaN becomes None)."""
        return _json_ready(asdict(self))


def _json_ready(value: object) -> object:
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_ready(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def angle_difference_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Smallest difference between wall orientations modulo 180 degrees, in degrees."""
    d = np.mod(np.asarray(a) - np.asarray(b), np.pi)
    return np.degrees(np.minimum(d, np.pi - d))


def evaluate_map(floor_map: FloorMap, truth: Truth, doc: Document | None = None) -> Evaluation:
    """Compare ``floor_map`` with ``truth``; ``doc`` is unused but kept for symmetry."""
    del doc
    estimates = {e.id: e for e in floor_map.landmarks}
    loc, ori, missing = [], [], []
    for t in truth.landmarks:
        e = estimates.get(t.id)
        if e is None:
            missing.append(t.id)
            continue
        loc.append(float(np.hypot(e.x - t.x, e.y - t.y)))
        ori.append(float(angle_difference_deg(e.phi, t.phi)))
    loc_a, ori_a = np.array(loc), np.array(ori)

    built_hall, true_hall = map_hallway_area(floor_map), truth_hallway_area(truth)
    built_all, true_all = map_area(floor_map), truth_area(truth)
    align = best_rigid_alignment(built_all, true_all)

    def moved(geom: BaseGeometry) -> BaseGeometry:
        return aligned_geometry(geom, align)

    aligned = moved(built_all)

    rooms = {r.id: r for r in floor_map.rooms}
    iou: dict[str, float] = {}
    right = 0
    for tr in truth.rooms:
        r = rooms.get(tr.id)
        if r is None:
            iou[tr.id] = 0.0
            continue
        a, b = room_polygon(r), ring_polygon(tr.polygon)
        u = a.union(b).area
        iou[tr.id] = intersection_area(a, b) / u if u > 0 else 0.0
        right += int(tr.shape is not None and r.shape == tr.shape)
    return Evaluation(
        location_error_m=ErrorStats.of(loc_a),
        location_error_aligned_m=ErrorStats.of(_aligned_errors(floor_map, truth, moved)),
        orientation_error_deg=ErrorStats.of(ori_a),
        hallway=AreaScore.of(built_hall, true_hall),
        whole_map=AreaScore.of(aligned, true_all),
        hallway_aligned=AreaScore.of(moved(built_hall), true_hall),
        alignment=align,
        room_iou=iou,
        room_shape_accuracy=right / len(truth.rooms) if truth.rooms else float("nan"),
        location_errors=loc,
        orientation_errors=ori,
        missing_landmarks=missing,
    )


def aligned_geometry(geom: BaseGeometry, align: dict[str, float]) -> BaseGeometry:
    """``geom`` turned and moved by an alignment. Turning valid polygons whose parts
    nearly touch can make them overlap by a rounding error, and GEOS then measures
    intersections larger than either area (a recall of 101%): the result is repaired,
    by structure (parts unioned, holes subtracted): the default "linework" repair can
    turn a part that grazes another's hole inside out and lose hundreds of square metres
    (seen on a simulated office: 4415 m2 of plan measured as 3745 m2)."""
    turned = affinity.rotate(geom, align["rotation_deg"], origin=(align["cx"], align["cy"]))
    shifted = affinity.translate(turned, align["dx"], align["dy"])
    if shifted.is_valid:
        return shifted
    try:
        return shapely.make_valid(shifted, method="structure")
    except shapely.errors.GEOSException:  # GEOS could not node it (seen on one plan)
        return shifted.buffer(0)


def _aligned_errors(floor_map: FloorMap, truth: Truth, moved) -> np.ndarray:  # noqa: ANN001
    """Landmark location errors after the whole map's alignment."""
    from shapely.geometry import MultiPoint

    est = {e.id: (e.x, e.y) for e in floor_map.landmarks}
    pairs = [(est[t.id], (t.x, t.y)) for t in truth.landmarks if t.id in est]
    if not pairs:
        return np.zeros(0)
    pts = np.asarray(moved(MultiPoint([p for p, _ in pairs])).geoms)
    moved_xy = np.array([[g.x, g.y] for g in pts])
    true_xy = np.array([t for _, t in pairs])
    return np.hypot(*(moved_xy - true_xy).T)


def require_truth(doc: Document, truth_doc: Document | None, file: str) -> Truth:
    """The truth to compare with: TRUTH's when given, else the document's own."""
    truth = truth_doc.truth if truth_doc is not None else doc.truth
    if truth is None:
        where = "truth" if truth_doc is None else None
        raise InputError(
            "no ground truth to compare with (give --truth FILE)", file=file, where=where
        )
    return truth
