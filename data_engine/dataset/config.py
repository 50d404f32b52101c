"""``GenerateConfig``: everything that defines a generation (what ``mtarl-data generate`` parses into)."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.drivers import DriverConfig
from data_engine.expert import ExpertConfig
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig
from data_engine.sim.world import WorldConfig


@dataclass(frozen=True)
class GenerateConfig(DictConfig):
    """One generation; ``mtarl-data generate`` options are derived from these fields (``config_cli``)."""

    out: str = option(help="output directory of the generation")
    towns: tuple[str, ...] = option(("town03",), "towns: built-in, procedural[:seed] or a path", cli="--town")
    episodes: int = option(20, "episodes in the whole generation")
    frames_per_episode: int = option(100, "recorded frames per episode")
    vehicles: tuple[int, ...] = option((20, 40, 60), "background vehicle densities (round robin over episodes)")
    pedestrian_rate: float = option(2.0, "pedestrian crossings ahead of the ego per minute")
    weather: str = option("random", "per-episode lighting", choices=("random", "fixed"))
    # 10 Hz control -> 2 Hz recording by default, as TransFuser
    record_every: int = option(5, "record every k-th 10 Hz control step")
    workers: int = option(1, "worker processes (one shard stream each)")
    episodes_per_shard: int = option(10, "episodes per shard")
    seed: int = option(0, "seed of the whole plan (episode seeds derive from it)")
    mcap: bool = option(False, "also write one .mcap per episode (Foxglove)")
    resume: bool = option(False, "continue an interrupted generation in --out")
    shard_index: int = option(0, "this machine's slice (cluster runs)")
    num_shards: int = option(1, "number of slices of the generation")
    camera: CameraConfig = field(default_factory=CameraConfig)
    lidar: LidarConfig = field(default_factory=LidarConfig)
    expert: ExpertConfig = field(default_factory=ExpertConfig)
    # Who drives (data_engine.drivers): the expert by default; an on-policy driver records the states it visits.
    driver: DriverConfig = field(default_factory=DriverConfig)
    # libsvtav1 is smaller but slower
    vcodec: str = option("h264", "PyAV encoder of the camera videos")
    crf: int = option(23, "encoder constant rate factor")
    preset: str | None = option("veryfast", "x264 speed preset", cli=None)  # None = the encoder default
    warmup_seconds: float = option(2.0, "driving before the first recorded frame of an episode")

    def __post_init__(self) -> None:
        if self.episodes < 1:
            raise ValueError(f"--episodes must be >= 1, got {self.episodes}")
        if self.frames_per_episode < 1:
            raise ValueError(f"--frames-per-episode must be >= 1, got {self.frames_per_episode}")
        if not self.towns:
            raise ValueError("--town needs at least one town")
        if not self.vehicles or any(v < 0 for v in self.vehicles):
            raise ValueError(f"--vehicles must be non-negative integers, got {self.vehicles}")
        if self.record_every < 1:
            raise ValueError(f"--record-every must be >= 1, got {self.record_every}")
        control_hz = WorldConfig().control_hz
        if abs(control_hz / self.record_every - round(control_hz / self.record_every)) > 1e-9:
            raise ValueError(f"--record-every {self.record_every} must divide the {control_hz:g} Hz control rate "
                             "(LeRobot needs an integer fps)")
        if self.workers < 1:
            raise ValueError(f"--workers must be >= 1, got {self.workers}")
        if self.episodes_per_shard < 1:
            raise ValueError(f"--episodes-per-shard must be >= 1, got {self.episodes_per_shard}")
        if self.weather not in ("random", "fixed"):
            raise ValueError(f"--weather must be 'random' or 'fixed', got {self.weather!r}")
        if self.pedestrian_rate < 0:
            raise ValueError(f"--pedestrian-rate must be >= 0, got {self.pedestrian_rate}")
        if not 0 <= self.shard_index < self.num_shards:
            raise ValueError(f"--shard-index must be in [0, --num-shards), got {self.shard_index} of "
                             f"{self.num_shards}")

    @property
    def fps(self) -> int:
        return round(WorldConfig().control_hz / self.record_every)

    def plan_dict(self) -> dict[str, Any]:
        """The parts of the config that define which episodes go where (checked on --resume)."""
        keys = ("towns", "episodes", "frames_per_episode", "vehicles", "pedestrian_rate", "weather", "record_every",
                "workers", "episodes_per_shard", "seed", "num_shards")
        plan = {k: v for k, v in asdict(self).items() if k in keys} | {"camera": asdict(self.camera),
                                                                        "lidar": asdict(self.lidar)}
        if self.driver.on_policy:  # only then: the plans of expert-driven generations stay as they were
            plan["driver"] = asdict(self.driver)
        return json.loads(json.dumps(plan))  # the form it has in manifest.json (tuples -> lists)


def tiny_config(out: str, **overrides: Any) -> GenerateConfig:
    """Small sensors for tests and smoke runs (same code path, tiny sizes)."""
    base = GenerateConfig(out=out, camera=CameraConfig(width=64, height=32, composite_width=140),
                          lidar=LidarConfig(channels=8, azimuth_steps=128), warmup_seconds=0.5)
    return replace(base, **overrides)

