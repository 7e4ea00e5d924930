"""The editor's main window: canvas in the middle, docks around it, menus and toolbar.

It wires the parts together and holds no model logic: the session owns the document
and its undo stack, panels show and ask, workers compute off the GUI thread.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QCloseEvent
from PySide6.QtWidgets import (
    QDockWidget,
    QLabel,
    QMainWindow,
    QUndoView,
    QWidget,
)
from shapely.geometry import LineString

from floored.app import dialogs
from floored.app.canvas import MapCanvas
from floored.app.cues_panel import CuesPanel
from floored.app.editing import Editor
from floored.app.exports import ExportMenu
from floored.app.files import AUTOSAVE_MS, FileController
from floored.app.layers import MapScene, ReviewMark
from floored.app.layers_panel import LayersPanel
from floored.app.metrics_dock import MetricsPanel
from floored.app.paths import geometry_rect, objects_geometry
from floored.app.plugins_dialog import PluginsDialog
from floored.app.proposals_panel import ProposalsPanel
from floored.app.session import Session
from floored.app.settings import Settings
from floored.app.window_actions import SHORTCUTS, build_actions, build_menus, build_toolbar
from floored.app.workers import CueJob, CueRunner, Evaluator, Pool
from floored.cues.api import Proposal
from floored.geometry import ring_polygon
from floored.model import Document
from floored.pipeline import CueRun
from floored.registry import Registry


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
        self.files = FileController(self.session, self.settings, self, self.pool, autosave_ms)
        self.exports = ExportMenu(self.session, self.settings, self)
        self.scene = MapScene(self)
        self.canvas = MapCanvas(self.scene, self)
        self.editor = Editor(self.session, self.scene)
        self.show_before = False
        self._map_dirty = False
        self._truth_copy = None
        self._available: dict[str, bool] = {}
        self._run_generation = -1
        self.last_error = ""
        self.setCentralWidget(self.canvas)

        self.layers_panel = LayersPanel()
        self.cues_panel = CuesPanel(self.registry)
        self.proposals_panel = ProposalsPanel()
        self.metrics_panel = MetricsPanel()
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
        self._restore_settings()
        if self.settings.window_state()[0] is None:  # first start: large, but on screen
            screen = self.screen().availableGeometry() if self.screen() else None
            width = min(1600, int(screen.width() * 0.92)) if screen else 1600
            height = min(1000, int(screen.height() * 0.92)) if screen else 1000
            self.resize(width, height)
            self.default_dock_sizes()
        self.session.set_document(Document(), None, title="untitled")

    # ------------------------------------------------------------------ building

    def default_dock_sizes(self) -> None:
        """Docks that leave the canvas at least half the window."""
        w, h = max(self.width(), 640), max(self.height(), 480)
        d = self.docks
        self.resizeDocks(
            [d["layers"], d["proposals"]],
            [min(290, int(w * 0.19)), min(430, int(w * 0.27))],
            Qt.Orientation.Horizontal,
        )
        self.resizeDocks(
            [d["layers"], d["cues"]], [int(h * 0.24), int(h * 0.56)], Qt.Orientation.Vertical
        )
        self.resizeDocks(
            [d["proposals"], d["metrics"]], [int(h * 0.47), int(h * 0.33)], Qt.Orientation.Vertical
        )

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
        history = self._dock("history", "History", self.undo_view, right)
        self.tabifyDockWidget(metrics, history)
        metrics.raise_()
        self.setCorner(Qt.Corner.BottomLeftCorner, left)
        self.setCorner(Qt.Corner.BottomRightCorner, right)

    def _build_status(self) -> None:
        bar = self.statusBar()
        self.selection_label = QLabel("")
        self.mode_label = QLabel("")
        self.zoom_label = QLabel("")
        self.coords_label = QLabel("x —  y —")
        self.coords_label.setMinimumWidth(190)
        self.coords_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        for label in (self.selection_label, self.mode_label, self.zoom_label, self.coords_label):
            bar.addPermanentWidget(label)

    def _connect(self) -> None:
        s = self.session
        s.changed.connect(self._on_changed)
        s.replaced.connect(self._on_replaced)
        s.modifiedChanged.connect(self.setWindowModified)
        s.error.connect(self.show_error_message)
        self.canvas.cursorMoved.connect(
            lambda x, y: self.coords_label.setText(f"x {x:9.2f} m   y {y:9.2f} m")
        )
        self.canvas.scaleChanged.connect(
            lambda ppm: self.zoom_label.setText(f"{ppm:.1f} px/m  ·  1:{_ratio(ppm)}")
        )
        self.scene.selectionChanged.connect(self._on_selection)
        self.layers_panel.visibilityChanged.connect(self._on_layer_visibility)
        self.cues_panel.runRequested.connect(self.run_cues)
        self.cues_panel.cancelRequested.connect(self.runner.cancel)
        self.runner.progress.connect(self.cues_panel.set_progress)
        self.runner.cueFinished.connect(self._on_cue_run)
        self.runner.finished.connect(self._on_runs_finished)
        self.proposals_panel.selected.connect(self._on_proposal_selected)
        self.proposals_panel.acceptRequested.connect(self.accept)
        self.proposals_panel.rejectRequested.connect(self.reject)
        self.proposals_panel.threshold.valueChanged.connect(self.settings.set_accept_threshold)
        self.evaluator.evaluated.connect(self.metrics_panel.show_result)
        self.evaluator.busy.connect(self.metrics_panel.set_busy)
        self.evaluator.failed.connect(lambda _l, e: self.show_error_message(f"Evaluation: {e}"))
        self.files.recentChanged.connect(self._fill_recent)
        self.files.message.connect(self.status)
        self.exports.message.connect(self.status)

    def _restore_settings(self) -> None:
        geometry, state = self.settings.window_state()
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None:
            self.restoreState(state)
        for layer_key, item in self.layers_panel.items.items():
            default = item.checkState(0) == Qt.CheckState.Checked
            visible = self.settings.layer_visible(layer_key, default)
            self.layers_panel.set_visible(layer_key, visible)
            self.scene.set_layer_visible(layer_key, visible)
        self.proposals_panel.threshold.setValue(self.settings.accept_threshold())

    # ------------------------------------------------------------------ documents

    def open_document(
        self, doc: Document, path: str | Path | None = None, title: str | None = None
    ) -> None:
        """Show ``doc`` (already loaded), replacing the open one without asking."""
        self.files.discard_recovery()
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

    def _on_replaced(self) -> None:
        doc = self.session.doc
        self.setWindowTitle(f"{self.session.title}[*] — floored")
        self.setWindowModified(self.session.modified)
        self.proposals_panel.clear()
        self.scene.set_highlight(None)
        self.scene.set_data(doc)
        self._refresh_map()
        self.canvas.update_scene_rect()
        self.fit()
        self._truth_copy = None
        self.evaluator.forget()
        self.runner.cancel()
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
        self.setWindowTitle(f"{self.session.title}[*] — floored")
        self._refresh_review()
        self._update_mode()
        if not self._map_dirty:  # rebuild after the event that caused the change
            self._map_dirty = True
            QTimer.singleShot(0, self._refresh_map)
        self._request_metrics()

    def _refresh_map(self) -> None:
        self._map_dirty = False
        fmap = self.session.uncorrected_map() if self.show_before else self.session.current_map()
        kinds = {lm.id: lm.kind for lm in self.session.doc.landmarks}
        self.scene.set_traces(self.session.doc, fmap)  # in the plan's frame
        self.scene.set_map(fmap, None if self.show_before else self.editor, kinds)
        self.scene.set_scale(self.canvas.pixels_per_metre)
        self.layers_panel.set_counts(self.scene.counts, self._available)

    def flush(self) -> None:
        """Apply a pending canvas rebuild now (tests and screenshots call this)."""
        if self._map_dirty:
            self._refresh_map()

    def _refresh_review(self) -> None:
        accepted, rejected = self.session.review_states()
        states = {}
        for p in self.proposals_panel.proposals():
            states[p.key] = (
                "rejected" if p.key in rejected else "accepted" if p.key in accepted else "pending"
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

    def _on_layer_visibility(self, key: str, visible: bool) -> None:
        self.scene.set_layer_visible(key, visible)
        self.settings.set_layer_visible(key, visible)

    def _on_selection(self) -> None:
        selected = self.scene.selected_element()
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
                self.selection_label.setText(f"Wall {ident} · {length:.2f} m")

    # ------------------------------------------------------------------ cues

    def run_cues(self, jobs: list[CueJob]) -> None:
        """Run cues off the GUI thread on a snapshot of the document."""
        if self.runner.running:
            self.status("A cue run is already going")
            return
        self._run_generation = self.session.generation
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
            self.proposals_panel.set_run(run.cue_id, run.name, run.proposals)
            self._refresh_review()
        if run.error:
            self.show_error_message(f"cue {run.name} failed: {run.error}")

    def _on_runs_finished(self, runs: list[CueRun]) -> None:
        self.cues_panel.finish(runs)
        self.act_cancel.setEnabled(False)
        self.act_run_all.setEnabled(True)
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
        if self.show_before:
            self.set_before(False)
        n = self.session.accept(proposals)
        if n:
            self.status(f"Accepted {n} proposal{'s' * (n != 1)}")
            self.proposals_panel.next_pending()
        return n

    def reject(self, proposal: Proposal) -> bool:
        ok = self.session.reject(proposal)
        if ok:
            self.status("Rejected: the cue will not propose it again")
            self.proposals_panel.next_pending()
        return ok

    def _on_proposal_selected(self, proposal: Proposal | None) -> None:
        if proposal is None:
            self.scene.set_highlight(None)
            return
        geom = (
            proposal.geometry
            if proposal.geometry is not None
            else objects_geometry(self.session.current_map(), proposal.objects)
        )
        self.scene.set_highlight(geom)
        rect = geometry_rect(geom)
        if rect is not None:
            self.canvas.frame(rect)
        state = self.proposals_panel.state(proposal)
        self.status(
            f"{proposal.cue} · {proposal.kind} · {proposal.confidence:.2f} · {state}: "
            f"{proposal.message}"
        )

    # ------------------------------------------------------------------ editing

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
        rows = "".join(
            f"<tr><td><b>{k}</b>&nbsp;&nbsp;</td><td>{v}</td></tr>" for k, v in SHORTCUTS
        )
        dialogs.info(self, "Keyboard shortcuts", f"<table>{rows}</table>")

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
        self.pool.wait(10000)
        self.files.shutdown()
        self.settings.set_window_state(self.saveGeometry(), self.saveState())
        self.settings.sync()
        event.accept()


def _ratio(pixels_per_metre: float, dpi: float = 96.0) -> str:
    """The drawing scale on a screen of ``dpi``: 1:N."""
    metres_per_pixel = 1.0 / max(pixels_per_metre, 1e-9)
    n = metres_per_pixel * dpi / 0.0254
    return f"{n:,.0f}" if n >= 10 else f"{n:.1f}"
