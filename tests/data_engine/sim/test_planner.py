import numpy as np
import pytest

from data_engine.sim.planner import RoadOption, RoutePlanner
from data_engine.sim.road_network import LaneKind
from data_engine.sim.towns import load_town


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
