from data_engine.sim.road_network import Signal
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import find_connector, follow_control, quiet_world, route_through


def _drive(world, steps, speed, hold_stop_at=None):
    kinds = []
    for _ in range(steps):
        control = follow_control(world, speed)
        result = world.step(control)
        kinds.extend(e.kind for e in result.events)
    return kinds


def _setup(light=None, stop=None):
    world = quiet_world("procedural:3")
    conn = find_connector(world.network, light=light, stop=stop)
    world.reset(0, route=route_through(world.network, conn))
    return world, conn


def test_running_a_red_light_raises_exactly_that_event():
    world, conn = _setup(light=True)
    lane = world.network.lanes[conn]
    program = world.network.traffic_lights[lane.tl_id]
    red = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] == "r")
    line_s = world.route.lane_entry_s[1]
    world.place_ego(line_s - 15.0, speed=8.0)
    world.signals.set_phase(lane.tl_id, red)
    assert world.signals.state[conn] == Signal.RED
    kinds = _drive(world, 60, 8.0)
    assert kinds == [EventKind.RED_LIGHT]


def test_green_light_crossing_raises_nothing():
    world, conn = _setup(light=True)
    lane = world.network.lanes[conn]
    program = world.network.traffic_lights[lane.tl_id]
    green = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] == "G")
    world.place_ego(world.route.lane_entry_s[1] - 15.0, speed=8.0)
    world.signals.set_phase(lane.tl_id, green)
    assert _drive(world, 60, 8.0) == []


def test_stop_sign_without_stopping_raises_exactly_that_event():
    world, _ = _setup(stop=True)
    world.place_ego(world.route.lane_entry_s[1] - 15.0, speed=7.0)
    assert _drive(world, 60, 7.0) == [EventKind.STOP_SIGN]


def test_stop_sign_after_a_full_stop_is_fine():
    world, _ = _setup(stop=True)
    half = world.ego.cfg.length / 2
    world.place_ego(world.route.lane_entry_s[1] - 6.0 - half, speed=0.0)
    world.step(EgoControl(0.0, -1.0))  # standing 6 m before the line counts as the stop
    assert _drive(world, 80, 6.0) == []


def test_driving_into_a_parked_vehicle_raises_one_collision():
    world, _ = _setup(light=False)
    route = world.route
    world.place_ego(5.0, speed=6.0)
    k = route.index_at(5.0 + 15.0)
    world.add_parked_vehicle(*route.xy[k], float(route.heading[k]))
    events = []
    for _ in range(80):
        result = world.step(follow_control(world, 6.0))
        events.extend(result.events)
    assert [e.kind for e in events] == [EventKind.COLLISION_VEHICLE]
    assert events[0].impact_speed > 3.0


def test_driving_off_the_road_raises_exactly_off_road():
    world, _ = _setup(light=False)
    world.place_ego(5.0, speed=6.0)
    kinds = []
    for _ in range(60):
        result = world.step(EgoControl(-0.6, 0.2))  # hard right, off the curb
        kinds.extend(e.kind for e in result.events)
    assert kinds == [EventKind.OFF_ROAD]
    assert world.step(EgoControl(0.0, -1.0)).off_road
