"""Georeferencing in the editor: an origin and bearing, or two control points (through
the GeoJSON export's own frame), set through undo; the north arrow follows."""

from __future__ import annotations

import numpy as np
import pytest

from floored.app import dialogs
from floored.app.georef_dialog import GeorefDialog
from floored.io.geojson import GeoFrame, map_feature_collection

TRUE = {"origin_lat": 52.5163, "origin_lon": 13.3777, "rotation_deg": 33.25}


def lat_lon(georef, xy):
    ((lon, lat),) = GeoFrame(georef).coords(np.array([xy]))
    return lat, lon


def test_two_control_points_give_the_bearing_and_origin(qtbot):
    a, b = (4.0, -3.0), (61.5, 27.25)
    dialog = GeorefDialog(None)
    qtbot.addWidget(dialog)
    dialog.set_control_points((*a, *lat_lon(TRUE, a)), (*b, *lat_lon(TRUE, b)))
    got = dialog.georef()
    assert got["rotation_deg"] == pytest.approx(TRUE["rotation_deg"], abs=0.001)
    assert got["origin_lat"] == pytest.approx(TRUE["origin_lat"], abs=1e-7)
    assert got["origin_lon"] == pytest.approx(TRUE["origin_lon"], abs=1e-7)
    assert "+0.0%" in dialog.check.text()  # the plan's scale matches the ground


def test_origin_and_bearing_typed(qtbot):
    dialog = GeorefDialog(None)
    qtbot.addWidget(dialog)
    dialog.lat.setValue(48.1), dialog.lon.setValue(11.5), dialog.bearing.setValue(-10.0)
    assert dialog.georef() == {"origin_lat": 48.1, "origin_lon": 11.5, "rotation_deg": 350.0}


def test_the_georef_goes_through_undo_and_the_north_arrow_follows(window, monkeypatch):
    arrow = window.canvas.north_arrow
    assert window.session.doc.georef is None and arrow.isHidden()
    monkeypatch.setattr(dialogs, "ask_georef", lambda _p, _c: (True, dict(TRUE)))
    window.act_georef.trigger()
    assert window.session.doc.georef == TRUE
    assert not arrow.isHidden() and arrow.screen_angle() == pytest.approx(-33.25)
    wall = window.session.current_map().walls[0]
    features = map_feature_collection(window.session.doc)["features"]
    line = next(f for f in features if f["properties"]["id"] == wall.id)
    lat, lon = lat_lon(TRUE, wall.a)
    assert line["geometry"]["coordinates"][0] == pytest.approx([lon, lat])
    window.act_undo.trigger()
    assert window.session.doc.georef is None and arrow.isHidden()
    window.act_redo.trigger()
    assert window.session.doc.georef == TRUE
    monkeypatch.setattr(dialogs, "ask_georef", lambda _p, _c: (True, None))  # Remove
    window.act_georef.trigger()
    assert window.session.doc.georef is None
