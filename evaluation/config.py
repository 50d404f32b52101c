"""Evaluation configuration (frozen, validated, JSON round trip) and the seed formula."""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass
from typing import Any

from data_engine.config_cli import option
from data_engine.config_io import config_from_dict
from data_engine.sim.world import WorldConfig

OBSERVATIONS = ("ground_truth", "noisy", "predicted")
AGENT_KINDS = ("expert", "rule", "random")
# Fields that define the episodes' content; a --resume or merge refuses a config differing in them.
IDENTITY_FIELDS = ("agent", "observation", "perception", "error_model", "pedestrians", "seed", "time_cap_base_s",
                   "time_cap_min_speed_mps", "no_progress_steps", "trajectory_stride", "no_progress_light_hold",
                   "no_progress_queue_hold")


# Fields added after grids were committed, with the value those older runs had in effect: a config.json
# without them is read with these (not with today's defaults), so a resume or merge compares like with like.
LEGACY_VALUES: dict[str, Any] = {"no_progress_light_hold": None, "no_progress_queue_hold": None}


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

    # help / cli: the mtarl-eval run options (data_engine.config_cli derives them from these fields)
    out: str = option("out/eval", "output directory")
    agent: str = option("expert", "expert | rule | random | sac:PATH")
    observation: str = option("ground_truth", "ground_truth | noisy | predicted")
    perception: str | None = option(None, "perception checkpoint (with --observation predicted)")
    error_model: str | None = option(None, "fitted perception error model JSON (policy.error_model, with "
                                           "--observation noisy)")
    towns: tuple[str, ...] = option(("town01", "town02", "town03"), "built-in towns (shipped routes) or route "
                                    "files (.json); the CLI's default with --routes: none")
    routes: tuple[str, ...] = option((), "route files made by make-routes")
    densities: tuple[int, ...] = option((20, 40, 60), "background vehicles")
    repeats: int = option(3, "episodes per town x route x density")
    max_routes: int | None = option(None, "only the first N routes of each file (demo / smoke runs)")
    pedestrians: bool = option(True, "random pedestrian crossings")
    # The paper's rule-aware shield on the agent's actions (policy.safety): the with / without ablation.
    safety_wrapper: bool = option(False, "brake for observed red lights / stops / hazards (policy.safety)")
    seed: int = option(0, "base seed of the episode seed formula")
    # time cap = base + route length / min speed (truncation, counted apart)
    time_cap_base_s: float = option(60.0, "s; time cap = base + route length / min speed", cli="--time-cap-base")
    time_cap_min_speed_mps: float = option(2.0, "m/s", cli="--time-cap-min-speed")
    no_progress_steps: int = option(50, "the paper's \"stuck for more than N steps\"")
    # The world's no-progress hold windows (policy.env.EnvConfig, WorldConfig.no_progress_*_hold_distance):
    # standing this close to a red light's / a stopped lead's stand point is waiting, not "no progress".
    # None: the general 6 m window, the only one before 2026-12-24 (read_config_json maps older configs to it).
    no_progress_light_hold: float | None = option(
        WorldConfig.no_progress_light_hold_distance,
        "m: standing this close to a red light's stand point is waiting, not 'no progress' (none: 6 m)")
    no_progress_queue_hold: float | None = option(
        WorldConfig.no_progress_queue_hold_distance,
        "m: standing this close behind a stopped lead vehicle is waiting, not 'no progress' (none: 6 m)")
    trajectory_stride: int = option(5, "ego x, y, speed kept every N control steps (plots)")
    workers: int = option(1, "worker processes (episodes in parallel)")
    # torch intra-op threads per worker (SAC / perception in the loop). 1: the grid is parallel over
    # episodes (workers), and OpenMP threads that spin on a shared CPU run ~10x slower (measured).
    torch_threads: int = option(1, "torch threads per worker (SAC / perception)")
    shard_index: int = option(0, "this run's slice of the grid (0 .. num-shards - 1)")
    num_shards: int = option(1, "slices of the grid (join them with mtarl-eval merge)")
    resume: bool = option(False, "skip episodes whose records exist in --out")
    record_episodes: tuple[str, ...] = option((), "episode keys town/route_id/density/repeat to film (MP4)",
                                              cli="--record-episode")
    report: bool = option(True, "write report.md and the plots")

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
        for name in ("no_progress_light_hold", "no_progress_queue_hold"):
            value = getattr(self, name)
            if value is not None and not value >= 0:
                raise ValueError(f"EvalConfig.{name} must be >= 0 m or None, got {value}")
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
    def from_dict(cls, data: dict[str, Any], where: str | None = None) -> EvalConfig:
        """The inverse of :meth:`to_dict` (JSON lists back to tuples; an unknown key is an error naming it)."""
        return config_from_dict(cls, data, where)
