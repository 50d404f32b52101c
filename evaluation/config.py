"""Evaluation configuration (frozen, validated, JSON round trip) and the seed formula."""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass, fields
from typing import Any

OBSERVATIONS = ("ground_truth", "noisy", "predicted")
AGENT_KINDS = ("expert", "rule", "random")
# Fields that define the episodes' content; a --resume or merge refuses a config differing in them.
IDENTITY_FIELDS = ("agent", "observation", "perception", "error_model", "pedestrians", "seed", "time_cap_base_s",
                   "time_cap_min_speed_mps", "no_progress_steps", "trajectory_stride")


def episode_seed(base_seed: int, town: str, route_id: str, density: int, repeat: int) -> int:
    """Seed of one episode: the first 4 bytes (little endian) of
    ``sha256(f"{base_seed}|{town}|{route_id}|{density}|{repeat}")``.

    It seeds the world's whole SeedSequence tree (background traffic, pedestrians, traffic-light
    offsets; weather too with camera observations) and the agent, so an episode depends on these
    four values and the base seed only, not on which worker ran it or what ran before.
    """
    digest = hashlib.sha256(f"{base_seed}|{town}|{route_id}|{density}|{repeat}".encode()).digest()
    return int.from_bytes(digest[:4], "little")


def time_cap_steps(route_length: float, base_s: float, min_speed_mps: float, control_hz: float = 10.0) -> int:
    """Control steps allowed for a route: ``base_s`` plus the route driven at ``min_speed_mps``."""
    return math.ceil((base_s + route_length / min_speed_mps) * control_hz)


@dataclass(frozen=True)
class EvalConfig:
    """Everything that defines an evaluation run; saved as ``config.json`` in the output directory.

    ``towns`` entries are built-in town names (their shipped route files are used) or paths of
    route files made by ``mtarl-eval make-routes``; ``routes`` adds route files explicitly.
    """

    out: str = "out/eval"
    agent: str = "expert"  # expert | rule | random | sac:PATH
    observation: str = "ground_truth"
    perception: str | None = None  # perception checkpoint (observation="predicted")
    error_model: str | None = None  # fitted perception error model JSON (observation="noisy", policy.error_model)
    towns: tuple[str, ...] = ("town01", "town02", "town03")
    routes: tuple[str, ...] = ()
    densities: tuple[int, ...] = (20, 40, 60)
    repeats: int = 3
    max_routes: int | None = None  # first N routes of every route file (demo / smoke runs)
    pedestrians: bool = True
    seed: int = 0  # base seed of the episode seed formula
    time_cap_base_s: float = 60.0  # time cap = base + route length / min speed (truncation, counted apart)
    time_cap_min_speed_mps: float = 2.0
    no_progress_steps: int = 50  # the paper's "stuck for more than 50 steps"
    trajectory_stride: int = 5  # ego x, y, speed kept every N control steps (plots)
    workers: int = 1
    # torch intra-op threads per worker (SAC / perception in the loop). 1: the grid is parallel over
    # episodes (workers), and OpenMP threads that spin on a shared CPU run ~10x slower (measured).
    torch_threads: int = 1
    shard_index: int = 0
    num_shards: int = 1
    resume: bool = False
    record_episodes: tuple[str, ...] = ()  # episode keys (town/route_id/density/repeat) to record as MP4
    report: bool = True

    def __post_init__(self) -> None:
        if not self.out:
            raise ValueError("EvalConfig.out must be a directory path")
        kind = self.agent.split(":", 1)[0]
        if kind not in (*AGENT_KINDS, "sac") or (kind == "sac" and not self.agent.partition(":")[2]):
            raise ValueError(f"EvalConfig.agent must be expert, rule, random or sac:PATH, got {self.agent!r}")
        if self.observation not in OBSERVATIONS:
            raise ValueError(f"EvalConfig.observation must be one of {', '.join(OBSERVATIONS)}, "
                             f"got {self.observation!r}")
        if self.observation == "predicted" and not self.perception:
            raise ValueError("EvalConfig.perception: a perception checkpoint is required with observation=predicted")
        if self.observation == "noisy" and not self.error_model:
            raise ValueError("EvalConfig.error_model: a perception error model (JSON) is required with "
                             "observation=noisy")
        if not self.towns and not self.routes:
            raise ValueError("EvalConfig.towns / routes: give at least one town or route file")
        if not self.densities or any(int(d) < 0 for d in self.densities):
            raise ValueError(f"EvalConfig.densities must be non-negative vehicle counts, got {self.densities}")
        if len(set(self.densities)) != len(self.densities):
            raise ValueError(f"EvalConfig.densities has duplicates: {self.densities}")
        for name in ("repeats", "workers", "num_shards", "trajectory_stride", "no_progress_steps", "torch_threads"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"EvalConfig.{name} must be >= 1, got {getattr(self, name)}")
        if not 0 <= self.shard_index < self.num_shards:
            raise ValueError(f"EvalConfig.shard_index must be in [0, num_shards={self.num_shards}), "
                             f"got {self.shard_index}")
        if self.max_routes is not None and self.max_routes < 1:
            raise ValueError(f"EvalConfig.max_routes must be >= 1, got {self.max_routes}")
        if self.time_cap_base_s < 0 or self.time_cap_min_speed_mps <= 0:
            raise ValueError("EvalConfig.time_cap_base_s must be >= 0 and time_cap_min_speed_mps > 0, got "
                             f"{self.time_cap_base_s}, {self.time_cap_min_speed_mps}")
        for key in self.record_episodes:
            if len(key.split("/")) != 4:
                raise ValueError(f"EvalConfig.record_episodes: {key!r} is not town/route_id/density/repeat")

    @property
    def agent_kind(self) -> str:
        return self.agent.split(":", 1)[0]

    def identity(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in IDENTITY_FIELDS}

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        for key, value in data.items():
            if isinstance(value, tuple):
                data[key] = list(value)
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EvalConfig:
        known = {f.name: f for f in fields(cls)}
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ValueError(f"EvalConfig: unknown field(s) {', '.join(unknown)}")
        values = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()}
        return cls(**values)
