"""Regression tests for the world holes a red team found by driving the env adversarially."""

import math

import numpy as np
import pytest

from data_engine.affordances import LOOKAHEAD_DISTANCE
from data_engine.sim.planner import RouteError
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import find_connector, quiet_world, route_through

HOLD = EgoControl(0.0, -1.0)


def _drive_expert(world, control_steps):
    from data_engine.expert import ExpertConfig, ExpertDriver

    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, replan=False))
    kinds = []
    for _ in range(control_steps):
        control = expert.act(0.1)[1]
        for _ in range(world.config.control_interval):
            kinds.extend(e.kind for e in world.step(control).events)
    return kinds


def test_a_walker_beside_the_front_half_does_not_hold_the_car():
    """Old: walkers were measured from the car's centre and clamped to 0, so one beside the front
    half held the car (PEDESTRIAN, distance 0) while it waited for the car: a deadlock."""
    world = quiet_world("procedural:3")
    net = world.network
    world.reset(0, route=route_through(net, find_connector(net, light=False)))
    world.place_ego(20.0)
    ego = world.ego
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    # 0.8 m behind the front bumper, 1.6 m right of the axis, walking towards the car's side.
    along, right = ego.cfg.length / 2 - 0.8, 1.6
    px, py = ego.x + c * along + s * right, ego.y + s * along - c * right
    ped = world.pedestrians.spawn(px, py, ego.yaw + math.pi / 2, 1.4, 10.0)
    world.step(HOLD)
    assert world.affordances().pedestrian_distance == LOOKAHEAD_DISTANCE
    assert world.pedestrian_near_path(4.5) == math.inf
    assert world.stopping_constraint() is None
    # The same walker ahead of the bumper does count.
    ped.x, ped.y = ego.x + c * (ego.cfg.length / 2 + 3.0), ego.y + s * (ego.cfg.length / 2 + 3.0)
    world.invalidate()
    assert 2.0 < world.affordances().pedestrian_distance < 3.0
    assert world.stopping_constraint().kind == "pedestrian"
    # With the walker back beside the car, the expert drives on and nobody is hit.
    ped.x, ped.y = px, py
    world.invalidate()
    start = world.odometer
    kinds = _drive_expert(world, 60)
    assert EventKind.COLLISION_PEDESTRIAN not in kinds
    assert world.odometer - start > 10.0
    assert np.isfinite(world.route_progress)


def test_stop_speed_is_public_and_is_the_worlds_stop_threshold():
    from data_engine.sim.oracle import STOP_SPEED

    assert STOP_SPEED == 0.1
    world = quiet_world("procedural:3")
    net = world.network
    world.reset(0, route=route_through(net, find_connector(net, light=False)))
    for speed, stops in ((1.2 * STOP_SPEED, False), (0.9 * STOP_SPEED, True)):
        world.place_ego(10.0, speed=speed)
        world._last_stop_odometer = -1e9
        for _ in range(5):  # coasting keeps the speed within 1 %
            world.step(EgoControl(0.0, 0.0))
        assert (world.last_stop_odometer > -1e9) == stops, speed


def _max_no_progress(world, speed, control_steps):
    from tests.data_engine.sim.helpers import follow_control

    assert world.no_progress_steps == 0  # switches counting on
    worst = 0
    for _ in range(control_steps):
        control = follow_control(world, speed)
        for _ in range(world.config.control_interval):
            world.step(control)
        worst = max(worst, world.no_progress_steps)
    return worst


def test_creeping_is_no_progress_but_slow_driving_is_not():
    """Old: 0.5 m of progress reset the counter, so creeping at 0.12 m/s never reached 50 steps."""
    world = quiet_world("procedural:3")
    net = world.network
    world.reset(0, route=route_through(net, find_connector(net, light=False, min_from_length=60.0)))
    assert world.config.no_progress_min_advance == 2.5
    assert _max_no_progress(world, 0.12, 80) >= 50  # creeping ends the episode (the env's limit: 50)
    world.place_ego(5.0)
    assert world.stopping_constraint() is None
    assert _max_no_progress(world, 1.0, 80) < 50  # 1 m/s: 2.5 m every ~25 steps
    world.place_ego(5.0)
    assert _max_no_progress(world, 0.3, 80) >= 50


def test_driving_on_a_parking_lane_is_off_road():
    """Old: town03's parking lanes counted as road surface and not as a lane: neither event fired."""
    world = quiet_world("town03")
    net = world.network
    driving = next(ln for ln in net.lanes if ln.lane_id == "76_1")  # the parking lane 76_0 is to its right
    parking = next(ln for ln in net.lanes if ln.lane_id == "76_0")
    world.reset(0, route=world.planner.build_route([driving.index]))
    world.place_ego(60.0, lateral=-(driving.width + parking.width) / 2)  # centred on the parking lane
    lanes = net.surface_lanes_at(world.ego.x, world.ego.y)
    assert [net.lanes[int(ln)].lane_id for ln in lanes] == ["76_0"]
    kinds = [e.kind for e in world.step(HOLD).events]
    assert EventKind.OFF_ROAD in kinds and world.off_road
    world.place_ego(60.0)  # back in the driving lane: on the road
    world.step(HOLD)
    assert not world.off_road and not world.off_lane


def _pursue(world, route, speed):
    """Pure pursuit along ``route`` (not necessarily the world's route), P speed control."""
    ego = world.ego
    k = int(np.argmin(((route.xy - (ego.x, ego.y)) ** 2).sum(axis=1)))
    tx, ty = route.xy[route.index_at(route.s[k] + 5.0)] - (ego.x, ego.y)
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    lx, ly = c * tx + s * ty, -s * tx + c * ty
    angle = math.atan(ego.cfg.wheelbase * 2.0 * ly / max(lx * lx + ly * ly, 1e-6))
    return EgoControl(max(-1.0, min(1.0, angle / ego.cfg.max_steer)), max(-1.0, min(1.0, 0.5 * (speed - ego.speed))))


def _mixed_light_scene():
    """town01 lane -17_0: in phase 2 its right turn is green and its straight movement red."""
    world = quiet_world("town01")
    net = world.network
    lane = net.lanes[net.lane_by_id["-17_0"]]
    conns = {net.lanes[c].direction: net.lanes[c] for c in lane.successors if net.lanes[c].is_connector}
    right, straight = conns["r"], conns["s"]
    program = net.traffic_lights[right.tl_id]
    assert program.phases[2][1][right.link_index] == "G" and program.phases[2][1][straight.link_index] == "r"
    routes = {d: world.planner.build_route([lane.index, c.index, c.to_lane]) for d, c in (("r", right),
                                                                                         ("s", straight))}
    return world, lane, right, routes


def _run_through(world, tl_id, drive_route, steps=160):
    world.place_ego(world.route.lane_entry_s[1] - 15.0)
    kinds = []
    for _ in range(steps):
        world.signals.set_phase(tl_id, 2)
        world.invalidate()
        kinds.extend(e.kind for e in world.step(_pursue(world, drive_route, 5.0)).events)
    return kinds


def test_a_red_movement_entered_off_the_route_is_a_violation():
    """Old: a crossing was judged by the route's movement (here the green right turn); going
    straight at red instead, or crossing from a lane the route does not leave, was never red."""
    world, _, right, routes = _mixed_light_scene()
    world.reset(0, route=routes["r"])
    kinds = _run_through(world, right.tl_id, routes["s"])  # the car goes straight: red
    assert kinds.count(EventKind.RED_LIGHT) == 1
    world.reset(0, route=routes["r"])
    assert EventKind.RED_LIGHT not in _run_through(world, right.tl_id, routes["r"])  # the green right turn
    # A route elsewhere (the car is not where its route is): the movement it enters decides.
    world.reset(0, route=routes["s"])
    world.set_route(world.planner.build_route([right.to_lane]))
    for drive, expected in (("s", 1), ("r", 0)):
        ego_route = routes[drive]
        x, y, heading = ego_route.point_at(ego_route.lane_entry_s[1] - 15.0)
        world.ego.reset(x, y, heading, 0.0)
        world.events.teleported()
        world.invalidate()
        kinds = []
        for _ in range(160):
            world.signals.set_phase(right.tl_id, 2)
            world.invalidate()
            kinds.extend(e.kind for e in world.step(_pursue(world, ego_route, 5.0)).events)
        assert kinds.count(EventKind.RED_LIGHT) == expected, drive


def _changes_before_junctions(world, seeds, max_cases):
    """(seed, route s of the junction entry, connector) for lane changes followed by a light / stop sign."""
    net = world.network
    cases = []
    for seed in seeds:
        world.reset(seed)
        route = world.route
        lanes = route.lanes
        for j in range(len(lanes) - 1):
            a = net.lanes[lanes[j]]
            if lanes[j + 1] not in (a.left, a.right):
                continue
            m = next((m for m in range(j + 1, len(lanes)) if net.lanes[lanes[m]].is_connector), None)
            if m is None or route.lane_entry_s[m] - 30.0 < 0 or route.lane_entry_s[m] + 15.0 > route.length:
                continue
            conn = net.lanes[lanes[m]]
            red = conn.tl_id is not None and any(st[conn.link_index] == "r"
                                                 for _, st in net.traffic_lights[conn.tl_id].phases)
            if red or (conn.tl_id is None and conn.stop_sign):
                cases.append((seed, float(route.lane_entry_s[m]), conn))
        if len(cases) >= max_cases:
            break
    return cases


def test_lane_changes_end_15_m_before_the_junction_and_the_observed_line_is_the_violation_line():
    """Old: the planner squeezed a change into a short last lane, so the route changed lanes at the
    stop line: the car crossed one lane's line (stop_sign_violation with stop_sign_distance 2.7 m
    observed; or a red light judged by the wrong lane's movements, no violation)."""
    from tests.data_engine.sim.helpers import follow_control

    world = quiet_world("town03")
    net = world.network
    # A change into 5_0, whose 0.8 m lane ends at a stop line, does not fit: the variant is refused.
    a, b = net.lane_by_id["5_1"], net.lane_by_id["5_0"]
    conn = next(c for c in net.lanes[b].successors if net.lanes[c].is_connector)
    with pytest.raises(RouteError, match="no room"):
        world.planner.build_route([a, b, conn])
    assert net.lane_change_limit(a, b) <= 0.0
    cases = _changes_before_junctions(world, range(40), 6)
    assert len(cases) >= 6
    half = world.ego.cfg.length / 2
    for seed, s_entry, conn in cases:
        world.reset(seed)
        route = world.route
        # The route lies on the lane it enters the junction from for the last 15 m.
        from_lane = conn.from_lane
        for back in (15.0, 10.0, 5.0, 0.5):
            x, y, _ = route.point_at(s_entry - back)
            # (the route's rounded corners, planner.smooth_polyline, leave the lane centre within ~3
            # sigma of a turning connector: 0.09 m at 0.5 m before the line)
            tolerance = 0.05 if back >= 5.0 else 0.15
            assert net.project_to_lane(from_lane, x, y).distance < tolerance, (seed, back)
        world.place_ego(s_entry - 25.0 - half)
        kinds, observed = [], []
        for _ in range(240):  # 6 m/s through the line (stop sign: no stop; light: held red)
            if conn.tl_id is not None:
                program = net.traffic_lights[conn.tl_id]
                world.signals.set_phase(conn.tl_id, next(i for i, (_, st) in enumerate(program.phases)
                                                         if st[conn.link_index] == "r"))
                world.invalidate()
            aff = world.affordances()
            before = aff.traffic_light_distance if conn.tl_id is not None else aff.stop_sign_distance
            for event in world.step(follow_control(world, 6.0)).events:
                kinds.append(event.kind)
                observed.append(before)
        want = EventKind.RED_LIGHT if conn.tl_id is not None else EventKind.STOP_SIGN
        assert kinds.count(want) == 1, (seed, conn.lane_id, kinds)
        assert observed[kinds.index(want)] <= 0.5 + 6.0 * world.dt, (seed, conn.lane_id, observed)


def _fast_approach(vehicles=0):
    world = quiet_world("procedural:3", vehicles=vehicles)
    net = world.network
    conn = next(c for c in (ln.index for ln in net.lanes if ln.is_connector)
                if len(net.conflicts.get(c, ())) and net.lanes[net.lanes[c].from_lane].length >= 50.0
                and net.lanes[c].tl_id is None and not net.lanes[c].stop_sign)
    world.reset(0, route=route_through(net, conn))
    entry = world.route.lane_entry_s[1]
    return world, conn, entry


def test_a_fast_ego_yields_to_a_held_crossing_movement_while_it_can_still_stop():
    """Old: held conflicts were seen only 12 m before the entry; at 12 m/s (20 m to stop) the expert
    saw one too late, braked into the junction and met the crossing car (town03, 2 of 20 episodes)."""
    from data_engine.sim.oracle import ConstraintKind

    world, conn, entry = _fast_approach()
    half = world.ego.cfg.length / 2
    world.place_ego(entry - 20.0 - half, speed=12.0)
    assert world.oracle.junction_yield_distance() > 24.0
    assert world.stopping_constraint() is None
    world.traffic._held_count[world.network.conflicts[conn][0]] += 1  # a background car holds a crossing movement
    world.invalidate()
    c = world.stopping_constraint()
    assert c is not None and c.kind == ConstraintKind.JUNCTION_YIELD and abs(c.distance - 20.0) < 0.5
    world.place_ego(entry - 20.0 - half, speed=3.0)  # slow: the fixed 12 m still applies
    assert world.oracle.junction_yield_distance() == 12.0 and world.stopping_constraint() is None


def test_a_fast_ego_claims_its_junction_movement_once_it_cannot_stop_before_it():
    """Old: the ego claimed its movement 6 m before the entry whatever its speed, so a crossing car
    was granted its movement while the ego, too fast to stop, was already committed."""
    world, conn, entry = _fast_approach(vehicles=1)
    half = world.ego.cfg.length / 2
    for speed, claims in ((12.0, True), (4.0, False)):
        world.place_ego(entry - 18.0 - half, speed=speed)
        for _ in range(world.traffic.cfg.decision_interval):  # until the next traffic decision
            world.step(EgoControl(0.0, 0.0))
        assert (world.traffic.ego_claim == conn) == claims, speed


def test_the_yield_covers_every_chained_connector_in_reach_not_only_the_next():
    """Old: only the next connector's conflicts counted; in town03's chained junction 1654 -> 9.14 ->
    1736 (0.1-1.4 m lanes between) the expert turned into :1736_4_0 across a car granted :1736_0_0."""
    world = quiet_world("town03")
    net = world.network
    ids = ["-13_0", ":1654_1_0", "-14_0", ":9.14_0_0", "-9_0", ":1736_4_0", "-10_0"]
    world.reset(0, route=world.planner.build_route([net.lane_by_id[i] for i in ids]))
    crossing = net.lane_by_id[":1736_0_0"]
    assert crossing in net.conflicts[net.lane_by_id[":1736_4_0"]]
    assert crossing not in net.conflicts.get(net.lane_by_id[":9.14_0_0"], ())
    half = world.ego.cfg.length / 2
    entries = dict(zip(ids, world.route.lane_entry_s, strict=True))
    world.place_ego(entries[":1736_4_0"] - 8.0 - half)  # on :1654_1_0; the next entry is :9.14_0_0's
    assert world.next_connector() == net.lane_by_id[":9.14_0_0"]
    assert not world.junction_conflict_ahead(12.0)
    world.traffic._held_count[crossing] += 1
    world.invalidate()
    assert world.junction_conflict_ahead(12.0)
    assert abs(world.oracle.junction_conflict_distance(12.0) - 8.0) < 0.3
    assert not world.junction_conflict_ahead(7.0)


def test_the_far_claim_is_not_made_for_a_red_light_the_ego_stops_at():
    world = quiet_world("procedural:3", vehicles=1)
    net = world.network
    conn = find_connector(net, light=True)
    world.reset(0, route=route_through(net, conn))
    program = net.traffic_lights[net.lanes[conn].tl_id]
    red = next(i for i, (_, st) in enumerate(program.phases) if st[net.lanes[conn].link_index] == "r")
    world.place_ego(world.route.lane_entry_s[1] - 18.0 - world.ego.cfg.length / 2, speed=12.0)
    for _ in range(world.traffic.cfg.decision_interval):
        world.signals.set_phase(net.lanes[conn].tl_id, red)
        world.step(EgoControl(0.0, 0.0))
    assert world.traffic.ego_claim == -1
