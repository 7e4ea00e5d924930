"""Edit > Georeference: where the plan is on Earth, typed as an origin and a bearing or
found from two control points (a local point and its latitude and longitude, twice).

The control points go through :func:`floored.io.geojson.georef_from_control_points`,
the inverse of the GeoJSON export's own local-to-WGS 84 frame, so what the dialog sets
is exactly what the export then writes.
"""

from __future__ import annotations

import math

from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QGridLayout,
    QLabel,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from floored.errors import InputError
from floored.io.geojson import GeoFrame, georef_from_control_points


def _spin(low: float, high: float, decimals: int, suffix: str = "") -> QDoubleSpinBox:
    spin = QDoubleSpinBox()
    spin.setRange(low, high)
    spin.setDecimals(decimals)
    spin.setSuffix(suffix)
    spin.setMinimumWidth(130)
    return spin


class GeorefDialog(QDialog):
    """Two ways to say where the plan is; :meth:`georef` is the answer."""

    def __init__(self, current: dict[str, float] | None, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Georeference")
        self.removed = False
        layout = QVBoxLayout(self)
        self.tabs = QTabWidget()
        layout.addWidget(self.tabs)

        page = QWidget()
        form = QFormLayout(page)
        self.lat = _spin(-90, 90, 9, "°")
        self.lon = _spin(-180, 180, 9, "°")
        self.bearing = _spin(-360, 360, 3, "°")
        self.bearing.setToolTip("Degrees clockwise from north to the plan's +y axis")
        form.addRow("Origin &latitude", self.lat)
        form.addRow("Origin l&ongitude", self.lon)
        form.addRow("&Bearing of +y", self.bearing)
        form.addRow(QLabel("The origin is local (0, 0); +y is the plan's up."))
        self.tabs.addTab(page, "&Origin and bearing")

        page = QWidget()
        grid = QGridLayout(page)
        for col, title in enumerate(("", "x (m)", "y (m)", "latitude", "longitude")):
            grid.addWidget(QLabel(title), 0, col)
        self.points: list[tuple[QDoubleSpinBox, ...]] = []
        for row in (1, 2):
            grid.addWidget(QLabel(f"Point {row}"), row, 0)
            spins = (
                _spin(-1e5, 1e5, 3),
                _spin(-1e5, 1e5, 3),
                _spin(-90, 90, 9, "°"),
                _spin(-180, 180, 9, "°"),
            )
            for col, spin in enumerate(spins, start=1):
                grid.addWidget(spin, row, col)
                spin.valueChanged.connect(self._check)
            self.points.append(spins)
        self.check = QLabel("")
        self.check.setObjectName("control_check")
        self.check.setWordWrap(True)
        grid.addWidget(self.check, 3, 0, 1, 5)
        self.tabs.addTab(page, "&Two control points")

        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        remove = buttons.addButton("&Remove", QDialogButtonBox.ButtonRole.DestructiveRole)
        remove.setEnabled(current is not None)
        remove.clicked.connect(self._remove)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        if current is not None:
            self.lat.setValue(current["origin_lat"])
            self.lon.setValue(current["origin_lon"])
            self.bearing.setValue(current.get("rotation_deg", 0.0))

    def _remove(self) -> None:
        self.removed = True
        self.accept()

    def set_control_points(
        self, a: tuple[float, float, float, float], b: tuple[float, float, float, float]
    ) -> None:
        """(x, y, latitude, longitude) of both points, and show that tab."""
        for spins, values in zip(self.points, (a, b)):
            for spin, value in zip(spins, values):
                spin.setValue(value)
        self.tabs.setCurrentIndex(1)

    def _control(self) -> dict[str, float]:
        (ax, ay, alat, alon), (bx, by, blat, blon) = (
            tuple(s.value() for s in spins) for spins in self.points
        )
        return georef_from_control_points((ax, ay), (alon, alat), (bx, by), (blon, blat))

    def _check(self) -> None:
        """How far apart the points are on the plan and on the ground (a check of the
        plan's scale, which the georeference keeps)."""
        try:
            georef = self._control()
        except InputError as exc:
            self.check.setText(str(exc))
            return
        (ax, ay, alat, alon), (bx, by, blat, blon) = (
            tuple(s.value() for s in spins) for spins in self.points
        )
        f = GeoFrame(georef)
        ground = math.hypot((blon - alon) * f.m_per_deg_lon, (blat - alat) * f.m_per_deg_lat)
        plan = math.hypot(bx - ax, by - ay)
        off = (plan - ground) / ground * 100 if ground else 0.0
        off = 0.0 if abs(off) < 0.05 else off  # no "-0.0%"
        self.check.setText(
            f"Bearing of +y {georef['rotation_deg']:.3f}° · the points are {plan:.2f} m apart "
            f"on the plan and {ground:.2f} m on the ground ({off:+.1f}%)"
        )

    def georef(self) -> dict[str, float] | None:
        """The georeference asked for (None: remove it); raises InputError for two
        control points that are one."""
        if self.removed:
            return None
        if self.tabs.currentIndex() == 1:
            return self._control()
        return {
            "origin_lat": self.lat.value(),
            "origin_lon": self.lon.value(),
            "rotation_deg": self.bearing.value() % 360.0,
        }
