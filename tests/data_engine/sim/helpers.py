"""Small scene builders for world tests (constructed scenes, a route-following controller)."""

from __future__ import annotations

import math

from data_engine.sim.props import PropsConfig
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig
from tests.scenes import find_connector as find_connector
from tests.scenes import route_through as route_through


def quiet_world(town: str = "procedural:3", vehicles: int = 0, buildings: bool = False) -> World:
    """A world without random pedestrians and (by default) without traffic or buildings."""
    config = WorldConfig(town=town, traffic=TrafficConfig(num_vehicles=vehicles), props=PropsConfig(
        buildings=buildings), pedestrian_crossings_per_minute=0.0, ambient_pedestrians_per_minute=0.0)
    return World.from_config(config)


def follow_control(world: World, target_speed: float) -> EgoControl:
    """Pure-pursuit-ish steering on the route plus a P speed controller (test driver only)."""
    aff = world.affordances()
    tx, ty = aff.target_point
    curvature = 2.0 * ty / max(tx * tx + ty * ty, 1e-6)
    steer_angle = math.atan(world.ego.cfg.wheelbase * curvature)
    steer = max(-1.0, min(1.0, steer_angle / world.ego.cfg.max_steer))
    long = max(-1.0, min(1.0, 0.5 * (target_speed - world.ego.speed)))
    return EgoControl(steer, long)
