"""The world's public oracle queries: pure (order-independent, cached per state) and correct."""

import math
from dataclasses import replace

import numpy as np
import pytest

from data_engine.affordances import LOOKAHEAD_DISTANCE
from data_engine.sim.oracle import ConstraintKind, StoppingConstraint
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import WorldConfig
from tests.data_engine.sim.helpers import find_connector, follow_control, quiet_world, route_through

HOLD = EgoControl(0.0, -1.0)


def _world(light=None, stop=None, vehicles=0):
    world = quiet_world("procedural:3", vehicles=vehicles)
    conn = find_connector(world.network, light=light, stop=stop)
    world.reset(0, route=route_through(world.network, conn))
    return world, conn


def _set_signal(world, conn, chars):
    lane = world.network.lanes[conn]
    program = world.network.traffic_lights[lane.tl_id]
    phase = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] in chars)
    world.signals.set_phase(lane.tl_id, phase)
    world.invalidate()


def test_lead_vehicle_speed_is_a_query_independent_of_call_order():
    world, _ = _world(light=False)
    world.place_ego(6.0)
    half = world.ego.cfg.length / 2
    world.add_parked_vehicle(*world.route.point_at(6.0 + half + 10.0 + 2.3))
    # Asked before affordances() ever ran (it used to be a side effect of affordances()).
    assert world.lead_vehicle_speed() == 0.0
    assert world.affordances().vehicle_distance == pytest.approx(10.0, abs=0.2)
    assert world.lead_vehicle_speed() == 0.0
    # Parked cars hold nobody legitimately: no VEHICLE constraint (the no-progress rule must end it).
    assert world.stopping_constraint() is None


def test_lead_background_vehicle_speed_matches_traffic():
    from data_engine.expert import ExpertConfig, ExpertDriver

    world = quiet_world("procedural:3", vehicles=30)
    world.reset(4)
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0))
    seen = 0
    for _ in range(300):
        speed = world.lead_vehicle_speed()  # before affordances(): order must not matter
        aff = world.affordances()
        if aff.vehicle_distance < 30.0 and speed > 0:
            assert any(math.isclose(speed, float(v)) for v in world.traffic.speed)
            seen += 1
        else:
            assert speed == 0.0 or aff.vehicle_distance < 30.0
        control = expert.act(0.1)[1]
        for _ in range(world.config.control_interval):
            world.step(control)
    assert seen > 0


def test_red_light_is_the_stopping_constraint_with_its_distance():
    world, conn = _world(light=True)
    line_s = world.route.lane_entry_s[1]
    half = world.ego.cfg.length / 2
    world.place_ego(line_s - 12.0 - half)
    _set_signal(world, conn, "r")
    constraint = world.stopping_constraint()
    assert constraint == StoppingConstraint(ConstraintKind.RED_LIGHT, pytest.approx(12.0, abs=0.05))
    _set_signal(world, conn, "Gg")
    assert world.stopping_constraint() is None


def test_unserved_stop_sign_is_a_constraint_until_the_stop_is_done():
    world, _ = _world(stop=True)
    line_s = world.route.lane_entry_s[1]
    half = world.ego.cfg.length / 2
    world.place_ego(line_s - 8.0 - half, speed=3.0)
    c = world.stopping_constraint()
    assert c is not None and c.kind == ConstraintKind.STOP_SIGN and c.distance == pytest.approx(8.0, abs=0.05)
    for _ in range(200):
        world.step(HOLD)
    assert world.ego.speed < 0.1
    assert world.stopping_constraint() is None


def test_desired_speed_is_the_lane_limit_fraction_on_a_straight():
    world, _ = _world(light=False)
    world.place_ego(5.0)
    limit = world.affordances().speed_limit
    assert world.desired_speed() == pytest.approx(max(1.0, min(0.9 * limit, 12.0)))
    assert world.desired_speed(speed_factor=0.5) == pytest.approx(max(1.0, min(0.5 * limit, 12.0)))


def test_odometer_progress_and_completion():
    world, _ = _world(light=False)
    assert world.odometer == 0.0 and world.route_completion == 0.0
    driven = 0.0
    for _ in range(100):
        driven += world.step(follow_control(world, 6.0)).distance
    assert world.odometer == pytest.approx(driven)
    assert world.route_progress == pytest.approx(driven, rel=0.05)
    assert world.route_completion == pytest.approx(world.route_progress / world.route.length)


def test_no_progress_counts_control_steps_and_pauses_at_a_red_light():
    world, conn = _world(light=True)
    assert world.no_progress_steps == 0  # the first read switches counting on
    interval = world.config.control_interval
    for _ in range(10 * interval):  # standing on a free road: 10 control steps without progress
        world.step(HOLD)
    assert world.no_progress_steps == 10
    line_s = world.route.lane_entry_s[1]
    world.place_ego(line_s - 3.0 - world.ego.cfg.length / 2)
    _set_signal(world, conn, "r")
    assert world.no_progress_steps == 0
    for _ in range(30 * interval):  # held by the red light: not counted
        world.step(HOLD)
        _set_signal(world, conn, "r")  # keep it red whatever the program says
    assert world.no_progress_steps == 0
    for _ in range(20):  # driving again resets the counter
        world.step(follow_control(world, 5.0))
    _set_signal(world, conn, "Gg")
    for _ in range(5 * interval):
        world.step(HOLD)
    assert 3 <= world.no_progress_steps <= 5


def _queue_world(ego_s: float):
    world, _ = _world(light=False, vehicles=1)
    lane = world.route.lanes[0]
    tr = world.traffic
    tr._release_all(0)
    tr._place(0, lane, 30.0, np.random.default_rng(0))  # a background car standing 30 m along the lane
    tr._compute_poses()
    x, y, heading = world.network.lane_point(lane, 36.5)
    world.add_parked_vehicle(x, y, heading)  # ... held there by a car parked in front of it
    world.place_ego(ego_s)
    return world


def test_no_progress_pauses_in_a_queue_behind_a_stopped_vehicle():
    world = _queue_world(22.0)  # about 3 m behind the standing car (vehicle_distance)
    assert world.no_progress_steps == 0
    for _ in range(60 * world.config.control_interval):
        world.step(HOLD)
    c = world.stopping_constraint()
    assert c is not None and c.kind == ConstraintKind.VEHICLE
    assert c.distance == pytest.approx(world.affordances().vehicle_distance)
    assert c.distance <= world.config.no_progress_hold_distance
    assert world.lead_vehicle_speed() < 1.0
    assert world.no_progress_steps == 0


def test_no_progress_counts_when_parked_far_behind_what_holds_the_car():
    """Red team R1: standing 20 m behind a stopped queue (or 14-28 m before a stop sign) is not being held."""
    world = _queue_world(5.0)
    assert world.no_progress_steps == 0
    for _ in range(60 * world.config.control_interval):
        world.step(HOLD)
    c = world.stopping_constraint()
    assert c is not None and c.kind == ConstraintKind.VEHICLE and c.distance > 15.0
    assert world.no_progress_steps == 60


def test_red_lights_hold_over_the_lookahead_and_narrower_windows_stay_selectable():
    """A red light turns green by itself, so it holds the no-progress counter wherever the car waits for it within
    the lookahead D (the default): SAC stood 8-13 m short on noisy observations (the 6 m window ended each wait as
    no_progress) and, retrained, 15-24 m short (the 15 m window of 2026-12-24 did the same). ``None`` is the general
    6 m window (grids before 2026-12-24); 15.0 reproduces that day's window."""
    assert WorldConfig().no_progress_light_hold_distance == LOOKAHEAD_DISTANCE == 30.0
    results = {}
    for hold in (None, 15.0, LOOKAHEAD_DISTANCE):
        for short in (10.0, 20.0):
            world, conn = _world(light=True)
            world.config = replace(world.config, no_progress_light_hold_distance=hold)
            line_s = world.route.lane_entry_s[1]
            world.place_ego(line_s - short - world.ego.cfg.length / 2)  # this far short of the stop line
            _set_signal(world, conn, "r")
            assert world.no_progress_steps == 0
            for _ in range(30 * world.config.control_interval):
                world.step(HOLD)
                _set_signal(world, conn, "r")
            c = world.stopping_constraint()
            assert c is not None and c.kind == ConstraintKind.RED_LIGHT and short - 4.0 < c.distance < short + 1.0
            assert world.hold_distance(c.kind) == (6.0 if hold is None else hold)
            results[hold, short] = world.no_progress_steps
    assert results == {(None, 10.0): 30, (None, 20.0): 30, (15.0, 10.0): 0, (15.0, 20.0): 30,
                       (LOOKAHEAD_DISTANCE, 10.0): 0, (LOOKAHEAD_DISTANCE, 20.0): 0}
    with pytest.raises(ValueError, match="no_progress_light_hold_distance"):
        WorldConfig(no_progress_light_hold_distance=-1.0)


def test_a_queue_holds_within_15_m_behind_a_stopped_lead_and_none_restores_6_m():
    """50 of SAC's 140 no_progress endings on ground truth were waits ~11 m behind a stopped lead: a lead moves on
    by itself, so the queue window is 15 m too (``no_progress_queue_hold_distance``); 20 m back still counts."""
    assert WorldConfig().no_progress_queue_hold_distance == 15.0
    results = {}
    for hold in (None, 15.0):
        world = _queue_world(14.0)
        world.config = replace(world.config, no_progress_queue_hold_distance=hold)
        assert world.no_progress_steps == 0
        for _ in range(40 * world.config.control_interval):
            world.step(HOLD)
        c = world.stopping_constraint()
        assert c is not None and c.kind == ConstraintKind.VEHICLE and 6.0 < c.distance < 15.0
        results[hold] = world.no_progress_steps
    assert results == {None: 40, 15.0: 0}
    with pytest.raises(ValueError, match="no_progress_queue_hold_distance"):
        WorldConfig(no_progress_queue_hold_distance=-0.5)
