"""How smoothly the planner's routes turn: the geometry the relative_angle label is measured against.

The world measures ``relative_angle`` (and ``lateral_distance``) against the segment of the route
polyline the ego is on, so every heading step between consecutive 1 m route segments is a step in the
label that no camera image shows. For ``--routes`` seeded random routes per town this script counts
the heading steps above 0.1 / 0.2 rad per km, the largest step, the reversed SUMO joint lanes the
routes pass (the planner skips them; steps above 2 rad left: reversals), the lane changes the routes
ask for (the route-relative lateral label moves by a lane width there while the cameras see the same
road) and how far the route lies from the raw lane polygon, for the raw polygon (``smoothing_sigma`` 0:
the planner before the fix) against the default planner in the same run, and the same figures over the
shipped route files.
In the loop (``--loop-seeds``): the expert drives quiet Town01 / Town03 episodes with each planner,
and the label's change from one world step to the next (|delta relative_angle| while faster than
2 m/s) is summarised on connectors and on lanes.

    .venv/bin/python benchmarks/route_geometry.py
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from _common import write_result

from data_engine.sim.geometry import wrap_angle
from data_engine.sim.planner import ROUTE_SMOOTHING_SIGMA, Route, RoutePlanner, is_lane_change
from data_engine.sim.road_network import RoadNetwork
from data_engine.sim.towns import load_town
from evaluation.routes import load_routes, shipped_route_file

RESULT = Path(__file__).resolve().parent / "results" / "route_geometry.json"


def heading_steps(route: Route) -> np.ndarray:
    d = np.diff(route.xy, axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0])
    return np.abs(wrap_angle(np.diff(heading)))


def distance_to(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance of each point to the nearest segment of ``polyline``."""
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    t = np.clip(np.einsum("psk,sk->ps", points[:, None] - a[None], ab) / np.maximum((ab * ab).sum(1), 1e-12), 0, 1)
    nearest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


def reversed_joints(net: RoadNetwork, route: Route) -> int:
    """Successor steps of ``route.lanes`` that double back (RoadNetwork.doubles_back: SUMO joint lanes that
    run backwards, which the planner skips)."""
    return sum(b in net.lanes[a].successors and net.doubles_back(a, b)
               for a, b in zip(route.lanes, route.lanes[1:], strict=False))


def lane_changes(net: RoadNetwork, route: Route) -> int:
    """Steps of ``route.lanes`` onto a neighbouring lane (the planner's ``is_lane_change``): the route changes
    lanes there, and the route-relative ``lateral_distance`` label moves by a lane width over the planner's
    blend while the road the cameras see does not change (no observation of the paper's says which lane the
    route wants)."""
    return sum(is_lane_change(net, a, b) for a, b in zip(route.lanes, route.lanes[1:], strict=False))


def figures(net: RoadNetwork, routes: list[Route], raw: list[Route] | None = None) -> dict[str, float]:
    steps = np.concatenate([heading_steps(r) for r in routes])
    km = sum(r.length for r in routes) / 1000.0
    joints = [reversed_joints(net, r) for r in routes]
    changes = [lane_changes(net, r) for r in routes]
    out = {"routes": len(routes), "km": round(km, 2),
           "reversed_joint_lanes_passed": int(sum(joints)),
           "routes_through_reversed_joints": int(sum(j > 0 for j in joints)),
           "lane_changes": int(sum(changes)),
           "routes_with_lane_change": int(sum(c > 0 for c in changes)),
           "lane_changes_per_km": round(float(sum(changes) / km), 2),
           "steps_over_0.1_rad_per_km": round(float((steps > 0.1).sum() / km), 2),
           "steps_over_0.2_rad_per_km": round(float((steps > 0.2).sum() / km), 2),
           "max_step_rad": round(float(steps.max()), 3),
           "reversals_left": int((steps > 2.0).sum())}
    if raw is not None:
        off = np.concatenate([distance_to(r.xy, q.xy) for r, q in zip(routes, raw, strict=True)])
        out["max_off_raw_polygon_m"] = round(float(off.max()), 3)
        out["p99_off_raw_polygon_m"] = round(float(np.percentile(off, 99)), 3)
    return out


def label_steps(town: str, sigma: float, seeds: int, steps: int) -> dict[str, dict[str, float]]:
    """|relative_angle change| per world step while the expert drives (no traffic, no walkers), split by
    whether the route segment under the car belongs to a connector."""
    from data_engine.expert import ExpertDriver
    from data_engine.sim.traffic import TrafficConfig
    from data_engine.sim.world import World, WorldConfig

    world = World.from_config(WorldConfig(town=town, traffic=TrafficConfig(num_vehicles=0),
                                          pedestrian_crossings_per_minute=0.0, ambient_pedestrians_per_minute=0.0))
    world.planner.smoothing_sigma = sigma
    jumps: dict[str, list[float]] = {"connector": [], "lane": []}
    for seed in range(seeds):
        world.reset(seed)
        expert = ExpertDriver(world)
        expert.reset(np.random.default_rng(seed))
        previous = None
        for _ in range(steps):
            _, executed = expert.act(world.dt)
            world.step(executed)
            angle = world.affordances().relative_angle
            lane = world.network.lanes[int(world._track.lane[world.route_frame().segment])]
            if previous is not None and world.ego.speed > 2.0:
                jumps["connector" if lane.is_connector else "lane"].append(abs(wrap_angle(angle - previous)))
            previous = angle
    return {kind: {"steps": len(v), "p50_rad": round(float(np.median(v)), 4),
                   "p99_rad": round(float(np.percentile(v, 99)), 4), "max_rad": round(float(np.max(v)), 4)}
            for kind, v in jumps.items() if v}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--towns", nargs="+", default=["town01", "town02", "town03", "netgen07"])
    parser.add_argument("--routes", type=int, default=30, help="random routes per town (default: 30)")
    parser.add_argument("--min-length", type=float, default=200.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--loop-towns", nargs="*", default=["town01", "town03"])
    parser.add_argument("--loop-seeds", type=int, default=4, help="expert episodes per town in the loop (0: none)")
    parser.add_argument("--loop-steps", type=int, default=1500, help="world steps per episode")
    parser.add_argument("--out", type=Path, default=RESULT)
    args = parser.parse_args(argv)
    towns = {}
    for town in args.towns:
        net = load_town(town)
        smooth_planner = RoutePlanner(net)
        raw_planner = RoutePlanner(net, smoothing_sigma=0.0)
        rng = np.random.default_rng(args.seed)
        raw_routes = [raw_planner.random_route(rng, args.min_length) for _ in range(args.routes)]
        smooth_routes = [smooth_planner.build_route(r.lanes) for r in raw_routes]
        # raw: the same lanes as the lane polygon (reversed joint lanes already skipped: forward_points is
        # always on), so the step figures isolate the smoothing.
        entry = {"raw_polygon": figures(net, raw_routes),
                 "default": figures(net, smooth_routes, raw_routes)}
        shipped = shipped_route_file(town)
        if shipped is not None:
            entry["shipped_routes"] = figures(net, list(load_routes(shipped, net).routes))
        towns[town] = entry
    loop = {}
    if args.loop_seeds > 0:
        for town in args.loop_towns:
            loop[town] = {"raw_polygon": label_steps(town, 0.0, args.loop_seeds, args.loop_steps),
                          "default": label_steps(town, ROUTE_SMOOTHING_SIGMA, args.loop_seeds, args.loop_steps)}
    payload = {"seed": args.seed, "routes_per_town": args.routes, "min_length_m": args.min_length,
               "smoothing_sigma_m": ROUTE_SMOOTHING_SIGMA, "towns": towns,
               "label_steps_in_loop": {"seeds": args.loop_seeds, "steps": args.loop_steps, "towns": loop}}
    write_result(args.out, payload, benchmark="route_geometry",
                 reference="the same lane sequences built as the raw lane polygon (smoothing_sigma 0), same run")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
