"""Regression tests for the world semantics the reward, the episode ends and the metrics rely on (issue 9)."""

import numpy as np
import pytest

from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import find_connector, follow_control, quiet_world, route_through

HOLD = EgoControl(0.0, -1.0)


def _kinds(world, steps, speed=None, control=None):
    kinds = []
    for _ in range(steps):
        result = world.step(control if control is not None else follow_control(world, speed))
        kinds.extend(e.kind for e in result.events)
    return kinds


def test_every_route_reached_fires_destination_after_set_route():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=False)
    world.reset(0, route=route_through(net, conn))
    world.place_ego(world.route.length - 8.0, speed=4.0)
    assert _kinds(world, 80, 4.0).count(EventKind.DESTINATION) == 1
    assert world.destination_reached
    # Replan from the end of the first route: the new route's end must fire again.
    last = world.route.lanes[-1]
    pos = net.project_to_lane(last, world.ego.x, world.ego.y)
    world.set_route(world.planner.random_route_from(last, np.random.default_rng(1), 60.0, start_s=pos.s))
    assert not world.destination_reached
    assert world.no_progress_steps == 0
    world.place_ego(world.route.length - 8.0, speed=4.0)
    assert _kinds(world, 80, 4.0).count(EventKind.DESTINATION) == 1


def _red(world, conn):
    lane = world.network.lanes[conn]
    program = world.network.traffic_lights[lane.tl_id]
    world.signals.set_phase(lane.tl_id, next(i for i, (_, st) in enumerate(program.phases)
                                             if st[lane.link_index] == "r"))
    world.invalidate()


def test_light_past_the_route_end_is_in_the_affordances():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=True, direction="s")
    approach = net.lanes[conn].from_lane
    # The route ends 20 m before the stop line; the ego stands 6 m before the line, past the end.
    route = world.planner.build_route([approach], goal_s=net.lanes[approach].length - 20.0)
    world.reset(0, route=route)
    half = world.ego.cfg.length / 2
    world.place_ego(route.length + 14.0 - half)
    _red(world, conn)
    aff = world.affordances()
    assert aff.traffic_light_distance == pytest.approx(6.0, abs=0.1)
    assert aff.red_light == 1
    c = world.stopping_constraint()
    assert c is not None and c.kind == "red_light"
    # Running it past the route end is a violation, as the affordances said.
    assert EventKind.RED_LIGHT in _kinds(world, 40, 6.0)


def test_stop_sign_past_the_route_end_is_in_the_affordances_and_the_constraint():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, stop=True)
    approach = net.lanes[conn].from_lane
    # The route ends 20 m before the stop line; the ego drives 6 m before the line, past the end.
    route = world.planner.build_route([approach], goal_s=net.lanes[approach].length - 20.0)
    world.reset(0, route=route)
    world.place_ego(route.length + 14.0 - world.ego.cfg.length / 2, speed=3.0)
    aff = world.affordances()
    assert aff.stop_sign_distance == pytest.approx(6.0, abs=0.1)
    assert aff.stop_sign == 1
    c = world.stopping_constraint()
    assert c is not None and c.kind == "stop_sign" and c.distance == pytest.approx(6.0, abs=0.1)
    # Driving through without stopping is the violation the affordances announced.
    assert EventKind.STOP_SIGN in _kinds(world, 40, 6.0)


def test_off_road_is_seen_past_the_route_end():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=False, direction="r")
    lane = net.lanes[conn]
    # The route ends in the middle of a right turn: its last segment points diagonally off the road.
    route = world.planner.build_route([lane.from_lane, conn], goal_s=lane.length / 2)
    world.reset(0, route=route)
    heading = float(route.heading[-1])
    x, y = route.xy[-1]
    world.place_ego(route.length - 0.5)  # the world tracks the ego near the route end ...
    world.ego.reset(x + 14.0 * np.cos(heading), y + 14.0 * np.sin(heading), heading, 0.0)
    world.invalidate()  # ... which then drives on 14 m straight past it
    ex, ey = world.ego.x, world.ego.y
    assert len(net.surface_lanes_at(ex, ey, margin=0.25)) == 0  # no road under the car there
    assert not world.events.in_junction_area(ex, ey)
    assert world.step(HOLD).off_road


def test_wrong_way_in_the_route_lane_is_off_lane():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=False)
    world.reset(0, route=route_through(net, conn))
    world.place_ego(20.0, heading_offset=np.pi, speed=3.0)  # centred in the route lane, facing back
    result = world.step(EgoControl(0.0, 0.0))
    assert result.off_lane and not result.off_road
    assert [e.kind for e in result.events] == [EventKind.OFF_LANE]
    # Facing the right way at the same spot is fine.
    world.place_ego(20.0, speed=3.0)
    assert not world.step(EgoControl(0.0, 0.0)).off_lane


def _leftmost_two_way_connector(net):
    """A straight connector whose approach is the leftmost lane of a two-way road."""
    for lane in net.lanes:
        if not lane.is_connector or lane.direction != "s" or lane.tl_id is not None:
            continue
        approach = net.lanes[lane.from_lane]
        if approach.left is None and approach.length > 40 and net.lanes[lane.to_lane].length > 30:
            return lane.index
    raise LookupError("no straight connector from a leftmost lane")


def _against_at(world, x, y):
    _, _lanes, headings = world.network.surface_segments_at(np.array([[x, y]]))
    diff = np.abs(np.angle(np.exp(1j * (headings - world.ego.yaw))))
    return bool(np.any(diff > np.radians(120)))


def test_off_lane_from_the_footprint_not_only_the_centre():
    world = quiet_world("procedural:3")
    net = world.network
    conn = _leftmost_two_way_connector(net)
    world.reset(0, route=route_through(net, conn))
    half_w = net.lanes[net.lanes[conn].from_lane].width / 2
    # Centre still 0.1 m inside the route lane, 1.05 m of the 1.9 m body over the oncoming lane.
    world.place_ego(20.0, lateral=half_w - 0.1, speed=3.0)
    left_front = world.ego.x - np.sin(world.ego.yaw) * (half_w + 0.3), world.ego.y + np.cos(world.ego.yaw) * (
        half_w + 0.3)
    assert _against_at(world, *left_front)  # there is an oncoming lane left of the route lane
    result = world.step(EgoControl(0.0, 0.0))
    assert result.off_lane and [e.kind for e in result.events] == [EventKind.OFF_LANE]
    # Less than 30 % of the width over the line is tolerated.
    world.place_ego(20.0, lateral=half_w - 0.6, speed=3.0)
    assert not world.step(EgoControl(0.0, 0.0)).off_lane


def test_off_lane_inside_a_junction_against_the_movements_own_connector():
    world = quiet_world("procedural:3")
    net = world.network
    conn = _leftmost_two_way_connector(net)
    world.reset(0, route=route_through(net, conn))
    lane = net.lanes[conn]
    mid = float(world.route.lane_entry_s[1]) + lane.length / 2
    world.place_ego(mid, speed=3.0)
    assert not world.step(EgoControl(0.0, 0.0)).off_lane  # on its own connector
    # One lane width to the left: on the oncoming movement's connector, inside the junction.
    world.place_ego(mid, lateral=lane.width, speed=3.0)
    assert world.network.lanes[int(world.extended_route.lane[world.track_index])].is_connector
    assert _against_at(world, world.ego.x, world.ego.y)
    result = world.step(EgoControl(0.0, 0.0))
    assert result.off_lane and not result.off_road


def test_route_progress_only_counts_what_was_driven():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=False, direction="l")
    world.reset(0, route=route_through(net, conn))
    entry = float(world.route.lane_entry_s[1])
    world.place_ego(entry - 3.0, speed=3.0)
    before = world.route_progress
    assert before == pytest.approx(entry - 3.0, abs=0.05)
    # Across the inside of the turn in one step: ~12 m of route, far less driven.
    x, y, heading = world.route.point_at(entry + 0.6 * net.lanes[conn].length)
    world.ego.reset(x, y, heading, 3.0)
    result = world.step(EgoControl(0.0, 0.0))
    assert world.route_frame().s - before > 8.0  # the car is now 8+ m further along the route ...
    assert result.route_progress - before <= 1.25 * result.distance + 0.02 + 1e-9  # ... but earned what it drove
    # Driving on earns progress again, never more per step than driven (x 1.25 + 2 cm).
    for _ in range(40):
        p0 = world.route_progress
        result = world.step(follow_control(world, 5.0))
        assert 0.0 <= result.route_progress - p0 <= 1.25 * result.distance + 0.02 + 1e-9
    assert world.route_progress > before + 5.0
    assert world.route_completion == pytest.approx(world.route_progress / world.route.length)


def test_walkers_do_not_walk_into_a_standing_car_and_turn_back():
    from data_engine.sim.pedestrians import plan_crossing

    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=False)
    world.reset(0, route=route_through(net, conn))
    world.place_ego(20.0)
    ego = world.ego
    sx, sy, heading, distance = plan_crossing(net, ego.x, ego.y, ego.yaw, from_right=True)
    ped = world.pedestrians.spawn(sx, sy, heading, 1.4, distance)
    kinds = _kinds(world, 400, control=HOLD)  # 20 s standing across the crossing
    assert EventKind.COLLISION_PEDESTRIAN not in kinds
    # It stopped short of the car, waited, and walked back to the curb it came from.
    assert ped not in world.pedestrians.active or np.hypot(ped.x - sx, ped.y - sy) < 1.0


def test_a_route_ending_at_a_red_stop_line_is_completed_standing_at_it():
    from data_engine.expert import ExpertConfig, ExpertDriver

    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=True, direction="s")
    approach = net.lanes[conn].from_lane
    world.reset(0, route=world.planner.build_route([approach]))  # ends at the stop line
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, replan=False))
    kinds = []
    for _ in range(300):
        _red(world, conn)
        control = expert.act(0.1)[1]
        kinds.extend(_kinds(world, world.config.control_interval, control=control))
    assert world.ego.speed < 0.1 and world.affordances().red_light == 1  # waiting at the red light ...
    assert kinds == [EventKind.DESTINATION]  # ... which is the end of the route: done, no violation
    assert world.route_completion == 1.0
