"""A quick sanity evaluation of an agent on seeded episodes (not the paper's protocol: that is ``mtarl-eval``)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from data_engine.affordances import CATEGORICAL_NAMES, REGRESSION_NAMES
from data_engine.jsonio import write_json
from policy.agents import load_agent
from policy.env import DrivingEnv, EnvConfig


class ObservationErrors:
    """Accumulates what the agent observed against the ground truth, step by step."""

    def __init__(self) -> None:
        self.abs_err: dict[str, list[float]] = {n: [] for n in REGRESSION_NAMES}
        self.flags = {n: {"fp": 0, "negatives": 0, "fn": 0, "positives": 0} for n in CATEGORICAL_NAMES}

    def add(self, info: dict[str, Any]) -> None:
        truth, seen = info["affordances"], info["observed_affordances"]
        for n in REGRESSION_NAMES:
            self.abs_err[n].append(abs(seen[n] - truth[n]))
        for n in CATEGORICAL_NAMES:
            c = self.flags[n]
            if truth[n] >= 0.5:
                c["positives"] += 1
                c["fn"] += int(seen[n] < 0.5)
            else:
                c["negatives"] += 1
                c["fp"] += int(seen[n] >= 0.5)

    def summary(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {f"mae.{n}": float(np.mean(v)) if v else None for n, v in self.abs_err.items()}
        for n, c in self.flags.items():
            out[f"false_positive_rate.{n}"] = c["fp"] / c["negatives"] if c["negatives"] else None
            out[f"false_negative_rate.{n}"] = c["fn"] / c["positives"] if c["positives"] else None
        return out


def run_episodes(env: DrivingEnv, agent_spec: str, seeds: list[int], max_steps: int | None = None,
                 progress: bool = False, errors: ObservationErrors | None = None) -> list[dict[str, Any]]:
    """One record per seeded episode: reward, steps, distance, route completion, routes, termination, speed.

    ``errors`` (optional) collects the observed-vs-true affordance errors of every step.
    """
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
            if errors is not None:
                errors.add(info)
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


def _write_result(out: Path, result: dict[str, Any]) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out, result)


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
        _write_result(Path(out), result)
    return result


def compare_sources(configs: dict[str, EnvConfig], agent_spec: str, episodes: int, seed: int,
                    max_steps: int | None, out: Path | None) -> dict[str, Any]:
    """The same agent on the same seeds under several observation sources (e.g. ``noisy`` vs ``predicted``):
    driving outcomes and the observed-vs-true affordance errors the agent saw, per source."""
    seeds = [seed + k for k in range(episodes)]
    result: dict[str, Any] = {"agent": agent_spec, "seeds": seeds, "max_steps": max_steps, "sources": {}}
    for name, cfg in configs.items():
        env = DrivingEnv(cfg)
        errors = ObservationErrors()
        try:
            records = run_episodes(env, agent_spec, seeds, max_steps, progress=True, errors=errors)
        finally:
            env.close()
        result["sources"][name] = {"env": cfg.to_dict(), "driving": summarise(records),
                                   "observation_errors": errors.summary(), "episodes": records}
    names = list(configs)
    if len(names) == 2:
        a, b = (result["sources"][n] for n in names)
        result["difference"] = {
            "driving": {k: a["driving"][k] - b["driving"][k] for k in a["driving"] if k.startswith("mean_")},
            "observation_errors": {k: (a["observation_errors"][k] - b["observation_errors"][k])
                                   if a["observation_errors"][k] is not None and b["observation_errors"][k]
                                   is not None else None for k in a["observation_errors"]},
            "of": f"{names[0]} - {names[1]}"}
    if out is not None:
        _write_result(Path(out), result)
    return result
