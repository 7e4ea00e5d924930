"""The sheet's frame and title block as a DXF block drawn in paper millimetres.

The block ``TITLE`` holds the sheet frame, the title band (name, scale and sheet, date,
"floored" and its version), a scale bar and a north arrow turned by the georef. It is
drawn in paper millimetres from the sheet's lower left corner and inserted in model
space at the plot scale (:func:`floored.export.dxf_plot.setup_plot` says why there).
"""

from __future__ import annotations

import datetime as dt
import math
import os
from collections.abc import Callable

from ezdxf import const
from ezdxf.document import Drawing
from ezdxf.enums import MTextEntityAlignment
from ezdxf.layouts import BlockLayout

from floored import __version__
from floored.export.sheet import MARGIN_MM, TAG_MM, TITLE_MM, TITLE_TEXT_MM, Sheet
from floored.export.text import display_text

TITLE_BLOCK = "TITLE"
BOX_MM = 170.0
"""Width of the title block's box at the sheet's lower right."""
SCALE_BAR_MM = 100.0
"""The longest a scale bar may be on paper; its length is a round number of metres."""
ROUND_METRES = (1, 2, 5)
TITLE_CHARS = 60
"""The most of a name the title box shows at 3.5 mm (longer ones end in an ellipsis)."""


def export_date() -> str:
    """Today (UTC) as YYYY-MM-DD, or the day of ``SOURCE_DATE_EPOCH`` when it is set, so
    that a reproducible build gets the same bytes."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    try:
        now = dt.datetime.fromtimestamp(int(epoch), dt.UTC) if epoch else dt.datetime.now(dt.UTC)
    except (ValueError, OverflowError, OSError):
        now = dt.datetime.now(dt.UTC)
    return now.date().isoformat()


def scale_bar_metres(denominator: int, max_mm: float = SCALE_BAR_MM) -> float:
    """The longest 1, 2 or 5 times a power of ten metres that is at most ``max_mm`` on paper."""
    best = 0.0
    for exp in range(-3, 8):
        for m in ROUND_METRES:
            length = m * 10.0**exp
            if length * 1000.0 / denominator <= max_mm:
                best = length
    return best


def add_title_block(
    doc: Drawing,
    sheet: Sheet,
    name: str | None,
    north: float,
    escape: Callable[[str], str],
) -> BlockLayout:
    """Define the block ``TITLE`` for ``sheet`` (origin: the sheet's lower left corner).

    ``north`` is geographic north in the plan (radians CCW from +x), ``escape`` makes a
    string MTEXT-safe (:func:`floored.export.dxf_backend.mtext_escape`).
    """
    block = doc.blocks.new(TITLE_BLOCK, base_point=(0, 0), dxfattribs={"description": "sheet"})
    w, h, m = sheet.width_mm, sheet.height_mm, MARGIN_MM
    band = m + TITLE_MM
    block.add_lwpolyline([(m, m), (w - m, m), (w - m, h - m), (m, h - m)], close=True)
    block.add_line((m, band), (w - m, band))

    def text(
        s: str,
        x: float,
        y: float,
        height: float = TAG_MM,
        where: MTextEntityAlignment = MTextEntityAlignment.MIDDLE_LEFT,
    ) -> None:
        e = block.add_mtext(escape(s), dxfattribs={"char_height": height})
        e.set_location((x, y), attachment_point=where)

    # The title box: the name in a 14 mm row, then scale and sheet, date, software.
    x0 = w - m - BOX_MM
    block.add_line((x0, m), (x0, band))
    row = (TITLE_MM - 14.0) / 3
    for y in (band - 14.0, m + 2 * row, m + row):
        block.add_line((x0, y), (w - m, y))
    title = display_text(name, TITLE_CHARS) if name else "floor plan"
    text(title, x0 + 4, band - 7.0, TITLE_TEXT_MM)
    text(f"Scale 1:{sheet.denominator}    Sheet ISO {sheet.name}", x0 + 4, m + 2.5 * row)
    text(f"Date {export_date()}", x0 + 4, m + 1.5 * row)
    text(f"floored {__version__}", x0 + 4, m + 0.5 * row)
    _scale_bar(block, sheet, m + 10.0, m + 14.0, text)
    _north_arrow(block, w - m - BOX_MM - 25.0, m + TITLE_MM / 2, north, text)
    return block


def _scale_bar(block: BlockLayout, sheet: Sheet, x: float, y: float, text: Callable) -> None:
    """Five alternating boxes over a round number of metres, labelled 0, half and all."""
    metres = scale_bar_metres(sheet.denominator)
    length = metres * 1000.0 / sheet.denominator
    step, tall = length / 5, 3.0
    for i in range(5):
        a, b = x + i * step, x + (i + 1) * step
        corners = [(a, y), (b, y), (b, y + tall), (a, y + tall)]
        block.add_lwpolyline(corners, close=True)
        if i % 2 == 0:
            hatch = block.add_hatch(color=const.BYLAYER)
            hatch.paths.add_polyline_path(corners, is_closed=True)
    below = MTextEntityAlignment.TOP_CENTER
    for frac in (0.0, 0.5, 1.0):
        value = metres * frac
        label = f"{value:g}" + (" m" if frac == 1.0 else "")
        text(label, x + frac * length, y - 1.5, TAG_MM, below)
    text(f"1:{sheet.denominator}", x, y + tall + 4.0, TAG_MM)


def _north_arrow(block: BlockLayout, cx: float, cy: float, north: float, text: Callable) -> None:
    """An arrow 20 mm long pointing to ``north`` (radians CCW from the sheet's +x), half
    filled, with an upright N beyond its tip."""
    half = 10.0
    c, s = math.cos(north - math.pi / 2), math.sin(north - math.pi / 2)

    def turn(px: float, py: float) -> tuple[float, float]:
        return (cx + px * c - py * s, cy + px * s + py * c)

    tip, tail, left, right = turn(0, half), turn(0, -half), turn(-4, -half), turn(4, -half)
    block.add_lwpolyline([tip, left, tail, right], close=True)
    hatch = block.add_hatch(color=const.BYLAYER)
    hatch.paths.add_polyline_path([tip, tail, right], is_closed=True)
    nx, ny = turn(0, half + 4.0)
    text("N", nx, ny, TITLE_TEXT_MM, MTextEntityAlignment.MIDDLE_CENTER)
