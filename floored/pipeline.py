"""Running cues in order, with progress, cancellation and a report. Never raises for a
cue's failure: a cue that raises is reported and the run goes on without it.

The editor runs one cue at a time (:func:`propose`) and lets a person review the
proposals; the command line runs them all (:func:`optimize`) and accepts what each
cue's default policy accepts.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from floored.commands import History, MapCommand, rejected_keys
from floored.cues.api import Canceled, Cue, Feedback, Proposal
from floored.errors import one_line_error
from floored.model import Document
from floored.registry import Registry


@dataclass
class CueRun:
    """What one cue did in one run."""

    cue_id: str
    name: str
    proposals: list[Proposal] = field(default_factory=list)
    accepted: int = 0
    skipped_rejected: int = 0
    seconds: float = 0.0
    error: str = ""
    canceled: bool = False


@dataclass
class Report:
    """Every cue's run, in order."""

    runs: list[CueRun] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether every cue ran to the end without an error."""
        return all(not r.error and not r.canceled for r in self.runs)

    def table(self) -> str:
        """A plain-text table for the terminal."""
        lines = [f"{'cue':<22} {'proposals':>9} {'accepted':>9} {'time':>9}  note"]
        for r in self.runs:
            note = r.error or ("canceled" if r.canceled else "")
            if r.skipped_rejected:
                note = (note + "; " if note else "") + f"{r.skipped_rejected} rejected before"
            lines.append(
                f"{r.cue_id:<22} {len(r.proposals):>9} {r.accepted:>9} "
                f"{r.seconds * 1000:>7.0f}ms  {note}"
            )
        total = sum(r.seconds for r in self.runs)
        lines.append(
            f"{'total':<22} {sum(len(r.proposals) for r in self.runs):>9} "
            f"{sum(r.accepted for r in self.runs):>9} {total * 1000:>7.0f}ms"
        )
        return "\n".join(lines)


def propose(
    doc: Document,
    cue_class: type[Cue],
    params: dict[str, Any] | None = None,
    feedback: Feedback | None = None,
) -> CueRun:
    """Run one cue and return its proposals, leaving out those rejected before."""
    feedback = feedback or Feedback()
    run = CueRun(cue_class.id, cue_class.name)
    start = time.perf_counter()
    try:
        resolved = cue_class.resolve_params(params)
        proposals = cue_class().run(doc, resolved, feedback)
        rejected = rejected_keys(doc)
        run.proposals = [p for p in proposals if p.key not in rejected]
        run.skipped_rejected = len(proposals) - len(run.proposals)
    except Canceled:
        run.canceled = True
    except Exception as exc:  # noqa: BLE001 - a failing cue must not take the run down
        run.error = one_line_error(exc)
    run.seconds = time.perf_counter() - start
    return run


def optimize(
    doc: Document,
    registry: Registry,
    cue_ids: list[str] | None = None,
    params: dict[str, dict[str, Any]] | None = None,
    feedback: Feedback | None = None,
    history: History | None = None,
) -> Report:
    """Run the cues in order, each accepting what its default policy accepts.

    ``cue_ids`` picks and orders nothing: the registry's order (walls, corners, rooms,
    then plugins) always holds, so that each cue sees the work of the ones before it.
    """
    feedback = feedback or Feedback()
    history = history or History(doc)
    params = params or {}
    records = registry.loaded()
    if cue_ids is not None:
        records = [r for r in records if r.id in cue_ids]
    if doc.map is None:
        history.push(MapCommand("start from the uncorrected map", lambda plan: None))
    report = Report()
    for i, record in enumerate(records):
        assert record.cue_class is not None
        cue_class = record.cue_class
        sub = Feedback(on_progress=lambda f, i=i: feedback.progress((i + f) / len(records)))
        if feedback.is_canceled:
            sub.cancel()
        run = propose(doc, cue_class, params.get(record.id), sub)
        start = time.perf_counter()
        if not run.error and not run.canceled:
            resolved = cue_class.resolve_params(params.get(record.id))
            judge = cue_class()
            for proposal in run.proposals:
                try:
                    if judge.accepts(proposal, resolved):
                        history.push(proposal.fix())
                        run.accepted += 1
                except Exception as exc:  # noqa: BLE001 - report the fix that failed
                    run.error = f"fixing {proposal.key}: {one_line_error(exc)}"
                    break
        run.seconds += time.perf_counter() - start
        report.runs.append(run)
    if doc.map is not None and doc.map.source != "optimized":
        history.push(
            MapCommand("mark the plan optimized", lambda plan: setattr(plan, "source", "optimized"))
        )
    feedback.progress(1.0)
    return report
