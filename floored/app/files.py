"""Open, Save, Save As, recent files, and the autosaved recovery copy.

Errors opening or saving are one line in a message box and leave the open document as
it was. While there are unsaved changes a recovery copy is written every minute (off
the GUI thread, from a snapshot) to the application data folder; it is removed on a
clean save or close, and offered on the next start when the editor did not stop cleanly.
A QLockFile per window tells a crashed window's copy from a running one's.

A kill at any moment of an autosave leaves either nothing to offer or a complete copy:
the small meta file (title, path) and then the document are each written atomically
(the document read back before its rename), so a complete document has its meta file;
one without (an older editor's order) is offered all the same, titled by its name. At the next start the
leftovers of a dead window (its QLockFile is stale: QLockFile checks that the process
that holds it is gone) are cleaned: its temporaries, a meta file without a document,
and the lock itself.
"""

from __future__ import annotations

import json
import re
import threading
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from PySide6.QtCore import QLockFile, QObject, QStandardPaths, QTimer, Signal, Slot
from PySide6.QtWidgets import QWidget

from floored.app import dialogs
from floored.app import settings as settings_module
from floored.app.session import Session
from floored.app.settings import Settings, data_dir
from floored.app.workers import Pool, Task
from floored.errors import InputError, one_line_error
from floored.io.atomic import remove_stale_temporaries, write_bytes_atomic
from floored.io.native import load_document, save_document

AUTOSAVE_MS = 60_000


@dataclass
class Recovery:
    """A recovery copy found on disk."""

    ident: str
    document: Path
    meta: Path
    lock: QLockFile
    original: str | None
    title: str
    saved_at: str


def recovery_dir() -> Path:
    """Where recovery copies live."""
    return data_dir() / "recovery"


def legacy_recovery_dirs() -> list[Path]:
    """Where earlier versions kept recovery copies (``floored/floored``), still looked
    in so that an upgrade does not lose a crashed session's changes."""
    if settings_module._data_override is not None:
        return []
    location = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    old = Path(location) / "recovery" if location else None
    return [old] if old is not None and old != recovery_dir() else []


class FileController(QObject):
    """The File menu's work for one window."""

    recentChanged = Signal()
    message = Signal(str)

    def __init__(
        self,
        session: Session,
        settings: Settings,
        parent: QWidget,
        pool: Pool,
        autosave_ms: int = AUTOSAVE_MS,
    ):
        super().__init__(parent)
        self.session = session
        self.settings = settings
        self.widget = parent
        self.pool = pool
        self.ident = uuid.uuid4().hex
        self._lock: QLockFile | None = None
        self._autosaved_revision = -1
        self._writing: threading.Event | None = None
        self.guard: Callable[[str], bool] | None = None
        """Asked before a save ("Save"): False stops it (the window asks about the
        validator's errors)."""
        self.timer = QTimer(self)
        self.timer.setInterval(autosave_ms)
        self.timer.timeout.connect(self.autosave)
        self.timer.start()

    # -- open and save

    def open_dialog(self) -> bool:
        """Ask for a document and open it."""
        if not self.maybe_save():
            return False
        path = dialogs.open_path(self.widget, self.settings.last_dir())
        return self.open_path(path, ask=False) if path else False

    def open_path(self, path: str | Path, ask: bool = True) -> bool:
        """Open ``path``; on a bad file, say why in one line and keep the open document."""
        if ask and not self.maybe_save():
            return False
        try:
            doc = load_document(path)
        except InputError as exc:
            dialogs.error(self.widget, "Cannot open document", str(exc))
            return False
        except Exception as exc:  # noqa: BLE001 - a bug, still one line and no crash
            dialogs.error(self.widget, "Cannot open document", f"{path}: {one_line_error(exc)}")
            return False
        from floored.app.launch import place_of

        self.discard_recovery()
        self.session.set_document(doc, *place_of(path, None))
        self.settings.add_recent(path)
        if self.session.path is not None:  # never suggest saving into a bundled folder
            self.settings.set_last_dir(Path(path).resolve().parent)
        self.recentChanged.emit()
        self.message.emit(f"Opened {path}")
        return True

    def save(self) -> bool:
        """Save to the document's file (Save As for a new document)."""
        if self.session.path is None:
            return self.save_as()
        if self.guard is not None and not self.guard("Save"):
            return False
        return self.write(self.session.path)

    def save_as(self) -> bool:
        """Ask where, then save."""
        from floored.app.launch import is_bundled

        if self.guard is not None and not self.guard("Save"):
            return False
        folder = Path(self.settings.last_dir())
        if is_bundled(folder / "x"):
            folder = Path.home()
        suggested = str(
            self.session.path or folder / f"{self.session.doc.name or 'floor'}.floored.json"
        )
        path = dialogs.save_path(self.widget, "Save document as", suggested)
        if not path:
            return False
        return self.write(path)

    def write(self, path: str | Path) -> bool:
        """Write the document atomically; on success it is the clean state."""
        try:
            save_document(self.session.doc, path)
        except InputError as exc:
            dialogs.error(self.widget, "Cannot save document", str(exc))
            return False
        except Exception as exc:  # noqa: BLE001
            dialogs.error(self.widget, "Cannot save document", f"{path}: {one_line_error(exc)}")
            return False
        self.session.mark_saved(path)
        self.discard_recovery()
        self.settings.add_recent(path)
        self.settings.set_last_dir(Path(path).resolve().parent)
        self.recentChanged.emit()
        self.message.emit(f"Saved {path}")
        return True

    def maybe_save(self) -> bool:
        """Before the document goes away: True when it may (saved, or changes discarded)."""
        if not self.session.modified:
            return True
        answer = dialogs.ask_save_changes(self.widget, self.session.title)
        if answer == "save":
            return self.save()
        return answer == "discard"

    # -- recovery

    def _paths(self, ident: str, folder: Path | None = None) -> tuple[Path, Path, Path]:
        folder = folder or recovery_dir()
        return (
            folder / f"{ident}.floored.json",
            folder / f"{ident}.meta.json",
            folder / f"{ident}.lock",
        )

    def autosave(self, wait: bool = False) -> bool:
        """Write the recovery copy if there are changes since the last one."""
        if not self.session.modified or self.session.revision == self._autosaved_revision:
            return False
        document, meta, lock = self._paths(self.ident)
        try:
            document.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            self.message.emit(f"Autosave failed: {exc}")
            return False
        if self._lock is None:
            self._lock = QLockFile(str(lock))
            self._lock.setStaleLockTime(0)  # stale only when its process is gone
            self._lock.tryLock(0)
        snapshot = self.session.snapshot()
        info = {
            "path": str(self.session.path) if self.session.path else None,
            "title": self.session.title,
            "saved_at": datetime.now().isoformat(timespec="seconds"),
        }
        self._autosaved_revision = self.session.revision

        writing = threading.Event()
        self._writing = writing

        def work() -> None:
            try:  # the meta file first: a complete document then always has one
                write_bytes_atomic(meta, json.dumps(info).encode("utf-8"))
                save_document(snapshot, document)
            finally:
                writing.set()

        if wait:
            work()
        else:
            task = Task(lambda _task: work())
            task.signals.failed.connect(self._autosave_failed)
            self.pool.start(task)
        return True

    @Slot(str)
    def _autosave_failed(self, error: str) -> None:
        self._autosaved_revision = -1
        self.message.emit(f"Autosave failed: {error}")

    def discard_recovery(self) -> None:
        """Remove this window's recovery copy (after a clean save or close)."""
        if self._writing is not None:  # an autosave in flight must not write it back later
            self._writing.wait(5.0)
        for path in self._paths(self.ident)[:2]:
            path.unlink(missing_ok=True)
        if self._lock is not None:
            self._lock.unlock()
            self._lock = None
        self._autosaved_revision = -1

    def pending_recoveries(self) -> list[Recovery]:
        """Recovery copies left by windows that did not close cleanly."""
        found = []
        for folder in [recovery_dir(), *legacy_recovery_dirs()]:
            if folder.is_dir():
                found += self._recoveries_in(folder)
        return found

    def _recoveries_in(self, folder: Path) -> list[Recovery]:
        """The complete copies of dead windows in ``folder``, each with its lock held;
        their leftovers (temporaries, a meta file without a document, a stale lock)
        removed."""
        found = []
        for ident in sorted(self._idents_in(folder)):
            if ident == self.ident:
                continue
            document, meta, lock_path = self._paths(ident, folder)
            lock = QLockFile(str(lock_path))
            lock.setStaleLockTime(0)  # stale only when its process is gone
            if not lock.tryLock(0):  # a running editor's copy
                continue
            for target in (document, meta):
                remove_stale_temporaries(target)
            if not document.is_file():
                meta.unlink(missing_ok=True)
                lock.unlock()  # removes the lock file
                continue
            try:
                info = json.loads(meta.read_text(encoding="utf-8"))
                if not isinstance(info, dict):
                    info = {}
            except (OSError, ValueError):  # killed before its meta file was written
                info = {}
            found.append(
                Recovery(
                    ident,
                    document,
                    meta,
                    lock,
                    info.get("path"),
                    str(info.get("title") or _title_of(document)),
                    str(info.get("saved_at") or _saved_at(document)),
                )
            )
        return found

    @staticmethod
    def _idents_in(folder: Path) -> set[str]:
        """Every window id with a copy, a meta file, a lock or a temporary in ``folder``."""
        idents = set()
        for path in folder.iterdir():
            name = path.name
            if name.startswith(".") and name.endswith(".tmp"):
                name = name[1:]  # .ID.floored.json.PID.XXXXXXXX.tmp
            for suffix in (".floored.json", ".meta.json", ".lock"):
                head, sep, _ = name.partition(suffix)
                if sep and head and "." not in head:
                    idents.add(head)
                    break
        return idents

    def offer_recovery(self) -> bool:
        """Offer each crashed window's changes; True when one was restored."""
        restored = False
        for rec in self.pending_recoveries():
            keep = not restored and dialogs.ask_restore(self.widget, rec.title, rec.saved_at)
            if keep:
                try:
                    doc = load_document(rec.document)
                except InputError as exc:
                    dialogs.error(self.widget, "Cannot restore", str(exc))
                    keep = False
                else:
                    self.session.set_document(doc, rec.original, title=rec.title, modified=True)
                    restored = True
                    self.message.emit(f"Restored unsaved changes to {rec.title}")
            for path in (rec.document, rec.meta):
                path.unlink(missing_ok=True)
            rec.lock.unlock()
            if keep:
                self.autosave(wait=True)  # the restored changes are this window's now
        return restored

    def shutdown(self) -> None:
        """The window closes cleanly: stop autosaving, drop the recovery copy."""
        self.timer.stop()
        self.discard_recovery()


def _title_of(document: Path) -> str:
    """A recovered document's title when its meta file is missing: its name inside."""
    try:
        with document.open("rb") as handle:
            head = handle.read(4096).decode("utf-8", "ignore")
        match = re.search(r'"name"\s*:\s*"([^"\\]{1,200})"', head)
    except OSError:
        match = None
    return match.group(1) if match else "Untitled"


def _saved_at(document: Path) -> str:
    """When a recovered document was written, from its modification time."""
    try:
        return datetime.fromtimestamp(document.stat().st_mtime).isoformat(timespec="seconds")
    except OSError:
        return "an earlier session"
