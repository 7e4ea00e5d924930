"""Rooms as a set (paper section IV-C-3, beyond the paper): placed rooms made to fit together.

:func:`floored.structure.rooms.place_room` places each room on its own, so neighbouring
rooms may overlap each other or reach into a hallway. :func:`arrange_rooms` settles them:

1. Each room loses the hallway area; if it falls apart, it keeps the piece at its door
   (within ``DOOR_REACH_M``), else the largest.
2. Each overlap of two rooms is cut in two by a straight line through its middle, along
   the long side of its minimum rotated rectangle, and each room keeps the half on its
   own centroid's side, so the two then share that line as a wall (two rectangles side
   by side stay rectangles). Where that would take a room's door off it, the room keeps
   the whole overlap; a room mostly inside the other (``NESTED``) gives it all up.
   Pairs come from an STRtree and are cut largest overlap first (ties by room id), so
   that where four rooms meet, the walls are cut before the small corner overlaps,
   which those cuts then mostly remove.
3. Trimmed outlines lose the slivers cuts leave (pieces under ``SLIVER_M2`` or narrower
   than ``SLIVER_WIDTH_M``; a room reaching only a little past a cut gives up all of
   itself there, see ``CAP_M``) and are simplified by ``SIMPLIFY_M`` (vertex by vertex,
   only ever cutting a corner off, so that walls do not tilt).
4. A room keeping less than ``min_keep`` of its placed area is left out and reported, and
   the others are arranged again without it (so they lose no area to a room that is not
   drawn); a room losing more than ``WARN_LOSS`` is kept with a warning.

Every step only ever removes area from a room, so once a pair is cut no later step can
make the two overlap again, nor push a room back into a hallway.
Everything runs on the rooms sorted by id, so the result does not depend on their order.
For speed the cuts run in rounds, each a batch of pairs with no room in common, through
shapely's array functions; a room's cuts still come in the order above, so the result is
the same as cutting one pair at a time.
"""

from __future__ import annotations

import copy
import heapq
import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient
from shapely.ops import split

from floored.geometry import (
    exterior_ring,
    overlay_difference,
    overlay_intersection,
    polygon_parts,
    room_polygon,
)
from floored.model import Circle, Room

DOOR_REACH_M = 0.6
"""A piece of a room within this distance of its door point holds the door."""
DOOR_MOVE_M = 0.01
"""A cut takes a room's door away when it leaves the room this much farther from it."""
NESTED = 0.8
"""When an overlap covers this share of one room, that room lies inside the other rather
than beside it: no straight cut makes them neighbours, so the other keeps the overlap."""
SLIVER_M2 = 0.05
"""Pieces smaller than this, left by cuts, are dropped."""
SLIVER_WIDTH_M = 0.1
"""...and so are pieces narrower than this (twice area over perimeter: a strip's width),
even at a door."""
SIMPLIFY_M = 0.01
"""Trimmed outlines lose the vertices that lie this close to the line joining their
neighbours (see :func:`_simplify_ring`)."""
SIMPLIFY_AREA_M2 = SIMPLIFY_M**2
"""...and cut off less than this (so a small step in a wall stays a step)."""
ALIGNED_DEG = 2.0
"""Rooms whose main axes agree this closely (modulo 90 degrees) are cut parallel to them."""
WARN_LOSS = 0.15
"""A kept room that lost more than this share of its placed area gets a warning."""
CAP_M = 0.2
"""A room reaching no farther than this past a cut (onto its neighbour's side), with no
more than this of it there beyond the ends of the overlap, gives up all of itself there,
not just its part of the overlap: the cut becomes its wall along its whole side, where
it would otherwise keep thin caps past the ends of a neighbour that is not quite aligned
with it (and a rectangle would stop being one). Longer caps (a neighbour much shorter
than the room's side, or a corner overlap) stay, so the room keeps its area there."""
CIRCLE_KEEP_LOSS = 0.01
"""A circular room keeps its circle only when it lost less than this share of its area."""
SHARED_WALL_M = 0.5
"""Two rooms share a wall when more than this much of their boundaries coincide."""
WALL_TOL_M = 0.005
"""Boundaries closer than this coincide (cut lines are computed in floating point)."""
HALLWAY = "the hallway"
_EPS_M2 = 1e-9
_EMPTY = Polygon()
_POLYGON = 3  # shapely.GeometryType.POLYGON


@dataclass
class RoomIssue:
    """A room left out, or kept but heavily trimmed, with a one-sentence reason."""

    room: str
    message: str


@dataclass
class ArrangedRooms:
    """The rooms as arranged, what went wrong with some, and which rooms share walls."""

    rooms: list[Room]
    issues: list[RoomIssue]
    shared_walls: list[tuple[str, str]]


class _Set:
    """The rooms while they are arranged: current areas, doors, and losses to whom."""

    def __init__(self, rooms: list[Room], doors: dict[str, tuple[float, float]]) -> None:
        self.rooms = rooms
        placed = _placed_polygons(rooms)
        self.placed = shapely.area(placed)
        self.doors = np.array(
            [Point(doors[r.door]) if r.door in doors else None for r in rooms], dtype=object
        )
        self.geoms = _pick_all(placed, self.doors)
        self.axes = _main_axes(self.geoms)
        self.losses: list[dict[str, float]] = [{} for _ in rooms]

    def lose(self, idx: np.ndarray, new: np.ndarray, to: list[str]) -> None:
        """Replace the areas of rooms ``idx`` by ``new`` (never larger), booking what
        each lost against the room (or hallway) named in ``to``."""
        lost = shapely.area(self.geoms[idx]) - shapely.area(new)
        for k, amount, name in zip(idx, lost, to):
            if amount > 0:
                self.losses[k][name] = self.losses[k].get(name, 0.0) + float(amount)
        self.geoms[idx] = new

    def changed(self) -> np.ndarray:
        """Which rooms lost any area (an untouched room keeps its ring exactly)."""
        return shapely.area(self.geoms) < self.placed - _EPS_M2

    def keeps_circle(self) -> np.ndarray:
        """Which circular rooms lost so little that they are still drawn as circles."""
        circular = np.array([r.circle is not None for r in self.rooms], dtype=bool)
        return circular & (shapely.area(self.geoms) >= (1 - CIRCLE_KEEP_LOSS) * self.placed)


def _placed_polygons(rooms: list[Room]) -> np.ndarray:
    """The rooms' areas as placed (as :func:`floored.geometry.room_polygon`, in one go)."""
    rings = [np.asarray(r.polygon, dtype=np.float64).reshape(-1, 2) for r in rooms]
    sizes = np.array([len(x) for x in rings], dtype=int)
    out = np.empty(len(rooms), dtype=object)
    fine = np.flatnonzero(sizes >= 3)
    if len(fine):
        coords = np.concatenate([rings[k] for k in fine])
        which = np.repeat(np.arange(len(fine)), sizes[fine])
        out[fine] = shapely.polygons(shapely.linearrings(coords, indices=which))
    for k in range(len(rooms)):
        if sizes[k] < 3 or not out[k].is_valid:
            out[k] = room_polygon(rooms[k]) if sizes[k] >= 3 else Polygon()
    return out


def arrange_rooms(
    rooms: list[Room],
    hallways: BaseGeometry,
    *,
    doors: dict[str, tuple[float, float]] | None = None,
    min_keep: float = 0.5,
) -> ArrangedRooms:
    """Arrange placed rooms so that none overlaps another room or a hallway.

    ``hallways`` is the union of the hallway areas (an empty polygon for none). ``doors``
    maps door landmark ids (``Room.door``) to their positions: a room that falls apart
    keeps the piece at its door, and where a cut would take a room's door off it, that
    room keeps the whole overlap instead. Rooms keeping less than ``min_keep`` of their
    placed area are left out and reported.
    """
    ordered = sorted(rooms, key=lambda r: (r.id, np.asarray(r.polygon, dtype=float).tobytes()))
    halls = [] if hallways is None or hallways.is_empty else polygon_parts(hallways)
    left_out: dict[str, RoomIssue] = {}
    while True:
        s = _arrange([r for r in ordered if r.id not in left_out], halls, doors or {})
        area = shapely.area(s.geoms)
        dropped = np.flatnonzero((area < min_keep * s.placed) | (area <= 0))
        if len(dropped) == 0:
            break
        for k in dropped:
            left_out[s.rooms[k].id] = RoomIssue(s.rooms[k].id, _sentence(s, k, "left out"))
    issues = list(left_out.values())
    loss = 1 - shapely.area(s.geoms) / np.maximum(s.placed, 1e-300)
    issues += [
        RoomIssue(s.rooms[k].id, _sentence(s, k, "kept")) for k in np.flatnonzero(loss > WARN_LOSS)
    ]
    issues.sort(key=lambda i: i.room)
    return ArrangedRooms(_output_rooms(s), issues, _shared_walls(s))


def _arrange(
    rooms: list[Room], halls: list[Polygon], doors: dict[str, tuple[float, float]]
) -> _Set:
    """One pass over rooms sorted by id: hallways out, overlaps cut, outlines tidied."""
    s = _Set(rooms, doors)
    _trim_hallways(s, halls)
    for batch in _rounds(_overlapping_pairs(s.geoms), len(rooms)):
        _cut(s, batch[:, 0], batch[:, 1])
    _tidy(s)
    return s


def _trim_hallways(s: _Set, halls: list[Polygon]) -> None:
    """Take the hallway area out of the rooms that reach into one."""
    if not halls or len(s.geoms) == 0:
        return
    hit, hall = shapely.STRtree(halls).query(s.geoms, predicate="intersects")
    halls_arr = np.asarray(halls, dtype=object)
    # Only real overlaps: a room merely touching a hallway is left exactly as it is.
    real = shapely.area(overlay_intersection(s.geoms[hit], halls_arr[hall])) > _EPS_M2
    hit, hall = hit[real], hall[real]
    if len(hit) == 0:
        return
    order = np.lexsort((hall, hit))
    hit, hall = hit[order], hall[order]
    rank = np.arange(len(hit)) - np.searchsorted(hit, hit)  # the how-many-th hallway hit
    rooms = np.unique(hit)
    g = s.geoms.copy()
    for r in range(int(rank.max()) + 1):
        sel = rank == r
        g[hit[sel]] = overlay_difference(g[hit[sel]], halls_arr[hall[sel]])
    s.lose(rooms, _pick_all(g[rooms], s.doors[rooms]), [HALLWAY] * len(rooms))


def _overlapping_pairs(geoms: np.ndarray) -> np.ndarray:
    """Index pairs (i < j) of overlapping areas, largest overlap first, then by index."""
    if len(geoms) < 2:
        return np.zeros((0, 2), dtype=int)
    a, b = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    keep = a < b
    a, b = a[keep], b[keep]
    areas = shapely.area(overlay_intersection(geoms[a], geoms[b]))
    real = areas > _EPS_M2
    a, b, areas = a[real], b[real], np.round(areas[real], 9)
    order = np.lexsort((b, a, -areas))
    return np.column_stack([a[order], b[order]])


def _rounds(pairs: np.ndarray, n: int) -> list[np.ndarray]:
    """The pairs in batches with no room in common, each pair after every earlier pair
    that shares a room with it (so a batch at a time is the same as one at a time)."""
    last = np.zeros(n, dtype=int)
    rounds: list[list[tuple[int, int]]] = []
    for i, j in pairs.tolist():
        r = max(last[i], last[j])
        if r == len(rounds):
            rounds.append([])
        rounds[r].append((i, j))
        last[i] = last[j] = r + 1
    return [np.array(r, dtype=int) for r in rounds]


def _cut(s: _Set, ia: np.ndarray, ib: np.ndarray) -> None:
    """Split the overlaps of pairs of rooms (``ia`` sort before ``ib``; no room twice)."""
    ga, gb = s.geoms[ia], s.geoms[ib]
    o = overlay_intersection(ga, gb)
    live = shapely.area(o) > _EPS_M2
    ia, ib, ga, gb, o = ia[live], ib[live], ga[live], gb[live], o[live]
    if len(ia) == 0:
        return
    area_o, area_a, area_b = shapely.area(o), shapely.area(ga), shapely.area(gb)
    share_a, share_b = area_o / area_a, area_o / area_b
    new_a, new_b = ga.copy(), gb.copy()
    # A room the overlap covers most of lies inside the other, which keeps it all.
    nested = np.maximum(share_a, share_b) >= NESTED
    b_in = nested & ((share_b > share_a) | ((share_b == share_a) & (area_b <= area_a)))
    a_in = nested & ~b_in
    new_b[b_in] = overlay_difference(gb[b_in], o[b_in])
    new_a[a_in] = overlay_difference(ga[a_in], o[a_in])
    sp = np.flatnonzero(~nested)
    if len(sp):
        ga_, gb_, o_ = ga[sp], gb[sp], o[sp]
        box_a, box_b, centre, normal = _cut_lines(
            o_, ga_, gb_, _common_axis(s.axes[ia[sp]], s.axes[ib[sp]])
        )
        past_a = _reach(ga_, centre, normal)  # (how far a reaches onto a's side, onto b's)
        past_b = _reach(gb_, centre, normal)
        # Each room gives up what lies on the other's side: the part of the overlap, or all
        # of itself there when that is a thin cap (see CAP_M).
        lose_a = _give(ga_, o_, box_b, past_a[1])
        lose_b = _give(gb_, o_, box_a, past_b[0])
        for k in _door_candidates(s, ia[sp], ib[sp], lose_a, lose_b):
            # A cut taking a door off its room: that room keeps the whole overlap instead.
            a, b, both = int(ia[sp][k]), int(ib[sp][k]), o_[k]
            options = [(lose_a[k], lose_b[k]), (_EMPTY, both), (both, _EMPTY)]
            lost = [_doors_lost(s, a, la) + _doors_lost(s, b, lb) for la, lb in options]
            lose_a[k], lose_b[k] = options[int(np.argmin(lost))]
        na, nb = overlay_difference(ga[sp], lose_a), overlay_difference(gb[sp], lose_b)
        # Where a half would punch a hole in a room, it keeps the whole overlap instead.
        hole_a = _has_hole(na)
        hole_b = ~hole_a & _has_hole(nb)
        na[hole_a], nb[hole_a] = ga[sp][hole_a], overlay_difference(gb[sp][hole_a], o[sp][hole_a])
        nb[hole_b], na[hole_b] = gb[sp][hole_b], overlay_difference(ga[sp][hole_b], o[sp][hole_b])
        new_a[sp], new_b[sp] = na, nb
    names = [r.id for r in s.rooms]
    s.lose(ia, _pick_all(new_a, s.doors[ia]), [names[k] for k in ib])
    s.lose(ib, _pick_all(new_b, s.doors[ib]), [names[k] for k in ia])


def _main_axes(g: np.ndarray) -> np.ndarray:
    """Each area's main axis, in [-pi/4, pi/4): the direction of the first edge of its
    minimum rotated rectangle modulo a quarter turn (NaN for a degenerate area)."""
    env = shapely.oriented_envelope(g)
    good = (shapely.get_type_id(env) == _POLYGON) & (shapely.get_num_coordinates(env) == 5)
    out = np.full(len(g), np.nan)
    if good.any():
        ring = shapely.get_coordinates(env[good]).reshape(-1, 5, 2)
        edge = ring[:, 1] - ring[:, 0]
        out[good] = np.mod(np.arctan2(edge[:, 1], edge[:, 0]) + np.pi / 4, np.pi / 2) - np.pi / 4
    out[np.abs(out) < 1e-12] = 0.0
    return out


def _common_axis(ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """Room a's axis where the two rooms' axes agree within ``ALIGNED_DEG``, else NaN."""
    diff = np.mod(ta - tb + np.pi / 4, np.pi / 2) - np.pi / 4
    return np.where(np.abs(diff) <= np.radians(ALIGNED_DEG), ta, np.nan)


def _cut_lines(
    o: np.ndarray, ga: np.ndarray, gb: np.ndarray, axis: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Lines cutting overlaps through their middles along their long sides, as the two
    half-planes each side of them (a's, b's; boxes covering both rooms), a point on each
    line and its unit normal towards a's side.

    The cut runs along the long side of the overlap's minimum rotated rectangle (for a
    strip between neighbours, the centre line of the strip); only when the rooms' centroids
    lie farther apart along that side than across it does it run along the short side,
    so that it still separates them. A room's half is the one on its centroid's side.
    Where the two rooms are aligned (``axis`` is not NaN), the rectangle is the overlap's
    bounding box in their frame instead: an overlap that is not quite a rectangle (after
    earlier cuts) would otherwise tilt the cut a little off the rooms' walls.
    """
    env = shapely.oriented_envelope(o)
    good = (shapely.get_type_id(env) == _POLYGON) & (shapely.get_num_coordinates(env) == 5)
    framed = ~np.isnan(axis)
    good &= ~framed
    ring = np.empty((len(o), 4, 2))
    if good.any():
        ring[good] = shapely.get_coordinates(env[good]).reshape(-1, 5, 2)[:, :4]
    if framed.any():
        ring[framed] = _framed_boxes(o[framed], axis[framed])
    rest = ~good & ~framed
    if rest.any():  # degenerate overlaps: their bounding boxes
        x0, y0, x1, y1 = shapely.bounds(o[rest]).T
        ring[rest] = np.stack([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).transpose(2, 0, 1)
    centre = ring.mean(axis=1)
    e1, e2 = ring[:, 1] - ring[:, 0], ring[:, 2] - ring[:, 1]
    swap = np.hypot(*e1.T) < np.hypot(*e2.T)
    e1[swap] = e2[swap]
    u = e1 / np.maximum(np.hypot(*e1.T), 1e-12)[:, None]  # along the long side
    v = np.column_stack([-u[:, 1], u[:, 0]])
    delta = shapely.get_coordinates(shapely.centroid(ga)) - shapely.get_coordinates(
        shapely.centroid(gb)
    )
    across, along = np.abs((v * delta).sum(1)), np.abs((u * delta).sum(1))
    normal = np.where((across >= along)[:, None], v, u)
    normal[(normal * delta).sum(1) < 0] *= -1  # points to a's side (a's on a tie)
    tangent = np.column_stack([-normal[:, 1], normal[:, 0]])
    ba, bb = shapely.bounds(ga), shapely.bounds(gb)
    lo, hi = np.minimum(ba[:, :2], bb[:, :2]), np.maximum(ba[:, 2:], bb[:, 2:])
    reach = (np.hypot(*(hi - lo).T) + 1.0)[:, None]  # past both rooms from the centre
    p, q = centre + reach * tangent, centre - reach * tangent
    box_a = shapely.polygons(np.stack([p, q, q + reach * normal, p + reach * normal], axis=1))
    box_b = shapely.polygons(np.stack([p, q, q - reach * normal, p - reach * normal], axis=1))
    return box_a, box_b, centre, normal


def _reach(g: np.ndarray, centre: np.ndarray, normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How far each geometry reaches past its cut line onto a's side and onto b's."""
    xy, which = shapely.get_coordinates(g, return_index=True)
    d = ((xy - centre[which]) * normal[which]).sum(axis=1)
    on_a, on_b = np.zeros(len(g)), np.zeros(len(g))
    np.maximum.at(on_a, which, d)
    np.maximum.at(on_b, which, -d)
    return on_a, on_b


def _give(g: np.ndarray, o: np.ndarray, side: np.ndarray, past: np.ndarray) -> np.ndarray:
    """What rooms ``g`` give up on the far ``side`` of their cuts: their part of the
    overlap ``o`` there, or all of themselves there when that is only the overlap and
    thin caps past its ends (see ``CAP_M``)."""
    out = overlay_intersection(o, side)
    near = np.flatnonzero(past <= CAP_M)
    if len(near):
        whole = overlay_intersection(g[near], side[near])
        caps = shapely.area(whole) - shapely.area(out[near])
        thin = caps <= CAP_M * past[near] + _EPS_M2
        out[near[thin]] = whole[thin]
    return out


def _framed_boxes(g: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Corners (n, 4, 2) of each geometry's bounding box in the frame turned by ``axis``."""
    xy, which = shapely.get_coordinates(g, return_index=True)
    c, s = np.cos(axis)[which], np.sin(axis)[which]
    u, v = c * xy[:, 0] + s * xy[:, 1], -s * xy[:, 0] + c * xy[:, 1]  # into the frame
    n = len(g)
    lo_u, hi_u, lo_v, hi_v = (
        np.full(n, np.inf),
        np.full(n, -np.inf),
        np.full(n, np.inf),
        np.full(n, -np.inf),
    )
    np.minimum.at(lo_u, which, u)
    np.maximum.at(hi_u, which, u)
    np.minimum.at(lo_v, which, v)
    np.maximum.at(hi_v, which, v)
    box = np.stack([[lo_u, lo_v], [hi_u, lo_v], [hi_u, hi_v], [lo_u, hi_v]]).transpose(2, 0, 1)
    c, s = np.cos(axis)[:, None], np.sin(axis)[:, None]
    return np.stack([c * box[..., 0] - s * box[..., 1], s * box[..., 0] + c * box[..., 1]], axis=-1)


def _door_candidates(
    s: _Set, ia: np.ndarray, ib: np.ndarray, lose_a: np.ndarray, lose_b: np.ndarray
) -> np.ndarray:
    """Pairs where a cut may take a door off its room: what the room gives up comes
    within ``DOOR_MOVE_M`` of the distance from the door to the room (else the room's
    point nearest the door stays)."""
    near = np.zeros(len(ia), dtype=bool)
    for idx, lose in ((ia, lose_a), (ib, lose_b)):
        has = np.array([d is not None for d in s.doors[idx]], dtype=bool)
        if has.any():
            door = s.doors[idx][has]
            before = shapely.distance(s.geoms[idx][has], door)
            gone = shapely.distance(lose[has], door)
            near[has] |= (before <= DOOR_REACH_M) & (gone <= before + DOOR_MOVE_M)
    return np.flatnonzero(near)


def _doors_lost(s: _Set, k: int, gone: BaseGeometry) -> int:
    """1 when giving up ``gone`` would take room ``k``'s door away from it, else 0."""
    door, g = s.doors[k], s.geoms[k]
    if door is None or gone.is_empty:
        return 0
    before = g.distance(door)
    if before > DOOR_REACH_M or gone.distance(door) > before + DOOR_MOVE_M:
        return 0
    return int(overlay_difference(g, gone).distance(door) > before + DOOR_MOVE_M)


def _has_hole(g: np.ndarray) -> np.ndarray:
    """Which geometries have a polygon with an interior ring."""
    simple = shapely.get_type_id(g) == _POLYGON
    out = np.zeros(len(g), dtype=bool)
    out[simple] = shapely.get_num_interior_rings(g[simple]) > 0
    for k in np.flatnonzero(~simple):
        out[k] = any(len(p.interiors) for p in polygon_parts(g[k]))
    return out


def _pick_all(g: np.ndarray, doors: np.ndarray) -> np.ndarray:
    """:func:`_pick` of each geometry (a polygon without holes is its own pick)."""
    out = g.copy()
    simple = shapely.get_type_id(g) == _POLYGON
    simple[simple] = shapely.get_num_interior_rings(g[simple]) == 0
    for k in np.flatnonzero(~simple):
        out[k] = _pick(g[k], doors[k])
    return out


def _pick(g: BaseGeometry, door: Point | None) -> Polygon:
    """The one piece of a room to keep (see :func:`_piece`), its holes opened."""
    best = _piece(g, door)
    return _open_holes(best, door) if best.interiors else best


def _piece(g: BaseGeometry, door: Point | None) -> Polygon:
    """The one piece of a room to keep: slivers dropped, then the piece at the door
    (nearest within ``DOOR_REACH_M``), else the largest."""
    parts = polygon_parts(g)
    if not parts:
        return Polygon()
    solid = [
        p for p in parts if p.area >= SLIVER_M2 and 2 * p.area >= SLIVER_WIDTH_M * p.length
    ] or parts[:1]
    if door is not None and len(solid) > 1:
        near = [(p.distance(door), k) for k, p in enumerate(solid)]
        near = [(d, k) for d, k in near if d <= DOOR_REACH_M]
        if near:
            return solid[min(near)[1]]
    return solid[0]


def _open_holes(poly: Polygon, door: Point | None) -> Polygon:
    """A room's outline is one ring, so a room round a hallway island is cut open: split
    through each hole across or along the x axis, whichever keeps more."""
    while poly.interiors:
        x, y = Polygon(poly.interiors[0]).representative_point().coords[0]
        x0, y0, x1, y1 = poly.bounds
        lines = (LineString([(x0 - 1, y), (x1 + 1, y)]), LineString([(x, y0 - 1), (x, y1 + 1)]))
        best = max((_piece(split(poly, line), door) for line in lines), key=lambda p: p.area)
        if best.area <= 0 or best.area >= poly.area:
            return Polygon(poly.exterior) if best.area <= 0 else best
        poly = best
    return poly


def _tidy(s: _Set) -> None:
    """Trimmed outlines (not those still drawn as circles) lose their near-collinear
    vertices and tiny corners; untouched ones stay as they were placed."""
    idx = np.flatnonzero(s.changed() & ~s.keeps_circle() & (shapely.area(s.geoms) > 0))
    idx = idx[shapely.get_num_interior_rings(s.geoms[idx]) == 0]
    if len(idx) == 0:
        return
    rings = shapely.get_exterior_ring(s.geoms[idx])
    ccw = shapely.is_ccw(rings)
    xy, which = shapely.get_coordinates(rings, return_index=True)
    ends = np.searchsorted(which, np.arange(len(idx) + 1))
    for n, k in enumerate(idx):
        ring = xy[ends[n] : ends[n + 1] - 1]  # without the closing vertex
        simple = _simplify_ring(ring if ccw[n] else ring[::-1])
        if len(simple) < len(ring):
            poly = Polygon(simple)
            if poly.is_valid:
                s.geoms[k] = poly


def _simplify_ring(ring: np.ndarray) -> np.ndarray:
    """A counter-clockwise ring without the vertices within ``SIMPLIFY_M`` of the line
    through their neighbours, smallest first.

    Douglas-Peucker (``shapely.simplify``) would join a corner to the far end of a wall
    past a small step, tilting the whole wall; here a vertex goes only with the triangle
    it makes with its neighbours, which must be a convex corner (or a straight run) of
    less than ``SIMPLIFY_AREA_M2``, so the outline only loses area and never reaches
    into a neighbour or a hallway. A heap of the removable vertices and a linked ring
    (only a removed vertex's neighbours are measured anew) make it n log n; ties go to
    the vertex first in the ring, as before.
    """
    p = np.asarray(ring, dtype=np.float64)
    n = len(p)
    if n <= 3:
        return p
    x, y = p[:, 0].tolist(), p[:, 1].tolist()
    prev = [(i - 1) % n for i in range(n)]
    nxt = [(i + 1) % n for i in range(n)]

    def removable(i: int) -> float | None:
        """The triangle of vertex ``i`` with its neighbours when it may go, else None."""
        a, b = prev[i], nxt[i]
        d1x, d1y, d2x, d2y = x[i] - x[a], y[i] - y[a], x[b] - x[i], y[b] - y[i]
        tri = 0.5 * (d1x * d2y - d1y * d2x)  # > 0: a convex corner
        chord = max(math.hypot(x[b] - x[a], y[b] - y[a]), 1e-12)
        if 2 * abs(tri) / chord < SIMPLIFY_M and -1e-12 < tri < SIMPLIFY_AREA_M2:
            return tri
        return None

    current = [removable(i) for i in range(n)]
    heap = [(t, i) for i, t in enumerate(current) if t is not None]
    heapq.heapify(heap)
    alive, left = [True] * n, n
    while left > 3 and heap:
        tri, i = heapq.heappop(heap)
        if not alive[i] or current[i] != tri:
            continue  # stale: measured anew since
        alive[i], left = False, left - 1
        a, b = prev[i], nxt[i]
        nxt[a], prev[b] = b, a
        for j in (a, b):
            current[j] = removable(j)
            if current[j] is not None:
                heapq.heappush(heap, (current[j], j))
    return p[np.asarray(alive)]


def _output_rooms(s: _Set) -> list[Room]:
    """The arranged rooms: original rings where untouched, else the trimmed outlines;
    counter-clockwise, not closed."""
    changed, circles = s.changed(), s.keeps_circle()
    out = []
    for k, r in enumerate(s.rooms):
        if changed[k]:
            ring = exterior_ring(orient(s.geoms[k], 1.0))
        else:
            ring = np.array(r.polygon, dtype=np.float64, copy=True)
            if len(ring) > 3 and np.array_equal(ring[0], ring[-1]):
                ring = ring[:-1]
            x, y = ring[:, 0], ring[:, 1]
            if np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y) < 0:
                ring = ring[::-1].copy()
        circle = Circle(r.circle.cx, r.circle.cy, r.circle.r) if circles[k] else None
        out.append(Room(r.id, ring, r.shape, r.door, circle, copy.deepcopy(r.extra)))
    return out


def _shared_walls(s: _Set) -> list[tuple[str, str]]:
    """Pairs of rooms whose boundaries run together for more than ``SHARED_WALL_M``."""
    geoms = s.geoms
    if len(geoms) < 2:
        return []
    near = shapely.buffer(geoms, WALL_TOL_M, join_style="mitre")
    a, b = shapely.STRtree(near).query(near, predicate="intersects")
    sel = a < b
    a, b = a[sel], b[sel]
    lengths = shapely.length(overlay_intersection(shapely.get_exterior_ring(geoms[a]), near[b]))
    ids = [r.id for r in s.rooms]
    pairs = {tuple(sorted((ids[i], ids[j]))) for i, j, n in zip(a, b, lengths) if n > SHARED_WALL_M}
    return sorted(pairs)


def _sentence(s: _Set, k: int, outcome: str) -> str:
    """A room's loss in one sentence: 'R7 lost 62% of its area to R6 and the hallway;
    left out'."""
    rid, placed = s.rooms[k].id, float(s.placed[k])
    if placed <= 0:
        return f"{rid} has no area; {outcome}"
    lost = 1 - float(s.geoms[k].area) / placed
    takers = sorted(s.losses[k].items(), key=lambda kv: (-kv[1], kv[0]))
    total = sum(v for _, v in takers)
    names = [n for n, v in takers if v >= 0.1 * total]  # those that took a tenth or more
    if not names:
        return f"{rid} lost {100 * lost:.0f}% of its area; {outcome}"
    who = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
    return f"{rid} lost {100 * lost:.0f}% of its area to {who}; {outcome}"
