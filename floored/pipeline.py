"""Running cues in order, with progress, cancellation and a report. Never raises for a
cue's failure: a cue that fails is reported and the run goes on without it.

The editor runs one cue at a time (:func:`propose`) and lets a person review the
proposals; the command line runs them all (:func:`optimize`) and accepts what each
cue's default policy accepts.

Cues are contained (:mod:`floored.cues.contain`). Each cue runs on a private snapshot
of the document, in a worker thread with a time limit, its output captured. Its result
is refused when it raised, returned anything but proposals, changed the snapshot it was
given, or did not finish in time. :func:`optimize` then accepts on that same snapshot
(still equal to the document) and commits the new plan and review record to the real
document only when every fix worked and left a plan floored can write and read back,
with the input data (landmarks, traces, truth, name, georef) untouched. So a fix that
raises, or leaves garbage, is rolled back whole: the document is as it was before that
cue.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from shapely.geometry.base import BaseGeometry

from floored.commands import Command, History, MacroCommand, rejected_keys
from floored.cues.api import Canceled, Cue, Feedback, Proposal
from floored.cues.contain import (
    can_isolate,
    carry_caches,
    contained,
    describe,
    differences,
    export_caches,
    import_caches,
    isolated,
    snapshot,
)
from floored.cues.options import CueOptions
from floored.cues.v1 import as_v2
from floored.errors import InputError, one_line_error
from floored.mapping import current_map
from floored.model import Document, FloorMap
from floored.model.elements import tree_copy
from floored.registry import Registry

if TYPE_CHECKING:
    from floored.checks import Checks

DEFAULT_CUE_TIMEOUT = 120.0
"""Seconds a cue may take for its run, and again for accepting its proposals
(``floored optimize --cue-timeout``)."""

INPUT_FIELDS = ("landmarks", "traces", "name", "georef", "truth")
"""The document's input data: no cue's run or fix may change it."""

OUTPUT_LINES_SHOWN = 20
"""Lines of a cue's captured output shown in the report."""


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
    rolled_back: bool = False
    """Accepting its proposals failed and was taken back whole."""
    timed_out: bool = False
    output: str = ""
    """What the cue wrote to standard output or error (captured, not printed)."""


@dataclass
class Report:
    """Every cue's run, in order."""

    runs: list[CueRun] = field(default_factory=list)
    checks_before: Checks | None = None
    checks_after: Checks | None = None
    not_run: list[str] = field(default_factory=list)
    """Cues that could not run at all (failed to load, incompatible), each with why."""
    standard_errors: dict[str, Any] = field(default_factory=dict)
    """The plan's standard errors (:func:`floored.adjust.uncertainty.standard_errors`)."""

    @property
    def ok(self) -> bool:
        """Whether every cue loaded and ran to the end without an error."""
        return not self.not_run and all(not r.error and not r.canceled for r in self.runs)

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
        lines += [f"not run: {why}" for why in self.not_run]
        for r in self.runs:
            lines += _output_lines(r)
        if self.checks_before is not None and self.checks_after is not None:
            from floored.checks import compare_table

            lines += ["", "checks against the plan's own evidence (no truth)"]
            lines.append(compare_table(self.checks_before, self.checks_after))
        lines += _standard_error_lines(self.standard_errors)
        return "\n".join(lines)


def _standard_error_lines(se: dict[str, Any]) -> list[str]:
    """Medians and maxima of the plan's standard errors, for the report."""
    rows = [
        ("hallway walls, across", [v.get("across_m") for v in se.get("walls", {}).values()]),
        ("hallway widths", [v.get("width_m") for v in se.get("hallways", {}).values()]),
        (
            "landmarks, across their wall",
            [v.get("across_m") for v in se.get("landmarks", {}).values()],
        ),
    ]
    out = []
    for name, values in rows:
        xs = [float(x) for x in values if isinstance(x, int | float)]
        if xs:
            out.append(
                f"{name:<30} median ±{statistics.median(xs):.2f} m, largest ±{max(xs):.2f} m"
            )
    if out:
        out = ["", "standard errors of the plan (given the warp; see README, Trust)"] + out
    return out


def _output_lines(run: CueRun) -> list[str]:
    """A cue's captured output, indented under its name, control characters escaped."""
    text = run.output.rstrip("\n")
    if not text:
        return []
    shown = text.split("\n")
    out = [f"output of {run.cue_id} ({len(shown)} lines, captured):"]
    for line in shown[:OUTPUT_LINES_SHOWN]:
        safe = "".join(c if c.isprintable() or c == "\t" else repr(c)[1:-1] for c in line)
        out.append(f"  | {safe}")
    if len(shown) > OUTPUT_LINES_SHOWN:
        out.append(f"  | ... {len(shown) - OUTPUT_LINES_SHOWN} more lines")
    return out


def propose(
    doc: Document,
    cue_class: type[Cue],
    params: CueOptions | dict[str, Any] | None = None,
    feedback: Feedback | None = None,
    timeout: float | None = None,
) -> CueRun:
    """Run one cue on a snapshot of ``doc`` and return its proposals, leaving out those
    rejected before. ``timeout``: seconds to wait for it (None: no limit)."""
    run, _ = _propose(doc, cue_class, params, feedback or Feedback(), timeout)
    return run


def _propose(
    doc: Document,
    cue_class: type[Cue],
    params: dict[str, Any] | None,
    feedback: Feedback,
    timeout: float | None,
) -> tuple[CueRun, Document]:
    """:func:`propose`, also returning the snapshot the cue ran on."""
    cue_class = as_v2(cue_class)  # a version-1 cue runs through its adapter
    run = CueRun(cue_class.id, cue_class.name)
    snap = snapshot(doc)

    def call() -> Any:
        options = cue_class.options(params)
        return cue_class().run(snap, options, feedback)

    start = time.perf_counter()
    outcome = contained(call, timeout, f"cue {cue_class.id}", on_timeout=feedback.cancel)
    run.seconds = time.perf_counter() - start
    run.output = outcome.output
    if isinstance(outcome.exception, Canceled):
        run.canceled = True
    elif not outcome.ok:
        plain = outcome.timed_out or isinstance(outcome.exception, SystemExit | KeyboardInterrupt)
        run.error = f"run {outcome.error}" if plain else f"run raised {outcome.error}"
        run.timed_out = outcome.timed_out
    elif (problem := garbage(outcome.value)) is not None:
        run.error = f"run returned garbage: {problem}; its proposals were refused"
    elif changed := differences(doc, snap):
        run.error = (
            f"run changed the document it was given ({'; '.join(changed)}); "
            "its proposals were refused"
        )
    else:
        proposals: list[Proposal] = list(outcome.value)  # type: ignore[arg-type]
        rejected = rejected_keys(doc)
        run.proposals = [p for p in proposals if p.key not in rejected]
        run.skipped_rejected = len(proposals) - len(run.proposals)
    return run, snap


def garbage(value: object) -> str | None:
    """What is wrong with a cue's return value, or None when it is a list of well-typed
    proposals."""
    if not isinstance(value, list | tuple):
        return f"a {type(value).__name__}, not a list of Proposal"
    for i, p in enumerate(value):
        where = f"proposals[{i}]"
        if not isinstance(p, Proposal):
            return f"{where} is a {type(p).__name__}, not a Proposal"
        for name in ("cue", "code", "kind", "message"):
            if not isinstance(getattr(p, name), str):
                return f"{where}.{name} is not a string"
        if not isinstance(p.objects, tuple | list) or not all(
            isinstance(o, str) for o in p.objects
        ):
            return f"{where}.objects is not a tuple of ids (strings)"
        c = p.confidence
        if isinstance(c, bool) or not isinstance(c, int | float) or not math.isfinite(c):
            return f"{where}.confidence is {c!r}, not a finite number"
        if not callable(p.fix):
            return f"{where}.fix is {p.fix!r}, not a callable returning a command"
        if p.geometry is not None and not isinstance(p.geometry, BaseGeometry):
            return f"{where}.geometry is a {type(p.geometry).__name__}, not a shapely geometry"
        if not isinstance(p.evidence, dict):
            return f"{where}.evidence is a {type(p.evidence).__name__}, not a dict"
    return None


def optimize(
    doc: Document,
    registry: Registry,
    cue_ids: list[str] | None = None,
    params: dict[str, dict[str, Any]] | None = None,
    feedback: Feedback | None = None,
    timeout: float | None = DEFAULT_CUE_TIMEOUT,
    isolate: bool = False,
) -> Report:
    """Run the cues in order, each accepting what its default policy accepts.

    ``isolate``: run each cue (its run and its accepting) in a child process of its
    own (:func:`floored.cues.contain.isolated`, where the platform can fork), so that
    ``os._exit``, a segfault or a hang past ``timeout`` ends only that cue; the new plan
    and review record come back pickled. ``floored optimize`` isolates by default.

    A cue's accepted proposals become constraints of one global adjustment
    (:mod:`floored.adjust.engine`), solved once per cue. The default policy also
    guards the plan's fit to its own evidence (:mod:`floored.checks`): when a cue's
    batch makes it clearly worse, the batch is taken back and its proposals are
    accepted one at a time, each only if the plan does not get worse; the declined ones
    say why in the report.

    Each cue is contained (see the module's docstring): ``timeout`` seconds for its
    run and as many again for accepting, a snapshot to run on, and a commit to ``doc``
    only when accepting worked; otherwise ``doc`` stays as it was before that cue and
    the report says why.

    ``cue_ids`` picks and orders nothing: the registry's order (walls, corners, rooms,
    then plugins) always holds.
    """
    from floored.checks import check_plan

    feedback = feedback or Feedback()
    params = params or {}
    records = registry.loaded()
    if cue_ids is not None:
        records = [r for r in records if r.id in cue_ids]
    report = Report()
    report.not_run = [
        f"{r.id} ({r.status}: {r.error})"
        for r in registry.records
        if r.status in ("failed", "incompatible") and (cue_ids is None or r.id in cue_ids)
    ]
    report.checks_before = checks = check_plan(doc, current_map(doc))
    for i, record in enumerate(records):
        cue_class = record.load()  # a cue's code is imported when it first runs
        if cue_class is None:
            report.runs.append(
                CueRun(record.id, record.name, error=f"failed to load: {record.error}")
            )
            continue
        sub = Feedback(on_progress=lambda f, i=i: feedback.progress((i + f) / len(records)))
        if feedback.is_canceled:
            sub.cancel()
        if isolate and can_isolate():
            run, checks = _isolated_step(
                doc, cue_class, params.get(record.id), sub, timeout, checks
            )
        else:
            run, snap = _propose(doc, cue_class, params.get(record.id), sub, timeout)
            if not run.error and not run.canceled:
                checks = _accept(doc, snap, cue_class, params.get(record.id), run, checks, timeout)
        report.runs.append(run)
    report.checks_after = checks
    adjustment = doc.map.extra.get("adjustment") if doc.map is not None else None
    if isinstance(adjustment, dict) and isinstance(adjustment.get("standard_errors"), dict):
        report.standard_errors = adjustment["standard_errors"]
    feedback.progress(1.0)
    return report


ISOLATION_SLACK_S = 60.0
"""Seconds an isolated cue's process gets beyond its run's and its accepting's time
limits (each contained inside it as without isolation) before it is killed."""


def _isolated_step(
    doc: Document,
    cue_class: type[Cue],
    values: Any,
    feedback: Feedback,
    timeout: float | None,
    checks: Checks,
) -> tuple[CueRun, Checks]:
    """One cue's run and accepting in a child process; commit what it sends back (the
    plan, the review record, the engine's caches) to ``doc``. Returns the cue's report
    (its proposals without their fixes, which stay in the child) and the checks."""

    def step() -> tuple[CueRun, tuple[Any, Any, Any] | None, Checks]:
        run, snap = _propose(doc, cue_class, values, feedback, timeout)
        after = checks
        if not run.error and not run.canceled:
            after = _accept(doc, snap, cue_class, values, run, checks, timeout)
        commit = None
        if after is not checks:  # committed to the child's doc
            commit = (doc.map, doc.extra, export_caches(doc))
        run.proposals = [_portable(p) for p in run.proposals]
        return run, commit, after

    limit = None if timeout is None else 2 * timeout + ISOLATION_SLACK_S
    outcome = isolated(step, limit, f"cue {cue_class.id}")
    if not outcome.ok:
        run = CueRun(cue_class.id, cue_class.name, output=outcome.output)
        run.error = f"{outcome.error}; the document is as before this cue"
        run.timed_out = outcome.timed_out
        return run, checks
    run, commit, after = outcome.value  # type: ignore[misc]
    run.output += outcome.output
    if commit is not None:
        doc.map, extra, caches = commit
        doc.extra.clear()
        doc.extra.update(extra)
        import_caches(doc, caches)
    return run, after


def _fix_left_in_child() -> Command:
    raise _Refused("the fix of an isolated cue stays in the cue's process")


def _portable(p: Proposal) -> Proposal:
    """``p`` without its fix (a closure, which does not pickle), for the report; its
    evidence and geometry too when they do not pickle."""
    import pickle

    out = dataclasses.replace(p, fix=_fix_left_in_child)
    try:
        pickle.dumps(out)
    except Exception:  # noqa: BLE001 - a plugin's evidence
        out = dataclasses.replace(out, evidence={}, geometry=None)
    return out


class _Refused(Exception):
    """Accepting a cue's proposals went wrong in a way the report explains."""


def _accept(
    doc: Document,
    work: Document,
    cue_class: type[Cue],
    values: dict[str, Any] | None,
    run: CueRun,
    before: Checks,
    timeout: float | None,
) -> Checks:
    """Accept what the cue's policy accepts, on ``work`` (the snapshot the cue ran on,
    still equal to ``doc``), and commit the plan and the review record to ``doc`` when
    that worked. Returns the checks of the plan ``doc`` is left with."""
    tally = CueRun(run.cue_id, run.name)  # the worker's, taken over only on success
    cue_class = as_v2(cue_class)

    def call() -> Checks | None:
        resolved = cue_class.options(values)
        judge = cue_class()
        chosen = []
        for proposal in run.proposals:
            try:
                if judge.accepts(proposal, resolved):
                    chosen.append(proposal)
            except Exception as exc:  # noqa: BLE001 - report the policy that failed
                raise _Refused(f"judging {proposal.key}: {describe(exc)}") from exc
        if not chosen:
            return None  # nothing to accept, nothing to commit
        checks = _accept_guarded(work, History(work), chosen, tally, before)
        _check_commit(doc, work)
        return checks

    if not run.proposals:
        return before

    start = time.perf_counter()
    outcome = contained(call, timeout, f"accepting {run.cue_id}")
    run.solve_seconds = time.perf_counter() - start
    run.output += outcome.output
    if not outcome.ok:
        reason = (
            str(outcome.exception) if isinstance(outcome.exception, _Refused) else outcome.error
        )
        run.error = f"accepting: {reason}; rolled back, the document is as before this cue"
        run.rolled_back, run.timed_out = True, outcome.timed_out
        return before
    if outcome.value is None:
        return before
    doc.map = work.map.clone() if work.map is not None else None
    extra = tree_copy(work.extra)
    doc.extra.clear()
    doc.extra.update(extra)
    carry_caches(work, doc)  # the next cue's accepting may need no new solve
    run.accepted, run.declined = tally.accepted, tally.declined
    return outcome.value


def _check_commit(doc: Document, work: Document) -> None:
    """Raise :class:`_Refused` unless ``work`` is fit to commit to ``doc``: the input
    data unchanged, a plan that floored writes and reads back, a review record that is
    JSON."""
    changed = differences(doc, work, fields=INPUT_FIELDS)
    if changed:
        raise _Refused(f"a fix changed the input data ({'; '.join(changed)})")
    problem = plan_problem(work.map)
    if problem is not None:
        raise _Refused(problem)
    from floored.io.native import json_bytes

    try:
        json_bytes(work.extra)
    except (TypeError, ValueError) as exc:
        raise _Refused(f"the review record is not JSON: {exc}") from exc


def plan_problem(plan: object) -> str | None:
    """Why ``plan`` is not a floor plan floored can save and open again, or None."""
    from floored.io.native import _map, json_bytes, map_to_dict

    if plan is None:
        return None
    if not isinstance(plan, FloorMap):
        return f"the plan is a {type(plan).__name__}, not a FloorMap"
    try:
        data = map_to_dict(plan)
        _map(data, "map")
        json_bytes(data)
    except InputError as exc:
        return f"the plan would not read back: {exc}"
    except Exception as exc:  # noqa: BLE001 - a plan that cannot even be written
        return f"the plan cannot be written: {one_line_error(exc)}"
    return None


def _fix(proposal: Proposal) -> Command:
    """The proposal's command, or :class:`_Refused` saying why there is none."""
    try:
        command = proposal.fix()
    except Exception as exc:  # noqa: BLE001 - a plugin's fix
        raise _Refused(f"the fix of {proposal.key} raised {describe(exc)}") from exc
    if not isinstance(command, Command):
        raise _Refused(
            f"the fix of {proposal.key} returned {type(command).__name__}, not a floored Command"
        )
    return command


def _accept_guarded(
    doc: Document, history: History, chosen: Sequence[Proposal], run: CueRun, before: Checks
) -> Checks:
    """Accept ``chosen`` as one step unless that makes the plan's own checks clearly
    worse than ``before``; then in halves, each half as one step, splitting a half that
    makes them worse again, down to the single proposals that do, which are declined
    (sorted by key, so the outcome does not depend on the cue's order). A few bad
    proposals among many cost a few solves each (about two per halving), not one solve
    per proposal: on a simulated grid 90 room shapes took 90 plans one at a time.
    Returns the checks of the plan it leaves."""
    if not chosen:
        return before
    return _accept_part(doc, history, sorted(chosen, key=lambda p: p.key), run, before)


def _accept_part(
    doc: Document, history: History, part: list[Proposal], run: CueRun, before: Checks
) -> Checks:
    from floored.adjust.engine import merged
    from floored.checks import check_plan

    commands = [_fix(p) for p in part]
    text = f"accept {len(part)} {run.cue_id} proposals" if len(part) > 1 else part[0].key
    history.push(
        commands[0] if len(part) == 1 else merged(commands, text) or MacroCommand(text, commands)
    )
    after = _checked(doc, check_plan)
    worse = _judged(after, before, any(p.kind == "room" for p in part))
    if worse is None:
        run.accepted += len(part)
        return after
    history.undo()
    if len(part) == 1:
        run.declined.append(f"{part[0].key}: {worse}")
        return before
    suspects = _suspects(part, after, before)
    if 0 < len(suspects) < len(part):
        # The rest first, as one step, then the few suspects, halved as needed: one
        # row of 418 that made an overlap cost 19 plans of a 5,000-landmark floor when
        # halving blindly (2.5 minutes), and 3 this way.
        taken = {id(p) for p in suspects}
        rest = [p for p in part if id(p) not in taken]
        before = _accept_part(doc, history, rest, run, before)
        return _accept_part(doc, history, suspects, run, before)
    half = len(part) // 2
    before = _accept_part(doc, history, part[:half], run, before)
    return _accept_part(doc, history, part[half:], run, before)


def _suspects(part: list[Proposal], after: Checks, before: Checks) -> list[Proposal]:
    """The proposals of ``part`` that touch an object named by a problem that ``after``
    has and ``before`` had not (a room of a new overlap, say), in ``part``'s order.
    Empty when no problem names what the proposals touch (a hallway parted by a wall
    proposal names hallways, not landmarks); then the caller halves blindly."""
    known = {(p.code, p.objects) for p in before.problems}
    named = {o for p in after.problems if (p.code, p.objects) not in known for o in p.objects}
    return [p for p in part if named.intersection(p.objects)]


def _checked(doc: Document, check_plan: Any) -> Checks:
    """The plan's checks, after making sure that there is a plan to check (cheaply: the
    full :func:`plan_problem` runs once, before the commit, not after every step)."""
    if doc.map is not None and not isinstance(doc.map, FloorMap):
        raise _Refused(f"the plan is a {type(doc.map).__name__}, not a FloorMap")
    return check_plan(doc, current_map(doc))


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
            rooms_left_out=before.rooms_left_out,
        )
    return after.worse_than(before)
