"""The plugin author's toolkit: the versioned surface of floored's geometry for cues.

Cues (the built-in ones too) import floored only through :mod:`floored.cues` and this
module, never ``floored.structure``, ``floored.adjust`` or ``floored.mapping`` directly
(an import-linter contract in ``.importlinter`` holds them to it). So floored may
rebuild its algorithms freely; this module keeps the names below working.

Stability promise: within cue API 2, the names in ``__all__`` keep their meaning and
signature; names are only ever added. A name that must change gets a new name, and the
old one stays until API 3.

What is here:

- reading the plan and the evidence: :func:`current_map`, :func:`network_of` (the
  hallway network built from the walks: segments, junctions), :func:`room_walks`,
  :func:`accepted_keys_of`;
- hallway and wall look-ups: :func:`hallway`, :func:`hallway_length`,
  :func:`assign_landmarks`, :func:`hallway_evidence`, :func:`free_walls`,
  :func:`best_position`, :func:`through_pairs` (segments that continue one another);
- lengths, angles and transforms: :class:`Line`, :class:`Strip` (a straight strip: an
  axis with an extent along it, as hallway segments and walls are), :func:`angle_between_deg`,
  :func:`angle_diff_pi`, :func:`direction`, :func:`rotate`;
- shapes: :func:`fit_room_shape`;
- the solver's constraint types: :class:`HallwayStraight`, :class:`WallLine`,
  :class:`Angle`, :class:`Through` (two hallways, one corridor), :class:`RoomShape`,
  :class:`RoomRow` (a common back wall, and
  perhaps a module width, for rooms along one side of a hallway; build them with
  ``key=PENDING``: :meth:`Cue.propose` sets the proposal's key), and
  :class:`ConstraintCommand`;
- finding and recording corners: :func:`junctions_near`, :func:`corner_confidence`,
  :func:`turn_to`, :func:`propose_corner` (accepting one records the corner in the
  plan once both hallways are straight).

Names are imported on first use (PEP 562), so a cue that never votes walls never
imports what the vote needs (OpenCV, scikit-learn).
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # the lazy names below, for type checkers and editors
    from floored.adjust.assign import (  # noqa: F401  # noqa: F401
        HallwayEvidence,
        SideWall,
        assign_landmarks,
        free_walls,
        hallway_evidence,
    )
    from floored.adjust.constraints import (  # noqa: F401
        Angle,
        Constraint,
        HallwayStraight,
        RoomRow,
        RoomShape,
        Through,
        WallLine,
    )
    from floored.adjust.engine import ConstraintCommand, accepted_keys_of, network_of  # noqa: F401
    from floored.adjust.network import (
        HallwayNetwork,
        JogLink,  # noqa: F401
        Junction,
        NetworkParams,  # noqa: F401
        Segment,
    )
    from floored.adjust.through import ThroughPair, through_pairs  # noqa: F401
    from floored.cues.api import Cue, Proposal
    from floored.mapping.uncorrected import current_map, room_walks  # noqa: F401
    from floored.model import Document
    from floored.structure.lines import Line, angle_diff_pi, direction  # noqa: F401
    from floored.structure.shapes import ShapeFit, fit_room_shape  # noqa: F401
    from floored.structure.strip import Strip  # noqa: F401

TOOLKIT_VERSION = 2
"""The cue API version this toolkit belongs to."""

PENDING = ""
"""The key to build a constraint with: :meth:`Cue.propose` replaces it by the proposal's."""

_LAZY = {
    "Angle": "floored.adjust.constraints",
    "Constraint": "floored.adjust.constraints",
    "HallwayStraight": "floored.adjust.constraints",
    "RoomRow": "floored.adjust.constraints",
    "RoomShape": "floored.adjust.constraints",
    "Through": "floored.adjust.constraints",
    "WallLine": "floored.adjust.constraints",
    "ConstraintCommand": "floored.adjust.engine",
    "accepted_keys_of": "floored.adjust.engine",
    "network_of": "floored.adjust.engine",
    "HallwayNetwork": "floored.adjust.network",
    "Junction": "floored.adjust.network",
    "JogLink": "floored.adjust.network",
    "NetworkParams": "floored.adjust.network",
    "Segment": "floored.adjust.network",
    "ThroughPair": "floored.adjust.through",
    "through_pairs": "floored.adjust.through",
    "HallwayEvidence": "floored.adjust.assign",
    "SideWall": "floored.adjust.assign",
    "assign_landmarks": "floored.adjust.assign",
    "free_walls": "floored.adjust.assign",
    "hallway_evidence": "floored.adjust.assign",
    "current_map": "floored.mapping.uncorrected",
    "room_walks": "floored.mapping.uncorrected",
    "Line": "floored.structure.lines",
    "Strip": "floored.structure.strip",
    "angle_diff_pi": "floored.structure.lines",
    "direction": "floored.structure.lines",
    "ShapeFit": "floored.structure.shapes",
    "fit_room_shape": "floored.structure.shapes",
}
"""Names re-exported from floored's internals, by the module that defines them."""


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


# -- lengths, angles, transforms


def angle_between_deg(phi_a: float, phi_b: float) -> float:
    """The angle between two lines of orientations ``phi_a``, ``phi_b`` (radians), in
    degrees in [0, 90]."""
    d = math.degrees(phi_b - phi_a) % 180.0
    return min(d, 180.0 - d)


def rotate(xy: Any, angle_deg: float, origin: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Points ``xy`` (shape (2,) or (N, 2)) turned by ``angle_deg`` counter-clockwise
    about ``origin`` (the plan's one turn, :func:`floored.model.turn_points`)."""
    from floored.model import turn_points

    return turn_points(xy, math.radians(angle_deg), origin)


# -- hallway and wall look-ups


def hallway(net: HallwayNetwork, segment_id: str) -> Segment:
    """The straight hallway segment ``segment_id`` of the network (KeyError if none)."""
    return net.segment(segment_id)


def hallway_length(net: HallwayNetwork, segment_id: str) -> float:
    """The walked length of a hallway segment, in metres."""
    return float(net.segment(segment_id).length)


def best_position(doc: Document, landmark_id: str) -> np.ndarray:
    """A landmark's best particle sample: (x, y, phi)."""
    return np.asarray(doc.landmark(landmark_id).samples.best()[:3], dtype=float)


# -- corners


def junctions_near(
    net: HallwayNetwork, target_deg: float, tolerance_deg: float
) -> Iterator[Junction]:
    """The junctions whose angle (in (0, 90]) is within ``tolerance_deg`` of
    ``target_deg`` (an angle between lines: 45 covers arms at 45 and 135 degrees)."""
    line_target = target_deg if target_deg <= 90 else 180.0 - target_deg
    for j in net.junctions:
        if abs(j.angle_deg - line_target) <= tolerance_deg:
            yield j


def corner_confidence(off_deg: float, tolerance_deg: float) -> float:
    """How sure a corner is: 1 at the target angle, falling linearly to 0.5 at the
    tolerance. The one place every corner cue (right angles, diagonals) takes it from."""
    return 1.0 - 0.5 * abs(off_deg) / max(tolerance_deg, 1e-9)


def turn_to(net: HallwayNetwork, j: Junction, angle_deg: float) -> float:
    """The signed turn from segment a to b (orientation of b minus a, mod 180) nearest
    to the input's that makes their lines meet at ``angle_deg``."""
    a, b = net.segment(j.segments[0]), net.segment(j.segments[1])
    diff = float(np.degrees(np.mod(b.phi - a.phi + np.pi / 2, np.pi) - np.pi / 2))
    candidates = [angle_deg, -angle_deg, 180.0 - angle_deg, angle_deg - 180.0]
    return min(candidates, key=lambda t: abs(diff - t))


def propose_corner(
    cue: Cue,
    code: str,
    net: HallwayNetwork,
    j: Junction,
    target_deg: float,
    tolerance_deg: float,
) -> Proposal:
    """A proposal of ``cue`` that junction ``j`` meets at exactly ``target_deg``: an
    angle constraint of the global adjustment, with :func:`corner_confidence`.
    Accepting it records the corner in the plan once both hallways are straight."""
    from shapely.geometry import Point

    from floored.adjust.constraints import Angle

    a, b = j.segments
    off = abs(j.angle_deg - (target_deg if target_deg <= 90 else 180 - target_deg))
    point = (float(j.point[0]), float(j.point[1]))
    return cue.propose(
        code,
        (a, b),
        (
            f"Hallways {a} and {b} meet at {j.angle_deg:.1f} deg ({j.kind} junction): "
            f"{off:.1f} deg off {target_deg:.0f}; make it exact"
        ),
        corner_confidence(off, tolerance_deg),
        Angle(PENDING, a, b, float(target_deg), turn_to(net, j, target_deg), point),
        label=f"corner of {a} and {b} at {target_deg:.0f} deg",
        geometry=Point(j.point).buffer(1.0),
        evidence={"angle_deg": j.angle_deg, "junction": j.kind, "hallways": [a, b]},
    )


__all__ = [
    "PENDING",
    "TOOLKIT_VERSION",
    *sorted(_LAZY),
    "angle_between_deg",
    "best_position",
    "corner_confidence",
    "hallway",
    "hallway_length",
    "junctions_near",
    "propose_corner",
    "rotate",
    "turn_to",
]
