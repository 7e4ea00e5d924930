"""Typed options (issue 11, item 1): one frozen dataclass per cue, each field's kind
from its type, values checked by type and range, unknown names listed; and the
proposal builder (item 2)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Literal

import pytest

from floored.cues import Cue, CueOptions, Degrees, option
from floored.cues.options import OptionSpec, check_values, fill, specs_of
from floored.errors import InputError


@dataclass(frozen=True)
class Every(CueOptions):
    reach_m: float = option(2.5, "a length", unit="m", min=0.0, max=10.0)
    count: int = option(3, "how many", min=0, max=20)
    strict: bool = option(False, "a switch")
    mode: Literal["all", "large"] = option("all", "a choice")
    turn_deg: Degrees = option(45.0, "an angle", min=0.0, max=90.0)


class EveryCue(Cue):
    id, name = "every", "Every kind"
    Options = Every

    def run(self, doc, options, feedback):
        return []


def test_kinds_come_from_the_types():
    specs = {s.name: s for s in specs_of(Every)}
    assert [s.name for s in specs_of(Every)][-1] == "min_confidence"  # the common one last
    assert {n: s.kind for n, s in specs.items()} == {
        "reach_m": "float",
        "count": "int",
        "strict": "bool",
        "mode": "choice",
        "turn_deg": "angle",
        "min_confidence": "float",
    }
    assert specs["mode"].choices == ("all", "large")
    assert specs["turn_deg"].unit == "deg" and specs["reach_m"].unit == "m"


@pytest.mark.parametrize(
    ("name", "text", "value"),
    [
        ("reach_m", "7.5", 7.5),
        ("count", "4", 4),
        ("strict", "on", True),
        ("strict", "no", False),
        ("mode", "large", "large"),
        ("turn_deg", "30", 30.0),
    ],
)
def test_set_strings_are_typed(name, text, value):
    out = fill(Every, {name: text}, "every")
    assert getattr(out, name) == value and type(getattr(out, name)) is type(getattr(out, name))
    assert isinstance(out.turn_deg, Degrees)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"reach_m": "11"}, "every.reach_m: must be <= 10"),
        ({"reach_m": "-1"}, "every.reach_m: must be >= 0"),
        ({"reach_m": "nan"}, "every.reach_m: not a finite number"),
        ({"reach_m": "far"}, "every.reach_m: expected a float, got 'far'"),
        ({"count": "2.5"}, "every.count: expected an integer"),
        ({"count": True}, "every.count: expected an integer"),
        ({"strict": "maybe"}, "every.strict: expected a bool"),
        ({"mode": "small"}, "every.mode: expected one of all, large, got 'small'"),
        ({"turn_deg": "100"}, "every.turn_deg: must be <= 90"),
        (
            {"reach": "1"},
            "every.reach: unknown parameter (known: reach_m, count, strict, mode, turn_deg, "
            "min_confidence)",
        ),
    ],
)
def test_bad_values_name_the_option(values, message):
    with pytest.raises(InputError) as caught:
        fill(Every, values, "every")
    assert str(caught.value).startswith(message)


def test_an_instance_checks_itself_and_is_frozen():
    with pytest.raises(InputError, match="count: must be <= 20"):
        Every(count=50)
    options = Every()
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.count = 4  # type: ignore[misc]
    assert EveryCue.options({"count": 5}).count == 5
    assert EveryCue.options(options) is options


def test_specs_round_trip_through_the_manifest_form():
    for spec in specs_of(Every):
        assert OptionSpec.from_json(spec.to_json(), "x") == spec


def test_check_values_needs_no_class():
    """What --set does with a manifest's options, before any cue is imported."""
    specs = specs_of(Every)
    assert check_values(specs, {"count": "7"}, "every") == {"count": 7}


def test_propose_fills_in_the_cue_and_the_key():
    from floored.cues import toolkit as tk

    cue = EveryCue()
    p = cue.propose(
        "wall",
        ("L2", "L1"),
        "two landmarks on one wall",
        0.8,
        tk.WallLine(tk.PENDING, ("L1", "L2"), 0.0, 1.0),
    )
    assert (p.cue, p.code, p.kind, p.objects) == ("every", "wall", "wall", ("L2", "L1"))
    assert p.key == "every:wall:L1,L2"
    command = p.fix()
    assert [c.key for c in command.constraints] == [p.key]  # the constraint carries it
    corner = cue.propose("x", ("S1", "S2"), "m", 0.9, tk.Angle(tk.PENDING, "S1", "S2", 90.0, 90.0))
    assert corner.kind == "corner"
    with pytest.raises(TypeError, match="a constraint or a fix"):
        cue.propose("x", ("S1",), "m", 0.9)


def test_the_corner_confidence_is_written_once():
    from floored.cues import toolkit as tk

    assert tk.corner_confidence(0.0, 10.0) == 1.0
    assert tk.corner_confidence(10.0, 10.0) == 0.5
    assert tk.angle_between_deg(0.0, 3.0) == pytest.approx(180.0 - 171.887, abs=1e-2)
