"""Walkers beside a car body and at the curb in front of a car that cannot stop (red team R4 / R5)."""

import math

import pytest

from data_engine.sim.pedestrians import CURB_OFFSET, PEDESTRIAN_RADIUS, TURN_BACK_AFTER, box_distance
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import find_connector, follow_control, quiet_world, route_through

HOLD = EgoControl(0.0, -1.0)


@pytest.fixture(scope="module")
def world():
    return quiet_world("procedural:3")


def _reset(world, route_s=20.0, speed=0.0, min_from_length=40.0):
    net = world.network
    world.reset(0, route=route_through(net, find_connector(net, light=False, min_from_length=min_from_length)))
    world.place_ego(route_s, speed=speed)
    return world.ego


def _body(ego):
    return (ego.x, ego.y, ego.yaw, ego.cfg.length, ego.cfg.width)


def _beside(ego, gap, along=-0.5):
    """A point ``gap`` m outside the collision box (walker centre) beside the car's right side."""
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    right = ego.cfg.width / 2 + PEDESTRIAN_RADIUS + gap
    return ego.x + c * along + s * right, ego.y + s * along - c * right


@pytest.mark.parametrize("gap", [0.05, 0.15])
def test_a_walker_beside_a_standing_car_does_not_walk_into_it(world, gap):
    """Old: a walker already inside the 0.2 m blocker margin walked on into the body: collision_pedestrian
    after 0 / 2 steps with the ego at 0 m/s (red team ped_side.py)."""
    ego = _reset(world)
    px, py = _beside(ego, gap)
    ped = world.pedestrians.spawn(px, py, ego.yaw + math.pi / 2, 1.3, 6.0)  # walking left, into the car
    ped.walked = 2.0  # 2 m into its crossing when the car pulled up beside it
    start = box_distance(_body(ego), ped.x, ped.y)
    kinds, closest = [], start
    for _ in range(int(3.0 * TURN_BACK_AFTER / world.dt)):
        kinds.extend(e.kind for e in world.step(HOLD).events)
        closest = min(closest, box_distance(_body(ego), ped.x, ped.y))
    assert EventKind.COLLISION_PEDESTRIAN not in kinds
    assert closest >= start - 1e-9  # never a step closer to the body
    # It stood, turned back after TURN_BACK_AFTER and walked away from the car.
    assert box_distance(_body(ego), ped.x, ped.y) > start + 1.0


def test_a_walker_inside_the_margin_still_walks_along_or_away(world):
    ego = _reset(world)
    px, py = _beside(ego, 0.1)
    along = world.pedestrians.spawn(px, py, ego.yaw, 1.3, 8.0)  # along the car's side
    away = world.pedestrians.spawn(*_beside(ego, 0.1, along=1.0), ego.yaw - math.pi / 2, 1.3, 8.0)
    for _ in range(10):
        world.step(HOLD)
    assert along.walked == pytest.approx(1.3 * 10 * world.dt)
    assert away.walked == pytest.approx(1.3 * 10 * world.dt)


def test_pedestrian_impact_speed_is_the_closing_speed(world):
    """A car driving into a standing walker: its speed. A walker touching the flank of a car driving
    past it: no closing speed (old: the ego's speed, so a graze read as a 6 m/s impact)."""
    ego = _reset(world, speed=4.0)
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    ahead = ego.cfg.length / 2 + PEDESTRIAN_RADIUS + 1.0
    world.pedestrians.spawn(ego.x + c * ahead, ego.y + s * ahead, ego.yaw + math.pi / 2, 1.3, 8.0, wait=10.0)
    hits = []
    for _ in range(40):
        hits.extend(e for e in world.step(EgoControl(0.0, 0.0)).events if e.kind == EventKind.COLLISION_PEDESTRIAN)
        if hits:
            break
    assert len(hits) == 1 and hits[0].impact_speed == pytest.approx(ego.speed, abs=0.05) and ego.speed > 3.5

    ego = _reset(world, speed=6.0)
    world.pedestrians.spawn(*_beside(ego, -0.1), ego.yaw + math.pi / 2, 1.3, 8.0)  # overlapping the right side
    hits = [e for e in world.step(EgoControl(0.0, 0.0)).events if e.kind == EventKind.COLLISION_PEDESTRIAN]
    assert len(hits) == 1 and hits[0].impact_speed == pytest.approx(0.0, abs=1e-6)


def _crossing_run(world, ahead, speed, steps=60):
    ego = _reset(world, route_s=5.0, speed=speed, min_from_length=60.0)
    assert world.spawn_crossing_ahead(ahead, from_right=True, speed=1.4, wait=0.0)
    ped = world.pedestrians.active[-1]
    line_s = world.route_frame().s + ego.cfg.length / 2 + ahead  # where the walker's path crosses the route
    kinds, walked_before_pass = [], 0.0
    for _ in range(steps):
        kinds.extend(e.kind for e in world.step(follow_control(world, speed)).events)
        if world.route_frame().s + ego.cfg.length / 2 < line_s:  # the front has not reached the path yet
            walked_before_pass = ped.walked
    return ped, kinds, walked_before_pass


def test_a_curb_walker_does_not_step_off_in_front_of_a_car_that_cannot_stop(world):
    """At 10 m/s the car needs 10^2/(2*3.5) + 2 = 16.3 m; the crossing is 14 m ahead. Old: the walker
    stepped off at once and was 2 m out, on the road, when the car got there (red team R4, seed 18)."""
    ped, kinds, walked_before_pass = _crossing_run(world, 14.0, 10.0)
    assert walked_before_pass < CURB_OFFSET  # still on the curb while the car came by
    assert EventKind.COLLISION_PEDESTRIAN not in kinds
    assert ped.walked > CURB_OFFSET + 1.0 or ped not in world.pedestrians.active  # crossed behind the car


def test_a_curb_walker_crosses_when_the_car_can_still_stop(world):
    ped, _, _ = _crossing_run(world, 30.0, 10.0, steps=20)  # 30 m > 16.3 m
    assert ped.walked == pytest.approx(1.4 * 20 * world.dt)
    ped, _, _ = _crossing_run(world, 1.5, 0.0, steps=20)  # a standing car can always stop
    assert ped.walked == pytest.approx(1.4 * 20 * world.dt)


def test_the_step_off_rule_is_the_cars_stopping_distance():
    """Unit level: a walker at the curb 1 m outside the car's lane, its path crossing the car's axis
    ``ahead`` m before the front; it waits iff ahead < v^2 / 7 + 2 and the car moves."""
    from data_engine.sim.pedestrians import Pedestrians

    peds = Pedestrians(network=None, max_pedestrians=4)  # stepping needs no network
    car = (0.0, 0.0, 0.0, 4.0, 2.0)  # front at x = 2, heading +x

    def walked_after_step(ahead, speed, x_offset=0.0):
        peds.reset()
        ped = peds.spawn(2.0 + ahead + x_offset, -3.0, math.pi / 2, 1.4, 8.0)  # walking +y, across the car's axis
        peds.step(0.1, blocker=car, blocker_speed=speed)
        return ped.walked, ped.walking

    need = 10.0 ** 2 / 7.0 + 2.0  # 16.29 m at 10 m/s
    assert walked_after_step(need - 0.5, 10.0) == (0.0, False)  # waits, and stands (snapshot speed 0)
    assert walked_after_step(need + 0.5, 10.0)[0] == pytest.approx(0.14)
    assert walked_after_step(1.0, 0.3)[0] == pytest.approx(0.14)  # a standing car can always stop
    assert walked_after_step(-3.0, 10.0)[0] == pytest.approx(0.14)  # behind the front: the car is passing


def test_the_path_corridor_is_the_observations():
    from data_engine.sim.oracle import PEDESTRIAN_CORRIDOR
    from data_engine.sim.pedestrians import PATH_HALF_WIDTH

    assert PATH_HALF_WIDTH == pytest.approx(PEDESTRIAN_CORRIDOR + PEDESTRIAN_RADIUS)


def test_a_walker_on_the_road_waits_at_the_edge_of_the_cars_path_unit():
    """A walker 5 m into its crossing (past the curb rule) does not step into the car's corridor while the car
    could not stop before its path (v^2 / 7 + 2 m); inside the corridor, walking away, far from the edge, or
    with the car standing / able to stop it walks on."""
    from data_engine.sim.pedestrians import PATH_HALF_WIDTH, Pedestrians

    peds = Pedestrians(network=None, max_pedestrians=4)
    car = (0.0, 0.0, 0.0, 4.0, 2.0)  # front at x = 2, heading +x
    need = 5.0 ** 2 / 7.0 + 2.0  # 5.57 m at 5 m/s

    def walked_after_step(ahead, speed, lateral=-(PATH_HALF_WIDTH + 0.05), heading=math.pi / 2):
        peds.reset()
        ped = peds.spawn(2.0 + ahead, lateral, heading, 1.4, 8.0)
        ped.walked = 5.0
        peds.step(0.1, blocker=car, blocker_speed=speed)
        return ped.walked - 5.0, ped.walking

    assert walked_after_step(need - 0.5, 5.0) == (0.0, False)  # waits at the edge, standing
    assert walked_after_step(1.0, 5.0, lateral=PATH_HALF_WIDTH + 0.05, heading=-math.pi / 2) == (0.0, False)
    assert walked_after_step(need + 0.5, 5.0)[0] == pytest.approx(0.14)  # the car can still stop
    assert walked_after_step(1.0, 0.3)[0] == pytest.approx(0.14)  # a standing car can always stop
    assert walked_after_step(-1.0, 5.0)[0] == pytest.approx(0.14)  # beside the car: the blocker margin rules
    assert walked_after_step(1.0, 5.0, lateral=-1.5)[0] == pytest.approx(0.14)  # already in the path: go on
    assert walked_after_step(1.0, 5.0, heading=-math.pi / 2)[0] == pytest.approx(0.14)  # walking away
    assert walked_after_step(1.0, 5.0, lateral=-(PATH_HALF_WIDTH + 0.5))[0] == pytest.approx(0.14)  # to the edge


def _mid_road_walker(world, speed, ahead, lateral=-3.0):
    """Ego at ``speed``; a walker 5 m into a crossing from the right, ``lateral`` m right of the route,
    its path crossing the route ``ahead`` m before the front."""
    ego = _reset(world, route_s=5.0, speed=speed, min_from_length=60.0)
    x, y, heading = world.route.point_at(world.route_frame().s + ego.cfg.length / 2 + ahead)
    ped = world.pedestrians.spawn(x + math.sin(heading) * -lateral, y - math.cos(heading) * -lateral,
                                  heading + math.pi / 2, 1.4, 8.0)
    ped.walked = 5.0
    return ped


def test_a_mid_road_walker_does_not_step_in_front_of_a_car_that_cannot_stop(world):
    """Red team R10: walkers 4-8 m into their crossing walked into the corridor 0.5-1.8 m ahead of a 5 m/s
    bumper, first seen by the observation inside the braking distance. Old: here collision_pedestrian."""
    ped = _mid_road_walker(world, 5.0, 4.0)
    kinds, first_seen, standing = [], None, 0
    for _ in range(80):
        kinds.extend(e.kind for e in world.step(follow_control(world, 5.0)).events)
        seen = world.affordances().pedestrian_distance
        if first_seen is None and seen < 29.9:
            first_seen = seen
        standing += not ped.walking
    assert EventKind.COLLISION_PEDESTRIAN not in kinds
    assert standing > 0  # it waited at the edge ...
    assert ped.walked > 5.0 + 3.0 or ped not in world.pedestrians.active  # ... and crossed once the car passed
    assert first_seen is None  # never inside the observed corridor ahead of the car


def test_a_mid_road_walker_waits_only_while_the_car_cannot_stop(world):
    """The car brakes to a stand short of the walker's path: the walker crosses in front of it (no deadlock)."""
    ped = _mid_road_walker(world, 5.0, 9.0)
    for _ in range(120):
        world.step(HOLD)
    assert world.ego.speed == 0.0
    assert ped.walked > 5.0 + 3.0  # crossed the car's path while it stood


def test_the_mid_road_rule_follows_the_cars_route_in_a_curve_unit():
    """Rule agent, town03_07/40/1: in a bend a walker 1.0 m off the car's axis was 3.3 m off the route, outside the
    observation's corridor; judged by the axis it was 'already in the path' and walked on, entered the observed
    corridor 4.2 m ahead of a 12 m/s bumper and was hit. Judged by the route it waits at the corridor's edge."""
    import numpy as np

    from data_engine.sim.pedestrians import PATH_HALF_WIDTH, CarPath, Pedestrians

    radius = 60.0  # a left bend starting at the car's front
    arc = np.arange(-5.0, 41.0)
    theta = arc / radius
    xy = np.stack([radius * np.sin(theta) + 2.0, radius * (1.0 - np.cos(theta))], axis=1)
    path = CarPath(xy=xy, heading=theta, ahead=arc)
    car = (0.0, 0.0, 0.0, 4.0, 2.0)  # centre at the origin, front at x = 2, heading +x
    k = 17  # 17 m ahead along the bend, where the route is 2.4 m left of the axis
    h = theta[k]
    normal = np.array([-np.sin(h), np.cos(h)])
    start = xy[k] - (PATH_HALF_WIDTH + 0.05) * normal  # just outside the corridor, on the right of the route
    peds = Pedestrians(network=None, max_pedestrians=4)

    def walked(path_arg):
        peds.reset()
        ped = peds.spawn(float(start[0]), float(start[1]), float(h + math.pi / 2), 1.4, 8.0)  # towards the route
        ped.walked = 3.0
        peds.step(0.1, blocker=car, blocker_speed=12.0, path=path_arg)
        return ped.walked - 3.0

    assert abs(start[1]) < PATH_HALF_WIDTH  # inside the corridor by the car's axis (y = 0) ...
    assert walked(None) == pytest.approx(0.14)  # ... so the axis rule let it walk on (the old behaviour)
    assert walked(path) == 0.0  # the route rule holds it: 12 m/s needs 12^2 / 7 + 2 = 22.6 m, it is 17 m ahead
    assert path.locate(*start)[0] == pytest.approx(-(PATH_HALF_WIDTH + 0.05))
    assert path.locate(500.0, 0.0)[0] is None  # far from the path: not beside it
