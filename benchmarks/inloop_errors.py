"""Perception errors in the loop: an agent drives on ``predicted`` observations; every step's prediction is scored
against the world's truth of the same step, on the states that agent reaches (the held-out benchmark scores the
expert's states only).

    .venv/bin/python benchmarks/inloop_errors.py --agent rule --perception runs/perception-offsets/best.pt \\
        --towns town01 town03 --seeds 3 5 --out reports/policy/inloop-rule-perception-offsets.json

Writes per episode its termination and distance, the last steps before it ended (truth vs prediction of the lane
heads and the red flag, the action), and pooled over all steps: per continuous affordance the MAE, the bias and
the least-squares slope of prediction on truth (1 = unbiased; the lane heads' shrinkage toward 0 shows as a slope
well below 1), split by whether the car is on a junction connector; per flag the false-positive rate where the
truth is 0 (for the red flag: with a green light within D, and with the car standing there too) and the
false-negative rate. ``--agent expert`` drives on the truth and scores the perception on the expert's states: the
reference the agent's figures are read against (run it in the same call with the same seeds).
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import write_result
from data_engine.affordances import AFFORDANCE_NAMES, LOOKAHEAD_DISTANCE
from policy.agents import load_agent
from policy.env import DrivingEnv, EnvConfig

CONTINUOUS = AFFORDANCE_NAMES[:6]
FLAGS = AFFORDANCE_NAMES[6:]
TAIL_STEPS = 12


def drive(agent_spec: str, town: str, seed: int, perception: str, vehicles: int, max_steps: int) -> dict[str, Any]:
    env = DrivingEnv(EnvConfig(town=town, num_vehicles=vehicles, observation="predicted",
                               perception_checkpoint=perception, seed=seed))
    agent = load_agent(agent_spec, env)
    observation, info = env.reset(seed=seed)
    agent.reset(seed)
    steps: list[dict[str, Any]] = []
    termination = None
    for _ in range(max_steps):
        action = agent.act(observation, info)
        observation, _, terminated, truncated, info = env.step(action)
        world = env.world
        steps.append({"true": info["affordances"], "pred": info["observed_affordances"],
                      "in_junction": bool(world.affordances().in_junction), "speed": float(info["speed_mps"]),
                      "light_visible": info["affordances"]["traffic_light_distance"] < LOOKAHEAD_DISTANCE,
                      "action": [round(float(a), 3) for a in action], "x": float(world.ego.x),
                      "y": float(world.ego.y), "route_progress": float(world.route_progress)})
        if terminated or truncated:
            termination = info["termination"] or ("truncated" if truncated else None)
            break
    env.close()
    tail = [{"lateral_true": round(s["true"]["lateral_distance"], 3),
             "lateral_pred": round(s["pred"]["lateral_distance"], 3),
             "angle_true": round(s["true"]["relative_angle"], 3), "angle_pred": round(s["pred"]["relative_angle"], 3),
             "red_true": int(s["true"]["red_light"]), "red_pred": int(s["pred"]["red_light"] >= 0.5),
             "in_junction": s["in_junction"], "speed": round(s["speed"], 2), "action": s["action"]}
            for s in steps[-TAIL_STEPS:]]
    return {"town": town, "seed": seed, "steps": len(steps), "termination": termination,
            "distance_m": round(float(info["distance_m"]), 1), "tail": tail, "_steps": steps}


def _continuous(steps: list[dict[str, Any]], name: str) -> dict[str, Any]:
    if not steps:
        return {"n": 0}
    true = np.array([s["true"][name] for s in steps], dtype=np.float64)
    pred = np.array([s["pred"][name] for s in steps], dtype=np.float64)
    out: dict[str, Any] = {"n": len(true), "mae": float(np.mean(np.abs(pred - true))),
                           "bias": float(np.mean(pred - true))}
    if np.var(true) > 1e-9:
        out["slope"] = float(np.cov(true, pred, bias=True)[0, 1] / np.var(true))
    return out


def _rate(values: list[float]) -> dict[str, Any]:
    return {"n": len(values), "rate": float(np.mean(values)) if values else None}


def summarise(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    steps = [s for e in episodes for s in e["_steps"]]
    continuous = {}
    for name in CONTINUOUS:
        continuous[name] = {"all": _continuous(steps, name),
                            "junction": _continuous([s for s in steps if s["in_junction"]], name),
                            "lane": _continuous([s for s in steps if not s["in_junction"]], name)}
    flags: dict[str, Any] = {}
    for name in FLAGS:
        negatives = [s for s in steps if s["true"][name] < 0.5]
        positives = [s for s in steps if s["true"][name] >= 0.5]
        flags[name] = {"false_positive": _rate([float(s["pred"][name] >= 0.5) for s in negatives]),
                       "false_negative": _rate([float(s["pred"][name] < 0.5) for s in positives])}
    green = [s for s in steps if s["light_visible"] and s["true"]["red_light"] < 0.5]
    flags["red_light"]["false_positive_at_green"] = _rate([float(s["pred"]["red_light"] >= 0.5) for s in green])
    flags["red_light"]["false_positive_at_green_standing"] = _rate(
        [float(s["pred"]["red_light"] >= 0.5) for s in green if s["speed"] < 0.5])
    ends: dict[str, int] = {}
    for e in episodes:
        ends[str(e["termination"])] = ends.get(str(e["termination"]), 0) + 1
    return {"steps": len(steps), "terminations": ends,
            "mean_distance_m": float(np.mean([e["distance_m"] for e in episodes])),
            "continuous": continuous, "flags": flags}


def write_steps(path: Path, episodes: list[dict[str, Any]]) -> None:
    """Every step of every episode as one CSV row (truth and prediction side by side, where the ego was), to find
    *where* an in-loop error arises; the JSON keeps only the pooled figures and each episode's last steps."""
    import pandas as pd

    rows = []
    for e in episodes:
        for k, s in enumerate(e["_steps"]):
            row = {"town": e["town"], "seed": e["seed"], "step": k, "x": round(s["x"], 2), "y": round(s["y"], 2),
                   "route_progress": round(s["route_progress"], 2), "in_junction": s["in_junction"],
                   "speed": round(s["speed"], 3), "steer": s["action"][0], "long": s["action"][1]}
            for name in AFFORDANCE_NAMES:
                row[f"true.{name}"] = round(float(s["true"][name]), 4)
                row[f"pred.{name}"] = round(float(s["pred"][name]), 4)
            rows.append(row)
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(path, index=False)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agent", default="rule", help="load_agent spec: rule | expert | sac:PATH")
    parser.add_argument("--perception", required=True, help="perception checkpoint (best.pt)")
    parser.add_argument("--towns", nargs="+", default=["town01", "town03"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[3, 5])
    parser.add_argument("--vehicles", type=int, default=60)
    parser.add_argument("--max-steps", type=int, default=600)
    parser.add_argument("--out", required=True, help="result JSON")
    parser.add_argument("--steps-csv", type=Path, default=None,
                        help="also write every step (truth, prediction, ego position) to this CSV (.csv.gz: gzipped)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    if not Path(args.perception).is_file():
        parser.error(f"--perception {args.perception}: no such checkpoint")
    episodes = []
    for town in args.towns:
        for seed in tqdm(args.seeds, desc=f"{args.agent} {town}"):
            episodes.append(drive(args.agent, town, seed, args.perception, args.vehicles, args.max_steps))
    summary = summarise(episodes)
    if args.steps_csv is not None:
        write_steps(args.steps_csv, episodes)
    from perception.evaluate import sha256_file

    payload = {"agent": args.agent, "perception": args.perception,
               "perception_sha256": sha256_file(Path(args.perception)), "towns": args.towns, "seeds": args.seeds,
               "vehicles": args.vehicles, "max_steps": args.max_steps, "summary": summary,
               "episodes": [{k: v for k, v in e.items() if k != "_steps"} for e in episodes]}
    write_result(args.out, payload, benchmark="inloop_errors",
                 reference="the world's truth at the same steps; --agent expert on the same seeds scores the "
                           "perception on the expert's states (the held-out benchmark's distribution)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
