import numpy as np
import pytest

from data_engine.sim.planner import RoadOption, RoutePlanner
from data_engine.sim.road_network import LaneKind
from data_engine.sim.towns import load_town


def test_routes_leave_out_connectors_tighter_than_the_car_can_turn():
    from data_engine.sim.road_network import DRIVABLE_TURN_RADIUS

    net = load_town("netgen07")
    bend = net.lane_by_id[":93_1_0"]  # 65 deg in 1.9 m: the only movement of its two-road node's right bend
    assert net.connector_turn_radius(bend) < DRIVABLE_TURN_RADIUS
    before, after = net.lanes[bend].from_lane, net.lanes[bend].to_lane
    path = net.shortest_lane_path(before, after)
    assert path is None or bend not in path  # around the block, or nowhere: never through the bend
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    for _ in range(30):
        route = planner.random_route(rng, min_length=300.0)
        assert all(net.connector_turn_radius(int(i)) >= DRIVABLE_TURN_RADIUS for i in route.lanes)


@pytest.mark.parametrize("town", ["town01", "town02", "town03", "procedural:1"])
def test_random_routes_are_connected_and_dense(town):
    net = load_town(town)
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    driving = [lane.index for lane in net.lanes if lane.kind == LaneKind.DRIVING]
    for _ in range(100):
        start, goal = (int(v) for v in rng.choice(driving, size=2, replace=False))
        route = planner.plan(start, goal)
        assert route.lanes[0] == start and route.lanes[-1] == goal
        for a, b in zip(route.lanes, route.lanes[1:], strict=False):
            lane = net.lanes[a]
            assert b in lane.successors or b in (lane.left, lane.right)
        gaps = np.linalg.norm(np.diff(route.xy, axis=0), axis=1)
        assert gaps.max() <= 1.5
        assert np.all(np.diff(route.s) > 0)
        assert set(np.unique(route.command)) <= {int(o) for o in RoadOption}


def test_turn_commands_label_left_and_right():
    net = load_town("procedural:2")
    planner = RoutePlanner(net)
    seen = set()
    for lane in net.lanes:
        if lane.is_connector and lane.direction in ("l", "r"):
            route = planner.build_route([lane.from_lane, lane.index, lane.to_lane])
            before = max(route.index_at(route.lane_entry_s[1]) - 5, 0)  # 5 m before the junction
            seen.add(int(route.command[before]))
            assert route.command[before] == (RoadOption.LEFT if lane.direction == "l" else RoadOption.RIGHT)
    assert seen == {int(RoadOption.LEFT), int(RoadOption.RIGHT)}
