"""The cues panel: every loaded cue with its parameter form, Run, Run all, progress and
Cancel. It only asks for runs (:attr:`CuesPanel.runRequested`); the window runs them off
the GUI thread and reports back through :meth:`show_run` and :meth:`set_progress`.

The pages are built from the registry's records (the cues' manifests): a cue's code is
imported when it first runs, not when the panel is built."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSizePolicy,
    QToolBox,
    QVBoxLayout,
    QWidget,
)

from floored.app.param_form import ParamForm
from floored.app.workers import CueJob
from floored.pipeline import CueRun
from floored.registry import CueRecord, Registry


class CuePage(QWidget):
    """One cue: description, form, Defaults and Run, and what its last run did."""

    def __init__(self, record: CueRecord, panel: CuesPanel):
        super().__init__()
        self.record = record
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 4, 6, 6)
        about = record.description or f"{record.name} cue"
        description = QLabel(
            f"{about}<br><span style='color:#777'>{record.id} "
            f"{record.version} · {record.origin}</span>"
        )
        description.setWordWrap(True)
        description.setTextFormat(Qt.TextFormat.RichText)
        layout.addWidget(description)
        self.form = ParamForm(record.options)
        layout.addWidget(self.form)
        row = QHBoxLayout()
        self.defaults = QPushButton("Defaults")
        self.defaults.setToolTip("Reset the parameters to the cue's defaults")
        self.defaults.clicked.connect(self.form.reset)
        self.run = QPushButton("Run")
        self.run.setToolTip(f"Run {record.name} on the current map")
        self.run.setObjectName(f"run_{record.id}")
        self.run.clicked.connect(lambda: panel.request_jobs([self]))
        row.addWidget(self.defaults)
        row.addStretch(1)
        row.addWidget(self.run)
        layout.addLayout(row)
        self.result = QLabel("Not run yet")
        self.result.setWordWrap(True)
        self.result.setStyleSheet("color: #666")
        layout.addWidget(self.result)
        layout.addStretch(1)

    def job(self) -> CueJob | None:
        """The run of this cue with the options shown; None when its code fails to
        import (the page then says why)."""
        cue_class = self.record.load()
        if cue_class is None:
            self.result.setText(f"Failed to load: {self.record.error}")
            self.result.setStyleSheet("color: #b3261e")
            return None
        return CueJob(cue_class, self.form.values())


class CuesPanel(QWidget):
    """Every loaded cue of a registry."""

    runRequested = Signal(list)
    """A list of CueJob to run, in order."""
    cancelRequested = Signal()

    def __init__(self, registry: Registry, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.toolbox = QToolBox()
        self.pages: dict[str, CuePage] = {}
        for record in registry.loaded():
            page = CuePage(record, self)
            self.pages[record.id] = page
            self.toolbox.addItem(page, record.name)
        if not self.pages:
            empty = QLabel("No cues are loaded. See Plugins… for what failed to load.")
            empty.setWordWrap(True)
            self.toolbox.addItem(empty, "No cues")
        layout.addWidget(self.toolbox, 1)
        row = QHBoxLayout()
        self.run_all = QPushButton("Run all")
        self.run_all.setObjectName("run_all")
        self.run_all.setToolTip("Run every cue in pipeline order (F5)")
        self.run_all.clicked.connect(self.request_all)
        self.run_all.setEnabled(bool(self.pages))
        self.cancel = QPushButton("Cancel")
        self.cancel.setEnabled(False)
        self.cancel.clicked.connect(self.cancelRequested.emit)
        row.addWidget(self.run_all, 1)
        row.addWidget(self.cancel)
        layout.addLayout(row)
        self.progress = QProgressBar()
        self.progress.setRange(0, 1000)
        self.progress.setTextVisible(False)
        self.progress.setFixedHeight(8)
        layout.addWidget(self.progress)
        self._not_loaded: list[CueRecord] = []
        """Cues of the last request whose code failed to import (kept in the status)."""
        self.status = QLabel("Ready")
        self.status.setWordWrap(True)
        self.status.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        layout.addWidget(self.status)

    # -- requests

    def request(self, jobs: list[CueJob]) -> None:
        self.runRequested.emit(jobs)

    def request_jobs(self, pages: list[CuePage]) -> None:
        """Run these pages' cues (importing each on its first run); a cue that fails to
        import is reported on its page and left out."""
        jobs = [job for job in (page.job() for page in pages) if job is not None]
        self._not_loaded = [page.record for page in pages if not page.record.loaded]
        for record in self._not_loaded:
            index = self.toolbox.indexOf(self.pages[record.id])
            self.toolbox.setItemText(index, f"{record.name} — error")
        if self._not_loaded:
            self.status.setText("; ".join(_load_failures(self._not_loaded)))
            self.status.setStyleSheet("color: #b3261e")
        if jobs:
            self.request(jobs)

    def request_all(self) -> None:
        self.request_jobs(list(self.pages.values()))

    # -- reports

    def set_running(self, running: bool, names: list[str] | None = None) -> None:
        for page in self.pages.values():
            page.run.setEnabled(not running)
        self.run_all.setEnabled(not running and bool(self.pages))
        self.cancel.setEnabled(running)
        if running:
            self.progress.setValue(0)
            self.status.setStyleSheet("")
            self.status.setText(f"Running {', '.join(names or [])}…")

    def reset(self) -> None:
        """Forget what the runs on the previous document did."""
        self._not_loaded = []
        for page in self.pages.values():
            page.result.setText("Not run yet")
            page.result.setStyleSheet("color: #666")
            self.toolbox.setItemText(self.toolbox.indexOf(page), page.record.name)
        self.progress.setValue(0)
        self.status.setStyleSheet("")
        self.status.setText("Ready")

    def set_progress(self, fraction: float) -> None:
        self.progress.setValue(int(round(1000 * fraction)))

    def show_run(self, run: CueRun) -> None:
        """Show one cue's result on its page (errors in red)."""
        page = self.pages.get(run.cue_id)
        text, colour = _describe(run)
        if page is not None:
            page.result.setText(text)
            page.result.setStyleSheet(f"color: {colour}")
            index = self.toolbox.indexOf(page)
            suffix = " — error" if run.error else f" — {len(run.proposals)}"
            self.toolbox.setItemText(index, page.record.name + suffix)
        if run.error:
            self.status.setText(f"{run.name}: {run.error}")
            self.status.setStyleSheet("color: #b3261e")

    def finish(self, runs: list[CueRun]) -> None:
        self.set_running(False)
        self.progress.setValue(1000)
        errors = [f"{r.name}: {r.error}" for r in runs if r.error]
        errors += _load_failures(self._not_loaded)  # not among the runs: say so still
        canceled = any(r.canceled for r in runs)
        total = sum(len(r.proposals) for r in runs)
        if errors:
            self.status.setText("; ".join(errors))
            self.status.setStyleSheet("color: #b3261e")
        else:
            self.status.setStyleSheet("")
            self.status.setText(
                ("Canceled. " if canceled else "")
                + f"{total} proposal{'s' * (total != 1)} from {len(runs)} "
                f"cue{'s' * (len(runs) != 1)}"
            )


def _load_failures(records: list[CueRecord]) -> list[str]:
    """One phrase per cue whose code failed to import, with its recorded error."""
    return [f"{r.name}: failed to load: {r.error}" for r in records]


def _describe(run: CueRun) -> tuple[str, str]:
    if run.error:
        return f"Failed: {run.error}", "#b3261e"
    if run.canceled:
        return "Canceled", "#8a6d00"
    n = len(run.proposals)
    text = f"{n} proposal{'s' * (n != 1)} in {run.seconds:.2f} s"
    if run.skipped_rejected:
        text += f" ({run.skipped_rejected} rejected before, not shown)"
    return text, "#2e7d32" if n else "#666"
