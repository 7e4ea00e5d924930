"""Plot set-up for a DXF drawn in metres, so that it prints at a true scale (1:100, 1:200).

What CAD programs do with a metre drawing, and why this module exists:

- Model space is in metres at true coordinates (``$INSUNITS`` = 6, ``$MEASUREMENT`` = 1,
  ``$LUNITS`` = 2 decimal). CAD users expect exactly that, and expect to *plot* a sheet
  layout (paper space) in which a viewport shows the model at a standard scale.
- **AutoCAD, BricsCAD, DraftSight** plot the paper space layout through its PLOTSETTINGS.
  A layout has a single drawing unit with the model (metres here), so the layout is set
  up as "1 mm = 0.001 units": paper space coordinates are metres on the sheet (an A3
  sheet is 0.420 x 0.297), and the viewport's scale 0.01 is 1:100 (0.005 is 1:200).
- **LibreCAD** has no layouts: ``librecad dxf2pdf`` (and its print preview) prints model
  space with three header variables, read in *drawing units*: ``$PLIMMIN``/``$PLIMMAX``
  for the paper size, ``$PSVPSCALE`` for the scale, ``$PINSBASE`` for where the drawing's
  origin sits on the paper. It converts drawing units to paper millimetres with
  ``$INSUNITS``, so a metre drawing with no such variables (ezdxf writes ``$PLIMMAX``
  = 420, 297 and ``$PSVPSCALE`` = 0) came out at 1:1 on a 420 m x 297 m "page": every
  metre became 1000 mm of paper. Because the layout above already keeps its limits in
  metres, ``$PLIMMAX`` (which ezdxf copies from the active layout) is the sheet in metres
  as LibreCAD wants it; ``$PSVPSCALE`` = 1/N and a centring ``$PINSBASE`` do the rest.

The scale is the finest of 1:100, 1:200, 1:500, ... at which the map fits an ISO sheet
no larger than A1, on the smallest such sheet, in landscape or portrait like the map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ezdxf.document import Drawing

from floored.export.layers import NOPLOT

SHEETS_MM: dict[str, tuple[float, float]] = {
    "A3": (420.0, 297.0),
    "A2": (594.0, 420.0),
    "A1": (841.0, 594.0),
}
"""ISO sheets, landscape, smallest first."""
SCALES = (100, 200, 500, 1000, 2000, 5000, 10000)
"""Scale denominators, finest first (1:100 and 1:200 are the usual floor plan scales)."""
MARGIN_MM = 10.0
MM = 0.001
"""Metres per millimetre: paper space is in the model's unit, metres."""


@dataclass(frozen=True)
class Sheet:
    """The chosen sheet (size in mm, portrait or landscape) and scale 1:``denominator``."""

    name: str
    width_mm: float
    height_mm: float
    denominator: int

    @property
    def scale(self) -> float:
        """Paper metres per model metre, e.g. 0.01 at 1:100."""
        return 1.0 / self.denominator


def choose_sheet(width_m: float, height_m: float) -> Sheet:
    """The finest standard scale at which a ``width_m`` x ``height_m`` map fits a sheet."""
    portrait = height_m > width_m
    for denominator in SCALES:
        for name, (w, h) in SHEETS_MM.items():
            if portrait:
                w, h = h, w
            usable_w, usable_h = (w - 2 * MARGIN_MM) * MM, (h - 2 * MARGIN_MM) * MM
            if width_m / denominator <= usable_w and height_m / denominator <= usable_h:
                return Sheet(name, w, h, denominator)
    w, h = SHEETS_MM["A1"]
    if portrait:
        w, h = h, w
    need = max(width_m / ((w - 2 * MARGIN_MM) * MM), height_m / ((h - 2 * MARGIN_MM) * MM))
    return Sheet("A1", w, h, int(10 ** math.ceil(math.log10(need))))


def setup_plot(doc: Drawing, bounds: tuple[float, float, float, float]) -> Sheet:
    """Give ``doc`` a sheet layout with a scaled viewport and LibreCAD's print variables."""
    xmin, ymin, xmax, ymax = bounds
    width, height = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    sheet = choose_sheet(width, height)
    name = f"Plan 1-{sheet.denominator}"
    layout = doc.layouts.active_layout()
    doc.layouts.rename(layout.name, name)
    layout.page_setup(
        size=(sheet.width_mm, sheet.height_mm),
        margins=(MARGIN_MM,) * 4,
        units="mm",
        scale=(1, MM),
        name=f"ISO_{sheet.name}",
    )
    # Paper limits relative to the plot origin (the printable area's lower left), in metres.
    layout.dxf.limmin = (-MARGIN_MM * MM, -MARGIN_MM * MM)
    layout.dxf.limmax = ((sheet.width_mm - MARGIN_MM) * MM, (sheet.height_mm - MARGIN_MM) * MM)
    usable_w = (sheet.width_mm - 2 * MARGIN_MM) * MM
    usable_h = (sheet.height_mm - 2 * MARGIN_MM) * MM
    main = layout.main_viewport()
    if main is not None:
        main.dxf.layer = NOPLOT
    layout.add_viewport(
        center=(usable_w / 2, usable_h / 2),
        size=(usable_w, usable_h),
        view_center_point=(cx, cy),
        view_height=usable_h * sheet.denominator,
        dxfattribs={"layer": NOPLOT},
    )
    # LibreCAD: paper size ($PLIMMIN/$PLIMMAX, copied from the layout's limits on save),
    # scale, and the drawing's origin on the paper so that the map is centred.
    paper_w, paper_h = sheet.width_mm * MM, sheet.height_mm * MM
    doc.header["$PSVPSCALE"] = sheet.scale
    k = sheet.scale
    doc.header["$PINSBASE"] = (
        (paper_w - width * k) / 2 - (cx - width / 2) * k,
        (paper_h - height * k) / 2 - (cy - height / 2) * k,
        0.0,
    )
    return sheet
