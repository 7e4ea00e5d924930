"""Running cues in order, with progress, cancellation and a report. Never raises for a
cue's failure: a cue that raises is reported and the run goes on without it.

The editor runs one cue at a time (:func:`propose`) and lets a person review the
proposals; the command line runs them all (:func:`optimize`) and accepts what each
cue's default policy accepts.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from floored.commands import History, MacroCommand, rejected_keys
from floored.cues.api import Canceled, Cue, Feedback, Proposal
from floored.errors import one_line_error
from floored.mapping import current_map
from floored.model import Document
from floored.registry import Registry

if TYPE_CHECKING:
    from floored.checks import Checks


@dataclass
class CueRun:
    """What one cue did in one run."""

    cue_id: str
    name: str
    proposals: list[Proposal] = field(default_factory=list)
    accepted: int = 0
    skipped_rejected: int = 0
    seconds: float = 0.0
    solve_seconds: float = 0.0
    """Time spent accepting: solving the adjustment and checking the plan."""
    declined: list[str] = field(default_factory=list)
    """Proposals the default policy declined because they made the plan's checks worse,
    each with the sentence why."""
    error: str = ""
    canceled: bool = False


@dataclass
class Report:
    """Every cue's run, in order."""

    runs: list[CueRun] = field(default_factory=list)
    checks_before: Checks | None = None
    checks_after: Checks | None = None

    @property
    def ok(self) -> bool:
        """Whether every cue ran to the end without an error."""
        return all(not r.error and not r.canceled for r in self.runs)

    def table(self) -> str:
        """A plain-text table for the terminal."""
        lines = [f"{'cue':<22} {'proposals':>9} {'accepted':>9} {'cue time':>9} {'solve':>9}  note"]
        for r in self.runs:
            note = r.error or ("canceled" if r.canceled else "")
            if r.skipped_rejected:
                note = (note + "; " if note else "") + f"{r.skipped_rejected} rejected before"
            if r.declined:
                note = (note + "; " if note else "") + f"{len(r.declined)} declined"
            lines.append(
                f"{r.cue_id:<22} {len(r.proposals):>9} {r.accepted:>9} "
                f"{r.seconds * 1000:>7.0f}ms {r.solve_seconds * 1000:>7.0f}ms  {note}"
            )
        total = sum(r.seconds for r in self.runs)
        solve = sum(r.solve_seconds for r in self.runs)
        lines.append(
            f"{'total':<22} {sum(len(r.proposals) for r in self.runs):>9} "
            f"{sum(r.accepted for r in self.runs):>9} {total * 1000:>7.0f}ms "
            f"{solve * 1000:>7.0f}ms"
        )
        for r in self.runs:
            lines += [f"declined {d}" for d in r.declined]
        if self.checks_before is not None and self.checks_after is not None:
            from floored.checks import compare_table

            lines += ["", "checks against the plan's own evidence (no truth)"]
            lines.append(compare_table(self.checks_before, self.checks_after))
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

    A cue's accepted proposals become constraints of one global adjustment
    (:mod:`floored.adjust.engine`), solved once per cue. The default policy also
    guards the plan's fit to its own evidence (:mod:`floored.checks`): when a cue's
    batch makes it clearly worse, the batch is taken back and its proposals are
    accepted one at a time, each only if the plan does not get worse; the declined ones
    say why in the report.

    ``cue_ids`` picks and orders nothing: the registry's order (walls, corners, rooms,
    then plugins) always holds.
    """
    from floored.checks import check_plan

    feedback = feedback or Feedback()
    history = history or History(doc)
    params = params or {}
    records = registry.loaded()
    if cue_ids is not None:
        records = [r for r in records if r.id in cue_ids]
    report = Report()
    report.checks_before = checks = check_plan(doc, current_map(doc))
    for i, record in enumerate(records):
        assert record.cue_class is not None
        cue_class = record.cue_class
        sub = Feedback(on_progress=lambda f, i=i: feedback.progress((i + f) / len(records)))
        if feedback.is_canceled:
            sub.cancel()
        run = propose(doc, cue_class, params.get(record.id), sub)
        if not run.error and not run.canceled:
            resolved = cue_class.resolve_params(params.get(record.id))
            judge = cue_class()
            chosen = []
            for proposal in run.proposals:
                try:
                    if judge.accepts(proposal, resolved):
                        chosen.append(proposal)
                except Exception as exc:  # noqa: BLE001 - report the policy that failed
                    run.error = f"judging {proposal.key}: {one_line_error(exc)}"
                    break
            start = time.perf_counter()
            try:
                checks = _accept_guarded(doc, history, chosen, run, checks)
            except Exception as exc:  # noqa: BLE001 - report the fix that failed
                run.error = f"accepting: {one_line_error(exc)}"
            run.solve_seconds = time.perf_counter() - start
        report.runs.append(run)
    report.checks_after = checks
    feedback.progress(1.0)
    return report


def _accept_guarded(
    doc: Document, history: History, chosen: list[Proposal], run: CueRun, before: Checks
) -> Checks:
    """Accept ``chosen`` as one step unless that makes the plan's own checks clearly
    worse than ``before``; then one at a time, declining each proposal that makes them
    worse. Returns the checks of the plan it leaves."""
    from floored.adjust.engine import merged
    from floored.checks import check_plan

    if not chosen:
        return before
    commands = [p.fix() for p in chosen]
    text = f"accept {len(chosen)} {run.cue_id} proposals"
    history.push(merged(commands, text) or MacroCommand(text, commands))
    after = check_plan(doc, current_map(doc))
    if _judged(after, before, any(p.kind == "room" for p in chosen)) is None:
        run.accepted = len(chosen)
        return after
    history.undo()
    for proposal in sorted(chosen, key=lambda p: p.key):
        history.push(proposal.fix())
        after = check_plan(doc, current_map(doc))
        worse = _judged(after, before, proposal.kind == "room")
        if worse is None:
            run.accepted += 1
            before = after
        else:
            history.undo()
            run.declined.append(f"{proposal.key}: {worse}")
    return before


def _judged(after: Checks, before: Checks, rooms: bool) -> str | None:
    """What got clearly worse. Hallway, wall and corner proposals are judged on the
    hallways (trace coverage, connectivity): until the rooms are reshaped, rooms drawn
    as walked follow their doors into overlaps that the room proposals then resolve."""
    if not rooms:
        import dataclasses

        after = dataclasses.replace(
            after,
            room_overlaps=before.room_overlaps,
            rooms_into_hallways=before.rooms_into_hallways,
            unreachable_rooms=before.unreachable_rooms,
        )
    return after.worse_than(before)
