"""A quick sanity evaluation of an agent on seeded episodes (not the paper's protocol: that is ``mtarl-eval``)."""

from __future__ import annotations

import json
import os
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from policy.agents import load_agent
from policy.env import DrivingEnv, EnvConfig


def run_episodes(env: DrivingEnv, agent_spec: str, seeds: list[int], max_steps: int | None = None,
                 progress: bool = False) -> list[dict[str, Any]]:
    """One record per seeded episode: reward, steps, distance, route completion, routes, termination, speed."""
    agent = load_agent(agent_spec, env)
    records = []
    for seed in tqdm(seeds, desc=agent_spec, disable=not progress):
        obs, info = env.reset(seed=seed)
        agent.reset(seed)
        total, speeds, steps = 0.0, [], 0
        while True:
            obs, reward, terminated, truncated, info = env.step(agent.act(obs, info))
            total += reward
            steps += 1
            speeds.append(info["speed_mps"])
            if terminated or truncated or (max_steps is not None and steps >= max_steps):
                break
        records.append({"seed": seed, "reward": total, "steps": steps, "distance_m": info["distance_m"],
                        "route_completion": info["route_completion"], "routes_completed": info["routes_completed"],
                        "progress": info["routes_completed"] + info["route_completion"],
                        "termination": info["termination"] or "step_limit",
                        "speed_kmh": 3.6 * float(np.mean(speeds))})
    return records


def summarise(records: list[dict[str, Any]]) -> dict[str, Any]:
    keys = ("reward", "steps", "distance_m", "route_completion", "routes_completed", "progress", "speed_kmh")
    out: dict[str, Any] = {f"mean_{k}": float(np.mean([r[k] for r in records])) for k in keys}
    out["episodes"] = len(records)
    out["terminations"] = dict(Counter(r["termination"] for r in records))
    return out


def evaluate_quick(env_cfg: EnvConfig, agent_spec: str, episodes: int, seed: int, max_steps: int | None,
                   out: Path | None) -> dict[str, Any]:
    env = DrivingEnv(env_cfg)
    try:
        seeds = [seed + k for k in range(episodes)]
        records = run_episodes(env, agent_spec, seeds, max_steps, progress=True)
    finally:
        env.close()
    result = {"agent": agent_spec, "env": env_cfg.to_dict(), "max_steps": max_steps, "summary": summarise(records),
              "episodes": records}
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_name(out.name + ".tmp")
        tmp.write_text(json.dumps(result, indent=1))
        os.replace(tmp, out)
    return result
