"""Landmarks assigned to a hallway segment and a side, after the traces made the network,
and each wall's line voted from all its particle samples (paper IV-A-2).

- A landmark belongs to the nearest segment whose centreline runs within
  ``ASSIGN_ANGLE_DEG`` of its wall orientation, that passes it within
  ``ASSIGN_OFFSET_M`` across and whose extent reaches it along; its side is the sign
  of its offset from that centreline, except for a door with a room walk: a door is in
  the wall between its hallway and its room, so its side is the side its room's walk
  goes to (:func:`room_ways`). Where walks of the hallway were placed beside it (its
  bundles), offsets are measured from the walked band nearest the landmark
  (:func:`band_offsets`): the walks that saw it placed it beside their band. Landmarks
  that no segment takes are clustered as the paper does, by DBSCAN on orientation then
  offset (:mod:`floored.structure.clustering`), into free walls (a wall with no walk
  along it).
- Both sides of a hallway are voted together (:func:`vote_parallel`), so they come out
  parallel and the vote gives the width; one side alone is voted by itself. A door
  that its room put on the other side of the centreline from its estimate does not
  vote: its samples say nothing about where its wall is.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np
import shapely

from floored.adjust.network import HallwayNetwork, Segment
from floored.mapping.uncorrected import room_walks
from floored.model import Document
from floored.structure.clustering import cluster_offsets, cluster_orientations
from floored.structure.lines import (
    Line,
    angle_diff_pi,
    circular_mean_pi,
    direction,
    normal,
    offsets,
)
from floored.structure.voting import Vote, vote_line, vote_parallel

ASSIGN_ANGLE_DEG = 20.0
"""Wall orientations of single best samples are off by up to ~10 degrees (p90 7)."""
HALLWAY_WINDOW_DEG = 0.0
"""How far from its walked direction a hallway's walls are voted (degrees; the vote's
fine step still searches half a degree either side). The hallway network comes from
the traces first, and the walks say a hallway's direction better than its landmarks'
orientations do: over the 118 hallways with walls of the 30 accuracy floors, mean
error 2.33 against 2.74 degrees, p90 4.78 against 6.19. Voted within the 8 degrees of
a free wall, a grid hallway's walls came out 7.5 degrees off its walks, and the solve,
which holds them parallel to the hallway, squeezed it to its 0.6 m bound."""
ROOM_ACROSS_DEG = 65.0
"""A door turned past ``ASSIGN_ANGLE_DEG`` still belongs to a hallway whose wall its room
walk goes across: the way in (door to the walk's middle) within this of the hallway's
normal. A room twice as wide along its hallway as it is deep, its door at a corner,
has its way in 63 degrees off the normal; at 45 degrees (until session 13: more across
than along) such a room was left out of its hallway's walls and unreachable (grid seed
1's R47, its door turned 24 degrees). A room beside a perpendicular hallway lies along
this one, its way in near 90 degrees. With the sightings' errors three times the
simulator's defaults (``sight_pos_sd=0.6,sight_phi_sd=8``), 56 of a grid's 87 doors
were turned past the angle gate and most of their rooms left out or unreachable."""
ASSIGN_OFFSET_M = 4.0
"""A wall within this of a walked centreline (half a wide 5 m hallway plus the across
error of a single landmark, p90 ~2 m in rough inputs) belongs to that hallway; a door
with a room walk reaches further (``DOOR_REACH_M``)."""
DOOR_REACH_M = 2 * ASSIGN_OFFSET_M
"""A door with a room walk is its hallway's up to this far across (8 m), when the walk
leads on away from the hallway on the door's side (:func:`_door_beyond`). With the
sightings' errors three times the defaults the grids had a tenth of their rooms
unreachable, their doors 2-10 m from any hallway inside their own rooms; over 30
such floors unreachable rooms fell 30 of 789 -> 18 of 797."""
ROOM_SIDE_MIN_M = 1.0
"""A room walk whose middle lies at least this far across the hallway from its start (the
door) says which side the door is on. Measured on the 30 simulated floors of the
accuracy bench: the door estimate's own side was wrong for 73 of 882 doors (the grid's
11-17 of about 80 each, wing45 seed 2's 5), the room walk's side for none, and only one
room walk came within 1 m (its door's estimate was on the right side)."""
ALONG_SLACK_M = 3.0
"""How far beyond a segment's walked extent a landmark may still sit (walks turn back
before a dead end's wall; a door may sit in the corner)."""
MIN_WIDTH_M = 1.2
"""The narrowest plausible hallway: a voted width below it is taken for a bad vote, and
the hallway gets the floor's typical width instead (so does one of traces alone)."""
MAX_WIDTH_M = 2 * ASSIGN_OFFSET_M
"""The widest plausible hallway, 8 m: the widest whose two walls can be assigned to it
at all (each within ``ASSIGN_OFFSET_M`` of the walks). A voted width above it is taken
for a bad vote too. It was 5 m, tuned to the simulated buildings' 2-3.5 m hallways: a
5 m corridor voted 5.2 m wide was drawn at the floor's typical 3 m (two of five seeds;
hallway F 84 -> 71%), a 6 m one at 4.7 m; the 30 accuracy floors are the same with
either."""
LANDMARK_ACROSS_SD_M = 0.7
"""How far one landmark's best estimate lies across its wall (standard deviation; the
rough inputs' across error p90 is about 1.2 m). With ``WALL_BIAS_SD_M`` it says how sure
a width voted from both walls is (:func:`width_sd`)."""
WALL_BIAS_SD_M = 0.2
"""... of which this much is shared by every landmark of one wall (the walks that saw
them were placed off together), so more landmarks do not make a wall exact."""
FLOOR_WIDTH_SD_M = 0.4
"""How much the hallways of one floor differ in width from their median (standard
deviation): a hallway's own vote is weighed against the floor's typical width with this
(:func:`shrunk_width`)."""
WIDTH_OUTLIER_Z = (2.0, 4.0)
"""The typical width's pull on a vote, by how many standard deviations (the vote's and
the floor's together) it lies away: in full up to the first, fading smoothly (a
biweight) to none at the second. A Gaussian prior alone drew a 5.4 m main corridor
among 2.5 m hallways to 4.6 m."""
WIDTH_SD_WALL_M = 0.4
"""... from one wall and the walked centreline (people walk off the middle)."""
WIDTH_SD_TYPICAL_M = 0.5
"""... taken from the floor's typical width (no walls, or a bad vote)."""


@dataclass
class SideWall:
    """The landmarks on one side of one hallway (or one free wall) and their vote."""

    landmarks: list[str]
    vote: Vote
    segment: str | None = None
    side: int = 0


@dataclass
class HallwayEvidence:
    """What the landmarks say about one segment: its walls and its width."""

    segment: Segment
    walls: list[SideWall] = field(default_factory=list)
    width: float = 0.0
    width_sd: float = WIDTH_SD_TYPICAL_M
    source: str = "traces"  # "walls", "wall+traces" or "traces"


def _bands(seg: Segment) -> list[tuple[np.ndarray, float, float]]:
    """Each walked band of a segment (its own walks first, then its bundles): the line
    offset = a + b station fitted to its points, and the stations it covers. Kept on
    the segment (a network's segments do not change once built)."""
    kept = seg.__dict__.get("_bands")
    if kept is not None and kept[0] == len(seg.bundles):
        return kept[1]
    out = []
    for pts in [seg.points, *seg.bundles]:
        st, off = seg.station(pts), seg.offset(pts)
        if len(st) >= 2 and np.ptp(st) > 1e-6:
            coef = np.polyfit(st, off, 1)
        else:
            coef = np.array([0.0, float(np.mean(off)) if len(off) else 0.0])
        out.append((coef, float(st.min(initial=0.0)), float(st.max(initial=0.0))))
    seg.__dict__["_bands"] = (len(seg.bundles), out)
    return out


def _nearest_bands(seg: Segment, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For points across ``seg``: their offsets from the walked band nearest each
    (among the bands that reach it along, ``ALONG_SLACK_M`` past their ends), that
    band's index (0: the segment's own walks) and the stations."""
    off = seg.offset(xy)
    st = seg.station(xy)
    bands = _bands(seg)
    best = off - np.polyval(bands[0][0], st)
    gap = np.abs(best)
    which = np.zeros(len(xy), dtype=int)
    for k, (coef, lo, hi) in enumerate(bands[1:], start=1):
        rel = off - np.polyval(coef, st)
        near = (np.abs(rel) < gap) & (st >= lo - ALONG_SLACK_M) & (st <= hi + ALONG_SLACK_M)
        best = np.where(near, rel, best)
        gap = np.where(near, np.abs(rel), gap)
        which = np.where(near, k, which)
    return best, which, st


def band_offsets(seg: Segment, xy: np.ndarray) -> np.ndarray:
    """Offsets of points across ``seg``, each from the walked band nearest it (among
    the bands that reach it along, ``ALONG_SLACK_M`` past their ends), as if that band
    lay along the segment's axis at its own walks' offset (their fitted line's, halfway
    along them), where the solve puts every band of a bundled hallway. Without
    bundles: the plain offsets."""
    return band_frame(seg, xy)[0]


def band_frame(seg: Segment, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`band_offsets` of points, and how far the walked band nearest each is
    turned from the segment's axis (radians, counter-clockwise positive): a landmark
    seen from a band that the input turned is turned with it, and the solve turns the
    band onto the hallway's axis (the mean of its walks when they fan out,
    ``_walked_axis``; its own walks then are turned too). Without bundles: the plain
    offsets and no turn."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if not seg.bundles or not len(xy):
        return seg.offset(xy), np.zeros(len(xy))
    best, which, _ = _nearest_bands(seg, xy)
    bands = _bands(seg)
    coef, lo, hi = bands[0]
    slopes = np.arctan([c[0] for c, _, _ in bands])
    return best + float(np.polyval(coef, 0.5 * (lo + hi))), slopes[which]


def _band_reach(seg: Segment) -> float:
    """How far across its centreline a segment's walked bands reach."""
    if not seg.bundles:
        return 0.0
    return max(float(np.abs(seg.offset(pts)).max(initial=0.0)) for pts in seg.bundles)


def assign_landmarks(doc: Document, net: HallwayNetwork) -> dict[str, tuple[str, int]]:
    """Landmark id -> (segment id, side) for the landmarks that a segment takes.

    The segments that may take a landmark come from an STRtree of their reach (the
    rectangle ``ASSIGN_OFFSET_M`` either side of the centreline, ``ALONG_SLACK_M`` past
    its ends), so the cost grows with the landmarks and their nearby segments, not
    with their product; of those, the nearest across wins, ties to the first segment."""
    out: dict[str, tuple[str, int]] = {}
    if not net.segments or not doc.landmarks:
        return out
    best = np.array([lm.samples.best()[:3] for lm in doc.landmarks])
    ways = room_ways(doc)
    reach = [
        s.centreline(ALONG_SLACK_M).buffer(DOOR_REACH_M + _band_reach(s) + 1e-6, cap_style="flat")
        for s in net.segments
    ]
    li, si = shapely.STRtree(reach).query(shapely.points(best[:, :2]), predicate="intersects")
    chosen: dict[int, tuple[float, int, int]] = {}
    for k in np.lexsort((si, li)):  # by landmark, then in the network's segment order
        i, j = int(li[k]), int(si[k])
        seg = net.segments[j]
        way = ways.get(doc.landmarks[i].id)
        if not _faces(seg, best[i, 2], way):
            continue
        p = best[i : i + 1, :2]
        off = float(band_offsets(seg, p)[0])
        st = float(seg.station(p)[0])
        if not (seg.s0 - ALONG_SLACK_M <= st <= seg.s1 + ALONG_SLACK_M):
            continue
        if abs(off) > ASSIGN_OFFSET_M and not _door_beyond(seg, off, way):
            continue
        if i not in chosen or abs(off) < chosen[i][0]:
            side = 1 if off > 0 else -1
            if way is not None:
                across = float(way @ normal(seg.phi))
                if abs(across) >= ROOM_SIDE_MIN_M:
                    side = 1 if across > 0 else -1
            chosen[i] = (abs(off), j, side)
    for i, (_, j, side) in chosen.items():
        out[doc.landmarks[i].id] = (net.segments[j].id, side)
    return out


def _door_beyond(seg: Segment, off: float, way: np.ndarray | None) -> bool:
    """Whether a door ``off`` metres across ``seg``, beyond ``ASSIGN_OFFSET_M`` and
    within ``DOOR_REACH_M``, is still the segment's: its room walk (``way``) leads on
    away from the hallway on the door's side, so the door estimate was placed into its
    own room, not at a room of another hallway (whose walk would lead back towards
    this one)."""
    if way is None or abs(off) > DOOR_REACH_M:
        return False
    across = float(way @ normal(seg.phi))
    return abs(across) >= ROOM_SIDE_MIN_M and (across > 0) == (off > 0)


def _faces(seg: Segment, phi: float, way: np.ndarray | None) -> bool:
    """Whether a landmark may be in a wall of ``seg``: its wall orientation ``phi``
    within ``ASSIGN_ANGLE_DEG`` of the segment, or, for a door with a room walk
    (``way``, from :func:`room_ways`, at least ``ROOM_SIDE_MIN_M`` long), its room
    across the segment (the way in within ``ROOM_ACROSS_DEG`` of the segment's
    normal). A door is in the wall between its hallway and its room, and its room walk
    says where the room is better than the door's orientation estimate does."""
    if abs(float(angle_diff_pi(phi, seg.phi))) <= np.radians(ASSIGN_ANGLE_DEG):
        return True
    if way is None or float(np.hypot(*way)) < ROOM_SIDE_MIN_M:
        return False
    along = abs(float(way @ direction(seg.phi)))
    across = abs(float(way @ normal(seg.phi)))
    return bool(np.degrees(np.arctan2(along, across)) <= ROOM_ACROSS_DEG)


def room_ways(doc: Document) -> dict[str, np.ndarray]:
    """Door id -> the way into its room: from the start of the room's walk (the door)
    to its middle. The walk is the one the plan places the room by
    (:func:`floored.mapping.uncorrected.room_walks`, started at its door), so the door
    takes the side its room is drawn on, whatever the door estimate says."""
    ways = {}
    for t in room_walks(doc).values():
        if t.door is not None and len(t.points) >= 2:
            pts = np.asarray(t.points, dtype=np.float64)
            ways[t.door] = pts.mean(axis=0) - pts[0]
    return ways


def on_its_side(doc: Document, seg: Segment, ids: list[str], side: int) -> list[str]:
    """Those of ``ids`` whose best estimate lies on ``side`` of the walked centreline,
    within ``ASSIGN_OFFSET_M`` of it: a door that its room put on the other side, or a
    door taken from deep inside its room (:func:`_door_beyond`), has no say in where
    its wall is."""
    if not ids:
        return []
    best = np.array([doc.landmark(lid).samples.best()[:2] for lid in ids])
    offs = band_offsets(seg, best)
    return [
        lid for lid, o in zip(ids, offs, strict=True) if o * side > 0 and abs(o) <= ASSIGN_OFFSET_M
    ]


def _samples(doc: Document, ids: list[str], seg: Segment | None = None) -> tuple[np.ndarray, ...]:
    """All samples of landmarks, each landmark's weights summing to one; with ``seg``,
    each landmark's samples moved across with its walked band onto the segment's axis
    and their orientations turned back by the band's turn (:func:`band_frame`), as the
    solve moves a bundle onto its hallway. (Their places are not turned about the
    landmark: a landmark's cloud is a metre or two, so that would move them by
    centimetres.)"""
    xs, ys, ps, ws = [], [], [], []
    shift = np.zeros((len(ids), 2))
    turn = np.zeros(len(ids))
    if seg is not None and seg.bundles and ids:
        best = np.array([doc.landmark(lid).samples.best()[:2] for lid in ids])
        offs, turn = band_frame(seg, best)
        shift = (offs - seg.offset(best))[:, None] * normal(seg.phi)[None, :]
    for k, lid in enumerate(ids):
        s = doc.landmark(lid).samples
        xs.append(s.x + shift[k, 0])
        ys.append(s.y + shift[k, 1])
        ps.append(s.phi - turn[k])
        ws.append(s.weight / s.weight.sum())
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(ps), np.concatenate(ws)


def _mirrored(
    doc: Document, seg: Segment, present: list[tuple[int, list[str]]], voters: list[list[str]]
) -> tuple[list[SideWall], float]:
    """Both sides have landmarks but one has none that may vote (only doors that their
    rooms put across the hallway): the other side is voted alone, and the silent side's
    wall is its mirror across the walked centreline, where the walks say the hallway's
    middle is. The walls and the width."""
    k = 0 if voters[0] else 1
    v = vote_line(*_samples(doc, voters[k], seg), seg.phi, window_deg=HALLWAY_WINDOW_DEG)
    centre = float(offsets(*seg.centre, v.line.phi))
    mirror = Vote(Line(v.line.phi, 2.0 * centre - v.line.d), 0.0, 0, 0)
    walls = [
        SideWall(present[k][1], v, seg.id, present[k][0]),
        SideWall(present[1 - k][1], mirror, seg.id, present[1 - k][0]),
    ]
    return walls, 2.0 * abs(v.line.d - centre)


def hallway_evidence(
    doc: Document, net: HallwayNetwork, assigned: dict[str, tuple[str, int]]
) -> list[HallwayEvidence]:
    """Each segment's walls, voted, and its width with how sure it is."""
    by: dict[tuple[str, int], list[str]] = {}
    for lid, key in sorted(assigned.items()):
        by.setdefault(key, []).append(lid)
    out = []
    for s in net.segments:
        ev = HallwayEvidence(s)
        sides = [(side, by.get((s.id, side), [])) for side in (-1, 1)]
        present = [(side, ids) for side, ids in sides if ids]
        voters = [on_its_side(doc, s, ids, side) for side, ids in present]
        if len(present) == 2 and any(voters) and not all(voters):
            ev.walls, ev.width = _mirrored(doc, s, present, voters)
            ev.source, ev.width_sd = "wall+traces", WIDTH_SD_WALL_M
            out.append(ev)
            continue
        # With no voter at all, a side votes with what it has.
        voters = [v or ids for v, (_, ids) in zip(voters, present, strict=True)]
        if len(present) == 2:
            votes = vote_parallel(
                [_samples(doc, ids, s) for ids in voters], s.phi, window_deg=HALLWAY_WINDOW_DEG
            )
            for (side, ids), v in zip(present, votes, strict=True):
                ev.walls.append(SideWall(ids, v, s.id, side))
            d = [float(offsets(*v.line.point(0.0), s.phi)) for v in votes]
            width = abs(d[1] - d[0])
            ev.width, ev.width_sd, ev.source = width, width_sd(voters), "walls"
        elif present:
            side, ids = present[0]
            v = vote_line(*_samples(doc, voters[0], s), s.phi, window_deg=HALLWAY_WINDOW_DEG)
            ev.walls.append(SideWall(ids, v, s.id, side))
            # The walls' distance from the walked centreline is about half the width.
            half = abs(float(offsets(*v.line.point(0.0), s.phi)) - float(offsets(*s.centre, s.phi)))
            ev.width, ev.width_sd, ev.source = 2 * half, WIDTH_SD_WALL_M, "wall+traces"
        out.append(ev)
    voted = [e.width for e in out if e.source == "walls" and MIN_WIDTH_M <= e.width <= MAX_WIDTH_M]
    typical = (
        float(np.median(voted)) if voted else float(np.clip(net.width, MIN_WIDTH_M, MAX_WIDTH_M))
    )
    for e in out:
        if e.source == "traces" or not (MIN_WIDTH_M <= e.width <= MAX_WIDTH_M):
            if e.source != "traces" and len(e.walls) == 2:
                _spread(e, typical)
            e.width, e.width_sd = typical, WIDTH_SD_TYPICAL_M
        elif voted:  # the typical width of the floor's other votes, not of its walks
            e.width, e.width_sd = shrunk_width(e.width, e.width_sd, typical)
    return out


def _spread(e: HallwayEvidence, width: float) -> None:
    """Move a hallway's two voted walls, whose distance is no hallway's width, to
    ``width`` apart about their middle. The width then falls back on the floor's
    typical one, and walls left where they were voted would pull the solved hallway
    to their distance anyway (grid seed 4's hallway S3: walls voted 1.16 m apart, the
    hallway solved 0.68 m wide); their middle and orientation are kept."""
    seg_n = normal(e.segment.phi)
    # Each line's offset along the segment's normal (a line's own normal may point back).
    flips = [1.0 if float(normal(w.vote.line.phi) @ seg_n) >= 0 else -1.0 for w in e.walls]
    mid = 0.5 * sum(f * w.vote.line.d for f, w in zip(flips, e.walls, strict=True))
    for f, w in zip(flips, e.walls, strict=True):
        d = f * (mid + w.side * 0.5 * width)
        w.vote = replace(w.vote, line=Line(w.vote.line.phi, float(d)))


def width_sd(sides: Iterable[list[str]]) -> float:
    """How sure a width voted from both walls is: each side's line is as sure as the
    mean of its landmarks' across errors, and keeps its wall's shared bias. One landmark
    a side gives about 1 m, a dozen about 0.4 m (it was 0.1 m whatever the support)."""
    var = sum(LANDMARK_ACROSS_SD_M**2 / len(ids) + WALL_BIAS_SD_M**2 for ids in sides)
    return float(np.sqrt(var))


def shrunk_width(width: float, sd: float, typical: float) -> tuple[float, float]:
    """A hallway's voted width weighed against the floor's typical one (precision
    weighted, a hierarchical prior), and how sure the result is: a width voted from one
    landmark a side moves most of the way to the typical width, one voted from many
    stays near its vote.

    The prior is robust (:data:`WIDTH_OUTLIER_Z`): a vote further from the typical
    width than the two uncertainties together explain is a hallway of another kind (a
    main corridor among side ones), not a bad vote, and keeps its width."""
    a, b = 1.0 / sd**2, 1.0 / FLOOR_WIDTH_SD_M**2
    z = abs(width - typical) / float(np.sqrt(sd**2 + FLOOR_WIDTH_SD_M**2))
    lo, hi = WIDTH_OUTLIER_Z
    b *= 1.0 if z <= lo else 0.0 if z >= hi else (1.0 - ((z - lo) / (hi - lo)) ** 2) ** 2
    return width + b / (a + b) * (typical - width), float(np.sqrt(1.0 / (a + b)))


def free_walls(
    doc: Document,
    assigned: dict[str, tuple[str, int]],
    orientation_eps_deg: float = 10.0,
    offset_eps_m: float = 1.2,
) -> list[SideWall]:
    """Walls of two or more landmarks that no hallway took: the paper's clustering (DBSCAN
    on orientation, then on offset) and vote."""
    rest = [lm for lm in doc.landmarks if lm.id not in assigned]
    if len(rest) < 2:
        return []
    best = np.array([lm.samples.best()[:3] for lm in rest])
    labels = cluster_orientations(best[:, 2], orientation_eps_deg)
    out = []
    for lab in sorted(set(labels.tolist())):
        group = np.flatnonzero(labels == lab)
        if len(group) < 2:
            continue
        phi0 = circular_mean_pi(best[group, 2])
        d = offsets(best[group, 0], best[group, 1], phi0)
        sub = cluster_offsets(d, offset_eps_m)
        for s in sorted(set(sub.tolist())):
            members = group[sub == s]
            if len(members) < 2:
                continue
            ids = sorted(rest[k].id for k in members)
            out.append(SideWall(ids, vote_line(*_samples(doc, ids), phi0)))
    return out
