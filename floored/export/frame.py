"""The pixel grid of a raster export: which metres each pixel covers, and its limits.

Row 0 is the top (largest y), column 0 the left (smallest x); pixel (col, row) covers
x in [x0 + col*res, x0 + (col+1)*res) and y in (ytop - (row+1)*res, ytop - row*res].
The world file and the ROS map YAML are both written from this one definition.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from floored.errors import InputError

MAX_PIXELS = 100_000_000
"""Refuse rasters above 100 megapixels: 400 MB of RGBA before any encoding."""
MAX_SIDE = 32_767
"""QPainter's raster engine works in 16-bit coordinates; no side may exceed this."""


@dataclass(frozen=True)
class Frame:
    """A raster of ``width`` x ``height`` pixels of ``res`` metres whose top left corner
    is at (``x0``, ``ytop``)."""

    x0: float
    ytop: float
    res: float
    width: int
    height: int

    @property
    def ybottom(self) -> float:
        """The y of the raster's lower edge (ROS map origin's y)."""
        return self.ytop - self.height * self.res

    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """Continuous pixel coordinates (0, 0 = top left corner of the raster)."""
        return ((x - self.x0) / self.res, (self.ytop - y) / self.res)

    def pixel_center(self, col: int, row: int) -> tuple[float, float]:
        """The metres at the centre of pixel (col, row)."""
        return (self.x0 + (col + 0.5) * self.res, self.ytop - (row + 0.5) * self.res)

    def world_file(self) -> str:
        """An ESRI world file (.pgw): pixel size, rotations, centre of the top left pixel."""
        cx, cy = self.pixel_center(0, 0)
        values = (self.res, 0.0, 0.0, -self.res, cx, cy)
        return "".join(f"{v:.10g}\n" for v in values)


def make_frame(
    bounds: tuple[float, float, float, float] | None,
    res: float,
    margin: float,
    min_width_px: int = 1,
) -> Frame:
    """The frame covering ``bounds`` plus ``margin`` metres on every side at ``res`` m/px.

    The frame is widened symmetrically to ``min_width_px`` (room for a plan's legend).
    Raises InputError for a bad resolution or margin, or a raster too large to make.
    """
    if not (isinstance(res, int | float) and math.isfinite(res) and res > 0):
        raise InputError(f"resolution must be a positive number of metres per pixel, not {res}")
    if not (isinstance(margin, int | float) and math.isfinite(margin) and margin >= 0):
        raise InputError(f"margin must be a number of metres >= 0, not {margin}")
    xmin, ymin, xmax, ymax = bounds if bounds is not None else (0.0, 0.0, 0.0, 0.0)
    xmin, ymin, xmax, ymax = xmin - margin, ymin - margin, xmax + margin, ymax + margin
    width = max(1, math.ceil((xmax - xmin) / res - 1e-9))
    height = max(1, math.ceil((ymax - ymin) / res - 1e-9))
    check_size(width, height, res)
    if width < min_width_px:
        xmin -= (min_width_px - width) * res / 2
        width = min_width_px
    return Frame(x0=xmin, ytop=ymax, res=float(res), width=width, height=height)


def check_size(width: int, height: int, res: float) -> None:
    """Raise InputError when a raster of this size is too large to make."""
    if width * height > MAX_PIXELS or max(width, height) > MAX_SIDE:
        raise InputError(
            f"the raster would be {width} x {height} pixels at {res:g} m/pixel "
            f"(at most {MAX_PIXELS // 1_000_000} megapixels and {MAX_SIDE} pixels a side); "
            "raise --resolution"
        )
