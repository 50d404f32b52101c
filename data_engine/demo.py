"""``make demo``: the main job, growing with each issue (now: the world without sensors)."""

from __future__ import annotations

import logging
from dataclasses import replace
from pathlib import Path

import numpy as np
from tqdm import tqdm

from data_engine.jsonio import write_json
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig

logger = logging.getLogger(__name__)


def run_world_demo(out: Path, town: str = "town03", vehicles: int = 60, seconds: float = 60.0, seed: int = 0) -> dict:
    """Run background traffic for ``seconds`` of sim time; write a top-down PNG and a JSON summary."""
    out.mkdir(parents=True, exist_ok=True)
    config = replace(WorldConfig(town=town), traffic=TrafficConfig(num_vehicles=vehicles))
    world = World.from_config(config)
    world.reset(seed)
    steps = round(seconds / config.dt)
    control = EgoControl(0.0, -1.0)  # the ego waits at its start; the expert driver comes with the data engine
    events: dict[str, int] = {}
    for _ in tqdm(range(steps), desc=f"{town}: {vehicles} vehicles", unit="step", mininterval=1.0):
        result = world.step(control)
        for event in result.events:
            events[str(event.kind)] = events.get(str(event.kind), 0) + 1
    tr = world.traffic
    png = world.render_topdown(out / "topdown.png")
    summary = {
        "town": world.network.summary(),
        "config": config.to_dict(),
        "seed": seed,
        "sim_seconds": steps * config.dt,
        "steps": steps,
        "background": {
            "vehicles": tr.n,
            "mean_distance_m": round(float(tr.odometer.mean()), 1) if tr.n else 0.0,
            "fraction_over_300m": round(float(np.mean(tr.odometer >= 300.0)), 3) if tr.n else 0.0,
            "collisions": world.bg_collision_count,
            "red_light_crossings": tr.red_light_crossings,
            "respawns": tr.respawns,
        },
        "ego_events": events,
        "affordances": world.affordances().as_dict(),
        "topdown_png": str(png),
    }
    write_json(out / "summary.json", summary)
    write_json(out / "config.json", config.to_dict())
    return summary


def run_full_demo(out: Path, town: str = "town03", vehicles: int | None = None, seconds: float = 60.0, seed: int = 0,
                  episodes: int = 4, frames_per_episode: int = 40, workers: int = 2) -> dict:
    """``make demo``: the world run, a sensor snapshot, then a small dataset that is validated.

    ``town`` and ``seed`` apply to all three parts; ``seconds`` to the world run; ``vehicles`` to the
    world run and the snapshot (60 and 40 when None) and, when given, is the dataset's one density
    (else the dataset mixes 20 and 40 vehicles).
    """
    from data_engine.dataset.generate import GenerateConfig, generate
    from data_engine.dataset.validate import validate
    from data_engine.sensors.snapshot import write_snapshot

    world = run_world_demo(out / "world", town=town, vehicles=60 if vehicles is None else vehicles, seconds=seconds,
                           seed=seed)
    snapshot = write_snapshot(out / "frame.png", town=town, seed=seed, vehicles=40 if vehicles is None else vehicles)
    dataset_dir = out / "dataset"
    if dataset_dir.exists():
        import shutil

        shutil.rmtree(dataset_dir)  # the demo always regenerates its small dataset
    manifest = generate(GenerateConfig(out=str(dataset_dir), towns=(town,), episodes=episodes,
                                       frames_per_episode=frames_per_episode,
                                       vehicles=(20, 40) if vehicles is None else (vehicles,), workers=workers,
                                       episodes_per_shard=max(1, episodes // workers), seed=seed, mcap=True))
    problems = validate(dataset_dir)
    card = dataset_dir / manifest["shards"][0]["name"] / "README.md"
    return {"world": world, "snapshot": snapshot["png"], "dataset": str(dataset_dir), "frames": manifest["frames"],
            "valid": not problems, "problems": problems, "card": str(card)}
