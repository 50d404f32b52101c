"""Regression tests for the world semantics the reward, the episode ends and the metrics rely on (issue 9)."""

import numpy as np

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
