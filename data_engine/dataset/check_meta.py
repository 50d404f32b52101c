"""Validation of a shard's metadata: info.json against the contract, tasks, meta/episodes and the sidecar."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from data_engine.affordances import AFFORDANCE_NAMES, LOOKAHEAD_DISTANCE
from data_engine.config_io import config_from_dict
from data_engine.dataset.report import Collector, short_error
from data_engine.dataset.schema import (
    CODEBASE_VERSION,
    DEFAULT_FEATURES,
    EPISODES_GLOB,
    INFO,
    ROBOT_TYPE,
    SIDECAR,
    TASKS,
    build_features,
)
from data_engine.dataset.sidecar import differing_fields
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig
from data_engine.sim.world import WorldConfig

EPISODE_COLUMNS = ("episode_index", "length", "dataset_from_index", "dataset_to_index", "data/chunk_index",
                   "data/file_index")
VIDEO_EPISODE_COLUMNS = ("chunk_index", "file_index", "from_timestamp", "to_timestamp")
@dataclass
class ShardContext:
    """What the later checks of one shard need from info.json and the sidecar."""

    root: Path
    info: dict
    fps: int
    features: dict[str, dict]  # the contract (schema.build_features + LeRobot defaults), not info.json's copy
    lidar_max_range: float
    video_keys: list[str]
    total_tasks: int | None


def _sensor_configs(sidecar: dict | None) -> tuple[CameraConfig, LidarConfig] | None:
    """Camera / lidar configs the shard was generated with (the sidecar's generate_config)."""
    if sidecar is None:
        return None
    config = sidecar.get("generate_config")
    if not isinstance(config, dict):
        return None
    try:
        return CameraConfig.from_dict(config["camera"]), LidarConfig.from_dict(config["lidar"])
    except (KeyError, TypeError, ValueError, AttributeError):
        return None


def check_info(root: Path, info: dict, sidecar: dict | None, col: Collector) -> ShardContext | None:
    """Schema: version, fps, totals, path templates and the feature dict of ``schema.build_features``."""
    path = root / INFO
    if info.get("codebase_version") != CODEBASE_VERSION:
        col.problem(path, f"codebase_version is {info.get('codebase_version')!r}, expected {CODEBASE_VERSION!r}")
    if info.get("robot_type") != ROBOT_TYPE:
        col.problem(path, f"robot_type is {info.get('robot_type')!r}, expected {ROBOT_TYPE!r}")
    fps = info.get("fps")
    if not isinstance(fps, int) or isinstance(fps, bool) or fps <= 0:
        col.problem(path, f"fps is {fps!r}, expected a positive integer")
        return None
    for key in ("total_frames", "total_episodes"):
        value = info.get(key)
        if not isinstance(value, int) or value < 0:
            col.problem(path, f"{key} is {value!r}, expected a non-negative integer")
            return None
    for key in ("data_path", "video_path"):
        if not isinstance(info.get(key), str):
            col.problem(path, f"{key} is {info.get(key)!r}, expected a path template")
            return None
    features = info.get("features")
    if not isinstance(features, dict):
        col.problem(path, "'features' is missing or not an object")
        return None

    configs = _sensor_configs(sidecar)
    if sidecar is not None and configs is None:
        col.problem(root / SIDECAR, "generate_config.camera / generate_config.lidar missing or invalid (expected "
                                    "the CameraConfig / LidarConfig the shard was generated with)")
    camera, lidar = configs if configs is not None else (CameraConfig(), LidarConfig())
    expected = build_features(camera, lidar)
    sensor_keys = {k for k, f in expected.items() if f["dtype"] == "video"} | {"observation.lidar.range"}
    for key, want in expected.items():
        got = features.get(key)
        if not isinstance(got, dict):
            col.problem(path, f"feature {key!r} is missing (expected dtype {want['dtype']}, shape {want['shape']})")
            continue
        if got.get("dtype") != want["dtype"]:
            col.problem(path, f"feature {key!r} has dtype {got.get('dtype')!r}, expected {want['dtype']!r}")
        if (configs is not None or key not in sensor_keys) and list(got.get("shape") or []) != want["shape"]:
            col.problem(path, f"feature {key!r} has shape {got.get('shape')!r}, expected {want['shape']} (from "
                              f"{'the sidecar generate_config' if key in sensor_keys else 'schema.build_features'})")
        if list(got.get("names") or []) != want["names"]:
            col.problem(path, f"feature {key!r} has names {got.get('names')!r}, expected {want['names']}")
        video = got.get("info") or {}
        if want["dtype"] == "video" and configs is not None:
            size = (video.get("video.height"), video.get("video.width"))
            if size != (None, None) and size != tuple(want["shape"][:2]):
                col.problem(path, f"feature {key!r} info has video size {size[0]}x{size[1]}, expected "
                                  f"{want['shape'][0]}x{want['shape'][1]}")
    for key, dtype in DEFAULT_FEATURES.items():
        got = features.get(key)
        if not isinstance(got, dict) or got.get("dtype") != dtype or list(got.get("shape") or []) != [1]:
            col.problem(path, f"feature {key!r} is {got!r}, expected dtype {dtype!r} with shape [1]")
    for key in features:
        if key not in expected and key not in DEFAULT_FEATURES:
            col.problem(path, f"unexpected feature {key!r} (not in schema.build_features)")
    if sidecar is not None and sidecar.get("fps") != fps:
        col.problem(root / SIDECAR, f"fps is {sidecar.get('fps')!r}, expected {fps} (from {path})")
    total_tasks = info.get("total_tasks")
    contract = expected | {k: {"dtype": dtype, "shape": [1], "names": None} for k, dtype in DEFAULT_FEATURES.items()}
    if configs is None:  # sizes unknown without the sidecar: check the frames against what info.json claims
        for key in sensor_keys & set(features):
            if isinstance(features[key], dict) and isinstance(features[key].get("shape"), list):
                contract[key] = dict(contract[key], shape=list(features[key]["shape"]))
    return ShardContext(root=root, info=info, fps=fps, features=contract,
                  lidar_max_range=float(lidar.max_range),
                  video_keys=[k for k, f in expected.items() if f["dtype"] == "video" and k in features],
                  total_tasks=total_tasks if isinstance(total_tasks, int) else None)


def check_tasks(shard: ShardContext, col: Collector) -> None:
    """meta/tasks.parquet must be readable and hold total_tasks rows (task_index points into it)."""
    path = shard.root / TASKS
    if not path.is_file():
        col.problem(path, "missing (expected the task strings of the episodes)")
        return
    try:
        rows = pq.read_metadata(path).num_rows
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({short_error(exc)})")
        return
    if shard.total_tasks is None or rows != shard.total_tasks:
        col.problem(path, f"{rows} task rows, expected total_tasks = {shard.info.get('total_tasks')!r} (from "
                          f"{shard.root / INFO})")


def _read_parquet_columns(path: Path, columns: list[str], col: Collector) -> dict[str, np.ndarray] | None:
    """Small scalar columns of a whole parquet file as numpy (None, with a problem, if unreadable)."""
    try:
        with pq.ParquetFile(path) as table:
            names = set(table.schema_arrow.names)
            missing = [c for c in columns if c not in names]
            data = None if missing else table.read(columns=columns)
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({short_error(exc)})")
        return None
    if data is None:
        col.problem(path, f"missing columns {missing}")
        return None
    return {c: data.column(c).to_numpy() for c in columns}


def read_episodes(shard: ShardContext, col: Collector) -> list[dict[str, Any]] | None:
    """Per-episode rows of meta/episodes, checked for contiguity and against info.json totals."""
    root, info = shard.root, shard.info
    files = sorted(root.glob(EPISODES_GLOB))
    if not files:
        col.problem(root / "meta" / "episodes", f"no episode metadata files (expected {EPISODES_GLOB})")
        return None
    columns = [*EPISODE_COLUMNS, *(f"videos/{key}/{c}" for key in shard.video_keys for c in VIDEO_EPISODE_COLUMNS)]
    parts = []
    for path in files:
        part = _read_parquet_columns(path, columns, col)
        if part is None:
            return None
        parts.append(part)
    merged = {c: np.concatenate([p[c] for p in parts]) for c in columns}
    order = np.argsort(merged["episode_index"], kind="stable")
    rows = [{c: merged[c][i].item() for c in columns} for i in order]
    where = files[0] if len(files) == 1 else root / "meta" / "episodes"
    indices = [r["episode_index"] for r in rows]
    if indices != list(range(len(rows))):
        col.problem(where, f"episode_index is {indices[:10]}{'...' if len(indices) > 10 else ''}, expected "
                           f"0..{len(rows) - 1} once each")
        return None
    if len(rows) != info["total_episodes"]:
        col.problem(where, f"{len(rows)} episode rows, expected total_episodes = {info['total_episodes']} "
                           f"(from {root / INFO})")
    total = sum(r["length"] for r in rows)
    if total != info["total_frames"]:
        col.problem(where, f"episode lengths sum to {total}, expected total_frames = {info['total_frames']} "
                           f"(from {root / INFO})")
    start = 0
    for r in rows:
        if r["length"] < 1:
            col.problem(where, f"episode {r['episode_index']} has length {r['length']}, expected >= 1")
        if r["dataset_from_index"] != start or r["dataset_to_index"] - r["dataset_from_index"] != r["length"]:
            col.problem(where, f"episode {r['episode_index']} spans dataset index [{r['dataset_from_index']}, "
                               f"{r['dataset_to_index']}), expected [{start}, {start + r['length']})")
        start += r["length"]
    return rows


def check_sidecar(shard: ShardContext, sidecar: dict, episodes: list[dict] | None, col: Collector,
                   expected_name: str | None) -> None:
    """The sidecar describes the same episodes as meta/episodes and the same affordance spec as the code."""
    path = shard.root / SIDECAR
    side_eps = sidecar.get("episodes")
    if not isinstance(side_eps, list) or not all(isinstance(e, dict) for e in side_eps):
        col.problem(path, "'episodes' is missing or not a list of objects")
        return
    if expected_name is not None and sidecar.get("shard") != expected_name:
        col.problem(path, f"shard is {sidecar.get('shard')!r}, expected {expected_name!r} (its directory name)")
    if episodes is not None:
        listed = [e.get("episode_index") for e in side_eps]
        meta = [r["episode_index"] for r in episodes]
        if listed != meta:
            col.problem(path, f"episodes list episode_index {listed}, expected {meta} (the rows of meta/episodes)")
        else:
            for e, r in zip(side_eps, episodes, strict=True):
                if e.get("frames") != r["length"]:
                    col.problem(path, f"episode {r['episode_index']} has frames {e.get('frames')!r}, expected "
                                      f"{r['length']} (its length in meta/episodes)")
    for key, value in (("towns", sorted({e.get("town") for e in side_eps if e.get("town") is not None})),
                       ("densities", sorted({e.get("vehicles") for e in side_eps if e.get("vehicles") is not None}))):
        if sidecar.get(key) != value:
            col.problem(path, f"{key} is {sidecar.get(key)!r}, expected {value} (from its episodes)")
    _check_episode_worlds(path, side_eps, col)
    towns = sorted({e.get("town") for e in side_eps if isinstance(e.get("town"), str)})
    maps = sidecar.get("map")
    if not isinstance(maps, dict) or sorted(maps) != towns:
        col.problem(path, f"map describes {sorted(maps) if isinstance(maps, dict) else maps!r}, expected one entry per "
                          f"town of its episodes {towns}")
    _check_sensor_config(path, sidecar, col)
    spec = sidecar.get("affordance_spec")
    if not isinstance(spec, dict):
        col.problem(path, "'affordance_spec' is missing")
        return
    names = [f.get("name") for f in spec.get("fields", []) if isinstance(f, dict)]
    if names != list(AFFORDANCE_NAMES):
        col.problem(path, f"affordance_spec names {names}, expected {list(AFFORDANCE_NAMES)}")
    if spec.get("lookahead_distance") != LOOKAHEAD_DISTANCE:
        col.problem(path, f"affordance_spec lookahead_distance is {spec.get('lookahead_distance')!r}, expected "
                          f"{LOOKAHEAD_DISTANCE}")


def _check_episode_worlds(path: Path, side_eps: list[dict], col: Collector) -> None:
    """Each episode carries the WorldConfig that drove it, matching the episode's town and density."""
    for k, e in enumerate(side_eps):
        where = f"episodes[{k}].world"
        try:
            world = config_from_dict(WorldConfig, e["world"], where)
        except KeyError:
            col.problem(path, f"{where} is missing (expected the WorldConfig of each episode)")
            continue
        except (TypeError, ValueError) as exc:
            col.problem(path, f"{where} is not a valid WorldConfig ({exc})")
            continue
        if world.town != e.get("town") or world.traffic.num_vehicles != e.get("vehicles"):
            col.problem(path, f"{where} has town {world.town!r} with {world.traffic.num_vehicles} vehicles, expected "
                              f"the episode's {e.get('town')!r} with {e.get('vehicles')!r}")


def _check_sensor_config(path: Path, sidecar: dict, col: Collector) -> None:
    """The rig's recorded configs are the generate_config's camera / lidar (what the features were built from)."""
    recorded = (sidecar.get("sensors") or {}).get("config")
    config = sidecar.get("generate_config")
    if not isinstance(recorded, dict) or not isinstance(config, dict):
        col.problem(path, "sensors.config / generate_config missing (expected the SensorConfig of the rig)")
        return
    for ours, theirs in (("camera", "camera"), ("lidar_config", "lidar")):
        diff = differing_fields(recorded.get(ours), config.get(theirs))
        if diff:
            col.problem(path, f"sensors.config.{ours} differs from generate_config.{theirs} in {diff[:8]}")
