"""A crossed stop line whose movements are partly red: judged by the movement the car drives (red team R2)."""

import math

import numpy as np
import pytest

from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import quiet_world

RED_PHASE = 2  # town03 light 498 in phase 2: the right turn :498_3_0 green, the straight :498_4_0 red


def _pursue_offset(world, route, speed, offset):
    """Pure pursuit along ``route`` shifted ``offset`` m to the left, P speed control."""
    ego = world.ego
    k = int(np.argmin(((route.xy - (ego.x, ego.y)) ** 2).sum(axis=1)))
    x, y, heading = route.point_at(route.s[k] + 5.0)
    tx, ty = x - math.sin(heading) * offset - ego.x, y + math.cos(heading) * offset - ego.y
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    lx, ly = c * tx + s * ty, -s * tx + c * ty
    angle = math.atan(ego.cfg.wheelbase * 2.0 * ly / max(lx * lx + ly * ly, 1e-6))
    return EgoControl(max(-1.0, min(1.0, angle / ego.cfg.max_steer)), max(-1.0, min(1.0, 0.5 * (speed - ego.speed))))


@pytest.fixture(scope="module")
def scene():
    world = quiet_world("town03")
    net = world.network
    lane = net.lanes[net.lane_by_id["0_0"]]
    conns = {net.lanes[c].direction: net.lanes[c] for c in lane.successors if net.lanes[c].is_connector}
    program = net.traffic_lights[conns["r"].tl_id]
    assert program.phases[RED_PHASE][1][conns["r"].link_index] == "G"
    assert program.phases[RED_PHASE][1][conns["s"].link_index] == "r"
    routes = {d: world.planner.build_route([lane.index, c.index, c.to_lane]) for d, c in conns.items()}
    return world, conns, routes


def _light_events(world, conns, route, drive, speed, offset):
    """Drive ``drive`` (a route) from 20 m before the line to 20 m past the junction; the 498 events."""
    world.reset(0, route=route)
    world.place_ego(route.lane_entry_s[1] - 20.0, lateral=offset, speed=speed)
    tl = conns["r"].tl_id
    events, lateral = [], []
    steps = int((40.0 + conns["s"].length) / (speed * world.dt))
    for _ in range(steps):
        world.signals.set_phase(tl, RED_PHASE)
        world.invalidate()
        result = world.step(_pursue_offset(world, drive, speed, offset))
        events.extend(e for e in result.events if e.kind == EventKind.RED_LIGHT and e.other == f"light:{tl}")
        lateral.append(world.route_frame().lateral)
    return events, lateral


@pytest.mark.parametrize(("speed", "offset"), [(12.0, 0.5), (5.0, 1.0), (8.0, 1.2), (13.0, 1.2)])
def test_driving_the_green_route_movement_off_centre_is_no_violation(scene, speed, offset):
    """Driven by pure pursuit on the route shifted ``offset`` m left. Old: 6 m past the line the nearest
    connector to the bumper decided, from 1.0-1.2 m left the red straight one sharing the right turn's first
    metres (the car's centre still inside its lane)."""
    world, conns, routes = scene
    events, lateral = _light_events(world, conns, routes["r"], routes["r"], speed, offset)
    assert max(abs(v) for v in lateral) < 1.5  # the centre stayed inside its 3.5 m lane the whole time
    assert events == []


@pytest.mark.parametrize("lateral", [0.3, 0.55, 0.8])
def test_a_car_carried_along_its_green_route_off_centre_is_no_violation(scene, lateral):
    """The red team's case (seed 28: 12.97 m/s, 0.50-0.58 m left of the green right turn): the ego is
    carried along the route ``lateral`` m left of its centre, heading along it. Old: a violation of the
    red straight movement for every offset here (its bumper 6 m past the line was nearer to it)."""
    world, conns, routes = scene
    route = routes["r"]
    tl = conns["r"].tl_id
    world.reset(0, route=route)
    s0 = route.lane_entry_s[1] - 10.0
    world.place_ego(s0, lateral=lateral)
    speed = 12.97
    events = []
    for k in range(int(40.0 / (speed * world.dt))):
        x, y, heading = route.point_at(s0 + k * speed * world.dt)
        world.ego.reset(x - math.sin(heading) * lateral, y + math.cos(heading) * lateral, heading, speed)
        world.signals.set_phase(tl, RED_PHASE)
        world.invalidate()
        result = world.step(EgoControl(0.0, 0.0))
        events.extend(e for e in result.events if e.kind == EventKind.RED_LIGHT and e.other == f"light:{tl}")
    assert world.route_frame().s > route.lane_entry_s[2]  # it went through the junction on its route
    assert events == []


@pytest.mark.parametrize("speed", [5.0, 12.0])
def test_taking_the_red_movement_instead_of_the_green_route_is_still_a_violation(scene, speed):
    world, conns, routes = scene
    events, _ = _light_events(world, conns, routes["r"], routes["s"], speed, 0.0)
    assert len(events) == 1
    assert events[0].impact_speed == pytest.approx(speed, abs=0.3)  # the speed at the line


def _carry(world, route, s_from, s_to, speed, tl, steps_still=0):
    """Carry the ego along ``route`` from ``s_from`` to ``s_to`` at ``speed`` (then stand ``steps_still``
    steps), the light held in RED_PHASE; the light's RED_LIGHT events."""
    events = []
    s = s_from
    n = int((s_to - s_from) / (speed * world.dt))
    for k in range(n + steps_still):
        moving = k < n
        x, y, heading = route.point_at(s)
        world.ego.reset(x, y, heading, speed if moving else 0.0)
        world.signals.set_phase(tl, RED_PHASE)
        world.invalidate()
        result = world.step(EgoControl(0.0, -1.0 if not moving else 0.0))
        events.extend(e for e in result.events if e.kind == EventKind.RED_LIGHT and e.other == f"light:{tl}")
        if moving:
            s += speed * world.dt
    return events


def _at_the_right_turn(scene):
    """The ego on the green right turn's route, 15 m before its stop line: (world, light id, right route,
    straight route, the line's route s, the ego's half length)."""
    world, conns, routes = scene
    right = routes["r"]
    world.reset(0, route=right)
    line_s = right.lane_entry_s[1]
    world.place_ego(line_s - 15.0)
    return world, conns["r"].tl_id, right, routes["s"], line_s, world.ego.cfg.length / 2.0


def test_standing_past_the_line_then_driving_the_red_movement_is_a_violation(scene):
    """Crossed the line by 1 m on the green right turn (the straight beside it red), stood 15 s inside the
    route's corridor, then drove the red straight movement. Old: the 10 s timeout cleared the crossing as
    "drove the route's movement" while the car stood, and the red straight movement was never judged."""
    world, tl, right, straight, line_s, front = _at_the_right_turn(scene)
    events = _carry(world, right, line_s - 15.0, line_s - front + 1.0, 5.0, tl, steps_still=300)
    assert events == []  # crossed onto its green movement and standing: nothing decided yet
    assert world.ego.speed == 0.0
    events = _carry(world, straight, line_s - front + 1.0, straight.lane_entry_s[2] + 5.0, 5.0, tl)
    assert len(events) == 1


def test_standing_past_the_line_then_driving_the_green_route_movement_is_no_violation(scene):
    """The same stand, then the route's own (green) movement: still no violation."""
    world, tl, right, _, line_s, front = _at_the_right_turn(scene)
    events = _carry(world, right, line_s - 15.0, line_s - front + 1.0, 5.0, tl, steps_still=300)
    events += _carry(world, right, line_s - front + 1.0, right.lane_entry_s[2] + 5.0, 5.0, tl)
    assert events == []


def test_a_crossing_carried_back_behind_the_line_in_its_own_lane_is_dropped(scene):
    """The front 1 m over the line on a mixed phase, then carried back 5 m in its own lane before standing
    (as a car that could reverse): it never entered the junction, and taking the red straight movement later
    is judged by its own crossing, once."""
    world, tl, right, straight, line_s, front = _at_the_right_turn(scene)
    events = _carry(world, right, line_s - 15.0, line_s - front + 1.0, 5.0, tl)
    assert world.events._pending is not None
    events += _carry(world, right, line_s - front - 4.0, line_s - front - 3.0, 5.0, tl, steps_still=5)
    assert world.events._pending is None
    assert events == []
    events = _carry(world, straight, line_s - front - 3.0, straight.lane_entry_s[2] + 5.0, 5.0, tl)
    assert len(events) == 1
