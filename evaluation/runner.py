"""Evaluation runner: the episode grid (town x route x density x repeat) through ``DrivingEnv``.

Grid order (also the order of ``episodes.csv``): route files in the order given, then density,
repeat and route. Each episode runs in a ``DrivingEnv`` of its town and density with
``replan_at_destination=False`` and ``reset(seed=episode_seed(...), options={"route": route})``
(:func:`evaluation.config.episode_seed`), so its record depends on (base seed, town, route,
density, repeat) only: not on the worker that ran it nor on the episodes before it in that env.
Ends: the env's terminations (collision, red light, stop sign, off-road / off-lane, no progress
for ``no_progress_steps`` control steps, route completed) or the route's time cap
(:func:`evaluation.config.time_cap_steps`, a truncation recorded as ``time_cap``).

Workers (``--workers N``) are spawned processes; each keeps one env + agent per town / density
(the two most recent) and writes every finished episode atomically to ``DIR/episodes/``, so a
killed run loses at most the episodes in flight and ``--resume`` reruns only those.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import multiprocessing as mp
import subprocess
import time
from collections import Counter, OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from evaluation.config import LEGACY_VALUES, EvalConfig, episode_seed, time_cap_steps
from evaluation.metrics import COLLISION_TERMINATIONS, INFRACTION_KINDS, MS_TO_KMH, driving_score
from evaluation.records import (
    EPISODES_DIR,
    csv_text,
    eval_info,
    read_all_episodes,
    read_episode,
    sort_records,
    write_episode,
    write_json_atomic,
    write_text_atomic,
)
from evaluation.routes import RouteFileError, RouteSet, load_routes, shipped_route_file

logger = logging.getLogger(__name__)

ENV_CACHE_SIZE = 2  # envs (town x density) a worker keeps alive


class EvalInputError(ValueError):
    """Bad evaluation input (town, route file, checkpoint); the message is one line naming it."""


@dataclass(frozen=True)
class EpisodeSpec:
    index: int  # position in the full grid (before sharding)
    route_file: str
    town: str  # what load_town() takes (the route file's "town")
    label: str  # table row name
    route_index: int
    route_id: str
    route_sha256: str
    route_length: float
    density: int
    repeat: int
    seed: int
    cap_steps: int

    @property
    def key(self) -> str:
        return f"{self.label}/{self.route_id}/{self.density}/{self.repeat}"


# --------------------------------------------------------------------------- inputs
def resolve_route_files(config: EvalConfig) -> list[str]:
    """Route files for ``config.towns`` (shipped files of built-in towns, or .json paths) + ``config.routes``."""
    from data_engine.sim.sumo_net import NetworkLoadError
    from data_engine.sim.towns import load_town

    files: list[str] = []
    for town in config.towns:
        if town.endswith(".json"):
            files.append(town)
            continue
        shipped = shipped_route_file(town)
        if shipped is not None:
            files.append(str(shipped))
            continue
        try:
            load_town(town)
        except (NetworkLoadError, OSError) as exc:
            raise EvalInputError(f"--towns {town}: {exc}") from exc
        raise EvalInputError(f"--towns {town}: no shipped route file; make one with `mtarl-eval make-routes --town "
                             f"{town} --count 10 --seed 0 --out routes.json` and pass `--routes routes.json`")
    files.extend(config.routes)
    if len(set(files)) != len(files):
        raise EvalInputError(f"the same route file is given twice: {files}")
    return files


def load_route_sets(files: list[str]) -> list[RouteSet]:
    sets = []
    for path in files:
        try:
            sets.append(load_routes(path))
        except RouteFileError as exc:
            raise EvalInputError(str(exc)) from exc
    labels = [s.label for s in sets]
    if len(set(labels)) != len(labels):
        raise EvalInputError(f"two route files are for the same town label: {labels}")
    return sets


def build_grid(config: EvalConfig, route_sets: list[RouteSet]) -> list[EpisodeSpec]:
    grid: list[EpisodeSpec] = []
    for rs in route_sets:
        n = len(rs) if config.max_routes is None else min(config.max_routes, len(rs))
        for density in config.densities:
            for repeat in range(config.repeats):
                for k in range(n):
                    spec = rs.specs[k]
                    grid.append(EpisodeSpec(
                        index=len(grid), route_file=rs.path, town=rs.town, label=rs.label, route_index=k,
                        route_id=spec.route_id, route_sha256=spec.route_sha256, route_length=spec.length_m,
                        density=int(density), repeat=repeat,
                        seed=episode_seed(config.seed, rs.label, spec.route_id, int(density), repeat),
                        cap_steps=time_cap_steps(spec.length_m, config.time_cap_base_s,
                                                 config.time_cap_min_speed_mps)))
    return grid


def shard(grid: list[EpisodeSpec], index: int, count: int) -> list[EpisodeSpec]:
    """Slice ``index`` of ``count`` (every count-th episode, so slices get a similar mix)."""
    return grid[index::count]


def file_sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def checkpoint_paths(config: EvalConfig) -> dict[str, str]:
    """{"checkpoint": sac path, "perception": path} for the files this config reads; checks they exist."""
    paths = {}
    if config.agent_kind == "sac":
        paths["checkpoint"] = config.agent.partition(":")[2]
    if config.perception:
        paths["perception"] = config.perception
    if config.error_model:
        paths["error_model"] = config.error_model
    for what, path in paths.items():
        if not Path(path).is_file():
            label = {"checkpoint": "policy checkpoint", "perception": "perception checkpoint",
                     "error_model": "error model file"}[what]
            raise EvalInputError(f"{path}: {label} not found")
    return paths


CODE_PATHS = ("data_engine", "perception", "policy", "evaluation")


def git_sha() -> str:
    """HEAD of the checkout, with ``-dirty`` when tracked code under :data:`CODE_PATHS` differs from it."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", *CODE_PATHS], cwd=root,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{head}-dirty" if dirty else head


# --------------------------------------------------------------------------- one episode
def make_env(config: EvalConfig, town: str, density: int, max_steps: int) -> Any:
    from policy.env import DrivingEnv, EnvConfig

    return DrivingEnv(EnvConfig(town=town, num_vehicles=density, pedestrians=config.pedestrians,
                                observation=config.observation, perception_checkpoint=config.perception,
                                error_model=config.error_model,
                                max_episode_steps=max_steps, replan_at_destination=False,
                                no_progress_steps=config.no_progress_steps, safety_wrapper=config.safety_wrapper,
                                no_progress_light_hold=config.no_progress_light_hold,
                                no_progress_queue_hold=config.no_progress_queue_hold))


def run_episode(env: Any, agent: Any, route: Any, spec: EpisodeSpec, config: EvalConfig,
                provenance: dict[str, str], on_frame: Callable[[dict[str, Any]], None] | None = None,
                ) -> tuple[dict[str, Any], dict[str, Any]]:
    """Drive one episode; returns (record, trajectory). ``on_frame(info)`` after reset and every step (video)."""
    wall0 = time.perf_counter()
    obs, info = env.reset(seed=spec.seed, options={"route": route})
    agent.reset(spec.seed)
    if on_frame is not None:
        on_frame(info)
    stride = config.trajectory_stride
    x0, y0 = info["position"]
    traj: list[list[float]] = [[round(x0, 2), round(y0, 2), round(info["speed_mps"], 2)]]
    counts: Counter[str] = Counter()
    speed_sum, speed_max = 0.0, 0.0
    collision: tuple[str, float, float] | None = None
    steps = overrides = 0
    termination = "time_cap"
    truncated = True
    while steps < spec.cap_steps:
        action = agent.act(obs, info)
        obs, _reward, terminated, env_truncated, info = env.step(action)
        steps += 1
        speed = float(info["speed_mps"])
        overrides += bool(info.get("safety_override", False))
        speed_sum += speed
        speed_max = max(speed_max, speed)
        for event in info["events"]:
            kind = str(event["kind"])
            counts[kind] += 1
            if kind in COLLISION_TERMINATIONS and collision is None:
                actor = str(event.get("other", "")).split(":", 1)[0] or kind.removeprefix("collision_")
                collision = (actor, speed * MS_TO_KMH, float(event.get("impact_speed", 0.0)) * MS_TO_KMH)
        if on_frame is not None:
            on_frame(info)
        if steps % stride == 0:
            x, y = info["position"]
            traj.append([round(x, 2), round(y, 2), round(speed, 2)])
        if terminated or env_truncated:
            termination = str(info["termination"])
            truncated = bool(env_truncated)
            break
    x, y = info["position"]
    if steps % stride:
        traj.append([round(x, 2), round(y, 2), round(float(info["speed_mps"]), 2)])
    wall = time.perf_counter() - wall0
    record: dict[str, Any] = {
        "town": spec.label, "route_id": spec.route_id, "density": spec.density, "repeat": spec.repeat,
        "seed": spec.seed, "agent": config.agent, "termination": termination,
        "distance_m": float(info["distance_m"]),
        # The destination fires within 5 m of the route end (DESTINATION_DISTANCE): a completed route is fully passed.
        "route_completion": 1.0 if termination == "route_completed" else float(info["route_completion"]),
        "avg_speed_kmh": speed_sum / steps * MS_TO_KMH if steps else 0.0,
        "collision_speed_kmh": collision[1] if collision and termination in COLLISION_TERMINATIONS else 0.0,
        "observation": config.observation, "checkpoint_sha256": provenance.get("checkpoint_sha256", ""),
        "perception_sha256": provenance.get("perception_sha256", ""), "route_sha256": spec.route_sha256,
        "route_length_m": spec.route_length, "truncated": truncated, "max_speed_kmh": speed_max * MS_TO_KMH,
        "collision_actor": collision[0] if collision else "",
        "collision_impact_kmh": collision[2] if collision else 0.0,
        **{f"n_{k}": int(counts[k]) for k in INFRACTION_KINDS},
        "steps": steps, "sim_seconds": round(steps * env.world.config.control_interval * env.world.dt, 6),
        "time_cap_steps": spec.cap_steps, "safety_overrides": overrides,  # control steps the shield changed
        "git_sha": provenance.get("git_sha", ""),
        "wall_seconds": wall, "wall_steps_per_s": steps / wall if wall > 0 else 0.0,
    }
    record["violations"] = int(sum(counts[k] for k in INFRACTION_KINDS))
    record["driving_score"] = driving_score(record)
    for key, value in record.items():
        if isinstance(value, float):
            record[key] = round(value, 6) if math.isfinite(value) else value
    trajectory = {"stride": stride, "columns": ["x", "y", "speed_mps"], "xyv": traj,
                  "end": [round(x, 2), round(y, 2)], "termination": termination}
    return record, trajectory


# --------------------------------------------------------------------------- workers
class _Worker:
    """Per-process state: route sets, and envs + agents per (town, density)."""

    def __init__(self, config: EvalConfig, provenance: dict[str, str]) -> None:
        if config.agent_kind == "sac" or config.observation == "predicted":
            import torch

            torch.set_num_threads(config.torch_threads)
        self.config = config
        self.provenance = provenance
        self.route_sets: dict[str, RouteSet] = {}
        self.envs: OrderedDict[tuple[str, int], tuple[Any, Any]] = OrderedDict()

    def env_for(self, spec: EpisodeSpec) -> tuple[Any, Any]:
        key = (spec.route_file, spec.density)
        if key in self.envs:
            self.envs.move_to_end(key)
            return self.envs[key]
        from policy.agents import load_agent

        rs = self.route_set(spec.route_file)
        max_steps = max(time_cap_steps(s.length_m, self.config.time_cap_base_s, self.config.time_cap_min_speed_mps)
                        for s in rs.specs)
        env = make_env(self.config, rs.town, spec.density, max_steps)
        agent = load_agent(self.config.agent, env)
        self.envs[key] = (env, agent)
        while len(self.envs) > ENV_CACHE_SIZE:
            _, (old_env, _) = self.envs.popitem(last=False)
            old_env.close()
        return env, agent

    def route_set(self, path: str) -> RouteSet:
        if path not in self.route_sets:
            self.route_sets[path] = load_routes(path)
        return self.route_sets[path]

    def run(self, spec: EpisodeSpec) -> dict[str, Any]:
        env, agent = self.env_for(spec)
        route = self.route_set(spec.route_file).routes[spec.route_index]
        video = None
        if spec.key in self.config.record_episodes:
            from evaluation.video import EpisodeVideo, video_path

            video = EpisodeVideo(env.world, video_path(Path(self.config.out), spec.key), spec.seed)
        try:
            record, trajectory = run_episode(env, agent, route, spec, self.config, self.provenance,
                                             on_frame=None if video is None else video.frame)
        except BaseException:
            if video is not None:
                video.abort()
            raise
        if video is not None:
            video.close()
        write_episode(Path(self.config.out), spec.key, record, trajectory)
        return record

    def close(self) -> None:
        for env, _ in self.envs.values():
            env.close()
        self.envs.clear()


_WORKER: _Worker | None = None


def _init_worker(config_dict: dict[str, Any], provenance: dict[str, str]) -> None:
    global _WORKER
    logging.basicConfig(level=logging.WARNING)
    _WORKER = _Worker(EvalConfig.from_dict(config_dict), provenance)


def _run_in_worker(spec: EpisodeSpec) -> dict[str, Any]:
    assert _WORKER is not None
    return _WORKER.run(spec)


# --------------------------------------------------------------------------- run / merge
def _check_out_dir(config: EvalConfig) -> None:
    out = Path(config.out)
    existing = out / "config.json"
    if not existing.is_file():
        return
    try:
        old, _ = read_config_json(existing)
    except (ValueError, TypeError) as exc:
        raise EvalInputError(f"{existing}: not an evaluation config ({exc}); choose another --out") from exc
    has_episodes = any((out / EPISODES_DIR).glob("*.json")) if (out / EPISODES_DIR).is_dir() else False
    if not has_episodes:
        return
    if not config.resume:
        raise EvalInputError(f"{out}: already holds episode records; pass --resume to continue it or choose "
                             "another --out")
    diff = [k for k, v in config.identity().items() if old.identity()[k] != v]
    if diff:
        raise EvalInputError(f"{out}: --resume with a different configuration ({', '.join(diff)} changed); "
                             "use another --out")


def read_config_json(path: Path) -> tuple[EvalConfig, dict[str, Any]]:
    """(EvalConfig, the run's extra keys: route_files, provenance, grid_size, merged_from) of a config.json."""
    raw = json.loads(Path(path).read_text())
    extra = {k: raw.pop(k) for k in ("route_files", "provenance", "grid_size", "merged_from") if k in raw}
    return EvalConfig.from_dict(LEGACY_VALUES | raw), extra


def provenance_of(config: EvalConfig) -> dict[str, str]:
    prov = {"git_sha": git_sha()}
    for what, path in checkpoint_paths(config).items():
        prov[f"{what}_sha256"] = file_sha256(path)
    return prov


def run(config: EvalConfig, progress: bool = True) -> dict[str, Any]:
    """Run (this shard of) the grid; returns the eval_info payload. Raises EvalInputError on bad input."""
    files = resolve_route_files(config)
    route_sets = load_route_sets(files)
    provenance = provenance_of(config)
    grid = build_grid(config, route_sets)
    unknown = sorted(set(config.record_episodes) - {s.key for s in grid})
    if unknown:
        raise EvalInputError(f"--record-episode {unknown[0]}: not an episode of this grid (keys are "
                             f"town/route_id/density/repeat, e.g. {grid[0].key})")
    mine = shard(grid, config.shard_index, config.num_shards)
    _check_out_dir(config)
    if config.agent_kind == "sac" or config.observation != "ground_truth":
        _preflight(config, route_sets[0])  # a mismatching checkpoint fails before anything is written
    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(out / "config.json", config.to_dict() | {"route_files": files, "provenance": provenance,
                                                               "grid_size": len(grid)})
    todo = [s for s in mine if not (config.resume and _done(out, s))]
    logger.info("%d episodes in this shard, %d to run (%d already recorded)", len(mine), len(todo),
                len(mine) - len(todo))
    # Group by town and density so a worker mostly reuses its env; results are sorted afterwards.
    todo.sort(key=lambda s: (s.route_file, s.density, s.index))
    wall0 = time.perf_counter()
    bar = tqdm(total=len(todo), desc=f"eval {config.agent}", unit="ep", disable=not progress)
    if config.workers == 1 or len(todo) <= 1:
        worker = _Worker(config, provenance)
        try:
            for spec in todo:
                worker.run(spec)
                bar.update()
        finally:
            worker.close()
    else:
        ctx = mp.get_context("spawn")
        with ctx.Pool(config.workers, initializer=_init_worker, initargs=(config.to_dict(), provenance)) as pool:
            for _ in pool.imap_unordered(_run_in_worker, todo, chunksize=1):
                bar.update()
    bar.close()
    wall = time.perf_counter() - wall0
    info = finalize(out, config, grid_keys=[s.key for s in mine], provenance=provenance, files=files,
                    grid_size=len(grid))
    info["wall_seconds_this_run"] = round(wall, 1)
    logger.info("%d episodes in %.0f s", len(todo), wall)
    return info


def _done(out: Path, spec: EpisodeSpec) -> bool:
    stored = read_episode(out, spec.key)
    return stored is not None and int(stored["record"].get("seed", -1)) == spec.seed


def _preflight(config: EvalConfig, route_set: RouteSet) -> None:
    from policy.agents import load_agent

    try:
        env = make_env(config, route_set.town, int(config.densities[0]), 10)
        try:
            load_agent(config.agent, env)
        finally:
            env.close()
    except (ValueError, FileNotFoundError, KeyError) as exc:
        raise EvalInputError(str(exc).splitlines()[0] if str(exc) else type(exc).__name__) from exc


def finalize(out: Path, config: EvalConfig, grid_keys: list[str], provenance: dict[str, str],
             files: list[str], grid_size: int) -> dict[str, Any]:
    """Write episodes.csv, eval_info.json and report.md with plots from the episode files of ``grid_keys``.

    ``complete`` in the provenance: the records cover the whole grid (``grid_size``), not just a shard.
    """
    order = {k: i for i, k in enumerate(grid_keys)}
    stored = [e for e in read_all_episodes(out) if e["key"] in order]
    records = sort_records([e["record"] for e in stored], order)
    write_text_atomic(out / "episodes.csv", csv_text(records))
    info = eval_info(records, provenance | {"agent": config.agent, "observation": config.observation,
                                            "route_files": files, "complete": len(records) == grid_size,
                                            "shard": f"{config.shard_index}/{config.num_shards}"})
    write_json_atomic(out / "eval_info.json", info)
    if config.report and records:
        from evaluation.report import write_report

        write_report(out)
    return info


def merge(dirs: list[str | Path], out: str | Path) -> dict[str, Any]:
    """Join shard directories (same configuration) into ``out``; identical duplicates are allowed."""
    out = Path(out)
    configs = []
    for d in dirs:
        path = Path(d) / "config.json"
        if not path.is_file():
            raise EvalInputError(f"{path}: not an evaluation directory (no config.json)")
        try:
            configs.append(read_config_json(path))
        except (ValueError, TypeError) as exc:
            raise EvalInputError(f"{path}: not an evaluation config ({exc})") from exc
    first, first_extra = configs[0]
    for (cfg, extra), d in zip(configs[1:], dirs[1:], strict=True):
        diff = [k for k, v in first.identity().items() if cfg.identity()[k] != v]
        if diff or extra.get("route_files") != first_extra.get("route_files"):
            raise EvalInputError(f"{d}: configuration differs from {dirs[0]} ({', '.join(diff) or 'route files'})")
    merged_cfg = EvalConfig.from_dict(first.to_dict() | {"out": str(out), "shard_index": 0, "num_shards": 1,
                                                         "resume": False, "report": True})
    route_sets = load_route_sets(list(first_extra.get("route_files", [])))
    grid = build_grid(merged_cfg, route_sets)
    seen: dict[str, dict[str, Any]] = {}
    for d in dirs:
        for episode in read_all_episodes(Path(d)):
            key = episode["key"]
            if key in seen:
                a = {k: v for k, v in seen[key]["record"].items() if not k.startswith("wall_")}
                b = {k: v for k, v in episode["record"].items() if not k.startswith("wall_")}
                if a != b:
                    raise EvalInputError(f"{d}: episode {key} differs from the one in another directory")
                continue
            seen[key] = episode
    grid_keys = [s.key for s in grid]
    unknown = sorted(set(seen) - set(grid_keys))
    if unknown:
        raise EvalInputError(f"episode {unknown[0]} is not in the grid of the merged configuration")
    for key, episode in seen.items():
        write_episode(out, key, episode["record"], episode["trajectory"])
    write_json_atomic(out / "config.json",
                      merged_cfg.to_dict() | first_extra | {"merged_from": [str(d) for d in dirs]})
    info = finalize(out, merged_cfg, grid_keys, dict(first_extra.get("provenance", {})),
                    list(first_extra.get("route_files", [])), grid_size=len(grid_keys))
    missing = len(grid_keys) - len(seen)
    if missing:
        logger.warning("merged %d of %d episodes; %d missing", len(seen), len(grid_keys), missing)
    return info
