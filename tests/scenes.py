"""Scene lookups shared by the world, sensor and policy tests: a junction connector of a kind, a route through it."""

from __future__ import annotations

from data_engine.sim.planner import Route, RoutePlanner
from data_engine.sim.road_network import RoadNetwork


def route_through(network: RoadNetwork, connector: int) -> Route:
    """Route: the connector's incoming lane, the connector, its exit lane."""
    lane = network.lanes[connector]
    return RoutePlanner(network).build_route([lane.from_lane, connector, lane.to_lane])


def find_connector(network: RoadNetwork, *, light: bool | None = None, stop: bool | None = None,
                   direction: str = "s", min_from_length: float = 40.0) -> int:
    """A junction connector (with a light / a stop sign as asked) between a >= ``min_from_length`` m and a
    >= 30 m lane."""
    for lane in network.lanes:
        if not lane.is_connector or lane.direction != direction:
            continue
        if light is not None and (lane.tl_id is not None) != light:
            continue
        if stop is not None and lane.stop_sign != stop:
            continue
        if network.lanes[lane.from_lane].length >= min_from_length and network.lanes[lane.to_lane].length >= 30:
            return lane.index
    raise LookupError("no matching connector")
