"""A hallway's jog: found where every walk passing it steps across, and drawn as two
straight hallways side by side rather than one straight hallway over both."""

from __future__ import annotations

import numpy as np
import pytest

from floored.adjust.jogs import JogParams, find_jog

P = JogParams()


def _walks(
    offset_at, n_walks: int = 3, length: float = 60.0, seed: int = 0
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Walks along an axis, a point every 0.7 m with lateral wander of 0.15 m, each at
    ``offset_at(stations, walk)`` across."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n_walks):
        st = np.arange(0.0, length, 0.7) + rng.uniform(0, 0.7)
        out.append((st, offset_at(st, k) + rng.normal(0, 0.15, len(st))))
    return out


def test_a_step_that_every_walk_makes_is_a_jog_at_its_station() -> None:
    walks = _walks(lambda st, k: 0.3 * (k - 1) + np.where(st > 35.0, 1.5, 0.0))
    jog = find_jog(walks, 0.0, 60.0, P)
    assert jog is not None
    assert abs(jog.station - 35.0) <= 1.0
    assert abs(jog.step - 1.5) <= 0.2
    assert jog.walks == 3


def test_walks_turned_off_the_axis_and_a_bowed_hallway_have_no_jog() -> None:
    turned = _walks(lambda st, k: np.tan(np.radians(3.0 + k)) * (st - 30.0))
    bowed = _walks(lambda st, k: 3.0 * (1 - ((st - 30.0) / 30.0) ** 2))
    kinked = _walks(lambda st, k: np.where(st > 30.0, np.tan(np.radians(4.0)) * (st - 30), 0.0))
    for walks in (turned, bowed, kinked):
        assert find_jog(walks, 0.0, 60.0, P) is None


def test_one_walk_placed_beside_the_others_is_not_a_jog() -> None:
    # Two walks step 1.5 m at 35 m in one of them only: they disagree.
    walks = _walks(lambda st, k: np.where((st > 35.0) & (k == 0), 1.5, 0.0), n_walks=2)
    assert find_jog(walks, 0.0, 60.0, P) is None
    # A walk that only covers the far half, placed 1.5 m aside, passes no station.
    near = _walks(lambda st, k: np.zeros_like(st), n_walks=2)
    st = np.arange(36.0, 60.0, 0.7)
    assert find_jog([*near, (st, np.full(len(st), 1.5))], 0.0, 60.0, P) is None


def test_a_step_that_one_walk_makes_alone_is_not_enough() -> None:
    walks = _walks(lambda st, k: np.where(st > 35.0, 1.5, 0.0), n_walks=1)
    assert find_jog(walks, 0.0, 60.0, P) is None


@pytest.fixture(scope="module")
def office():
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    return simulate(BUILDINGS["office"](), seed=1, n_particles=30)


def test_the_office_south_hallway_is_two_hallways_joined_at_its_jog(office) -> None:
    """The office's south hallway steps 1.5 m north at x = 60-62 m: the network makes
    two segments of it, joined by an edge of the deformation graph, and does not
    propose them as one corridor."""
    from floored.adjust.engine import network_of
    from floored.adjust.through import through_pairs
    from floored.io.native import parse_document

    net = network_of(parse_document(office))
    assert len(net.jogs) == 1
    assert 0.6 <= abs(net.jogs[0].step_m) <= 2.4 and net.jogs[0].walks >= 2
    assert 55 < net.jogs[0].point[0] < 68
    a, b = net.segment(net.jogs[0].a), net.segment(net.jogs[0].b)
    xs = sorted([a.ends()[:, 0], b.ends()[:, 0]], key=lambda e: e.min())
    assert xs[0].min() < 5 and 58 < xs[0].max() < 66  # the west hallway, to the jog
    assert 56 < xs[1].min() < 64 and xs[1].max() > 85  # the east one, from it
    edges = {tuple(e) for e in net.edges.tolist()}
    assert any((min(i, j), max(i, j)) in edges for i in a.nodes for j in b.nodes)
    assert not any({p.a, p.b} == {a.id, b.id} for p in through_pairs(net))


def test_the_optimised_office_draws_the_jog(office) -> None:
    """The plan's two hallways at the jog are parallel, end to end, their centrelines
    more than a quarter of a hallway's width apart, as the walks step at 30 particles
    (one straight hallway over both before)."""
    from floored.adjust.engine import network_of
    from floored.io.native import parse_document
    from floored.pipeline import optimize
    from floored.registry import Registry

    doc = parse_document(office)
    optimize(doc, Registry.discover())
    pair = network_of(doc).jogs[0]
    axes = {h.id: np.asarray(h.axis) for h in doc.map.hallways if h.id in (pair.a, pair.b)}
    assert set(axes) == {pair.a, pair.b}
    (a0, a1), (b0, b1) = axes[pair.a], axes[pair.b]
    u = (a1 - a0) / np.hypot(*(a1 - a0))
    v = (b1 - b0) / np.hypot(*(b1 - b0))
    assert abs(u[0] * v[1] - u[1] * v[0]) < np.sin(np.radians(1.0))
    n = np.array([-u[1], u[0]])
    assert 0.6 <= abs(float((b0 - a0) @ n)) <= 2.4


@pytest.mark.parametrize("seed", range(4))
def test_a_jog_does_not_depend_on_the_axis_origin_or_direction(seed: int) -> None:
    """Shifting the stations or the offsets, or walking the axis the other way, finds
    the same jog (its station and step seen from the other end)."""
    rng = np.random.default_rng(seed)
    at, step = rng.uniform(20, 40), rng.choice([-1, 1]) * rng.uniform(0.8, 2.0)
    walks = _walks(lambda st, k: np.where(st > at, step, 0.0), n_walks=3, seed=seed)
    jog = find_jog(walks, 0.0, 60.0, P)
    assert jog is not None
    moved = find_jog([(st + 1000.0, off - 7.0) for st, off in walks], 1000.0, 1060.0, P)
    assert moved is not None
    assert moved.station - 1000.0 == pytest.approx(jog.station, abs=1e-6)
    assert moved.step == pytest.approx(jog.step, abs=1e-6)
    back = find_jog([(-st, off) for st, off in walks], -60.0, 0.0, P)
    assert back is not None
    assert abs(-back.station - jog.station) <= 1.0
    assert back.step == pytest.approx(-jog.step, abs=0.1)


def test_the_jog_is_found_however_the_office_is_written_down(office) -> None:
    """Turned at a UTM easting and northing, or its walks written at every third step
    or five times as often, the office still has its one jog."""
    from floored.adjust.engine import network_of
    from floored.io.native import parse_document
    from floored.sim.rewrite import densified, thinned, turned

    for raw in (
        turned(office, 17.0, (500000.0, 5400000.0)),
        thinned(office, 3),
        densified(office, 5),
    ):
        assert len(network_of(parse_document(raw)).jogs) == 1


def test_a_cut_with_no_walk_beyond_it_leaves_the_segment_whole() -> None:
    from floored.adjust.network import Segment, _split_at

    pts = np.column_stack([np.arange(0.0, 30.0, 0.7), np.zeros(43)])
    seg = Segment.of(pts, [(0, 0, len(pts) - 1)], "S1")
    assert _split_at(seg, seg.s1 + 5.0, {0: pts}, 1.5) is None
    cut = float(seg.point(0.0)[0])
    before, after = _split_at(seg, 0.0, {0: pts}, 1.5)
    # Each side reaches 1.5 m past the cut: the two hallways overlap there.
    assert before.ends()[:, 0].max() == pytest.approx(cut + 1.5)
    assert after.ends()[:, 0].min() == pytest.approx(cut - 1.5)
    assert before.ends()[:, 0].min() == pytest.approx(0.0)


def _jogged_corridor(turn_deg: float, seed: int = 0) -> dict:
    """Three walks down an 80 m corridor that steps 1.5 m north at x = 40 m, with no
    hallway crossing it; the input turned the east half ``turn_deg`` about the jog (a
    heading error there), so the two halves were walked that far apart."""
    rng = np.random.default_rng(seed)
    a = np.radians(turn_deg)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    traces = []
    for k in range(3):
        x = np.arange(0.0, 80.0, 0.7) + rng.uniform(0, 0.7)
        y = np.where(x > 40.0, 1.5, 0.0) + 0.3 * (k - 1) + rng.normal(0, 0.1, len(x))
        pts = np.column_stack([x, y])
        east = pts[:, 0] > 40.0
        pts[east] = (pts[east] - [40.0, 1.5]) @ r.T + [40.0, 1.5]
        traces.append({"id": f"T{k}", "kind": "hallway", "points": pts.tolist()})
    return {"format": "floored", "version": 1, "units": "m", "landmarks": [], "traces": traces}


def test_the_walls_cue_holds_the_two_hallways_of_a_jog_parallel() -> None:
    """With no crossing hallway to square them, only the jog's proposal ties the two
    halves: accepted, they are parallel (they were walked 2 degrees apart), and the plan
    draws no corner there."""
    from floored.adjust.constraints import Angle
    from floored.adjust.engine import accepted_constraints, solve_document
    from floored.io.native import parse_document
    from floored.pipeline import optimize
    from floored.registry import Registry

    doc = parse_document(_jogged_corridor(2.0))
    report = optimize(doc, Registry.discover())
    walls = next(r for r in report.runs if r.cue_id == "walls")
    (jog,) = [p for p in walls.proposals if p.code == "jog"]
    assert jog.kind == "hallway"  # reviewed with the hallways, judged on them
    assert "the 3 walks that pass it step 1.7 m across there" in jog.message  # truth 1.5

    def turn_between(plan) -> float:  # noqa: ANN001 - a FloorMap
        axes = [np.asarray(h.axis) for h in plan.hallways if h.straight]
        assert len(axes) == 2
        (a0, a1), (b0, b1) = axes
        turn = np.degrees(np.arctan2(*(a1 - a0)[::-1]) - np.arctan2(*(b1 - b0)[::-1])) % 180
        return min(turn, 180.0 - turn)

    assert turn_between(doc.map) < 1e-6
    assert doc.map.corners == []
    held = accepted_constraints(doc)
    parallel = [c for c in held if isinstance(c, Angle) and c.angle_deg == 180.0]
    assert len(parallel) == 1
    # Taken back, each half follows its own walks again.
    without = solve_document(doc, [c for c in held if c not in parallel]).plan
    assert turn_between(without) > 1.0
