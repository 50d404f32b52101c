"""World speed measurement shared by ``mtarl-data bench`` and ``benchmarks/world_speed.py``."""

from __future__ import annotations

import time
from dataclasses import replace

from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig


def measure_world_speed(town: str, vehicles: int, steps: int, seed: int = 0, dt: float = 0.05) -> dict:
    """Sim steps per second of the world without sensors (ego holds still, traffic runs)."""
    config = replace(WorldConfig(town=town, dt=dt), traffic=TrafficConfig(num_vehicles=vehicles))
    world = World.from_config(config)
    world.reset(seed)
    control = EgoControl(0.0, -1.0)
    for _ in range(20):  # warm caches
        world.step(control)
    start = time.perf_counter()
    for _ in range(steps):
        world.step(control)
    elapsed = time.perf_counter() - start
    return {"town": world.network.name, "vehicles": vehicles, "steps": steps, "dt": dt,
            "seconds": round(elapsed, 4), "steps_per_s": round(steps / elapsed, 1),
            "realtime_factor": round(steps * dt / elapsed, 1), "sensors": "none"}
