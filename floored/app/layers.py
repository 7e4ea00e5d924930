"""The canvas scene: one root item per layer, rebuilt from the model.

Three kinds of content: the data, which never changes while a document is open
(samples, truth); the map, rebuilt after every command (hallways, rooms, walls,
landmark estimates, corners, labels, and the traces, drawn in the plan's frame: warped
with its adjustment, so that the walks line up with the adjusted hallways); and the
review overlay (proposals and the highlighted one). Scene coordinates are model
metres, y up; the view flips them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PySide6.QtCore import QObject, QRectF, Qt
from PySide6.QtGui import QBrush, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsScene
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.geometry.base import BaseGeometry

from floored.adjust.plan import plan_traces
from floored.app import style
from floored.app.edit_items import DoorItem, EditSink, RoomItem, WallItem
from floored.app.items import LabelItem, LayerRoot, MarkerItem
from floored.app.label_placer import Box, Label, place
from floored.app.paths import geometry_path, geometry_points, polyline_path, ring_path
from floored.app.samples_item import SamplesItem
from floored.cues.api import Proposal
from floored.model import Document, FloorMap, Room
from floored.model.attributes import room_attributes

PROPOSAL_DISPLAYS = ("faint", "hidden", "all")
"""How the proposals other than the selected one are drawn while one is selected."""
FAINT = 0.22
"""The opacity of the other proposals when they are drawn faintly."""

DETAIL_SCALE = 9.0
"""Pixels per metre from which landmark and corner labels are shown."""


ROOM_PRIORITY = 1e6
"""Room labels come first, larger rooms before smaller (the priority adds the area)."""
CORNER_PRIORITY = 1e3
LANDMARK_PRIORITY = 0.0


@dataclass
class LabelGroup:
    """Labels shown or hidden together at one model point, the first the most needed."""

    priority: float
    at: tuple[float, float]
    items: list[LabelItem]
    detail: bool = False
    """A landmark label, shown only from :data:`DETAIL_SCALE`."""


def _box(rect: QRectF) -> Box:
    return (rect.left(), rect.top(), rect.right(), rect.bottom())


def _union(boxes: list[Box]) -> Box:
    return (
        min(b[0] for b in boxes),
        min(b[1] for b in boxes),
        max(b[2] for b in boxes),
        max(b[3] for b in boxes),
    )


@dataclass
class ReviewMark:
    """A proposal on the canvas, with its review state."""

    proposal: Proposal
    state: str


class MapScene(QGraphicsScene):
    """Every layer of one document."""

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.roots: dict[str, LayerRoot] = {}
        for layer in style.LAYERS:
            root = LayerRoot(layer.key, layer.z)
            self.addItem(root)
            self.roots[layer.key] = root
        self.detail = LayerRoot("detail", 0)
        self.detail.setParentItem(self.roots["labels"])
        self.highlight = LayerRoot("highlight", style.Z_HIGHLIGHT)
        self.addItem(self.highlight)
        self.problem = LayerRoot("problem", style.Z_PROBLEM)
        """The validator's selected problem (drawn apart from the proposal highlight)."""
        self.addItem(self.problem)
        self.counts: dict[str, int] = {layer.key: 0 for layer in style.LAYERS}
        self.samples: SamplesItem | None = None
        self.snapping = None
        self.label_groups: list[LabelGroup] = []
        """Every label of the map, for :meth:`place_labels`."""
        self.proposal_display = "faint"
        """One of :data:`PROPOSAL_DISPLAYS`."""
        """The :class:`~floored.app.snap_overlay.SnapController` the drags ask, if any."""
        self._data_rect = QRectF()
        self._map_rect = QRectF()
        self._trace_rect = QRectF()

    # -- building

    def set_data(self, doc: Document) -> None:
        """Draw what does not change while the document is open (the traces follow the
        plan: :meth:`set_traces`)."""
        for key in ("samples", "traces", "truth"):
            self.roots[key].clear()
        xs = [lm.samples.x for lm in doc.landmarks]
        ys = [lm.samples.y for lm in doc.landmarks]
        x = np.concatenate(xs) if xs else np.zeros(0)
        y = np.concatenate(ys) if ys else np.zeros(0)
        self.samples = SamplesItem(x, y, style.SAMPLES.stroke)
        self.samples.setParentItem(self.roots["samples"])
        self.counts["samples"] = len(x)
        self.counts["traces"] = 0
        self._trace_rect = QRectF()
        self.counts["truth"] = 0
        if doc.truth is not None:
            for area in [*doc.truth.hallways, *doc.truth.rooms]:
                item = QGraphicsPathItem(ring_path(area.polygon), self.roots["truth"])
                item.setPen(style.TRUTH.pen())
                item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
            for lm in doc.truth.landmarks:
                marker = MarkerItem(
                    (lm.x, lm.y), "plus", None, style.TRUTH.stroke, size=9, width=1.4
                )
                marker.setParentItem(self.roots["truth"])
                marker.setToolTip(f"True position of {lm.id}")
            self.counts["truth"] = len(doc.truth.hallways) + len(doc.truth.rooms)
        # The data's own items: the scene still holds the previous document's plan here,
        # and a floor opened after one far away was framed together with it.
        self._data_rect = (
            self.roots["samples"]
            .childrenBoundingRect()
            .united(self.roots["truth"].childrenBoundingRect())
        )
        self.cache_items()

    def set_traces(self, doc: Document, fmap: FloorMap | None) -> None:
        """Draw the document's traces in the frame of ``fmap`` (warped by its adjustment;
        as walked for a plan without one, such as the uncorrected map)."""
        root = self.roots["traces"]
        root.clear()
        points = plan_traces(doc, fmap) if fmap is not None else [t.points for t in doc.traces]
        mode = QGraphicsItem.CacheMode.DeviceCoordinateCache
        for t, pts in zip(doc.traces, points):
            item = QGraphicsPathItem(polyline_path(pts), root)
            pen = style.TRACES.pen()
            if t.kind == "room":
                pen.setStyle(Qt.PenStyle.DotLine)
            item.setPen(pen)
            item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
            item.setToolTip(f"Trace {t.id} ({t.kind})")
            item.setCacheMode(mode)
        self.counts["traces"] = len(doc.traces)
        self._trace_rect = root.childrenBoundingRect()

    def set_map(
        self, fmap: FloorMap, editor: EditSink | None, kinds: dict[str, str] | None = None
    ) -> None:
        """Draw a floor plan; ``editor`` (None: read only) receives the edits;
        ``kinds`` maps landmark ids to door, poster or other."""
        kinds = kinds or {}
        if self.snapping is not None:
            self.snapping.invalidate()
        selected = self.selected_element()
        selected_door = self.selected_door()
        for key in ("hallways", "rooms", "walls", "landmarks", "corners"):
            self.roots[key].clear()
        self.roots["labels"].clear()
        self.detail = LayerRoot("detail", 0)
        self.detail.setParentItem(self.roots["labels"])
        for h in fmap.hallways:
            item = QGraphicsPathItem(ring_path(h.polygon, h.holes), self.roots["hallways"])
            item.setBrush(style.HALLWAYS.brush())
            item.setPen(style.HALLWAYS.pen())
            item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
            item.setToolTip(f"Hallway {h.id}")
        self.label_groups = []
        for r in fmap.rooms:
            RoomItem(r, editor).setParentItem(self.roots["rooms"])
            self._room_label(r)
        for w in fmap.walls:
            WallItem(w, editor).setParentItem(self.roots["walls"])
        for e in fmap.landmarks:
            kind = kinds.get(e.id, "other")
            if kind == "door" and editor is not None:
                door = DoorItem(e.id, (e.x, e.y), e.phi)
                door.setParentItem(self.roots["landmarks"])
                door.setToolTip(f"Door {e.id} at ({e.x:.2f}, {e.y:.2f}) m: click to edit it")
                self._landmark_label(e.id, (e.x, e.y))
                continue
            symbol, colour = {
                "door": ("square", style.DOOR),
                "poster": ("diamond", style.POSTER),
            }.get(kind, ("circle", style.OTHER))
            marker = MarkerItem(
                (e.x, e.y), symbol, colour, style.rgba(255, 255, 255), size=8, phi=e.phi, width=1.2
            )
            marker.setParentItem(self.roots["landmarks"])
            marker.setToolTip(f"{kind.capitalize()} {e.id} at ({e.x:.2f}, {e.y:.2f}) m")
            self._landmark_label(e.id, (e.x, e.y))
        for c in fmap.corners:
            colour = {
                "accepted": style.STATE_COLOURS["accepted"],
                "rejected": style.STATE_COLOURS["rejected"],
            }.get(c.status, style.STATE_COLOURS["proposed"])
            symbol = "cross" if c.status == "rejected" else "circle"
            marker = MarkerItem((c.x, c.y), symbol, colour, style.rgba(60, 60, 60), size=10)
            marker.setParentItem(self.roots["corners"])
            marker.setToolTip(f"Corner {c.id}: {c.angle_deg:.1f}° ({c.status})")
            label = LabelItem(
                f"{c.angle_deg:.0f}°",
                (c.x, c.y),
                size=8.0,
                bold=True,
                colour=colour.darker(160),
                offset=(8.0, 11.0),
            )
            label.setParentItem(self.roots["labels"])
            self.label_groups.append(LabelGroup(CORNER_PRIORITY, (c.x, c.y), [label]))
        self.counts.update(
            hallways=len(fmap.hallways),
            rooms=len(fmap.rooms),
            walls=len(fmap.walls),
            landmarks=len(fmap.landmarks),
            corners=len(fmap.corners),
            labels=len(fmap.rooms),
        )
        self._map_rect = QRectF()
        for key in ("hallways", "rooms", "walls"):
            self._map_rect = self._map_rect.united(self.roots[key].childrenBoundingRect())
        self.cache_items()
        if selected is not None:
            self.select_element(*selected)
        elif selected_door is not None:
            self.select_door(selected_door)

    def _room_label(self, room: Room) -> None:
        """The room's number and name (its id while it has neither) over its area; the
        larger the room, the sooner it is labelled."""
        poly = ShapelyPolygon(room.polygon)
        point = poly.representative_point() if poly.is_valid else poly.centroid
        at = (float(point.x), float(point.y))
        names = room_attributes(room)
        title = " ".join(v for v in (names.get("number"), names.get("name")) if v) or room.id
        name = LabelItem(title, at, size=9.5, bold=True, offset=(0.0, -6.0))
        name.setParentItem(self.roots["labels"])
        area = LabelItem(
            f"{abs(poly.area):.0f} m²",
            at,
            size=7.5,
            colour=style.rgba(110, 100, 90),
            offset=(0.0, 7.0),
        )
        area.setParentItem(self.roots["labels"])
        self.label_groups.append(LabelGroup(ROOM_PRIORITY + abs(poly.area), at, [name, area]))

    def _landmark_label(self, ident: str, at: tuple[float, float]) -> None:
        label = LabelItem(ident, at, size=7.5, colour=style.rgba(90, 90, 100), offset=(7.0, -9.0))
        label.setParentItem(self.detail)
        self.label_groups.append(LabelGroup(LANDMARK_PRIORITY, at, [label], detail=True))

    def place_labels(self, pixels_per_metre: float) -> None:
        """Show the labels that fit at this zoom, by priority (see :mod:`label_placer`):
        a room's name and area, else its name alone, else nothing; the landmark labels
        only from :data:`DETAIL_SCALE`. Zooming in brings hidden labels back."""
        s = pixels_per_metre
        detail = s >= DETAIL_SCALE
        groups = [g for g in self.label_groups if detail or not g.detail]
        labels = []
        for g in groups:
            boxes = [_box(item.boundingRect()) for item in g.items]
            options = [_union(boxes)] + ([boxes[0]] if len(boxes) > 1 else [])
            labels.append(Label((g.at[0] * s, -g.at[1] * s), g.priority, options))
        for g in self.label_groups:
            for item in g.items:
                item.setVisible(False)
        for g, option in zip(groups, place(labels)):
            if option is None:
                continue
            for k, item in enumerate(g.items):
                item.setVisible(option == 0 or k == 0)

    def set_proposals(self, marks: list[ReviewMark]) -> None:
        """Draw every listed proposal's geometry in the colour of its state."""
        root = self.roots["proposals"]
        root.clear()
        for mark in marks:
            colour = style.STATE_COLOURS[mark.state]
            geom = mark.proposal.geometry
            path = geometry_path(geom)
            if not path.isEmpty():
                item = QGraphicsPathItem(path, root)
                pen = QPen(colour, 1.3 if mark.state == "pending" else 1.0)
                pen.setCosmetic(True)
                if mark.state == "pending":
                    pen.setDashPattern([5.0, 3.0])
                elif mark.state == "rejected":
                    pen.setDashPattern([1.5, 3.0])
                elif mark.state == "stale":
                    pen.setDashPattern([2.0, 2.0])
                item.setPen(pen)
                item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
            for point in geometry_points(geom):
                MarkerItem(point, "ring", None, colour, size=14, width=1.8).setParentItem(root)
        self.counts["proposals"] = len(marks)
        self.cache_items()

    def set_proposal_display(self, display: str) -> None:
        """Draw the other proposals faintly, not at all, or all in full, while one is
        selected (with none selected, all are drawn in full)."""
        if display not in PROPOSAL_DISPLAYS:
            raise ValueError(f"proposal display {display!r}: one of {PROPOSAL_DISPLAYS}")
        self.proposal_display = display
        self._dim_proposals()

    def _dim_proposals(self) -> None:
        focused = bool(self.highlight.childItems())
        opacity = {"faint": FAINT, "hidden": 0.0}.get(self.proposal_display, 1.0)
        self.roots["proposals"].setOpacity(opacity if focused else 1.0)

    def set_highlight(self, geom: BaseGeometry | None) -> None:
        """Outline one proposal's geometry strongly (None clears it); the others fade
        as :attr:`proposal_display` says."""
        self.highlight.clear()
        self._dim_proposals()
        if geom is None:
            return
        path = geometry_path(geom)
        if not path.isEmpty():
            item = QGraphicsPathItem(path, self.highlight)
            pen = QPen(style.HIGHLIGHT, 3.0)
            pen.setCosmetic(True)
            item.setPen(pen)
            item.setBrush(QBrush(style.HIGHLIGHT_FILL))
            item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        for point in geometry_points(geom):
            MarkerItem(
                point, "ring", style.HIGHLIGHT_FILL, style.HIGHLIGHT, size=20, width=2.5
            ).setParentItem(self.highlight)
        self._dim_proposals()

    def set_problem(self, geom: BaseGeometry | None, severity: str = "error") -> None:
        """Outline a validator problem's geometry, hatched in its severity's colour
        (None clears it)."""
        self.problem.clear()
        if geom is None:
            return
        colour = style.PROBLEM_COLOURS.get(severity, style.PROBLEM_COLOURS["warning"])
        path = geometry_path(geom)
        if not path.isEmpty():
            item = QGraphicsPathItem(path, self.problem)
            pen = QPen(colour, 2.6)
            pen.setCosmetic(True)
            pen.setDashPattern([4.0, 2.0])
            item.setPen(pen)
            fill = QBrush(colour, Qt.BrushStyle.BDiagPattern)
            fill.setTransform(fill.transform().scale(0.25, 0.25))
            item.setBrush(fill)
            item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        points = geometry_points(geom)
        for point in points[:2000]:  # an uncovered-trace warning has thousands
            size, width = (18, 2.4) if len(points) <= 20 else (6, 1.2)
            MarkerItem(point, "ring", None, colour, size=size, width=width).setParentItem(
                self.problem
            )

    def select_elements(self, ids: tuple[str, ...] | list[str]) -> int:
        """Select the rooms and walls among ``ids`` (others are not selectable);
        returns how many are selected."""
        self.clearSelection()
        wanted = set(ids)
        n = 0
        for key, attr in (("rooms", "room_id"), ("walls", "wall_id")):
            for item in self.roots[key].childItems():
                if getattr(item, attr, None) in wanted and (
                    item.flags() & QGraphicsItem.GraphicsItemFlag.ItemIsSelectable
                ):
                    item.setSelected(True)
                    n += 1
        return n

    # -- state

    def cache_items(self) -> None:
        """Cache every vector item as a device pixmap: a repaint blits instead of
        re-rasterising antialiased paths and text (about 3x faster full frames)."""
        mode = QGraphicsItem.CacheMode.DeviceCoordinateCache
        for root in (*self.roots.values(), self.detail):
            for item in root.childItems():
                if not isinstance(item, SamplesItem | LayerRoot):
                    item.setCacheMode(mode)

    def set_layer_visible(self, key: str, visible: bool) -> None:
        self.roots[key].setVisible(visible)

    def set_scale(self, pixels_per_metre: float) -> None:
        """Show fine labels only when zoomed in enough to read them, and only the labels
        that do not collide."""
        self.detail.setVisible(pixels_per_metre >= DETAIL_SCALE)
        self.place_labels(pixels_per_metre)

    def content_rect(self) -> QRectF:
        """What 'fit' frames: the map and the data."""
        rect = self._map_rect.united(self._data_rect).united(self._trace_rect)
        return rect if not rect.isEmpty() else QRectF(-10, -10, 20, 20)

    def selected_element(self) -> tuple[str, str] | None:
        """("room" | "wall", id) of the selected map element, if any."""
        for item in self.selectedItems():
            if isinstance(item, RoomItem):
                return ("room", item.room_id)
            if isinstance(item, WallItem):
                return ("wall", item.wall_id)
        return None

    def selected_elements(self) -> list[tuple[str, str]]:
        """("room" | "wall", id) of every selected map element, rooms first."""
        rooms = [("room", i.room_id) for i in self.selectedItems() if isinstance(i, RoomItem)]
        walls = [("wall", i.wall_id) for i in self.selectedItems() if isinstance(i, WallItem)]
        return sorted(rooms) + sorted(walls)

    def selected_door(self) -> str | None:
        """The id of the selected door landmark, if one is selected."""
        for item in self.selectedItems():
            if isinstance(item, DoorItem):
                return item.landmark_id
        return None

    def select_door(self, landmark_id: str) -> bool:
        """Select a door's marker; False when it is not drawn (read only, or none)."""
        self.clearSelection()
        for item in self.roots["landmarks"].childItems():
            if isinstance(item, DoorItem) and item.landmark_id == landmark_id:
                item.setSelected(True)
                return True
        return False

    def select_element(self, kind: str, ident: str) -> bool:
        """Select the room or wall with this id; False when there is none."""
        self.clearSelection()
        root = self.roots["rooms" if kind == "room" else "walls"]
        for item in root.childItems():
            if getattr(item, "room_id" if kind == "room" else "wall_id", None) == ident:
                item.setSelected(True)
                return True
        return False

    def element_item(self, kind: str, ident: str) -> QGraphicsItem | None:
        """The canvas item of a room or wall."""
        root = self.roots["rooms" if kind == "room" else "walls"]
        for item in root.childItems():
            if getattr(item, "room_id" if kind == "room" else "wall_id", None) == ident:
                return item
        return None
