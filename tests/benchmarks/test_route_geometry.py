"""benchmarks/route_geometry.py: the lane changes a route asks for are counted, successor steps are not."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import numpy as np
from route_geometry import figures, lane_changes

from data_engine.sim.planner import RoutePlanner
from data_engine.sim.towns import load_town


def test_a_step_to_the_neighbour_lane_is_a_lane_change_and_a_successor_step_is_not() -> None:
    net = load_town("town03")
    planner = RoutePlanner(net)
    lane = next(ln for ln in net.lanes if ln.left is not None and ln.length > 60.0 and ln.successors)
    changed = planner.build_route([lane.index, lane.left])
    followed = planner.build_route([lane.index, lane.successors[0]])
    assert lane_changes(net, changed) == 1
    assert lane_changes(net, followed) == 0
    f = figures(net, [changed, followed])
    assert f["lane_changes"] == 1 and f["routes_with_lane_change"] == 1
    assert f["lane_changes_per_km"] == round(1 / ((changed.length + followed.length) / 1000.0), 2)


def test_single_lane_town_routes_change_no_lanes() -> None:
    net = load_town("town01")
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    routes = [planner.random_route(rng) for _ in range(5)]
    assert figures(net, routes)["routes_with_lane_change"] == 0
