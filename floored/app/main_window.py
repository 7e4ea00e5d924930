"""The editor's main window: canvas in the middle, docks around it, menus and toolbar.

It wires the parts together and holds no model logic: the session owns the document
and its undo stack, panels show and ask, workers compute off the GUI thread.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QRectF, Qt, QTimer
from PySide6.QtGui import QCloseEvent, QShowEvent
from PySide6.QtWidgets import (
    QDockWidget,
    QLabel,
    QMainWindow,
    QUndoView,
    QWidget,
)
from shapely.geometry import LineString, box
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from floored.app import dialogs
from floored.app.attribute_edits import SetDoorAttributes, SetGeoref, set_room_attributes
from floored.app.attributes_panel import AttributesPanel
from floored.app.canvas import MapCanvas
from floored.app.cues_panel import CuesPanel
from floored.app.editing import Editor
from floored.app.exports import ExportMenu
from floored.app.files import AUTOSAVE_MS, FileController
from floored.app.layers import PROPOSAL_DISPLAYS, MapScene, ReviewMark
from floored.app.layers_panel import LayersPanel
from floored.app.leaf_steps import CENTRE as CENTRE_ROW
from floored.app.metrics_dock import MetricsPanel
from floored.app.paths import geometry_rect, objects_geometry
from floored.app.plugins_dialog import PluginsDialog
from floored.app.proposals_panel import ProposalsPanel
from floored.app.session import Session
from floored.app.settings import Settings
from floored.app.snap_overlay import SnapController
from floored.app.standard_errors import landmark_error_text, wall_error_text
from floored.app.validator_dock import Validation, Validator, ValidatorPanel
from floored.app.window_actions import (
    accept_all_text,
    build_actions,
    build_menus,
    build_toolbar,
    shortcuts_html,
)
from floored.app.workers import CueJob, CueRunner, Evaluator, Pool
from floored.checks import Problem
from floored.cues.api import Proposal
from floored.geometry import ring_polygon
from floored.model import Document
from floored.pipeline import CueRun
from floored.registry import Registry

WIDE = 1440
"""Window width (logical pixels) from which docks go on both sides of the canvas."""
CANVAS_SHARE = 0.6
"""The share of the window's width the default layout leaves the canvas."""
MIN_RESTORED_SHARE = 0.4
"""A restored layout that leaves the canvas less than this is replaced by the default."""


def default_registry() -> Registry:
    """Entry points and the folders in FLOORED_PLUGIN_PATH, as the command line does."""
    folders = [p for p in os.environ.get("FLOORED_PLUGIN_PATH", "").split(os.pathsep) if p]
    return Registry.discover(plugin_dirs=folders)


class MainWindow(QMainWindow):
    """One editor window on one document."""

    def __init__(
        self,
        registry: Registry | None = None,
        settings: Settings | None = None,
        autosave_ms: int = AUTOSAVE_MS,
    ):
        super().__init__()
        self.setObjectName("floored-main")
        self.registry = registry if registry is not None else default_registry()
        self.settings = settings or Settings()
        self.session = Session(self)
        self.pool = Pool(self)
        self.runner = CueRunner(self.pool, self)
        self.evaluator = Evaluator(self.pool, parent=self)
        self.validator = Validator(self.session, self)
        self.files = FileController(self.session, self.settings, self, self.pool, autosave_ms)
        self.exports = ExportMenu(self.session, self.settings, self)
        self.scene = MapScene(self)
        self.canvas = MapCanvas(self.scene, self)
        self.editor = Editor(self.session, self.scene)
        self.snapping = SnapController(
            self.session.current_map,
            lambda: self.canvas.pixels_per_metre,
            self.canvas.grid_step,
            self,
        )
        self.snapping.attach(self.scene)
        self.snapping.enabled = self.settings.choice("snap", "on") == "on"
        display = self.settings.choice("proposal_display", "faint")
        self.scene.set_proposal_display(display if display in PROPOSAL_DISPLAYS else "faint")
        self.show_before = False
        self._map_dirty = False
        self._truth_copy = None
        self._available: dict[str, bool] = {}
        self._run_generation = -1
        self._run_baseline: frozenset[int] = frozenset()
        self._baselines: dict[str, frozenset[int]] = {}
        """Proposal key -> the direct edits done when its cue ran (see :meth:`stale_keys`)."""
        self.last_error = ""
        self.setCentralWidget(self.canvas)

        self.layers_panel = LayersPanel()
        self.cues_panel = CuesPanel(self.registry)
        self.proposals_panel = ProposalsPanel()
        self.metrics_panel = MetricsPanel()
        self.validator_panel = ValidatorPanel()
        self.attributes_panel = AttributesPanel()
        self.undo_view = QUndoView(self.session.stack)
        self.undo_view.setEmptyLabel("<opened>")
        self.undo_view.setObjectName("history")
        self.docks: dict[str, QDockWidget] = {}
        self._build_docks()
        build_actions(self)
        build_menus(self)
        build_toolbar(self)
        self._build_status()
        self._connect()
        self._layout_checked = False
        self._needs_layout = False
        self.layout_restored = self._restore_settings()
        """Whether the window has the layout saved last time (it fits this screen)."""
        if not self.layout_restored:  # first start, or a layout for another screen
            screen = self.screen().availableGeometry() if self.screen() else None
            width = min(1600, int(screen.width() * 0.92)) if screen else 1600
            height = min(1000, int(screen.height() * 0.92)) if screen else 1000
            self.resize(width, height)
            self._needs_layout = True  # laid out on showing, at the size it is shown at
        self.session.set_document(Document(), None, title="untitled")
        self.update_hint()

    # ------------------------------------------------------------------ building

    def default_layout(self) -> None:
        """Docks for the window's width that leave the canvas at least
        :data:`CANVAS_SHARE` of it: below :data:`WIDE`, one column on the right (the
        cues and layers tabbed behind the proposals, the validator and history behind
        the metrics); from there, layers, cues and the validator on the left, proposals
        and metrics on the right."""
        self._needs_layout = False
        w, h = max(self.width(), 640), max(self.height(), 480)
        d = self.docks
        left, right = Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea
        for dock in d.values():  # from scratch, so that calling it again changes nothing
            dock.setFloating(False)
            self.removeDockWidget(dock)
        if w < WIDE:
            for key in (
                "proposals",
                "metrics",
                "cues",
                "layers",
                "validator",
                "history",
                "attributes",
            ):
                self.addDockWidget(right, d[key])
            self.splitDockWidget(d["proposals"], d["metrics"], Qt.Orientation.Vertical)
            self.tabifyDockWidget(d["proposals"], d["cues"])
            self.tabifyDockWidget(d["cues"], d["layers"])
            self.tabifyDockWidget(d["metrics"], d["validator"])
            self.tabifyDockWidget(d["validator"], d["attributes"])
            self.tabifyDockWidget(d["attributes"], d["history"])
            self._settle()
            column = int(w * (1 - CANVAS_SHARE) * 0.8)
            self.resizeDocks([d["proposals"]], [column], Qt.Orientation.Horizontal)
            self.resizeDocks(
                [d["proposals"], d["metrics"]],
                [int(h * 0.52), int(h * 0.40)],
                Qt.Orientation.Vertical,
            )
        else:
            self.addDockWidget(left, d["layers"])
            self.splitDockWidget(d["layers"], d["cues"], Qt.Orientation.Vertical)
            self.splitDockWidget(d["cues"], d["validator"], Qt.Orientation.Vertical)
            self.addDockWidget(right, d["proposals"])
            self.splitDockWidget(d["proposals"], d["metrics"], Qt.Orientation.Vertical)
            self.tabifyDockWidget(d["metrics"], d["attributes"])
            self.tabifyDockWidget(d["attributes"], d["history"])
            self._settle()
            self.resizeDocks(
                [d["layers"], d["proposals"]],
                [min(290, int(w * 0.165)), min(440, int(w * 0.225))],
                Qt.Orientation.Horizontal,
            )
            self.resizeDocks(
                [d["layers"], d["cues"], d["validator"]],
                [int(h * 0.235), int(h * 0.43), int(h * 0.24)],
                Qt.Orientation.Vertical,
            )
            self.resizeDocks(
                [d["proposals"], d["metrics"]],
                [int(h * 0.50), int(h * 0.40)],
                Qt.Orientation.Vertical,
            )
        for dock in d.values():
            dock.show()
        d["proposals"].raise_()
        d["metrics"].raise_()
        current = self.proposals_panel.tree.currentItem()
        if current is not None:  # the docks changed size: keep the selection in view
            QTimer.singleShot(
                0, lambda: self.proposals_panel.tree.scrollToItem(current, CENTRE_ROW)
            )

    def default_dock_sizes(self) -> None:
        """The default layout (the name ``bench/gui_speed.py`` calls)."""
        self.default_layout()

    def _settle(self) -> None:
        """Lay the re-added docks out now, so that the sizes asked next apply to them."""
        for dock in self.docks.values():
            dock.show()
        self.layout().activate()

    def _dock(self, key: str, title: str, widget: QWidget, area: Qt.DockWidgetArea) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(f"dock-{key}")
        dock.setWidget(widget)
        dock.setFeatures(
            QDockWidget.DockWidgetFeature.DockWidgetMovable
            | QDockWidget.DockWidgetFeature.DockWidgetClosable
            | QDockWidget.DockWidgetFeature.DockWidgetFloatable
        )
        self.addDockWidget(area, dock)
        self.docks[key] = dock
        return dock

    def _build_docks(self) -> None:
        left, right = Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea
        self._dock("layers", "Layers · legend", self.layers_panel, left)
        self._dock("cues", "Cues", self.cues_panel, left)
        self._dock("proposals", "Proposals", self.proposals_panel, right)
        metrics = self._dock("metrics", "Metrics", self.metrics_panel, right)
        self._dock("validator", "Validator", self.validator_panel, left)
        attributes = self._dock("attributes", "Attributes", self.attributes_panel, right)
        history = self._dock("history", "History", self.undo_view, right)
        self.tabifyDockWidget(metrics, attributes)
        self.tabifyDockWidget(attributes, history)
        metrics.raise_()
        self.setCorner(Qt.Corner.BottomLeftCorner, left)
        self.setCorner(Qt.Corner.BottomRightCorner, right)
        self.setDockOptions(
            QMainWindow.DockOption.AnimatedDocks
            | QMainWindow.DockOption.AllowTabbedDocks
            | QMainWindow.DockOption.AllowNestedDocks
        )

    def _build_status(self) -> None:
        bar = self.statusBar()
        self.hint_label = QLabel("")
        self.hint_label.setObjectName("tool_hint")
        self.hint_label.setStyleSheet("color: #555")
        self.hint_label.setContentsMargins(4, 0, 4, 0)
        bar.addWidget(self.hint_label, 1)  # hidden while a message shows, as Qt does
        self.selection_label = QLabel("")
        self.mode_label = QLabel("")
        self.zoom_label = QLabel("")
        self.coords_label = QLabel("x —  y —")
        self.coords_label.setMinimumWidth(190)
        self.coords_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        for label in (self.selection_label, self.mode_label, self.zoom_label, self.coords_label):
            label.setContentsMargins(10, 0, 4, 0)
            bar.addPermanentWidget(label)
        bar.setStyleSheet("QStatusBar::item { border: none; border-left: 1px solid #d4d4d0; }")

    def _connect(self) -> None:
        s = self.session
        s.changed.connect(self._on_changed)
        s.replaced.connect(self._on_replaced)
        s.modifiedChanged.connect(lambda _m: self._update_title())
        s.error.connect(self.show_error_message)
        self.canvas.cursorMoved.connect(
            lambda x, y: self.coords_label.setText(f"x {x:9.2f} m   y {y:9.2f} m")
        )
        self.canvas.scaleChanged.connect(
            lambda ppm: self.zoom_label.setText(f"{ppm:.1f} px/m  ·  1:{_ratio(ppm)}")
        )
        self.scene.selectionChanged.connect(self._on_selection)
        self.canvas.measure.activeChanged.connect(self._on_measure_active)
        self.canvas.measure.measured.connect(self.statusBar().showMessage)
        self.snapping.snapped.connect(self._on_snapped)
        self.layers_panel.visibilityChanged.connect(self._on_layer_visibility)
        self.cues_panel.runRequested.connect(self.run_cues)
        self.cues_panel.cancelRequested.connect(self.runner.cancel)
        self.runner.progress.connect(self.cues_panel.set_progress)
        self.runner.cueFinished.connect(self._on_cue_run)
        self.runner.finished.connect(self._on_runs_finished)
        self.proposals_panel.selected.connect(self._on_proposal_selected)
        self.proposals_panel.acceptRequested.connect(self.accept)
        self.proposals_panel.rejectRequested.connect(self.reject_many)
        self.proposals_panel.selectedMany.connect(self._on_many_selected)
        self.canvas.areaSelected.connect(self.select_in_area)
        self.proposals_panel.threshold.valueChanged.connect(self.settings.set_accept_threshold)
        self.proposals_panel.threshold.valueChanged.connect(
            lambda value: self.act_accept_all.setText(accept_all_text(value))
        )
        self.proposals_panel.reviewable.connect(self._update_review_actions)
        self.evaluator.evaluated.connect(self.metrics_panel.show_result)
        self.evaluator.busy.connect(self.metrics_panel.set_busy)
        self.evaluator.failed.connect(lambda _l, e: self.show_error_message(f"Evaluation: {e}"))
        self.validator.validated.connect(self._on_validated)
        self.validator.failed.connect(lambda e: self.show_error_message(f"Validator: {e}"))
        self.validator_panel.selected.connect(self._on_problem_selected)
        self.validator_panel.kept.connect(self._on_problem_kept)
        self.attributes_panel.roomEdited.connect(self.set_room_attribute)
        self.attributes_panel.doorEdited.connect(self.set_door_attributes)
        self.files.guard = self.may_write
        self.exports.guard = self.may_write
        self.files.recentChanged.connect(self._fill_recent)
        self.files.message.connect(self.status)
        self.exports.message.connect(self.status)

    def screen_key(self) -> str:
        """The screen a layout is saved for: its logical size and pixel ratio."""
        screen = self.screen()
        if screen is None:
            return ""
        g = screen.availableGeometry()
        return f"{g.width()}x{g.height()}@{screen.devicePixelRatio():g}"

    def _layout_fits(self) -> bool:
        """Whether the restored geometry lies on one screen's available area."""
        frame = self.frameGeometry()
        screens = [s.availableGeometry() for s in self.screen().virtualSiblings()]
        return any(
            g.width() >= frame.width() and g.height() >= frame.height() and g.intersects(frame)
            for g in screens
        )

    def _restore_settings(self) -> bool:
        """Layers, threshold and the saved layout; False when there was no layout, or
        it was saved for another screen or does not fit this one (then dropped)."""
        restored = False
        geometry, state = self.settings.window_state()
        if geometry is not None and self.settings.window_screen() == self.screen_key():
            restored = self.restoreGeometry(geometry) and self._layout_fits()
            if restored and state is not None:
                restored = self.restoreState(state)
        if geometry is not None and not restored:
            self.settings.clear_window_state()
        for layer_key, item in self.layers_panel.items.items():
            default = item.checkState(0) == Qt.CheckState.Checked
            visible = self.settings.layer_visible(layer_key, default)
            self.layers_panel.set_visible(layer_key, visible)
            self.scene.set_layer_visible(layer_key, visible)
        self.proposals_panel.threshold.setValue(self.settings.accept_threshold())
        return restored

    def showEvent(self, event: QShowEvent) -> None:
        if self._needs_layout:
            self.default_layout()
        super().showEvent(event)
        if not self._layout_checked:
            self._layout_checked = True
            QTimer.singleShot(0, self._check_layout)

    def _check_layout(self) -> None:
        """A restored layout that squeezes the canvas gives way to the default one."""
        if self.canvas.width() < MIN_RESTORED_SHARE * self.width():
            self.default_layout()

    # ------------------------------------------------------------------ documents

    def open_document(
        self, doc: Document, path: str | Path | None = None, title: str | None = None
    ) -> None:
        """Show ``doc`` (already loaded), replacing the open one without asking; a
        bundled sample opens as an untitled copy."""
        from floored.app.launch import place_of

        self.files.discard_recovery()
        path, title = place_of(path, title)
        self.session.set_document(doc, path, title=title)

    def open_path(self, path: str | Path) -> bool:
        """Open a file, asking about unsaved changes first."""
        return self.files.open_path(path)

    def open_sample(self) -> None:
        from floored.app.launch import load_sample

        if not self.files.maybe_save():
            return
        doc, path, title = load_sample()
        self.open_document(doc, path, title)

    def _fill_recent(self) -> None:
        self.recent_menu.clear()
        recent = self.settings.recent_files()
        for i, path in enumerate(recent):
            action = self.recent_menu.addAction(f"&{i + 1}  {Path(path).name}")
            action.setToolTip(path)
            action.setStatusTip(path)
            action.triggered.connect(lambda _=False, p=path: self._open_recent(p))
        if not recent:
            self.recent_menu.addAction("No recent files").setEnabled(False)

    def _open_recent(self, path: str) -> None:
        if not Path(path).exists():
            dialogs.error(self, "Cannot open document", f"{path}: no such file")
            self.settings.remove_recent(path)
            self._fill_recent()
            return
        self.files.open_path(path)

    # ------------------------------------------------------------------ refreshing

    def _update_title(self) -> None:
        """``name — floored``, with ``*`` after the name while there are unsaved changes."""
        self.setWindowTitle(f"{self.session.title}[*] — floored")
        self.setWindowModified(self.session.modified)

    def _on_replaced(self) -> None:
        doc = self.session.doc
        self._update_title()
        self._update_north()
        self.runner.cancel()
        self._baselines.clear()
        self.proposals_panel.clear()
        self.cues_panel.reset()
        self.scene.set_highlight(None)
        self.scene.set_proposals([])
        self.validator_panel.clear()
        self.scene.set_problem(None)
        self.validator.request(now=True)
        self.selection_label.setText("")
        self.canvas.measure.clear()
        self.scene.set_data(doc)
        self._refresh_map()
        self.canvas.update_scene_rect()
        self.fit()
        self._truth_copy = None
        self.evaluator.forget()
        has_truth = doc.truth is not None
        self.metrics_panel.set_available(has_truth)
        available = {"truth": has_truth, "samples": bool(doc.landmarks), "traces": bool(doc.traces)}
        self._available = available
        self.layers_panel.set_counts(self.scene.counts, available)
        if has_truth:
            import copy

            self._truth_copy = copy.deepcopy(doc.truth)
            self.evaluator.request(
                "uncorrected",
                self.session.uncorrected_map(),
                self._truth_copy,
                self.session.revision,
                now=True,
            )
            self._request_metrics()
        self._update_mode()

    def _on_changed(self) -> None:
        self._update_title()
        self._update_north()
        self._refresh_review()
        self._update_mode()
        if not self._map_dirty:  # rebuild after the event that caused the change
            self._map_dirty = True
            QTimer.singleShot(0, self._refresh_map)
        self._request_metrics()
        self.validator.request()

    def _refresh_map(self) -> None:
        self._map_dirty = False
        fmap = self.session.uncorrected_map() if self.show_before else self.session.current_map()
        kinds = {lm.id: lm.kind for lm in self.session.doc.landmarks}
        self.scene.set_traces(self.session.doc, fmap)  # in the plan's frame
        self.scene.set_map(fmap, None if self.show_before else self.editor, kinds)
        self.scene.set_scale(self.canvas.pixels_per_metre)
        self.layers_panel.set_counts(self.scene.counts, self._available)
        self._show_attributes()

    def flush(self) -> None:
        """Apply a pending canvas rebuild now (tests and screenshots call this)."""
        if self._map_dirty:
            self._refresh_map()

    def stale_keys(self, proposals: list[Proposal]) -> set[str]:
        """Keys of the proposals whose objects were edited, moved or deleted after
        their cue ran (or whose edits since were undone): they wait for a new run."""
        out: set[str] = set()
        changed: dict[frozenset[int], set[str]] = {}
        for p in proposals:
            baseline = self._baselines.get(p.key)
            if baseline is None:
                continue
            if baseline not in changed:
                changed[baseline] = self.session.changed_since(baseline)
            if changed[baseline] & set(p.objects):
                out.add(p.key)
        return out

    def _refresh_review(self) -> None:
        accepted, rejected = self.session.review_states()
        proposals = self.proposals_panel.proposals()
        stale = self.stale_keys(proposals)
        states = {}
        for p in proposals:
            states[p.key] = (
                "rejected"
                if p.key in rejected
                else "accepted"
                if p.key in accepted
                else "stale"
                if p.key in stale
                else "pending"
            )
        self.proposals_panel.refresh(states)
        self.scene.set_proposals(
            [ReviewMark(p, states[p.key]) for p in self.proposals_panel.proposals()]
        )
        self.layers_panel.set_counts(self.scene.counts, self._available)

    def _request_metrics(self) -> None:
        if self._truth_copy is not None:
            self.evaluator.request(
                "current", self.session.current_map(), self._truth_copy, self.session.revision
            )

    def _update_mode(self) -> None:
        fmap = self.session.doc.map
        if self.show_before:
            self.mode_label.setText("Before: uncorrected map (read only)")
            return
        source = (
            "raw input" if fmap is None else ("optimized" if fmap.source == "optimized" else "plan")
        )
        edits = self.session.stack.index()
        self.mode_label.setText(
            f"After: current map ({source})"
            + (f" · {edits} edit{'s' * (edits != 1)}" if edits else "")
        )

    # ------------------------------------------------------------------ view

    def fit(self) -> None:
        self.canvas.fit()

    def set_before(self, before: bool) -> None:
        """Show the uncorrected map (read only) or the current one."""
        self.show_before = before
        self.act_before.setChecked(before)
        self.act_after.setChecked(not before)
        self._refresh_map()
        self._update_mode()
        self.update_hint()

    def _on_layer_visibility(self, key: str, visible: bool) -> None:
        self.scene.set_layer_visible(key, visible)
        self.settings.set_layer_visible(key, visible)

    def _on_selection(self) -> None:
        self._show_attributes()
        self.update_hint()
        selected = self.scene.selected_element()
        for action in (self.act_move_selection, self.act_rotate_selection):
            action.setEnabled(selected is not None)
        if selected is None:
            self.selection_label.setText("")
            return
        kind, ident = selected
        fmap = self.session.current_map()
        if kind == "room":
            room = next((r for r in fmap.rooms if r.id == ident), None)
            if room is not None:
                area = ring_polygon(room.polygon).area
                self.selection_label.setText(f"Room {ident} · {room.shape} · {area:.1f} m²")
        else:
            wall = next((w for w in fmap.walls if w.id == ident), None)
            if wall is not None:
                length = LineString([wall.a, wall.b]).length
                sd = wall_error_text(fmap, ident)
                placed = f" · placed to {sd} (standard error)" if sd else ""
                self.selection_label.setText(f"Wall {ident} · {length:.2f} m{placed}")

    def _show_attributes(self) -> None:
        """The attributes dock shows the one selected room or door."""
        panel = self.attributes_panel
        door = self.scene.selected_door()
        if door is not None:
            landmark = next((lm for lm in self.session.doc.landmarks if lm.id == door), None)
            if landmark is not None:
                panel.show_door(landmark, landmark_error_text(self.session.current_map(), door))
                return
        selected = self.scene.selected_elements()
        if len(selected) == 1 and selected[0][0] == "room":
            fmap = self.session.current_map()
            room = next((r for r in fmap.rooms if r.id == selected[0][1]), None)
            if room is not None:
                panel.show_room(room)
                return
        if len(selected) == 1:
            sd = wall_error_text(self.session.current_map(), selected[0][1])
            placed = f"; the solve placed it to {sd}" if sd else ""
            panel.show_nothing(f"Wall {selected[0][1]}: walls have no attributes{placed}")
        elif selected:
            panel.show_nothing(f"{len(selected)} elements selected: select one room or door")
        else:
            panel.show_nothing()

    def set_room_attribute(self, room_id: str, key: str, value: str) -> bool:
        """Name, number or use of a room (``""`` clears it), as one undo step."""
        if self.show_before:
            self.status("The uncorrected map is read only: switch to After to edit")
            return False
        return self.session.push(set_room_attributes(room_id, {key: value}), edit=False)

    def set_door_attributes(self, landmark_id: str, width: float | None, kind: str | None) -> bool:
        """A door's width (metres; None: the default) and type, as one undo step."""
        try:
            command = SetDoorAttributes(landmark_id, width, kind)
        except ValueError as exc:
            self.show_error_message(str(exc))
            return False
        return self.session.push(command, edit=False)

    # ------------------------------------------------------------------ cues

    def run_cues(self, jobs: list[CueJob]) -> None:
        """Run cues off the GUI thread on a snapshot of the document."""
        if self.runner.running:
            self.status("A cue run is already going")
            return
        self._run_generation = self.session.generation
        self._run_baseline = self.session.done_edits()
        if self.runner.run(self.session.snapshot(), jobs):
            names = [job.cue_class.name for job in jobs]
            self.cues_panel.set_running(True, names)
            self.act_cancel.setEnabled(True)
            self.act_run_all.setEnabled(False)
            self.status(f"Running {', '.join(names)}…")

    def _on_cue_run(self, run: CueRun) -> None:
        if self._run_generation != self.session.generation:
            return  # proposals for a document that is no longer open
        self.cues_panel.show_run(run)
        if not run.error and not run.canceled:
            for p in run.proposals:
                self._baselines[p.key] = self._run_baseline
            self.proposals_panel.set_run(run.cue_id, run.name, run.proposals)
            self._refresh_review()
        if run.error:
            self.show_error_message(f"cue {run.name} failed: {run.error}")

    def _on_runs_finished(self, runs: list[CueRun]) -> None:
        self.act_cancel.setEnabled(False)
        self.act_run_all.setEnabled(True)
        if self._run_generation != self.session.generation:
            self.cues_panel.set_running(False)  # a run for the document closed since
            return
        self.cues_panel.finish(runs)
        if self.proposals_panel.current() is None:
            self.proposals_panel.next_pending()
        errors = [r for r in runs if r.error]
        if errors:  # last, so that it is what the status bar shows
            self.show_error_message("; ".join(f"cue {r.name} failed: {r.error}" for r in errors))
        else:
            total = sum(len(r.proposals) for r in runs)
            self.status(f"{total} proposals to review" if total else "No proposals")

    # ------------------------------------------------------------------ review

    def accept(self, proposals: list[Proposal]) -> int:
        """Accept proposals through the undo stack; move on to the next one."""
        stale = self.stale_keys(proposals)
        if stale:
            proposals = [p for p in proposals if p.key not in stale]
            self.show_error_message(
                f"{len(stale)} stale proposal{'s' * (len(stale) != 1)} not accepted: "
                "their objects changed after the cue ran; run it again"
            )
        if not proposals:
            return 0
        if self.show_before:
            self.set_before(False)
        n = self.session.accept(proposals)
        if n:
            self.status(f"Accepted {n} proposal{'s' * (n != 1)}")
            self.proposals_panel.next_pending()
        return n

    def reject_many(self, proposals: list[Proposal]) -> int:
        """Reject proposals as one undo step; move on to the next one."""
        if len(proposals) == 1:
            return int(self.reject(proposals[0]))
        n = self.session.reject_many(proposals)
        if n:
            self.status(f"Rejected {n} proposals: the cues will not propose them again")
            self.proposals_panel.next_pending()
        return n

    def proposal_geometry(self, proposal: Proposal) -> BaseGeometry | None:
        """Where a proposal is on the canvas: its geometry, or the elements it names."""
        if proposal.geometry is not None:
            return proposal.geometry
        return objects_geometry(self.session.current_map(), proposal.objects)

    def select_in_area(self, rect: QRectF, add: bool = False) -> int:
        """Select the listed proposals that a model rectangle touches (a rubber band);
        ``add`` keeps the ones already selected. Returns how many are selected."""
        area = box(rect.left(), rect.top(), rect.right(), rect.bottom())
        inside = [
            p
            for p in self.proposals_panel.proposals()
            if (geom := self.proposal_geometry(p)) is not None and geom.intersects(area)
        ]
        n = self.proposals_panel.select_many(inside, add=add)
        self.status(f"{n} proposal{'s' * (n != 1)} selected" if n else "No proposal there")
        return n

    def _on_many_selected(self, proposals: list[Proposal]) -> None:
        parts = [g for p in proposals if (g := self.proposal_geometry(p)) is not None]
        self.scene.set_highlight(unary_union(parts) if parts else None)

    def reject(self, proposal: Proposal) -> bool:
        ok = self.session.reject(proposal)
        if ok:
            self.status("Rejected: the cue will not propose it again")
            self.proposals_panel.next_pending()
        return ok

    def _update_review_actions(self, accept: bool, reject: bool, accept_all: bool) -> None:
        self.act_accept.setEnabled(accept)
        self.act_reject.setEnabled(reject)
        self.act_accept_all.setEnabled(accept_all)

    def _on_proposal_selected(self, proposal: Proposal | None) -> None:
        if proposal is None:
            self.scene.set_highlight(None)
            return
        geom = self.proposal_geometry(proposal)
        self.scene.set_highlight(geom)
        rect = geometry_rect(geom)
        if rect is not None:
            self.canvas.frame(rect)
        state = self.proposals_panel.state(proposal)
        self.status(
            f"{proposal.cue} · {proposal.kind} · {proposal.confidence:.2f} · {state}: "
            f"{proposal.message}"
        )

    # ------------------------------------------------------------------ validator

    def _on_validated(self, result: Validation) -> None:
        self.validator_panel.show_result(result)
        n = len(result.problems)
        self.docks["validator"].setWindowTitle(f"Validator ({n})" if n else "Validator")

    def _on_problem_selected(self, problem: Problem | None) -> None:
        """Frame a problem the person selected, highlight it and select its rooms and
        walls (so that Delete or a drag fixes it, through undo)."""
        if problem is None:
            self.scene.set_problem(None)
            return
        if self.show_before:  # problems are the current map's
            self.set_before(False)
        self.flush()
        self.scene.set_problem(problem.geometry, problem.severity)
        rect = geometry_rect(problem.geometry)
        if rect is not None:
            self.canvas.zoom_to(rect)
        self.scene.select_elements(problem.objects)
        self.status(f"{problem.severity.capitalize()}: {problem.message}")

    def _on_problem_kept(self, problem: Problem | None) -> None:
        """A new check: the selected problem's new geometry, or no highlight (fixed)."""
        if problem is None:
            self.scene.set_problem(None)
        else:
            self.scene.set_problem(problem.geometry, problem.severity)

    def show_validator(self) -> None:
        """Show the validator dock in front of the docks tabbed with it."""
        dock = self.docks["validator"]
        dock.show()
        dock.raise_()

    def toggle_validator(self) -> None:
        """View > Validator: bring the dock to the front, or close it when in front."""
        dock = self.docks["validator"]
        if in_front(dock):
            dock.close()
        else:
            self.show_validator()
        self.act_validator.setChecked(not dock.isHidden())

    def may_write(self, action: str) -> bool:
        """Before a save or export: True when the plan has no errors, or the person
        chose to go on despite them (else the validator is shown)."""
        errors = self.validator.current().errors
        if not errors:
            return True
        if dialogs.ask_despite_errors(self, action, [p.message for p in errors]):
            return True
        self.show_validator()
        n = len(errors)
        self.status(f"{action} canceled: the plan has {n} error{'s' * (n != 1)}")
        return False

    # ------------------------------------------------------------------ editing

    def move_selection(self) -> bool:
        """Edit > Move selection: move the selected rooms and walls by a typed (dx, dy)."""
        if not self.scene.selected_elements():
            self.status("Select a room or a wall to move")
            return False
        answer = dialogs.ask_move(self)
        if answer is None:
            return False
        dx, dy = answer
        done = self.editor.move_selected(dx, dy)
        if done:
            self.status(f"Moved the selection by ({dx:+.3f}, {dy:+.3f}) m")
        return done

    def rotate_selection(self) -> bool:
        """Edit > Rotate selection: turn the selected rooms and walls by typed degrees
        (counter-clockwise) about their centroid."""
        if not self.scene.selected_elements():
            self.status("Select a room or a wall to rotate")
            return False
        degrees = dialogs.ask_rotate(self)
        if degrees is None:
            return False
        done = self.editor.rotate_selected(degrees)
        if done:
            self.status(f"Rotated the selection by {degrees:+.2f}° about its centroid")
        return done

    def escape(self) -> None:
        """Esc: leave the Measure tool, or else select nothing."""
        if self.canvas.measure.active:
            self.canvas.measure.set_active(False)
        else:
            self.scene.clearSelection()

    def _on_measure_active(self, _on: bool) -> None:
        self.statusBar().clearMessage()
        self.update_hint()

    def update_hint(self) -> None:
        """The status bar's hint for the tool in use and what is selected."""
        self.hint_label.setText(self.tool_hint())

    def tool_hint(self) -> str:
        """What the mouse does now, in one line."""
        if self.canvas.measure.active:
            return (
                "Measure: click the start and the end (or drag); a third click starts "
                "anew · Esc leaves"
            )
        if self.show_before:
            return "Before: the uncorrected map, read only · B or After shows the current map"
        free = "Ctrl or Alt while dragging: no snapping" if self.snapping.enabled else "S snaps"
        if self.scene.selected_door() is not None:
            return "Door: its width and type are in the Attributes panel · Esc selects nothing"
        selected = self.scene.selected_elements()
        if len(selected) > 1:
            return "Selection: Edit > Move or Rotate selection types a move · Esc selects nothing"
        if selected and selected[0][0] == "room":
            return (
                "Room: drag to move · grips move a corner, the round grip rotates · "
                f"Delete removes · name it in Attributes · {free}"
            )
        if selected:
            return f"Wall: drag to move · drag an end grip · Delete removes · {free}"
        return (
            "Select: click a room, wall or door · drag on empty canvas selects proposals · "
            "wheel zooms · middle drag pans · M measures"
        )

    def _update_north(self) -> None:
        georef = self.session.doc.georef
        self.canvas.north_arrow.set_bearing(
            float(georef.get("rotation_deg", 0.0)) if georef is not None else None
        )

    def edit_georef(self) -> bool:
        """Edit > Georeference: type an origin and bearing, or two control points."""
        changed, georef = dialogs.ask_georef(self, self.session.doc.georef)
        return changed and self.set_georef(georef)

    def set_georef(self, georef: dict[str, float] | None) -> bool:
        """Set (None: remove) the document's georeference, as one undo step; the north
        arrow and the GeoJSON export follow it."""
        if georef == self.session.doc.georef:
            return False
        done = self.session.push(SetGeoref(georef), edit=False)
        if done:
            self.status(SetGeoref(georef).text)
        return done

    def set_proposal_display(self, display: str) -> None:
        """View > Other proposals: faintly, hidden or in full (remembered)."""
        self.scene.set_proposal_display(display)
        self.settings.set_choice("proposal_display", display)
        self.proposal_display_actions[display].setChecked(True)

    def set_snapping(self, on: bool) -> None:
        """Edit > Snap: whether drags snap (remembered)."""
        self.snapping.enabled = on
        self.settings.set_choice("snap", "on" if on else "off")
        self.update_hint()
        if self.act_snap.isChecked() != on:
            self.act_snap.setChecked(on)
        self.status(
            "Snapping on: drags snap to vertices, walls, edges, right angles and the grid "
            "(hold Ctrl or Alt to drag freely)"
            if on
            else "Snapping off"
        )

    def _on_snapped(self, text: str) -> None:
        if text:
            self.statusBar().showMessage(f"{text} · hold Ctrl or Alt to drag freely", 3000)

    def delete_selected(self) -> None:
        if self.show_before:
            self.status("The uncorrected map is read only: switch to After to edit")
            return
        if not self.editor.delete_selected():
            self.status("Select a room or a wall to delete")

    # ------------------------------------------------------------------ dialogs

    def show_plugins(self) -> PluginsDialog:
        dialog = PluginsDialog(self.registry, self)
        dialog.setModal(False)
        dialog.show()
        return dialog

    def show_shortcuts(self) -> None:
        """Help > Keyboard shortcuts: read from the window's actions."""
        dialogs.info(self, "Keyboard shortcuts", shortcuts_html(self))

    def show_about(self) -> None:
        from floored import __version__

        dialogs.info(
            self,
            "About floored",
            f"floored {__version__}: turn rough crowdsourced "
            "indoor maps into accurate floor plans.",
        )

    def status(self, text: str) -> None:
        self.statusBar().showMessage(text, 8000)

    def show_error_message(self, text: str) -> None:
        """An error that does not need a dialog: the status bar, in one line."""
        self.statusBar().showMessage(f"Error: {text}", 15000)
        self.last_error = text

    # ------------------------------------------------------------------ closing

    def closeEvent(self, event: QCloseEvent) -> None:
        if not self.files.maybe_save():
            event.ignore()
            return
        self.runner.cancel()
        self.evaluator.stop()
        self.validator.stop()
        self.pool.wait(10000)
        self.validator.pool.wait(10000)
        self.files.shutdown()
        self.settings.set_window_state(self.saveGeometry(), self.saveState(), self.screen_key())
        self.settings.sync()
        event.accept()


def in_front(dock: QDockWidget) -> bool:
    """Whether a dock shows (Qt keeps the docks tabbed behind another "visible",
    parked out of sight)."""
    return dock.isVisible() and not dock.visibleRegion().isEmpty()


def _ratio(pixels_per_metre: float, dpi: float = 96.0) -> str:
    """The drawing scale on a screen of ``dpi``: 1:N."""
    metres_per_pixel = 1.0 / max(pixels_per_metre, 1e-9)
    n = metres_per_pixel * dpi / 0.0254
    return f"{n:,.0f}" if n >= 10 else f"{n:.1f}"
