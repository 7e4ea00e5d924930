"""The printed sheet of a DXF plan: paper size, plot scale 1:N, and where the map sits.

Headless (no ezdxf), so that the drawing walk can size its text from the scale before
any backend runs. Paper coordinates are millimetres from the sheet's lower left corner;
the map is centred in the sheet's drawing area, above the title block's band.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from floored.errors import InputError

SHEETS_MM: dict[str, tuple[float, float]] = {
    "A3": (420.0, 297.0),
    "A2": (594.0, 420.0),
    "A1": (841.0, 594.0),
    "A0": (1189.0, 841.0),
}
"""ISO sheets, landscape, smallest first."""
AUTO_SHEETS = ("A3", "A2", "A1")
"""The sheets an automatic scale chooses among (A0 only when a scale is asked for)."""
SCALES = (100, 200, 500, 1000, 2000, 5000, 10000)
"""Scale denominators, finest first (1:100 and 1:200 are the usual floor plan scales)."""
MARGIN_MM = 10.0
"""The sheet's unprinted border on every side."""
TITLE_MM = 40.0
"""The band at the bottom of the drawing area that the title block takes."""
PAD_MM = 5.0
"""The least room left between the map and the frame or the title band."""
MAX_DENOMINATOR = 100_000
TAG_MM = 2.5
"""Room tag text height on paper (ISO 3098 / ISO 128 lettering, the usual annotation)."""
TITLE_TEXT_MM = 3.5
"""Title text height on paper (the next ISO lettering size)."""


@dataclass(frozen=True)
class Sheet:
    """A ``width_mm`` x ``height_mm`` sheet at 1:``denominator`` on which model point
    ``origin`` (metres) prints at the sheet's lower left corner."""

    name: str
    width_mm: float
    height_mm: float
    denominator: int
    origin: tuple[float, float] = (0.0, 0.0)

    @property
    def scale(self) -> float:
        """Paper metres per model metre, e.g. 0.01 at 1:100."""
        return 1.0 / self.denominator

    @property
    def m_per_mm(self) -> float:
        """Model metres per millimetre of paper (0.1 at 1:100)."""
        return self.denominator / 1000.0

    def to_model(self, x_mm: float, y_mm: float) -> tuple[float, float]:
        """The model point (metres) that prints at (``x_mm``, ``y_mm``) on the sheet."""
        k = self.m_per_mm
        return (self.origin[0] + x_mm * k, self.origin[1] + y_mm * k)

    def drawing_area_mm(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) of the map's area: inside the margins, above the title band."""
        return (
            MARGIN_MM,
            MARGIN_MM + TITLE_MM,
            self.width_mm - MARGIN_MM,
            self.height_mm - MARGIN_MM,
        )


def parse_scale(text: str | int | None) -> int | None:
    """``1:N`` (or ``N``) as the denominator N; None or ``auto`` for the automatic scale.

    Raises InputError for anything but a whole N from 1 to 100,000.
    """
    if text is None or (isinstance(text, str) and text.strip().lower() in ("", "auto")):
        return None
    match = re.fullmatch(r"\s*(?:1\s*:\s*)?(\d{1,7})\s*", str(text))
    n = int(match.group(1)) if match else 0
    if not 1 <= n <= MAX_DENOMINATOR:
        raise InputError(
            f"scale {text!r}: expected 1:N with N a whole number from 1 to {MAX_DENOMINATOR:,} "
            "(e.g. 1:100)"
        )
    return n


def _fits(width_m: float, height_m: float, size: tuple[float, float], n: int) -> bool:
    w, h = size
    room_w = (w - 2 * MARGIN_MM - 2 * PAD_MM) * 1e-3
    room_h = (h - 2 * MARGIN_MM - TITLE_MM - 2 * PAD_MM) * 1e-3
    return width_m / n <= room_w and height_m / n <= room_h


def _size(name: str, portrait: bool) -> tuple[float, float]:
    w, h = SHEETS_MM[name]
    return (h, w) if portrait else (w, h)


def choose_sheet(width_m: float, height_m: float, denominator: int | None = None) -> Sheet:
    """The sheet for a ``width_m`` x ``height_m`` map, landscape or portrait like the map.

    Without ``denominator``: the finest of :data:`SCALES` at which the map fits A3, A2 or
    A1, on the smallest such sheet (beyond 1:10,000 on A1, the next power of ten that
    fits). With it: the smallest of A3 to A0 that holds the map at 1:``denominator``,
    else InputError naming the finest standard scale that would fit.
    """
    portrait = height_m > width_m
    if denominator is not None:
        for name in SHEETS_MM:
            if _fits(width_m, height_m, _size(name, portrait), denominator):
                return Sheet(name, *_size(name, portrait), denominator)
        finest = choose_sheet(width_m, height_m).denominator
        raise InputError(
            f"scale 1:{denominator}: the {width_m:.0f} m x {height_m:.0f} m plan does not fit "
            f"an A0 sheet; use 1:{finest} or coarser (a larger N)"
        )
    for n in SCALES:
        for name in AUTO_SHEETS:
            if _fits(width_m, height_m, _size(name, portrait), n):
                return Sheet(name, *_size(name, portrait), n)
    w, h = _size("A1", portrait)
    need = max(
        width_m / ((w - 2 * MARGIN_MM - 2 * PAD_MM) * 1e-3),
        height_m / ((h - 2 * MARGIN_MM - TITLE_MM - 2 * PAD_MM) * 1e-3),
    )
    return Sheet("A1", w, h, int(10 ** math.ceil(math.log10(need))))


def place_sheet(bounds: tuple[float, float, float, float] | None, denominator: int | None) -> Sheet:
    """The sheet for a map of ``bounds``, with the map centred in its drawing area."""
    xmin, ymin, xmax, ymax = bounds if bounds is not None else (0.0, 0.0, 1.0, 1.0)
    width, height = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
    sheet = choose_sheet(width, height, denominator)
    x0, y0, x1, y1 = sheet.drawing_area_mm()
    k = sheet.m_per_mm
    origin = ((xmin + xmax) / 2 - (x0 + x1) / 2 * k, (ymin + ymax) / 2 - (y0 + y1) / 2 * k)
    return Sheet(sheet.name, sheet.width_mm, sheet.height_mm, sheet.denominator, origin)
