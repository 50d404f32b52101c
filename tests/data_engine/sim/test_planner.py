import numpy as np
import pytest

from data_engine.sim.planner import RoadOption, RoutePlanner
from data_engine.sim.road_network import LaneKind
from data_engine.sim.towns import load_town


def test_routes_avoid_connectors_tighter_than_the_car_can_turn(monkeypatch):
    from data_engine.sim import road_network
    from data_engine.sim.road_network import DRIVABLE_TURN_RADIUS

    net = load_town("netgen07")
    bend = net.lane_by_id[":93_1_0"]  # 65 deg in 1.9 m: the right bend of a two-road node
    assert net.connector_turn_radius(bend) < DRIVABLE_TURN_RADIUS
    before, after = net.lanes[bend].from_lane, net.lanes[bend].to_lane
    assert net.shortest_lane_path(before, after) == [before, bend, after]  # the only way: still a route

    def tight_connectors(cost: float) -> int:
        monkeypatch.setattr(road_network, "UNDRIVABLE_TURN_COST", cost)
        planner = RoutePlanner(net)
        rng = np.random.default_rng(0)
        routes = [planner.random_route(rng, min_length=300.0) for _ in range(40)]
        return sum(net.connector_turn_radius(int(i)) < DRIVABLE_TURN_RADIUS for r in routes for i in set(r.lanes))

    # The rest of the penalised ones are forced: routes that start or end on a road whose only way
    # on is the bend (netgen07's tight bends sit at its edge).
    unpenalised = tight_connectors(0.0)
    assert unpenalised >= 10 and tight_connectors(1000.0) < 0.7 * unpenalised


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
