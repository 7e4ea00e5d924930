"""Helpers for the editor tests: small cues, a dialog recorder, run and wait helpers."""

from __future__ import annotations

import copy
import time
from pathlib import Path

from shapely.geometry import Point, Polygon

from floored.app import dialogs
from floored.commands import MapCommand
from floored.cues import Cue, Param, Proposal
from floored.mapping import current_map
from floored.model import Corner, Document
from floored.registry import Registry

SAMPLE = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"


# ---------------------------------------------------------------- cues for the tests


def _delete_room(room_id: str) -> MapCommand:
    def edit(plan):
        plan.rooms = [r for r in plan.rooms if r.id != room_id]

    return MapCommand(f"delete room {room_id}", edit)


class DeleteRoomsCue(Cue):
    """Proposes to delete rooms, most sure first for the first rooms."""

    id = "test-delete-rooms"
    name = "Delete rooms"
    version = "0.1"
    order = 30
    description = "Test cue: proposes to delete each room."
    params = (
        Param("limit", "int", 6, "how many rooms at most", minimum=1, maximum=50),
        Param("margin", "float", 0.25, "a float with a unit", minimum=0.0, maximum=5.0, unit="m"),
        Param("strict", "bool", False, "a bool"),
        Param("mode", "choice", "all", "a choice", choices=("all", "large")),
    )

    def run(self, doc, params, feedback):
        fmap = current_map(doc)
        rooms = fmap.rooms
        if params["mode"] == "large":
            rooms = sorted(rooms, key=lambda r: -Polygon(r.polygon).area)
        out = []
        for i, room in enumerate(rooms[: params["limit"]]):
            feedback.check()
            feedback.progress(i / max(1, params["limit"]))
            out.append(
                Proposal(
                    cue=self.id,
                    code="delete",
                    kind="spurious room",
                    objects=(room.id,),
                    message=f"Room {room.id} looks spurious",
                    confidence=round(0.95 - 0.1 * i, 2),
                    fix=lambda rid=room.id: _delete_room(rid),
                    geometry=Polygon(room.polygon),
                )
            )
        return out


def _add_corner(corner: Corner) -> MapCommand:
    def edit(plan):
        plan.corners.append(copy.deepcopy(corner))

    return MapCommand(f"add corner {corner.id}", edit)


class CornerCue(Cue):
    """Proposes a right-angle corner at the first few landmark estimates."""

    id = "test-corners"
    name = "Corners"
    order = 20
    params = (Param("count", "int", 3, "how many corners", minimum=0, maximum=20),)

    def run(self, doc, params, feedback):
        fmap = current_map(doc)
        out = []
        for i, e in enumerate(fmap.landmarks[: params["count"]]):
            corner = Corner(id=f"C{i + 1}", x=e.x, y=e.y, angle_deg=90.0, status="accepted")
            out.append(
                Proposal(
                    cue=self.id,
                    code="right-angle",
                    kind="corner",
                    objects=(e.id,),
                    message=f"Right angle at {e.id}",
                    confidence=0.7,
                    fix=lambda c=corner: _add_corner(c),
                    geometry=Point(e.x, e.y),
                )
            )
        return out


class RaisingCue(Cue):
    id = "test-raises"
    name = "Raises"
    order = 90

    def run(self, doc, params, feedback):
        raise RuntimeError("boom in the cue")


class SlowCue(Cue):
    """Runs until cancelled (or 5 s), and remembers which document object it saw."""

    id = "test-slow"
    name = "Slow"
    order = 95
    seen: list[int] = []

    def run(self, doc, params, feedback):
        SlowCue.seen.append(id(doc))
        end = time.monotonic() + 5
        while time.monotonic() < end:
            feedback.check()
            time.sleep(0.005)
        return []


def make_registry(*classes: type[Cue]) -> Registry:
    registry = Registry()
    for cls in classes:
        assert registry.add(cls, "test").loaded
    return registry


class DialogRecorder:
    """Stands in for every modal dialog; tests set the answers."""

    def __init__(self) -> None:
        self.errors: list[tuple[str, str]] = []
        self.infos: list[str] = []
        self.save_answer = "discard"
        self.restore_answer = True
        self.open_answer: str | None = None
        self.save_path_answer: str | None = None
        self.confirm_answer = True
        self.despite_errors_answer = True
        self.despite_errors: list[tuple[str, list[str]]] = []
        """(action, error messages) of every "Save anyway" / "Export anyway" question."""
        self.asked: list[str] = []
        self.move_answer: tuple[float, float] | None = None
        """What the Move selection dialog returns ((dx, dy) metres; None: canceled)."""
        self.rotate_answer: float | None = None
        """What the Rotate selection dialog returns (degrees; None: canceled)."""

    def install(self, monkeypatch) -> None:
        monkeypatch.setattr(
            dialogs, "error", lambda _p, title, text: self.errors.append((title, text))
        )
        monkeypatch.setattr(dialogs, "info", lambda _p, _t, text: self.infos.append(text))
        monkeypatch.setattr(dialogs, "ask_save_changes", self._ask_save)
        monkeypatch.setattr(dialogs, "ask_restore", self._ask_restore)
        monkeypatch.setattr(dialogs, "open_path", lambda _p, _f: self.open_answer)
        monkeypatch.setattr(dialogs, "save_path", lambda *_a: self.save_path_answer)
        monkeypatch.setattr(dialogs, "confirm", self._confirm)
        monkeypatch.setattr(dialogs, "ask_despite_errors", self._despite_errors)
        monkeypatch.setattr(dialogs, "ask_move", self._ask_move)
        monkeypatch.setattr(dialogs, "ask_rotate", self._ask_rotate)

    def _ask_move(self, _parent):
        self.asked.append("move")
        return self.move_answer

    def _ask_rotate(self, _parent):
        self.asked.append("rotate")
        return self.rotate_answer

    def _despite_errors(self, _parent, action, errors):
        self.despite_errors.append((action, list(errors)))
        return self.despite_errors_answer

    def _ask_save(self, _parent, name):
        self.asked.append(f"save {name}")
        return self.save_answer

    def _confirm(self, _parent, title, text, _action):
        self.asked.append(f"confirm {title}: {text}")
        return self.confirm_answer

    def _ask_restore(self, _parent, name, _when):
        self.asked.append(f"restore {name}")
        return self.restore_answer


def sample_document() -> Document:
    from floored.io.native import load_document, parse_document

    if SAMPLE.is_file():
        return load_document(SAMPLE)
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    return parse_document(simulate(BUILDINGS["lab"](), seed=1, n_particles=100))


def run_all(qtbot, window, timeout=10000):
    """Run every cue and wait until the batch is done."""
    with qtbot.waitSignal(window.runner.finished, timeout=timeout) as blocker:
        window.cues_panel.run_all.click()
    window.flush()
    return blocker.args[0]


def wait_validated(qtbot, window, timeout=10000):
    """Wait until the validator shows the problems of the document as it is now."""
    window.flush()
    qtbot.waitUntil(lambda: window.validator.idle, timeout=timeout)
    return window.validator.last


def wait_metrics(qtbot, window, timeout=15000):
    """Wait until the metrics of both maps are shown and no evaluation is pending."""

    def done():
        shown = {"uncorrected", "current"} <= set(window.metrics_panel.results)
        return window.evaluator.idle and (shown or window.session.doc.truth is None)

    qtbot.waitUntil(done, timeout=timeout)
