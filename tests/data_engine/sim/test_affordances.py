import math

import pytest

from data_engine.affordances import LOOKAHEAD_DISTANCE, braking_distance
from data_engine.sim.pedestrians import PEDESTRIAN_RADIUS
from data_engine.sim.road_network import Signal
from data_engine.sim.vehicle import EgoControl
from tests.data_engine.sim.helpers import find_connector, quiet_world, route_through

HOLD = EgoControl(0.0, -1.0)


def _world_on_connector(light=None, stop=None):
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=light, stop=stop)
    world.reset(0, route=route_through(net, conn))
    return world, conn


def test_nothing_within_D_gives_D():
    world, _ = _world_on_connector(light=False, stop=False)
    world.place_ego(5.0)
    aff = world.affordances()
    for name in ("vehicle_distance", "pedestrian_distance", "traffic_light_distance", "stop_sign_distance"):
        assert getattr(aff, name) == LOOKAHEAD_DISTANCE
    assert (aff.red_light, aff.stop_sign, aff.hazard_stop) == (0, 0, 0)


def test_lead_vehicle_12m_ahead():
    world, _ = _world_on_connector(light=False)
    world.place_ego(6.0)
    route = world.route
    half = world.ego.cfg.length / 2
    lead_len = 4.6
    centre_s = 6.0 + half + 12.0 + lead_len / 2
    world.add_parked_vehicle(*route.point_at(centre_s), length=lead_len)
    assert world.affordances().vehicle_distance == pytest.approx(12.0, abs=0.2)


def test_red_light_ahead_and_stop_line_distance():
    world, conn = _world_on_connector(light=True)
    net = world.network
    lane = net.lanes[conn]
    program = net.traffic_lights[lane.tl_id]
    red_phase = next(i for i, (_, state) in enumerate(program.phases) if state[lane.link_index] == "r")
    green_phase = next(i for i, (_, state) in enumerate(program.phases) if state[lane.link_index] in "Gg")
    line_s = world.route.lane_entry_s[1]
    world.place_ego(line_s - 20.0 - world.ego.cfg.length / 2)
    world.signals.set_phase(lane.tl_id, red_phase)
    assert world.signals.state[conn] == Signal.RED
    world.invalidate()
    aff = world.affordances()
    assert aff.red_light == 1
    assert aff.traffic_light_distance == pytest.approx(20.0, abs=0.05)
    world.signals.set_phase(lane.tl_id, green_phase)
    world.invalidate()
    assert world.affordances().red_light == 0
    world.place_ego(line_s - 40.0)  # light beyond D: no light within D
    assert world.affordances().traffic_light_distance == LOOKAHEAD_DISTANCE


def test_stop_sign_flag_until_the_stop_is_done():
    world, _conn = _world_on_connector(stop=True)
    line_s = world.route.lane_entry_s[1]
    half = world.ego.cfg.length / 2
    world.place_ego(line_s - 8.0 - half, speed=3.0)
    aff = world.affordances()
    assert aff.stop_sign == 1 and aff.stop_sign_distance == pytest.approx(8.0, abs=0.05)
    for _ in range(200):  # brake to a stop short of the line
        world.step(HOLD)
    assert world.ego.speed < 0.1
    aff = world.affordances()
    assert aff.stop_sign_distance < 10.0 and aff.stop_sign == 0


def test_pedestrian_hazard_only_inside_braking_distance():
    world, _ = _world_on_connector(light=False, stop=False)
    world.place_ego(5.0)
    speed = world.ego.speed
    brake = braking_distance(speed)
    assert world.spawn_crossing_ahead(brake - 1.5, from_right=True, speed=1.4, wait=0.0)
    saw_outside = saw_inside = False
    for _ in range(200):
        world.step(HOLD)
        aff = world.affordances()
        ped = world.pedestrians.active[0] if world.pedestrians.active else None
        if ped is None:
            break
        if aff.pedestrian_distance >= LOOKAHEAD_DISTANCE:
            assert aff.hazard_stop == 0  # still on the curb / out of the corridor
            saw_outside = True
        else:
            assert aff.pedestrian_distance <= brake
            assert aff.hazard_stop == 1
            saw_inside = True
    assert saw_outside and saw_inside
    # The same walker beyond braking distance is in the corridor but no hazard.
    world2, _ = _world_on_connector(light=False, stop=False)
    world2.place_ego(5.0)
    assert world2.spawn_crossing_ahead(brake + 8.0, from_right=False, speed=1.4)
    inside = 0
    for _ in range(200):
        world2.step(HOLD)
        aff = world2.affordances()
        if aff.pedestrian_distance < LOOKAHEAD_DISTANCE:
            inside += 1
            assert aff.hazard_stop == 0
            assert aff.pedestrian_distance == pytest.approx(brake + 8.0 - PEDESTRIAN_RADIUS, abs=0.1)
    assert inside > 0


def test_lateral_offset_and_heading_after_known_displacement():
    world, _ = _world_on_connector(light=False)
    world.place_ego(10.0, lateral=0.7, heading_offset=0.12)
    aff = world.affordances()
    assert aff.lateral_distance == pytest.approx(0.7, abs=1e-3)
    assert aff.relative_angle == pytest.approx(0.12, abs=1e-3)
    world.place_ego(10.0, lateral=-0.4, heading_offset=-0.3)
    aff = world.affordances()
    assert aff.lateral_distance == pytest.approx(-0.4, abs=1e-3)
    assert aff.relative_angle == pytest.approx(-0.3, abs=1e-3)
    assert math.isfinite(aff.target_point[0]) and aff.target_point[0] > 0
