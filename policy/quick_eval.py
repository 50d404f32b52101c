"""A quick sanity evaluation of an agent on seeded episodes (not the paper's protocol: that is ``mtarl-eval``)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from data_engine.affordances import CATEGORICAL_NAMES, REGRESSION_NAMES
from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.jsonio import write_json
from policy.agents import load_agent
from policy.env import OBSERVATION_SOURCES, DrivingEnv, EnvConfig

AGENT_HELP = "expert | rule | random | sac:PATH"


def _check_episodes(cfg: Any) -> None:
    name = type(cfg).__name__
    if isinstance(cfg.episodes, bool) or not isinstance(cfg.episodes, int) or cfg.episodes < 1:
        raise ValueError(f"{name}.episodes must be an integer >= 1, got {cfg.episodes!r}")
    if cfg.max_steps is not None and (not isinstance(cfg.max_steps, int) or cfg.max_steps < 1):
        raise ValueError(f"{name}.max_steps must be an integer >= 1 or None, got {cfg.max_steps!r}")
    if not cfg.agent:
        raise ValueError(f"{name}.agent must name an agent ({AGENT_HELP})")


# help / cli: the mtarl-policy evaluate-quick / compare-sources options (data_engine.config_cli derives them)
@dataclass(frozen=True)
class QuickEvalConfig(DictConfig):
    """``mtarl-policy evaluate-quick``: one agent on ``episodes`` seeded episodes (seeds seed, seed + 1, ...)."""

    agent: str = option(help=AGENT_HELP)
    episodes: int = option(5, "episodes")
    seed: int = option(0, "first episode seed")
    max_steps: int | None = option(None, "stop each episode after this many steps (None: the env's cap)")
    out: str | None = option(None, "JSON with the per-episode records and the summary")

    def __post_init__(self) -> None:
        _check_episodes(self)


@dataclass(frozen=True)
class CompareSourcesConfig(DictConfig):
    """``mtarl-policy compare-sources``: one agent, the same seeds, under several observation sources."""

    agent: str = option(help=AGENT_HELP)
    out: str = option(help="JSON with driving summaries and observation errors per source")
    sources: tuple[str, ...] = option(("noisy", "predicted"), "observation sources to compare",
                                      choices=OBSERVATION_SOURCES)
    episodes: int = option(5, "episodes per source")
    seed: int = option(0, "first episode seed")
    max_steps: int | None = option(None, "stop each episode after this many steps (None: the env's cap)")

    def __post_init__(self) -> None:
        _check_episodes(self)
        bad = [s for s in self.sources if s not in OBSERVATION_SOURCES]
        if not self.sources or bad:
            raise ValueError(f"CompareSourcesConfig.sources must be some of {list(OBSERVATION_SOURCES)}, "
                             f"got {list(self.sources)}")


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


def evaluate_quick(env_cfg: EnvConfig, run: QuickEvalConfig) -> dict[str, Any]:
    """``run.agent`` on ``run.episodes`` seeded episodes of ``env_cfg``; written to ``run.out`` when set."""
    env = DrivingEnv(env_cfg)
    try:
        seeds = [run.seed + k for k in range(run.episodes)]
        records = run_episodes(env, run.agent, seeds, run.max_steps, progress=True)
    finally:
        env.close()
    result = {"agent": run.agent, "config": run.to_dict(), "env": env_cfg.to_dict(), "max_steps": run.max_steps,
              "summary": summarise(records), "episodes": records}
    if run.out is not None:
        _write_result(Path(run.out), result)
    return result


def compare_sources(configs: dict[str, EnvConfig], run: CompareSourcesConfig) -> dict[str, Any]:
    """The same agent on the same seeds under several observation sources (e.g. ``noisy`` vs ``predicted``):
    driving outcomes and the observed-vs-true affordance errors the agent saw, per source."""
    seeds = [run.seed + k for k in range(run.episodes)]
    result: dict[str, Any] = {"agent": run.agent, "config": run.to_dict(), "seeds": seeds,
                              "max_steps": run.max_steps, "sources": {}}
    for name, cfg in configs.items():
        env = DrivingEnv(cfg)
        errors = ObservationErrors()
        try:
            records = run_episodes(env, run.agent, seeds, run.max_steps, progress=True, errors=errors)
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
    _write_result(Path(run.out), result)
    return result
