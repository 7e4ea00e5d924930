"""The review engine: accepted proposals are constraints, and the plan is their solution.

One Qt-free engine serves ``floored optimize`` and the editor. The accepted constraints
are kept in the document (``review.accepted``, their JSON forms), so a saved file can be
solved again; :class:`ConstraintCommand` adds or removes constraints and re-solves, and
its undo restores the earlier plan exactly. The plan is a function of the evidence and
the accepted *set*: the same whatever the order of acceptance.
"""

from __future__ import annotations

from dataclasses import dataclass

from floored.adjust.anchor import anchored
from floored.adjust.constraints import PLACED_ON_PLAN, Constraint, Through, from_json, to_json
from floored.adjust.network import HallwayNetwork, build_network
from floored.adjust.plan import build_plan, carry_walks, landmark_evidence, walk_starts
from floored.adjust.solver import Solution, solve
from floored.adjust.through import corridor_network
from floored.commands import Command, MapCommand
from floored.mapping import build_uncorrected_map
from floored.model import Document, FloorMap
from floored.model.attributes import carry_room_attributes


def network_of(doc: Document) -> HallwayNetwork:
    """The document's hallway network, built once per set of traces (cached on it)."""
    key = (id(doc.traces), len(doc.traces), sum(len(t.points) for t in doc.traces))
    cached = doc.__dict__.get("_network")
    if cached is not None and cached[0] == key:
        return cached[1]
    net = build_network(doc)
    doc.__dict__["_network"] = (key, net)
    return net


def accepted_constraints(doc: Document) -> list[Constraint]:
    """The accepted constraints saved in the document (unreadable entries skipped)."""
    review = doc.extra.get("review")
    raw = review.get("accepted") if isinstance(review, dict) else None
    out = []
    for item in raw if isinstance(raw, list) else []:
        try:
            out.append(from_json(item))
        except (ValueError, KeyError, TypeError):
            continue
    return out


def accepted_keys_of(doc: Document) -> set[str]:
    """Keys of the accepted constraints (read without building them: views ask this
    for every proposal they draw)."""
    review = doc.extra.get("review")
    raw = review.get("accepted") if isinstance(review, dict) else None
    return {
        item["key"]
        for item in (raw if isinstance(raw, list) else [])
        if isinstance(item, dict) and isinstance(item.get("key"), str)
    }


def _store(doc: Document, constraints: list[Constraint]) -> None:
    review = doc.extra.setdefault("review", {})
    if constraints:
        review["accepted"] = [to_json(c) for c in sorted(constraints, key=lambda c: c.key)]
    else:
        review.pop("accepted", None)
        if not review:
            doc.extra.pop("review", None)


@dataclass
class Solved:
    """A solved plan and what the solve says about it."""

    plan: FloorMap
    solution: Solution | None
    notes: list[str]


def solve_document(doc: Document, constraints: list[Constraint] | None = None) -> Solved:
    """The plan for ``constraints`` (the document's accepted ones by default)."""
    constraints = accepted_constraints(doc) if constraints is None else constraints
    net = _network_for(doc, network_of(doc), constraints)
    if not constraints or len(net.nodes) == 0:
        plan = build_uncorrected_map(doc)
        carry_room_attributes(doc.map, plan)
        return Solved(plan, None, [])
    sol = _solution(doc, net, constraints)
    plan, notes = build_plan(doc, net, sol, constraints)
    carry_room_attributes(doc.map, plan)  # a room's name and use outlive the solve
    return Solved(plan, sol, notes)


def _network_for(
    doc: Document, net: HallwayNetwork, constraints: list[Constraint]
) -> HallwayNetwork:
    """The network the accepted corridors (:class:`Through`) solve on
    (:func:`~floored.adjust.through.corridor_network`), remembered per set of them so
    that a solution remembered for it is found again."""
    throughs = frozenset(c for c in constraints if isinstance(c, Through))
    if not throughs:
        return net
    cache: dict = doc.__dict__.setdefault("_corridor_networks", {})
    key = (id(net), throughs)
    if key not in cache:
        if len(cache) >= SOLUTIONS_KEPT:
            cache.pop(next(iter(cache)))
        cache[key] = corridor_network(net, sorted(throughs, key=lambda c: c.key))
    return cache[key]


SOLUTIONS_KEPT = 8
"""Solutions remembered per document: accepting a room shape, or undoing and redoing,
needs no new solve."""


def _solution(doc: Document, net: HallwayNetwork, constraints: list[Constraint]) -> Solution:
    """The solve for the constraints that enter it (room shapes and rows do not: they
    are placed on the solved plan), remembered for the same network and set."""
    key = (id(net), frozenset(c for c in constraints if not isinstance(c, PLACED_ON_PLAN)))
    cache: dict = doc.__dict__.setdefault("_solutions", {})
    if key not in cache:
        if len(cache) >= SOLUTIONS_KEPT:
            cache.pop(next(iter(cache)))
        evidence = landmark_evidence(doc)
        sol = solve(net, evidence, constraints)
        cache[key] = carry_walks(sol, anchored(sol, net, walk_starts(doc, net, sol)))
    return cache[key]


class ConstraintCommand(Command):
    """Accept (or, with ``remove``, take back) constraints and solve the plan again."""

    def __init__(self, text: str, constraints: list[Constraint], *, remove: bool = False):
        self.text = text
        self.constraints = list(constraints)
        self.remove = remove
        self._before: tuple[list[Constraint], FloorMap | None] | None = None
        self._after: tuple[list[Constraint], FloorMap] | None = None
        self.solved: Solved | None = None
        self._edits: list[MapCommand] = []
        self.lost_edits: list[str] = []
        """The kept edits that no longer applied to the new plan (what they edit is gone)."""

    def keep_edits(self, edits: list[MapCommand]) -> None:
        """The hand edits done before this command, in order: a solve builds the plan
        anew from the evidence and the constraints, and then makes these edits again on
        it, so that accepting or rejecting a proposal never throws a person's edits
        away. The history that runs the command says which (``History.push``, and the
        editor's session)."""
        self._edits = list(edits)

    def do(self, doc: Document) -> None:
        if self._after is not None:  # redo: exactly the plan of the first time
            self._before = (accepted_constraints(doc), doc.map)
            _store(doc, self._after[0])
            doc.map = self._after[1].clone()
            return
        current = accepted_constraints(doc)
        self._before = (current, doc.map)
        keys = {c.key for c in self.constraints}
        kept = [c for c in current if c.key not in keys]
        new = kept if self.remove else kept + self.constraints
        solved = solve_document(doc, new)
        self.solved = solved
        plan = solved.plan.clone() if self._edits else solved.plan
        self.lost_edits = []
        for edit in self._edits:
            try:
                edit.replay(plan)
            except (KeyError, ValueError, IndexError) as exc:
                self.lost_edits.append(f"{edit.text}: {exc}")
        _store(doc, new)
        doc.map = plan
        self._after = (new, plan.clone())

    def undo(self, doc: Document) -> None:
        assert self._before is not None
        _store(doc, self._before[0])
        doc.map = self._before[1]


def merged(commands: list[Command], text: str) -> Command | None:
    """One command for several accepts that are all constraint commands (one solve
    instead of one per proposal), else None."""
    if not commands or not all(isinstance(c, ConstraintCommand) and not c.remove for c in commands):
        return None
    constraints = [k for c in commands for k in c.constraints]  # type: ignore[attr-defined]
    return ConstraintCommand(text, constraints)
