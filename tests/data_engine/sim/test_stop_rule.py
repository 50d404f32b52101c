"""One rule for when a stop at a stop sign counts, shared by the violation and the observation (red team R8)."""

import math

import pytest

from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import find_connector, follow_control, quiet_world, route_through

BRAKE = EgoControl(0.0, -1.0)


@pytest.fixture(scope="module")
def scene():
    world = quiet_world("procedural:3")
    conn = find_connector(world.network, stop=True)
    return world, conn


def _stand(world, conn, front_before_line):
    """Reset onto the stop-sign route and stand with the front ``front_before_line`` m before the line."""
    world.reset(0, route=route_through(world.network, conn))
    line_s = float(world.route.lane_entry_s[1])
    world.place_ego(line_s - front_before_line - world.ego.cfg.length / 2, speed=0.0)
    world.step(BRAKE)
    assert world.ego.speed < 0.1
    return line_s


def _drive_to_line(world, line_s, weave):
    """Roll to 5 m past the line at 3 m/s, steering a slow sine weave of amplitude ``weave`` held near the lane
    centre by a P term on the lateral offset (``weave`` 0: the route follower); the events, the stop_sign flag
    seen while approaching and the odometer since the stand when the front reached the line."""
    kinds, flags = [], []
    half = world.ego.cfg.length / 2
    start = world.odometer
    odometer_at_line = None
    for k in range(600):
        control = follow_control(world, 3.0)
        if weave:
            steer = weave * math.sin(0.05 * k) - 0.8 * world.route_frame().lateral
            control = EgoControl(max(-1.0, min(1.0, steer)), control.long)
        kinds.extend(e.kind for e in world.step(control).events)
        front_s = world.route_frame().s + half
        if front_s < line_s:
            flags.append(world.affordances().stop_sign)
        elif odometer_at_line is None:
            odometer_at_line = world.odometer - start
        if front_s > line_s + 5.0:
            break
    return kinds, flags, odometer_at_line


def test_a_stop_9_8_m_short_counts_even_when_a_weave_drives_more_than_10_m(scene):
    """Old: the event measured the odometer since the stop (> 10 m fired), the observation route s: the weave
    made 10+ m at the line, stop_sign_violation with the flag showing 0 all the way."""
    world, conn = scene
    line_s = _stand(world, conn, 9.8)
    assert world.events.stop_counts(world.network.lanes[conn].from_lane)
    kinds, flags, driven = _drive_to_line(world, line_s, 0.5)
    assert driven > 10.0  # the case the odometer rule got wrong
    assert set(flags) == {0}
    assert kinds == []  # no stop-sign violation (and the weave stays in the lane)


def test_a_stop_10_3_m_short_does_not_count_and_both_say_so(scene):
    world, conn = scene
    line_s = _stand(world, conn, 10.3)
    assert not world.events.stop_counts(world.network.lanes[conn].from_lane)
    kinds, flags, _ = _drive_to_line(world, line_s, 0.0)
    assert set(flags) == {1}
    assert kinds.count(EventKind.STOP_SIGN) == 1


@pytest.mark.parametrize("front_before_line", [0.3, 3.0, 9.5, 9.9, 10.1, 12.0])
def test_the_observation_and_the_event_rule_agree_after_a_stop(scene, front_before_line):
    world, conn = scene
    _stand(world, conn, front_before_line)
    counts = world.events.stop_counts(world.network.lanes[conn].from_lane)
    assert counts == (front_before_line <= 10.0)
    assert world.affordances().stop_sign == int(not counts)
    constraint = world.stopping_constraint()
    assert (constraint is None or constraint.kind != "stop_sign") == counts


def test_a_stop_is_spent_on_the_line_it_was_made_for(scene):
    world, conn = scene
    net = world.network
    _stand(world, conn, 5.0)
    lane = net.lanes[conn].from_lane
    assert world.events.stop_counts(lane)
    others = [k for k in world.events.lines.lane.tolist() if k != lane]
    assert others and not any(world.events.stop_counts(k) for k in others)  # only this line's window
    world.place_ego(world.route_frame().s + 10.0, speed=3.0)  # a teleport forgets the stand point
    assert not world.events.stop_counts(lane)


def test_a_stop_made_before_a_replan_still_counts_on_the_new_route(scene):
    """Red team R11: a route ending at a stop line (the destination) is replanned while the car stands there;
    the old flag compared route s with the stand's route s, which set_route reset, so the new route's
    observation asked for the stop again (stop_sign 1) while the event rule counted it (no violation)."""
    world, conn = scene
    net = world.network
    _stand(world, conn, 2.0)
    lane = net.lanes[conn].from_lane
    assert world.affordances().stop_sign == 0
    world.set_route(route_through(net, conn))  # same movement, a new route object: route s restarts
    assert world.events.stop_counts(lane)
    assert world.affordances().stop_sign == 0
    constraint = world.stopping_constraint()
    assert constraint is None or constraint.kind != "stop_sign"
    kinds, flags, _ = _drive_to_line(world, float(world.route.lane_entry_s[1]), 0.0)
    assert set(flags) == {0} and EventKind.STOP_SIGN not in kinds


def test_creeping_up_to_a_stop_sign_inside_its_window_is_not_a_stall(scene):
    """SAC crept in from 10 m at 0.2-1 m/s and stood ~7.9 m before the line: the counter had run since 10 m (the
    hold reached 6 m only), so the episode ended right after a stop the world counted. Inside the stop window the
    sign holds the car; once its stop counts, nothing does: standing on counts, the car has to drive off."""
    world, conn = scene
    world.reset(0, route=route_through(world.network, conn))
    line_s = float(world.route.lane_entry_s[1])
    half = world.ego.cfg.length / 2
    world.place_ego(line_s - 9.8 - half, speed=0.3)
    assert world.no_progress_steps == 0
    interval = world.config.control_interval
    for _ in range(30 * interval):  # creep ~1 m at 0.3 m/s: < no_progress_min_advance, 30 control steps
        speed_error = 0.3 - world.ego.speed
        world.step(EgoControl(-0.8 * world.route_frame().lateral, max(-1.0, min(1.0, 2.0 * speed_error))))
    assert world.stopping_constraint().kind == "stop_sign"
    assert 8.0 < line_s - (world.route_frame().s + half) < 9.8 and world.ego.speed > 0.1
    assert world.no_progress_steps == 0  # old: 30 (the constraint was farther than 6 m)
    for _ in range(10 * interval):
        world.step(BRAKE)
    assert world.events.stop_counts(world.network.lanes[conn].from_lane)  # the stop counted ...
    assert world.stopping_constraint() is None  # ... so nothing holds the car any more
    assert world.no_progress_steps >= 8  # and standing on counts
