"""World speed measurement shared by ``mtarl-data bench`` and ``benchmarks/world_speed.py``."""

from __future__ import annotations

import time
from dataclasses import replace
from typing import TYPE_CHECKING

from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig

if TYPE_CHECKING:
    from data_engine.sensors.rig import SensorConfig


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


def measure_sensor_speed(town: str, vehicles: int, steps: int, sensors: str, seed: int = 0,
                         sensor_config: SensorConfig | None = None) -> dict:
    """Recorded-frame speed: one world step + one sensor read per frame (``sensors``: cameras/lidar/all)."""
    from data_engine.sensors.rig import SensorConfig, SensorRig

    if sensors not in ("cameras", "lidar", "all"):
        raise ValueError(f"sensors must be cameras, lidar or all, got {sensors!r}")
    config = replace(WorldConfig(town=town), traffic=TrafficConfig(num_vehicles=vehicles))
    world = World.from_config(config)
    world.reset(seed)
    control = EgoControl(0.0, -1.0)
    for _ in range(20):
        world.step(control)
    rig = SensorRig(world, replace(sensor_config or SensorConfig(), cameras=sensors in ("cameras", "all"),
                                   lidar=sensors in ("lidar", "all")))
    rig.reset(seed)
    rig.read()  # warm-up: first visibility pass
    sensor_time = 0.0
    start = time.perf_counter()
    for _ in range(steps):
        world.step(control)
        t0 = time.perf_counter()
        rig.read()
        sensor_time += time.perf_counter() - t0
    elapsed = time.perf_counter() - start
    rays = rig.lidar.rays_per_scan if rig.lidar is not None else 0
    rig.close()
    return {"town": world.network.name, "vehicles": vehicles, "frames": steps, "sensors": sensors,
            "seconds": round(elapsed, 4), "frames_per_s": round(steps / elapsed, 2),
            "sensor_ms_per_frame": round(1000 * sensor_time / steps, 2),
            "rays_per_scan": rays, "rays_per_s": round(rays * steps / sensor_time, 1) if rays else 0.0}
