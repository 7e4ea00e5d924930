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

The sheet and scale come from :mod:`floored.export.sheet` (``--scale 1:N``, else the
finest of 1:100, 1:200, 1:500, ... at which the map fits A3 to A1). The sheet frame and
title block (:mod:`floored.export.dxf_title`) are one INSERT in *model* space at the
plot scale, which the layout's viewport (the whole sheet at 1:N) shows where a paper
space title block would be: LibreCAD reads paper space entities into model space (a
paper space title block printed a second, 1:1000 copy at the drawing's origin) and
prints model space only, so this is the one place that prints the same sheet in
AutoCAD's layout and in ``librecad dxf2pdf``.
"""

from __future__ import annotations

from collections.abc import Callable

from ezdxf.document import Drawing

from floored.export.dxf_title import TITLE_BLOCK, add_title_block
from floored.export.layers import NOPLOT, TITLE
from floored.export.sheet import MARGIN_MM, SCALES, SHEETS_MM, Sheet, choose_sheet

__all__ = ["MARGIN_MM", "MM", "SCALES", "SHEETS_MM", "Sheet", "choose_sheet", "setup_plot"]

MM = 0.001
"""Metres per millimetre: paper space is in the model's unit, metres."""


def setup_plot(
    doc: Drawing,
    sheet: Sheet,
    name: str | None,
    north: float,
    escape: Callable[[str], str],
) -> None:
    """Give ``doc`` a sheet layout with a viewport at the sheet's scale, the sheet's title
    block, and LibreCAD's print variables."""
    layout = doc.layouts.active_layout()
    doc.layouts.rename(layout.name, f"Plan 1-{sheet.denominator}")
    layout.page_setup(
        size=(sheet.width_mm, sheet.height_mm),
        margins=(MARGIN_MM,) * 4,
        units="mm",
        scale=(1, MM),
        name=f"ISO_{sheet.name}",
    )
    # Paper space coordinates are metres from the plot origin, the printable area's
    # lower left corner (MARGIN_MM in from the sheet's corner).
    layout.dxf.limmin = (-MARGIN_MM * MM, -MARGIN_MM * MM)
    layout.dxf.limmax = ((sheet.width_mm - MARGIN_MM) * MM, (sheet.height_mm - MARGIN_MM) * MM)
    main = layout.main_viewport()
    if main is not None:
        main.dxf.layer = NOPLOT
    # The viewport is the whole sheet, so that the frame at the margin lies inside it.
    layout.add_viewport(
        center=((sheet.width_mm / 2 - MARGIN_MM) * MM, (sheet.height_mm / 2 - MARGIN_MM) * MM),
        size=(sheet.width_mm * MM, sheet.height_mm * MM),
        view_center_point=sheet.to_model(sheet.width_mm / 2, sheet.height_mm / 2),
        view_height=sheet.height_mm * MM * sheet.denominator,
        dxfattribs={"layer": NOPLOT},
    )
    add_title_block(doc, sheet, name, north, escape)
    k = sheet.m_per_mm
    doc.modelspace().add_blockref(
        TITLE_BLOCK, sheet.origin, dxfattribs={"layer": TITLE, "xscale": k, "yscale": k}
    )
    # LibreCAD: paper size ($PLIMMIN/$PLIMMAX, copied from the layout's limits on save),
    # scale, and where the drawing's origin lands on the paper (metres from its corner).
    doc.header["$PSVPSCALE"] = sheet.scale
    doc.header["$PINSBASE"] = (-sheet.origin[0] * sheet.scale, -sheet.origin[1] * sheet.scale, 0.0)
