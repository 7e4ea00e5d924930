"""The main window's actions (with shortcuts, icons and tooltips), menus and toolbar.

One QAction per command, shared by its menu entry, its toolbar button and its shortcut.
"""

from __future__ import annotations

import functools
import html
from collections.abc import Callable
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QMenu, QToolBar, QWidget

from floored.app.icons import icon

if TYPE_CHECKING:
    from floored.app.main_window import MainWindow

MOUSE = (
    ("Wheel", "zoom about the cursor"),
    ("Middle or right drag, Space+drag", "pan"),
    ("Click", "select a room, wall or door (the Attributes panel shows it)"),
    ("Drag a room or wall", "move it; its grips move a corner or an end; the round grip rotates"),
    ("Ctrl or Alt while dragging", "no snapping for this drag"),
    ("Drag on empty canvas", "select the proposals it touches (Shift adds); A / R act on all"),
)
"""What the mouse does: gestures have no actions, so they are listed here; every key is
read from the window's actions (:func:`shortcut_rows`)."""


def action_name(action: QAction) -> str:
    """An action's name for the shortcuts list: its ``help`` property, else its text
    without mnemonics and ellipsis."""
    name = action.property("help")
    if isinstance(name, str) and name:
        return name
    text = action.text().replace("&&", "\0").replace("&", "").replace("\0", "&")
    return text.replace("…", "").strip()


def shortcut_rows(widget: QWidget) -> list[tuple[str, str]]:
    """(keys, name) of every action of ``widget`` and of its menus that has a shortcut,
    in the order they were added: the Help > Keyboard shortcuts table, never out of
    date."""
    actions: list[QAction] = []
    for action in [
        *widget.actions(),
        *(a for menu in widget.findChildren(QMenu) for a in menu.actions()),
    ]:
        if not any(action is seen for seen in actions):  # a menu's and the window's
            actions.append(action)
    rows = []
    for action in actions:
        keys = [
            k.toString(QKeySequence.SequenceFormat.NativeText)
            for k in action.shortcuts()
            if not k.isEmpty()
        ]
        if keys:
            rows.append((" / ".join(keys), action_name(action)))
    return rows


def shortcuts_html(widget: QWidget) -> str:
    """The keyboard shortcuts of ``widget``'s actions, then the mouse, as tables."""

    def table(rows: list[tuple[str, str]] | tuple[tuple[str, str], ...]) -> str:
        return (
            "<table>"
            + "".join(
                f"<tr><td><b>{html.escape(k)}</b>&nbsp;&nbsp;</td><td>{html.escape(v)}</td></tr>"
                for k, v in rows
            )
            + "</table>"
        )

    return f"<h4>Keys</h4>{table(shortcut_rows(widget))}<h4>Mouse</h4>{table(MOUSE)}"


def _action(
    w: MainWindow,
    text: str,
    slot: Callable[[], object],
    shortcut: str | QKeySequence | QKeySequence.StandardKey | list | None = None,
    icon_name: str | None = None,
    tip: str | None = None,
) -> QAction:
    action = QAction(text, w)
    if icon_name:
        action.setIcon(icon(icon_name))
    if isinstance(shortcut, list):
        action.setShortcuts(shortcut)
    elif shortcut is not None:
        action.setShortcut(shortcut)
    if tip or shortcut:
        keys = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        action.setToolTip(f"{tip or text.replace('…', '')}" + (f" ({keys})" if keys else ""))
    action.triggered.connect(lambda _=False: slot())
    w.addAction(action)
    return action


def accept_all_text(threshold: float) -> str:
    """The menu text of Accept all, which says its threshold (no dialog, no ellipsis)."""
    return f"Accept all at or &above {threshold:.2f}"


def build_actions(w: MainWindow) -> None:
    """Every action of the window, with its shortcut, icon and tooltip."""
    a = functools.partial(_action, w)
    w.act_open = a("&Open…", w.files.open_dialog, QKeySequence.StandardKey.Open, "open")
    w.act_sample = a("Open &sample floor", w.open_sample)
    w.act_save = a("&Save", w.files.save, QKeySequence.StandardKey.Save, "save")
    w.act_save_as = a("Save &As…", w.files.save_as, QKeySequence("Ctrl+Shift+S"))
    w.act_quit = a("&Quit", w.close, QKeySequence.StandardKey.Quit)
    w.act_undo = w.session.stack.createUndoAction(w, "&Undo")
    w.act_undo.setShortcut(QKeySequence.StandardKey.Undo)
    w.act_undo.setIcon(icon("undo"))
    w.act_undo.setProperty("help", "Undo")
    w.act_redo = w.session.stack.createRedoAction(w, "&Redo")
    w.act_redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    w.act_redo.setIcon(icon("redo"))
    w.act_redo.setProperty("help", "Redo")
    for action in (w.act_undo, w.act_redo):
        w.addAction(action)
    w.act_delete = a(
        "&Delete",
        w.delete_selected,
        QKeySequence.StandardKey.Delete,
        tip="Delete the selected room or wall",
    )
    w.act_deselect = a("Select &none", w.escape, QKeySequence("Esc"))
    w.act_move_selection = a(
        "&Move selection…",
        w.move_selection,
        tip="Move the selected rooms and walls by a typed distance",
    )
    w.act_rotate_selection = a(
        "R&otate selection…",
        w.rotate_selection,
        tip="Turn the selected rooms and walls by a typed angle about their centroid",
    )
    for action in (w.act_move_selection, w.act_rotate_selection):
        action.setEnabled(False)  # until something is selected
    w.act_snap = a(
        "S&nap while dragging",
        lambda: None,  # the check state turns snapping on and off (below)
        QKeySequence("S"),
        tip="Snap dragged rooms, corners and wall ends to vertices, walls, edges, right "
        "angles and the grid; hold Ctrl or Alt while dragging to drag freely",
    )
    w.act_snap.setCheckable(True)
    w.act_snap.setChecked(w.snapping.enabled)
    w.act_snap.toggled.connect(w.set_snapping)
    w.act_measure = a(
        "&Measure",
        w.canvas.setFocus,  # the check state turns the tool on and off (below)
        QKeySequence("M"),
        "measure",
        tip="Measure the distance and angle between two points (Esc leaves)",
    )
    w.act_measure.setCheckable(True)
    w.act_measure.toggled.connect(w.canvas.measure.set_active)
    w.canvas.measure.activeChanged.connect(w.act_measure.setChecked)
    w.act_fit = a(
        "&Fit floor",
        w.fit,
        [QKeySequence("F"), QKeySequence("Home")],
        "fit",
        tip="Fit the floor in the view",
    )
    w.act_zoom_in = a(
        "Zoom &in",
        lambda: w.canvas.zoom_by(1.25),
        [QKeySequence.StandardKey.ZoomIn, QKeySequence("Ctrl+=")],
        "zoom-in",
    )
    w.act_zoom_out = a(
        "Zoom &out", lambda: w.canvas.zoom_by(0.8), QKeySequence.StandardKey.ZoomOut, "zoom-out"
    )
    w.act_before = a(
        "&Before: uncorrected map",
        lambda: w.set_before(True),
        tip="Show the map the data implies before any cue",
    )
    w.act_after = a(
        "&After: current map", lambda: w.set_before(False), tip="Show the current, edited map"
    )
    group = QActionGroup(w)
    for action in (w.act_before, w.act_after):
        action.setCheckable(True)
        group.addAction(action)
    w.act_after.setChecked(True)
    w.act_toggle_before = a(
        "Toggle before / after", lambda: w.set_before(not w.show_before), QKeySequence("B")
    )
    w.act_run_all = a(
        "Run &all cues",
        w.cues_panel.request_all,
        QKeySequence("F5"),
        "run",
        tip="Run every cue in pipeline order",
    )
    w.act_cancel = a("&Cancel run", w.runner.cancel, None, "stop", tip="Cancel the running cue")
    w.act_cancel.setEnabled(False)
    w.act_accept = a(
        "&Accept",
        w.proposals_panel.accept_current,
        QKeySequence("A"),
        "accept",
        tip="Accept the selected proposal",
    )
    w.act_reject = a(
        "&Reject",
        w.proposals_panel.reject_current,
        QKeySequence("R"),
        "reject",
        tip="Reject the selected proposal",
    )
    w.act_next = a("&Next proposal", w.proposals_panel.next, QKeySequence("N"))
    w.act_previous = a("&Previous proposal", w.proposals_panel.previous, QKeySequence("P"))
    w.act_accept_all = a(
        accept_all_text(w.proposals_panel.threshold.value()),
        w.proposals_panel.accept_all,
        QKeySequence("Shift+A"),
        tip="Accept every pending proposal at least as sure as the threshold of the "
        "Proposals panel, as one undo step",
    )
    for action in (w.act_accept, w.act_reject, w.act_accept_all):
        action.setEnabled(False)  # until the proposals panel has something to act on
    w.act_validator = a(
        "&Validator",
        w.toggle_validator,
        QKeySequence("Alt+Shift+V"),
        tip="Show the problems of the current plan: overlaps, cut hallways, rooms "
        "without a way in, landmarks far from their samples",
    )
    w.act_validator.setCheckable(True)
    w.act_validator.setChecked(not w.docks["validator"].isHidden())
    w.docks["validator"].toggleViewAction().toggled.connect(w.act_validator.setChecked)
    w.act_georef = a(
        "&Georeference…",
        w.edit_georef,
        tip="Say where the plan is on Earth: an origin and a bearing, or two control points",
    )
    w.proposal_display_actions = {}
    display_group = QActionGroup(w)
    for key, text in (
        ("faint", "&Faintly"),
        ("hidden", "&Hidden"),
        ("all", "In f&ull"),
    ):
        action = QAction(text, w)
        action.setCheckable(True)
        action.setChecked(key == w.scene.proposal_display)
        action.setToolTip(
            f"While a proposal is selected, draw the other proposals {text.replace('&', '').lower()}"
        )
        action.triggered.connect(lambda _=False, k=key: w.set_proposal_display(k))
        display_group.addAction(action)
        w.proposal_display_actions[key] = action
    w.act_plugins = a("&Plugins…", w.show_plugins)
    w.act_shortcuts = a("&Keyboard shortcuts", w.show_shortcuts)
    w.act_about = a("&About floored", w.show_about)


def build_menus(w: MainWindow) -> None:
    """File, Edit, View, Review, Tools, Plugins and Help."""
    bar = w.menuBar()
    m = bar.addMenu("&File")
    m.addActions([w.act_open, w.act_sample])
    w.recent_menu = m.addMenu("Open &Recent")
    m.addSeparator()
    m.addActions([w.act_save, w.act_save_as])
    m.addSeparator()
    w.export_menu = m.addMenu("&Export")
    w.exports.fill(w.export_menu)
    m.addSeparator()
    m.addAction(w.act_quit)
    m = bar.addMenu("&Edit")
    m.addActions([w.act_undo, w.act_redo])
    m.addSeparator()
    m.addActions([w.act_delete, w.act_deselect])
    m.addSeparator()
    m.addActions([w.act_move_selection, w.act_rotate_selection])
    m.addSeparator()
    m.addAction(w.act_snap)
    m.addSeparator()
    m.addAction(w.act_georef)
    m = bar.addMenu("&View")
    m.addActions([w.act_fit, w.act_zoom_in, w.act_zoom_out])
    m.addSeparator()
    m.addActions([w.act_before, w.act_after, w.act_toggle_before])
    m.addSeparator()
    m.addAction(w.act_validator)
    others = m.addMenu("&Other proposals")
    others.setToolTipsVisible(True)
    others.addActions(list(w.proposal_display_actions.values()))
    panels = m.addMenu("&Panels")
    for dock in w.docks.values():
        panels.addAction(dock.toggleViewAction())
    m = bar.addMenu("&Review")
    m.addActions([w.act_run_all, w.act_cancel])
    m.addSeparator()
    m.addActions([w.act_accept, w.act_reject, w.act_accept_all])
    m.addSeparator()
    m.addActions([w.act_next, w.act_previous])
    m = bar.addMenu("&Tools")
    m.addAction(w.act_measure)
    m = bar.addMenu("&Plugins")
    m.addAction(w.act_plugins)
    m = bar.addMenu("&Help")
    m.addActions([w.act_shortcuts, w.act_about])
    w._fill_recent()


def build_toolbar(w: MainWindow) -> None:
    """The main toolbar: files, undo, view, before/after, cues, review."""
    bar = QToolBar("Main toolbar", w)
    bar.setObjectName("toolbar-main")
    bar.setMovable(False)
    bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
    bar.setIconSize(bar.iconSize().scaled(20, 20, Qt.AspectRatioMode.KeepAspectRatio))
    for action in (w.act_open, w.act_save):
        bar.addAction(action)
    bar.addSeparator()
    bar.addActions([w.act_undo, w.act_redo])
    bar.addSeparator()
    bar.addActions([w.act_fit, w.act_zoom_in, w.act_zoom_out, w.act_measure])
    bar.addSeparator()
    w.act_before.setText("Before")
    w.act_after.setText("After")
    bar.addActions([w.act_before, w.act_after])
    bar.addSeparator()
    bar.addActions([w.act_run_all, w.act_cancel])
    bar.addSeparator()
    bar.addActions([w.act_accept, w.act_reject])
    for action in (
        w.act_open,
        w.act_save,
        w.act_undo,
        w.act_redo,
        w.act_zoom_in,
        w.act_zoom_out,
        w.act_cancel,
    ):
        button = bar.widgetForAction(action)
        if button is not None:
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonIconOnly)
    w.addToolBar(bar)
    w.toolbar = bar
