"""What held the car when a grid's ``no_progress`` episodes ended: replays them (episodes are seeded, so a
replay is the same episode) and records the world's stopping constraint when the counter started.

    .venv/bin/python benchmarks/no_progress_causes.py reports/driving/sac_noisy-noisy

writes ``<grid>/no_progress_causes.json``: per episode the constraint kind (``red_light``, ``vehicle``, ... or
``none``), its distance from where the car must stand (the world suspends the counter only within that
constraint's window, ``World.hold_distance``: the lookahead D = 30 m at a red light, 15 m behind a stopped lead,
10 m at a stop sign, 6 m otherwise; the grid's config.json says which windows it ran with) and the flags of the
observation the agent acted on then; the true lead, walker and lane pose when the counter started and on the
step the episode ended; for a SAC agent its action then, as seen and with the lane pose centred; plus a summary.
The replay runs the evaluation's own episode loop
(``run_episode``). Needs the grid's ``episodes/`` records and its agent (a SAC checkpoint on this machine).
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from data_engine.affordances import AFFORDANCES, LOOKAHEAD_DISTANCE
from evaluation.records import read_all_episodes, write_json_atomic
from evaluation.routes import load_routes
from evaluation.runner import (
    build_grid,
    load_route_sets,
    make_env,
    read_config_json,
    resolve_route_files,
    run_episode,
)
from policy.agents import SACAgent, load_agent


class _Watching:
    """The agent, keeping the observation it last acted on (run_episode's ``on_frame`` sees only ``info``)."""

    def __init__(self, agent: Any) -> None:
        self.agent, self.observation = agent, None

    def reset(self, seed: int) -> None:
        self.agent.reset(seed)

    def act(self, observation: np.ndarray, info: dict) -> np.ndarray:
        self.observation = observation
        return self.agent.act(observation, info)


def _truth(world: Any) -> dict[str, Any]:
    """What the world says at a step: the true hazard inputs (the lead and its kind, the walker), the pose."""
    aff = world.affordances()
    frame = world.route_frame()
    return {"speed_mps": round(world.ego.speed, 2), "lateral_m": round(float(frame.lateral), 2),
            "relative_angle_rad": round(float(aff.relative_angle), 3), "in_junction": bool(aff.in_junction),
            "vehicle_distance_m": round(float(aff.vehicle_distance), 2),
            "lead": ("background" if world.oracle.lead_is_background() else "parked")
            if aff.vehicle_distance < LOOKAHEAD_DISTANCE else None,
            "lead_speed_mps": round(world.oracle.lead_vehicle_speed(), 2),
            "pedestrian_distance_m": round(float(aff.pedestrian_distance), 2), "hazard_stop": int(aff.hazard_stop)}


def _probe(agent: Any, observation: np.ndarray, info: dict) -> dict[str, list[float]]:
    """The agent's action (steer, long) on the observation it last acted on, and on the same observation with
    the lane pose (``lateral_distance``, ``relative_angle``) set to the lane centre: whether the pose alone keeps a
    standing car braking (a car cannot turn while it stands, so a policy that straightens up before it drives
    off never does). Stateless agents only (SAC, random): the rule agent's PIDs would step twice."""
    centred = observation.copy()
    for k in (0, 1):  # the affordance order: lateral_distance, relative_angle first
        centred[k] = AFFORDANCES[k].normalise(0.0)
    return {"as_seen": np.round(np.asarray(agent.act(observation, info), np.float64), 2).tolist(),
            "lane_pose_centred": np.round(np.asarray(agent.act(centred, info), np.float64), 2).tolist()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("grid", type=Path, help="an mtarl-eval output directory with episodes/")
    args = parser.parse_args()
    config, _ = read_config_json(args.grid / "config.json")
    records = [e["record"] for e in read_all_episodes(args.grid)]
    stalled = [r for r in records if r["termination"] == "no_progress"]
    grid = {s.key: s for s in build_grid(config, load_route_sets(resolve_route_files(config)))}
    agent = _Watching(load_agent(config.agent))
    probe = isinstance(agent.agent, SACAgent)
    envs: dict = {}
    rows = []
    for record in stalled:
        spec = grid[f"{record['town']}/{record['route_id']}/{record['density']}/{record['repeat']}"]
        key = (spec.town, spec.density)
        if key not in envs:
            envs[key] = make_env(config, spec.town, spec.density, spec.cap_steps)
        env = envs[key]
        cause: dict = {"kind": "unknown"}

        def on_frame(info: dict, env: Any = env, cause: dict = cause) -> None:
            if env.world.no_progress_steps == 1 and agent.observation is not None:  # the counter (re)started
                c = env.world.stopping_constraint()
                flags = agent.observation[6:9].round().astype(int).tolist()
                cause.clear()
                cause.update(kind=str(c.kind) if c else "none", distance_m=round(c.distance, 2) if c else None,
                             observed_flags=dict(zip(("red_light", "stop_sign", "hazard_stop"), flags, strict=True)),
                             at_start=_truth(env.world))
            elif env.world.no_progress_steps >= env.config.no_progress_steps and cause:
                cause["at_end"] = _truth(env.world)  # the step the episode ends on
                if probe:
                    cause["action_at_end"] = _probe(agent.agent, agent.observation, info)

        # The evaluation's own episode loop, so the replay is the recorded episode (same seed, route, cap).
        replay, _ = run_episode(env, agent, load_routes(spec.route_file).routes[spec.route_index], spec, config,
                                {}, on_frame=on_frame)
        rows.append({"episode": spec.key, "reproduced": replay["termination"] == "no_progress", **cause})
    kinds = collections.Counter(r["kind"] for r in rows)
    summary = {"episodes": len(records), "no_progress": len(rows), "reproduced": sum(r["reproduced"] for r in rows),
               "by_kind": dict(kinds.most_common()), "distance_m_p10_p50_p90": {
                   k: np.percentile([r["distance_m"] for r in rows if r["kind"] == k and r["distance_m"] is not None],
                                    [10, 50, 90]).round(1).tolist()
                   for k in kinds if any(r["kind"] == k and r["distance_m"] is not None for r in rows)}}
    unheld = [r for r in rows if r["kind"] == "none" and "at_start" in r]
    if unheld:  # nothing held the car: what stood in front of it when the counter started, and how it stood
        summary["unheld"] = {
            "episodes": len(unheld),
            "lead_within_5m_at_start": sum(r["at_start"]["vehicle_distance_m"] <= 5.0 for r in unheld),
            "lead_speed_mps_p10_p50_p90": np.percentile([r["at_start"]["lead_speed_mps"] for r in unheld],
                                                        [10, 50, 90]).round(2).tolist(),
            "road_clear_at_end": sum(r.get("at_end", {}).get("vehicle_distance_m", 0.0) >= LOOKAHEAD_DISTANCE
                                     and r.get("at_end", {}).get("pedestrian_distance_m", 0.0) >= LOOKAHEAD_DISTANCE
                                     for r in unheld),
            "abs_lateral_m_at_end_p10_p50_p90": np.percentile(
                [abs(r.get("at_end", r["at_start"])["lateral_m"]) for r in unheld], [10, 50, 90]).round(2).tolist(),
            "abs_relative_angle_rad_at_end_p10_p50_p90": np.percentile(
                [abs(r.get("at_end", r["at_start"])["relative_angle_rad"]) for r in unheld], [10, 50, 90]
            ).round(3).tolist(),
        }
        probed = [r["action_at_end"] for r in unheld if "action_at_end" in r]
        if probed:  # braking as seen, driving off once the lane pose is centred: the pose holds the car
            summary["unheld"]["brakes_as_seen_drives_off_centred"] = sum(
                p["as_seen"][1] < 0.0 < p["lane_pose_centred"][1] for p in probed)
            summary["unheld"]["probed"] = len(probed)
    write_json_atomic(args.grid / "no_progress_causes.json", {"grid": str(args.grid), "agent": config.agent,
                                                               "summary": summary, "episodes": rows})
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
