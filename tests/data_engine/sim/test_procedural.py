"""Procedural towns: topology, control, geometry and determinism of generate_town."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections import deque

import numpy as np
import pytest

from data_engine.sim.procedural import ProceduralTownConfig, generate_town
from data_engine.sim.road_network import LaneKind, RoadNetwork
from data_engine.sim.signals import SignalController

SEED = 7


@pytest.fixture(scope="module")
def town() -> RoadNetwork:
    return generate_town(ProceduralTownConfig(seed=SEED))


@pytest.fixture(scope="module")
def town_two_lanes() -> RoadNetwork:
    return generate_town(ProceduralTownConfig(seed=SEED, lanes_per_direction=2, remove_edges=2))


def _driving(network: RoadNetwork) -> list[int]:
    return [lane.index for lane in network.lanes if lane.kind == LaneKind.DRIVING]


def _axis(network: RoadNetwork, lane_index: int) -> int:
    """0 for a north-south lane, 1 for an east-west lane (from its own geometry)."""
    shape = network.lanes[lane_index].shape
    d = shape[-1] - shape[0]
    return 0 if abs(d[1]) > abs(d[0]) else 1


def _heading(network: RoadNetwork, lane_index: int, at_end: bool) -> float:
    shape = network.lanes[lane_index].shape
    d = shape[-1] - shape[-2] if at_end else shape[1] - shape[0]
    return math.atan2(d[1], d[0])


def _reachable(network: RoadNetwork, start: int, lane_changes: bool) -> set[int]:
    seen = {start}
    queue = deque([start])
    while queue:
        lane = network.lanes[queue.popleft()]
        nxt = list(lane.successors)
        if lane_changes:
            nxt += [n for n in (lane.left, lane.right) if n is not None]
        for n in nxt:
            if n not in seen and network.lanes[n].routable:
                seen.add(n)
                queue.append(n)
    return seen


def test_counts_for_three_by_three(town: RoadNetwork) -> None:
    # 16 nodes: 4 corners (bends), 8 border T-junctions, 4 interior crossroads.
    assert len(town.junctions) == 16
    approaches = sorted(j.num_approaches for j in town.junctions.values())
    assert approaches == [2] * 4 + [3] * 8 + [4] * 4
    # 24 road segments, two directions, one lane each.
    assert len(_driving(town)) == 48
    # Connectors per node: 4-way 4x(r, s, l), T 3x2, bend 2x1.
    assert len(town.connector_ids) == 4 * 12 + 8 * 6 + 4 * 2
    summary = town.summary()
    assert summary["junctions"] == 12
    assert summary["traffic_lights"] + summary["stop_sign_junctions"] == 12
    assert len(town.traffic_lights) == summary["traffic_lights"]
    assert 0 < summary["traffic_lights"] < 12  # seed 7 with fraction 0.5 mixes both controls


@pytest.mark.parametrize("fraction, lights", [(0.0, 0), (1.0, 12)])
def test_signalized_fraction_extremes(fraction: float, lights: int) -> None:
    network = generate_town(ProceduralTownConfig(seed=SEED, signalized_fraction=fraction))
    assert len(network.traffic_lights) == lights
    # One stop sign per minor approach lane: T stems (8) and two opposite approaches per crossroads.
    assert len(network.stop_signs) == (8 * 1 + 4 * 2 if lights == 0 else 0)


def test_every_intersection_is_signalized_or_stops_its_minor_road(town: RoadNetwork) -> None:
    signed_by_junction: dict[str, set[int]] = {}
    for sign in town.stop_signs:
        signed_by_junction.setdefault(sign.junction_id, set()).add(sign.lane)
    for jid, junction in town.junctions.items():
        conns = [town.lanes[c] for c in junction.connectors]
        assert all(c.junction_id == jid for c in conns)
        if junction.num_approaches == 2:
            assert junction.kind == "priority" and junction.tl_id is None
            assert jid not in signed_by_junction
            assert all(c.tl_id is None and not c.stop_sign and c.direction in "lr" for c in conns)
            continue
        if junction.tl_id is not None:
            assert junction.kind == "traffic_light" and junction.tl_id == jid
            assert jid not in signed_by_junction
            program = town.traffic_lights[jid]
            assert all(c.tl_id == jid for c in conns)
            assert sorted(c.link_index for c in conns) == list(range(len(conns)))
            assert all(len(state) == len(conns) for _, state in program.phases)
            continue
        assert junction.kind == "priority"
        signed = signed_by_junction[jid]
        axes = {_axis(town, lane) for lane in signed}
        assert len(axes) == 1, "stop signs on both axes"
        minor = axes.pop()
        edges = {town.lanes[lane].edge_id for lane in signed}
        incoming_axis = [_axis(town, lane) for lane in junction.incoming_lanes]
        expected = {lane for lane in junction.incoming_lanes if _axis(town, lane) == minor}
        assert signed == expected
        if junction.num_approaches == 3:
            assert len(edges) == 1 and incoming_axis.count(minor) == 1  # the stem of the T
        else:
            assert len(edges) == 2
        for c in conns:
            assert c.stop_sign == (c.from_lane in signed)


def test_signal_phases_follow_axes(town: RoadNetwork) -> None:
    controller = SignalController(town)
    controller.reset(np.random.default_rng(0))
    for tl_id, program in town.traffic_lights.items():
        junction = town.junctions[tl_id]
        conns = [town.lanes[c] for c in junction.connectors]
        assert len(program.phases) == 6
        durations = [d for d, _ in program.phases]
        assert 20.0 <= durations[0] <= 30.0 and 20.0 <= durations[3] <= 30.0
        assert durations[1] == durations[4] == 3.0 and durations[2] == durations[5] == 1.0
        for phase, axis in ((0, 0), (3, 1)):
            state = program.phases[phase][1]
            for c in conns:
                ch = state[c.link_index]
                if _axis(town, c.from_lane) != axis:
                    assert ch == "r"
                elif c.direction in "sr":
                    assert ch == "G"
                else:
                    assert ch in "Gg"
            yellow = program.phases[phase + 1][1]
            assert all((y == "y") == (g in "Gg") for g, y in zip(state, yellow, strict=True))
        assert set(program.phases[2][1]) == {"r"}
        controller.set_phase(tl_id, 0)
        assert controller.light_states()[tl_id] == program.phases[0][1]
    # A left turn at a crossroads faces oncoming traffic, so it is permissive ('g').
    crossroads = [t for t in town.traffic_lights if town.junctions[t].num_approaches == 4]
    for tl_id in crossroads:
        state = town.traffic_lights[tl_id].phases[0][1]
        lefts = [town.lanes[c] for c in town.junctions[tl_id].connectors
                 if town.lanes[c].direction == "l" and _axis(town, town.lanes[c].from_lane) == 0]
        assert lefts and all(state[c.link_index] == "g" for c in lefts)


def test_deterministic() -> None:
    a = generate_town(ProceduralTownConfig(seed=3, remove_edges=2))
    b = generate_town(ProceduralTownConfig(seed=3, remove_edges=2))
    assert np.array_equal(a.wp_xy, b.wp_xy)
    assert [lane.lane_id for lane in a.lanes] == [lane.lane_id for lane in b.lanes]
    assert {k: v.phases for k, v in a.traffic_lights.items()} == {k: v.phases for k, v in b.traffic_lights.items()}
    assert a.stop_sign_lanes == b.stop_sign_lanes
    c = generate_town(ProceduralTownConfig(seed=4, remove_edges=2))
    centres_a = np.array([j.center for j in a.junctions.values()])
    centres_c = np.array([j.center for j in c.junctions.values()])
    assert not np.allclose(centres_a, centres_c)


def test_spacings_within_range(town: RoadNetwork) -> None:
    xs = sorted({round(float(j.center[0]), 6) for j in town.junctions.values()})
    ys = sorted({round(float(j.center[1]), 6) for j in town.junctions.values()})
    assert len(xs) == 4 and len(ys) == 4
    for coords in (xs, ys):
        gaps = np.diff(coords)
        assert np.all((gaps >= 60.0) & (gaps <= 90.0))


@pytest.mark.parametrize("fixture", ["town", "town_two_lanes"])
def test_lane_graph_strongly_connected(fixture: str, request: pytest.FixtureRequest) -> None:
    network: RoadNetwork = request.getfixturevalue(fixture)
    for index in _driving(network):
        lane = network.lanes[index]
        assert lane.successors and lane.predecessors, lane.lane_id
    routable = set(network.routable_lanes())
    # One lane per direction: successors alone connect everything. With two lanes the
    # leftmost lanes only ever feed leftmost lanes, so lane changes are part of connectivity.
    lane_changes = fixture == "town_two_lanes"
    assert _reachable(network, 0, lane_changes) == routable
    # Reachability from every lane to lane 0 too (reverse direction of strong connectivity).
    assert all(0 in _reachable(network, start, lane_changes) for start in _driving(network)[::5])


@pytest.mark.parametrize("fixture", ["town", "town_two_lanes"])
def test_shortest_paths_between_random_lanes(fixture: str, request: pytest.FixtureRequest) -> None:
    network: RoadNetwork = request.getfixturevalue(fixture)
    driving = _driving(network)
    rng = np.random.default_rng(1)
    for _ in range(25):
        start, goal = (int(x) for x in rng.choice(driving, size=2, replace=False))
        path = network.shortest_lane_path(start, goal)
        assert path is not None and path[0] == start and path[-1] == goal
        for a, b in itertools.pairwise(path):
            lane = network.lanes[a]
            assert b in lane.successors or b in (lane.left, lane.right)


@pytest.mark.parametrize("fixture", ["town", "town_two_lanes"])
def test_connectors_meet_their_lanes(fixture: str, request: pytest.FixtureRequest) -> None:
    network: RoadNetwork = request.getfixturevalue(fixture)
    for c in network.connector_ids:
        conn = network.lanes[int(c)]
        src, dst = network.lanes[conn.from_lane], network.lanes[conn.to_lane]
        assert conn.successors == [dst.index] and conn.index in src.successors
        start = network.wp_xy[conn.wp_start]
        end = network.wp_xy[conn.wp_start + conn.wp_count]
        assert np.linalg.norm(start - network.wp_xy[src.wp_start + src.wp_count]) < 1e-6
        assert np.linalg.norm(end - network.wp_xy[dst.wp_start]) < 1e-6
        # Tangent continuity: the connector leaves along the incoming lane, arrives along the outgoing one.
        # (1 m samples of a 5-10 m radius turn: the first chord deviates from the tangent by up to ~0.12 rad.)
        d_start = _heading(network, conn.index, False) - _heading(network, src.index, True)
        d_end = _heading(network, conn.index, True) - _heading(network, dst.index, False)
        assert abs(math.remainder(d_start, 2 * math.pi)) < 0.2
        assert abs(math.remainder(d_end, 2 * math.pi)) < 0.2
        assert conn.length < 40.0
        turn = math.remainder(_heading(network, dst.index, False) - _heading(network, src.index, True), 2 * math.pi)
        expected = {"s": 0.0, "l": math.pi / 2, "r": -math.pi / 2}[conn.direction]
        assert abs(turn - expected) < 1e-6, (conn.lane_id, conn.direction)
        assert conn.speed_limit == (13.89 if conn.direction == "s" else 6.0)


def test_lanes_end_on_junction_boundary(town_two_lanes: RoadNetwork) -> None:
    network = town_two_lanes
    radius = 10.0
    for junction in network.junctions.values():
        assert junction.shape.shape == (4, 2)
        assert np.allclose(np.abs(junction.shape - junction.center), radius)
        for lane_index in junction.incoming_lanes:
            lane = network.lanes[lane_index]
            d = np.abs(lane.shape[-1] - junction.center)
            assert math.isclose(d.max(), radius)
            # Right-hand traffic: the incoming lane lies to the right of the road centre line.
            heading = _heading(network, lane_index, True)
            rel = lane.shape[-1] - junction.center
            lateral = -math.sin(heading) * rel[0] + math.cos(heading) * rel[1]
            assert math.isclose(lateral, -(2 - 1 - lane.lane_offset + 0.5) * 3.5)
    # Offset 0 is the rightmost lane; its left neighbour is offset 1 on the same edge.
    for index in _driving(network):
        lane = network.lanes[index]
        if lane.lane_offset == 0:
            assert lane.left is not None and network.lanes[lane.left].edge_id == lane.edge_id
            assert network.lanes[lane.left].lane_offset == 1 and lane.right is None


def test_remove_edges_creates_t_junctions(town_two_lanes: RoadNetwork) -> None:
    network = town_two_lanes
    counts = [j.num_approaches for j in network.junctions.values()]
    removed = counts.count(3) - 8
    assert removed % 2 == 0 and 1 <= removed // 2 <= 2
    assert counts.count(4) == 4 - removed and counts.count(2) == 4
    assert len(_driving(network)) == (24 - removed // 2) * 2 * 2


def test_left_turn_conflicts_with_opposing_straight(town: RoadNetwork) -> None:
    crossroads = [j for j in town.junctions.values() if j.num_approaches == 4]
    assert crossroads
    for junction in crossroads:
        conns = [town.lanes[c] for c in junction.connectors]
        checked = 0
        for left in (c for c in conns if c.direction == "l"):
            h_in = _heading(town, left.from_lane, True)
            opposing = [c for c in conns if c.direction == "s"
                        and abs(abs(math.remainder(_heading(town, c.from_lane, True) - h_in, 2 * math.pi)) - math.pi)
                        < 1e-6]
            assert len(opposing) == 1
            assert town.in_conflict(left.index, opposing[0].index)
            assert town.in_conflict(opposing[0].index, left.index)
            checked += 1
        assert checked == 4
        # Opposing straights run a lane width apart: no conflict between them.
        straights = [c for c in conns if c.direction == "s"]
        for a in straights:
            for b in straights:
                if _axis(town, a.from_lane) == _axis(town, b.from_lane):
                    assert not town.in_conflict(a.index, b.index)


@pytest.mark.parametrize("changes, field", [
    ({"blocks_x": 0}, "blocks_x"),
    ({"blocks_y": -1}, "blocks_y"),
    ({"lanes_per_direction": 3}, "lanes_per_direction"),
    ({"block_size_range": (-10.0, 50.0)}, "block_size_range"),
    ({"block_size_range": (80.0, 60.0)}, "block_size_range"),
    ({"block_size_range": (15.0, 60.0)}, "block_size_range"),
    ({"signalized_fraction": 1.5}, "signalized_fraction"),
    ({"lane_width": 0.0}, "lane_width"),
    ({"junction_radius": 3.0}, "junction_radius"),
    ({"remove_edges": -1}, "remove_edges"),
    ({"seed": -1}, "seed"),
    ({"name": ""}, "name"),
])
def test_bad_config_names_the_field(changes: dict[str, object], field: str) -> None:
    with pytest.raises(ValueError, match=field):
        ProceduralTownConfig(**changes)  # type: ignore[arg-type]


def test_config_is_frozen() -> None:
    config = ProceduralTownConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        config.seed = 1  # type: ignore[misc]
