"""The rigid alignment (rotation and translation) that best overlays a map on its truth.

The paper (section V-C) overlays the constructed map "onto the ground truth to achieve
the maximum overlap by rotation and translation" without saying how. Choice: for each
rotation in a grid, rasterise both areas at ``RESOLUTION`` and find the translation of
largest overlap by FFT cross-correlation (exact on the grid, every shift at once); then
refine the best rotation on a finer grid. Rotation is about the map's centroid. The
search window (``MAX_ROTATION_DEG``, ``MAX_SHIFT_M``) is wide enough for the drift of
a crowdsourced map but keeps a symmetric building from snapping onto a wrong wing.

The raster has at most ``MAX_PIXELS`` pixels: a floor larger than about 200 x 200 m
is rasterised coarser (see :func:`raster_resolution`), so that memory and time stay
bounded by the extent limit (``floored.io.limits``); the exact pattern search after
the raster keeps the result below the raster's resolution either way.
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy import fft as sfft
from scipy.fft import next_fast_len
from shapely import affinity
from shapely.geometry.base import BaseGeometry

from floored.geometry import intersection_area, polygon_parts

RESOLUTION = 0.1
MAX_ROTATION_DEG = 6.0
COARSE_STEP_DEG = 0.5
FINE_STEP_DEG = 0.1
MAX_SHIFT_M = 5.0
FFT_WORKERS = -1
"""scipy.fft's threads: every core (the FFTs are most of a large floor's evaluation)."""
MAX_PIXELS = 4_000_000
"""Pixels of the alignment raster at most: 16 MB per mask, about 35 FFTs each."""


def raster_resolution(width_m: float, height_m: float) -> float:
    """Metres per pixel for a raster of this size: ``RESOLUTION``, or coarser so that
    it has at most ``MAX_PIXELS`` pixels."""
    need = float(np.sqrt(max(width_m, 0.0) * max(height_m, 0.0) / MAX_PIXELS))
    return max(RESOLUTION, need * 1.001)


def rasterise(
    geom: BaseGeometry,
    x0: float,
    y0: float,
    shape: tuple[int, int],
    resolution: float = RESOLUTION,
) -> np.ndarray:
    """A 0/1 float mask of ``geom`` on a grid with lower-left corner (x0, y0); single
    precision, which halves the FFTs' time and memory and counts overlaps of millions
    of pixels to well under one pixel."""
    mask = np.zeros(shape, dtype=np.uint8)
    for poly in polygon_parts(geom):
        rings = [poly.exterior, *poly.interiors]
        for k, ring in enumerate(rings):
            pts = (np.asarray(ring.coords) - (x0, y0)) / resolution
            pts = np.round(pts * 16).astype(np.int32)  # 4 bits of sub-pixel precision
            cv2.fillPoly(mask, [pts], 0 if k else 1, lineType=cv2.LINE_8, shift=4)
    return mask.astype(np.float32)


def _best_shift(built: np.ndarray, truth_fft: np.ndarray, max_px: int) -> tuple[float, int, int]:
    """Overlap (in pixels) and shift (rows, cols) of the best translation of ``built``."""
    corr = sfft.irfft2(
        truth_fft * np.conj(sfft.rfft2(built, workers=FFT_WORKERS)),
        s=built.shape,
        workers=FFT_WORKERS,
    )
    rows, cols = built.shape
    dy = np.fft.fftfreq(rows, 1 / rows).astype(int)
    dx = np.fft.fftfreq(cols, 1 / cols).astype(int)
    window = (np.abs(dy)[:, None] <= max_px) & (np.abs(dx)[None, :] <= max_px)
    corr = np.where(window, corr, -np.inf)
    i, j = np.unravel_index(int(np.argmax(corr)), corr.shape)
    return float(corr[i, j]), int(dy[i]), int(dx[j])


def best_rigid_alignment(built: BaseGeometry, truth: BaseGeometry) -> dict[str, float]:
    """Rotation (degrees, about the centroid cx, cy) then shift (dx, dy) of largest overlap."""
    if built.is_empty or truth.is_empty:
        return {"rotation_deg": 0.0, "cx": 0.0, "cy": 0.0, "dx": 0.0, "dy": 0.0}
    c = built.centroid
    cx, cy = float(c.x), float(c.y)
    pad = MAX_SHIFT_M + 1.0  # zero margin so that no shift in the window wraps around
    minx, miny, maxx, maxy = truth.union(built).bounds
    x0, y0 = minx - pad, miny - pad
    res = raster_resolution(maxx - x0 + pad, maxy - y0 + pad)
    # Padded to sizes whose FFT is fast (small prime factors): a raster side with a
    # large prime factor made the FFTs several times slower. More zero margin changes
    # no overlap.
    shape = (
        next_fast_len(int(np.ceil((maxy - y0 + pad) / res)), real=True),
        next_fast_len(int(np.ceil((maxx - x0 + pad) / res)), real=True),
    )
    truth_fft = sfft.rfft2(rasterise(truth, x0, y0, shape, res), workers=FFT_WORKERS)
    max_px = max(1, int(MAX_SHIFT_M / res))

    def score(angle: float) -> tuple[float, int, int]:
        rotated = affinity.rotate(built, angle, origin=(cx, cy))
        return _best_shift(rasterise(rotated, x0, y0, shape, res), truth_fft, max_px)

    coarse = np.arange(-MAX_ROTATION_DEG, MAX_ROTATION_DEG + 1e-9, COARSE_STEP_DEG)
    best = max(((score(a), a) for a in coarse), key=lambda s: s[0][0])
    fine = best[1] + np.arange(-COARSE_STEP_DEG, COARSE_STEP_DEG + 1e-9, FINE_STEP_DEG)
    (_, dy, dx), angle = max(((score(a), a) for a in fine), key=lambda s: s[0][0])
    start = max(
        [(0.0, 0.0, 0.0), (float(angle), dx * res, dy * res)],
        key=lambda p: _overlap(built, truth, cx, cy, p),
    )
    angle, sx, sy = _refine(built, truth, cx, cy, start, res / 2)
    return {"rotation_deg": angle, "cx": cx, "cy": cy, "dx": sx, "dy": sy}


def _overlap(
    built: BaseGeometry, truth: BaseGeometry, cx: float, cy: float, pose: tuple[float, float, float]
) -> float:
    """Exact overlap area of ``built`` turned and moved by ``pose`` with ``truth``."""
    moved = affinity.translate(affinity.rotate(built, pose[0], origin=(cx, cy)), pose[1], pose[2])
    return intersection_area(moved, truth)


def _refine(
    built: BaseGeometry,
    truth: BaseGeometry,
    cx: float,
    cy: float,
    pose: tuple[float, float, float],
    step_m: float = RESOLUTION / 2,
) -> tuple[float, float, float]:
    """Pattern search on the exact overlap, below the raster's resolution."""
    best = _overlap(built, truth, cx, cy, pose)
    steps = [FINE_STEP_DEG, step_m, step_m]
    for _ in range(5):
        improved = True
        while improved:
            improved = False
            for axis in range(3):
                for sign in (-1.0, 1.0):
                    trial = list(pose)
                    trial[axis] += sign * steps[axis]
                    value = _overlap(built, truth, cx, cy, tuple(trial))
                    if value > best + 1e-9:
                        best, pose, improved = value, tuple(trial), True
        steps = [s / 2 for s in steps]
    return float(pose[0]), float(pose[1]), float(pose[2])
