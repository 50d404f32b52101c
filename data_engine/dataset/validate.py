"""``mtarl-data validate`` / ``info``: check a generation (or one shard) against the dataset contract.

A generation is only useful for training if every shard is exactly what ``schema`` promises:
LeRobot would load a truncated parquet or a short video lazily and fail (or silently misalign
frames) hours into training, so this module reads everything once up front and reports each
problem with the file it is in and what was expected. It reads parquet with pyarrow and decodes
video with PyAV only (no torchcodec, no LeRobot loader), so it also runs where those are broken.

``validate`` returns the problems as strings (empty = valid); ``validate_report`` also returns
the warnings (interrupted ``.partial`` shards, which ``--resume`` redoes and which are not part
of the dataset). ``dataset_info`` summarises a valid dataset and ``format_info`` renders it.
"""

from __future__ import annotations

import json
import logging
import math
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import av
import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from data_engine.affordances import AFFORDANCE_NAMES, AFFORDANCES, CATEGORICAL_NAMES, LOOKAHEAD_DISTANCE
from data_engine.dataset.schema import (
    CODEBASE_VERSION,
    MANIFEST,
    PARTIAL_SUFFIX,
    ROBOT_TYPE,
    SHARD_RE,
    SIDECAR,
    build_features,
    is_dataset_root,
    list_shards,
)
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig
from data_engine.sim.planner import RoadOption

logger = logging.getLogger(__name__)

INFO = "meta/info.json"
TASKS = "meta/tasks.parquet"
EPISODES_GLOB = "meta/episodes/chunk-*/file-*.parquet"
DATA_GLOB = "data/chunk-*/file-*.parquet"
MANIFEST_FORMAT = "mtarl-generation/1"

TIMESTAMP_TOL = 1e-4  # s; LeRobot's own tolerance for timestamp == frame_index / fps
LATERAL_LIMIT = 10.0  # m; a larger lane offset means the ego left the road or the route is wrong
ANGLE_TOL = 1e-6  # float32(pi) is slightly above math.pi
UNIT_TOL = 1e-6  # actions in [-1, 1]
DISTANCE_TOL = 1e-4  # m; distances are min(x, D) in float32
RANGE_TOL = 1e-3  # m; lidar ranges are quantised to range_resolution
BATCH_ROWS = 1024  # parquet rows per batch: bounds memory for full-size lidar columns
MIB = 1024 * 1024

# Columns LeRobot adds to every dataset (name -> dtype), all of shape [1].
DEFAULT_FEATURES: dict[str, str] = {"timestamp": "float32", "frame_index": "int64", "episode_index": "int64",
                                    "index": "int64", "task_index": "int64"}
EPISODE_COLUMNS = ("episode_index", "length", "dataset_from_index", "dataset_to_index", "data/chunk_index",
                   "data/file_index")
VIDEO_EPISODE_COLUMNS = ("chunk_index", "file_index", "from_timestamp", "to_timestamp")
BALANCE_NAMES = ("red_light", "stop_sign", "hazard_stop")
ROAD_OPTIONS = frozenset(int(option) for option in RoadOption)
ARROW_DTYPES: dict[str, pa.DataType] = {"float32": pa.float32(), "float64": pa.float64(), "int64": pa.int64(),
                                        "int32": pa.int32(), "bool": pa.bool_()}


# ---------------------------------------------------------------------- reporting
@dataclass
class ValidationReport:
    """Problems make a dataset invalid; warnings (unfinished shards) do not."""

    problems: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    truncated: bool = False  # stopped early at max_problems: there may be more

    @property
    def ok(self) -> bool:
        return not self.problems


class _Full(Exception):
    """Raised by the collector once max_problems is reached, to stop all checks at once."""


class _Collector:
    """Accumulates problems; raising at the limit keeps every check free of 'are we done' tests."""

    def __init__(self, max_problems: int) -> None:
        self.report = ValidationReport()
        self.max_problems = max_problems

    def problem(self, path: Path, message: str) -> None:
        self.report.problems.append(f"{path}: {message}")
        if len(self.report.problems) >= self.max_problems:
            self.report.truncated = True
            raise _Full

    def warning(self, path: Path, message: str) -> None:
        self.report.warnings.append(f"{path}: {message}")
        logger.warning("%s: %s", path, message)


# ---------------------------------------------------------------------- public API
def validate(path: Path, max_problems: int = 20) -> list[str]:
    """Problems of a generation dir or a single shard root (empty list = valid); stops after max_problems."""
    return validate_report(path, max_problems).problems


def validate_report(path: Path, max_problems: int = 20) -> ValidationReport:
    """Like :func:`validate`, also returning warnings (unfinished ``.partial`` shards) and whether it stopped early."""
    if max_problems < 1:
        raise ValueError(f"max_problems must be >= 1, got {max_problems}")
    path = Path(path)
    col = _Collector(max_problems)
    try:
        if not path.exists():
            col.problem(path, "does not exist")
        elif _is_generation(path):
            _check_generation(path, col)
        elif is_dataset_root(path):
            _check_shard(path, col)
        else:
            col.problem(path, f"neither a generation directory (no {MANIFEST}, no shard-WWW-IIII dirs) nor a "
                              f"LeRobot dataset root (no {INFO})")
    except _Full:
        pass
    return col.report


def dataset_info(path: Path) -> dict[str, Any]:
    """Summary of a generation dir or one shard (frames, episodes, towns, class balance, sensors, size).

    Class balance is recomputed from the parquet affordance column rather than copied from the
    sidecars, so it describes the frames that are actually on disk. Meant for datasets that pass
    :func:`validate`: an unreadable file raises instead of being reported. In a generation dir only
    finished shards count (``unfinished_shards`` lists the ``.partial`` ones).
    """
    path = Path(path)
    if _is_generation(path):
        kind = "generation"
        roots = [p for p in list_shards(path) if _shard_complete(p)]
    elif is_dataset_root(path):
        kind, roots = "shard", [path]
    else:
        raise ValueError(f"{path}: neither a generation directory nor a LeRobot dataset root")
    frames = episodes = 0
    towns: set[str] = set()
    densities: set[int] = set()
    fps: set[int] = set()
    cameras: dict[str, list[int]] = {}
    lidar: set[tuple[int, ...]] = set()
    affordances: list[np.ndarray] = []
    for root in roots:
        info = json.loads((root / INFO).read_text())
        frames += int(info.get("total_frames", 0))
        episodes += int(info.get("total_episodes", 0))
        fps.add(int(info["fps"]))
        for key, feature in info.get("features", {}).items():
            if feature.get("dtype") == "video":
                cameras[key.removeprefix("observation.images.")] = list(feature["shape"])
            elif key == "observation.lidar.range":
                lidar.add(tuple(feature["shape"]))
        if (root / SIDECAR).is_file():
            side = json.loads((root / SIDECAR).read_text())
            towns.update(side.get("towns", []))
            densities.update(int(d) for d in side.get("densities", []))
        affordances.extend(_read_affordances(root))
    values = np.concatenate(affordances) if affordances else np.zeros((0, len(AFFORDANCE_NAMES)), np.float32)
    partial = sorted(p.name for p in path.glob(f"shard-*{PARTIAL_SUFFIX}")) if kind == "generation" else []
    return {
        "path": str(path),
        "kind": kind,
        "shards": len(roots),
        "unfinished_shards": partial,
        "episodes": episodes,
        "frames": frames,
        "parquet_frames": len(values),
        "fps": next(iter(fps)) if len(fps) == 1 else sorted(fps),
        "towns": sorted(towns),
        "densities": sorted(densities),
        "cameras": cameras,
        "lidar_shape": list(next(iter(lidar))) if len(lidar) == 1 else [list(s) for s in sorted(lidar)],
        "class_balance": class_balance(values),
        "size_mb": round(_disk_bytes(path) / MIB, 3),
    }


def class_balance(affordances: np.ndarray) -> dict[str, dict[str, float | int]]:
    """Positives / negatives / positive fraction of the categorical affordances (same format as the sidecar)."""
    out: dict[str, dict[str, float | int]] = {}
    for name in BALANCE_NAMES:
        column = np.asarray(affordances)[:, AFFORDANCE_NAMES.index(name)] > 0.5 if len(affordances) else np.zeros(
            0, bool)
        out[name] = {"positive": int(column.sum()), "negative": int((~column).sum()),
                     "positive_fraction": round(float(column.mean()), 4) if len(column) else 0.0}
    return out


def format_info(info: dict[str, Any]) -> str:
    """A small aligned text table of :func:`dataset_info` for the CLI."""
    cams = info.get("cameras", {})
    shapes = {"x".join(str(s) for s in shape) for shape in cams.values()}
    cam_text = ", ".join(cams) + (f" ({', '.join(sorted(shapes))})" if shapes else "") if cams else "-"
    lidar = info.get("lidar_shape") or []
    lidar_text = "x".join(str(s) for s in lidar) if lidar and not isinstance(lidar[0], list) else str(lidar or "-")
    rows = [
        ("path", info.get("path", "")),
        ("kind", info.get("kind", "")),
        ("shards", str(info.get("shards", 0))),
        ("episodes", str(info.get("episodes", 0))),
        ("frames", str(info.get("frames", 0))),
        ("fps", str(info.get("fps", ""))),
        ("towns", ", ".join(info.get("towns", [])) or "-"),
        ("densities", ", ".join(str(d) for d in info.get("densities", [])) or "-"),
        ("cameras", cam_text),
        ("lidar", lidar_text),
        ("size", f"{info.get('size_mb', 0.0):.2f} MB"),
    ]
    if info.get("unfinished_shards"):
        rows.append(("unfinished", ", ".join(info["unfinished_shards"])))
    width = max(len(k) for k, _ in rows)
    lines = [f"{key:<{width}}  {value}" for key, value in rows]
    balance = info.get("class_balance", {})
    if balance:
        name_w = max(len("class balance"), *(len(n) + 2 for n in balance))
        lines += ["", f"{'class balance':<{name_w}}  {'positive':>9}  {'negative':>9}  {'fraction':>8}"]
        for name, row in balance.items():
            lines.append(f"{'  ' + name:<{name_w}}  {row['positive']:>9}  {row['negative']:>9}  "
                         f"{row['positive_fraction']:>8.4f}")
    return "\n".join(lines)


# ---------------------------------------------------------------------- generation
def _is_generation(path: Path) -> bool:
    if not path.is_dir():
        return False
    if (path / MANIFEST).is_file():
        return True
    return not is_dataset_root(path) and any(
        p.is_dir() and (SHARD_RE.match(p.name) or SHARD_RE.match(p.name.removesuffix(PARTIAL_SUFFIX)))
        for p in path.iterdir())


def _shard_complete(path: Path) -> bool:
    return (path / SIDECAR).is_file() and (path / INFO).is_file()


def _check_generation(out: Path, col: _Collector) -> None:
    """Manifest vs shards on disk first (cheap, explains later shard problems), then every shard in full."""
    manifest_path = out / MANIFEST
    manifest = _load_json(manifest_path, col) if manifest_path.exists() else None
    if not manifest_path.exists():
        col.problem(manifest_path, "missing (a generation directory needs its manifest; rewrite it with --resume)")
    listed: list[str] = []
    if manifest is not None:
        listed = _check_manifest(out, manifest_path, manifest, col)
    on_disk = list_shards(out)
    for shard in on_disk:
        if shard.name in listed:
            continue
        if _shard_complete(shard):
            col.problem(shard, f"complete shard is not listed in {manifest_path} (expected every finished shard "
                               "in the manifest; rewrite it with --resume)")
        else:
            col.problem(shard, f"shard directory is incomplete (expected {INFO} and {SIDECAR}; finished shards are "
                               f"renamed from {PARTIAL_SUFFIX} only when complete)")
    for partial in sorted(out.glob(f"shard-*{PARTIAL_SUFFIX}")):
        base = partial.name.removesuffix(PARTIAL_SUFFIX)
        if partial.name not in listed and base not in listed:
            col.warning(partial, "unfinished shard (interrupted generation; not part of the dataset, --resume redoes "
                                 "it)")
    for shard in on_disk:
        if _shard_complete(shard):  # incomplete ones are reported above; their contents are not the dataset
            _check_shard(shard, col, expected_name=shard.name)


def _check_manifest(out: Path, path: Path, manifest: dict, col: _Collector) -> list[str]:
    """Returns the shard names the manifest lists; reports every disagreement with the shards on disk."""
    if manifest.get("format") != MANIFEST_FORMAT:
        col.problem(path, f"format is {manifest.get('format')!r}, expected {MANIFEST_FORMAT!r}")
    entries = manifest.get("shards")
    if not isinstance(entries, list):
        col.problem(path, "'shards' is missing or not a list")
        return []
    names: list[str] = []
    episode_owner: dict[int, str] = {}
    for k, entry in enumerate(entries):
        if not isinstance(entry, dict) or not isinstance(entry.get("name"), str):
            col.problem(path, f"shards[{k}] has no 'name'")
            continue
        name = entry["name"]
        if name in names:
            col.problem(path, f"shard {name} is listed twice")
        names.append(name)
        for ep in entry.get("episodes", []):
            if ep in episode_owner:
                col.problem(path, f"episode {ep} is listed in both {episode_owner[ep]} and {name} (expected each "
                                  "episode in one shard)")
            episode_owner.setdefault(ep, name)
        _check_manifest_entry(out, path, entry, col)
    for key, value in (("episodes", sum(len(e.get("episodes", [])) for e in entries if isinstance(e, dict))),
                       ("frames", sum(int(e.get("frames", 0)) for e in entries if isinstance(e, dict)))):
        if manifest.get(key) != value:
            col.problem(path, f"'{key}' is {manifest.get(key)!r}, expected {value} (the sum over its shards)")
    for key in ("towns", "densities"):
        union = sorted({v for e in entries if isinstance(e, dict) for v in e.get(key, [])})
        if manifest.get(key) != union:
            col.problem(path, f"'{key}' is {manifest.get(key)!r}, expected {union} (the union over its shards)")
    return names


def _check_manifest_entry(out: Path, path: Path, entry: dict, col: _Collector) -> None:
    name = entry["name"]
    shard = out / name
    if name.endswith(PARTIAL_SUFFIX) or not SHARD_RE.match(name):
        col.problem(path, f"lists {name!r}, expected a finished shard name shard-WWW-IIII")
        return
    if not shard.is_dir():
        partial = out / (name + PARTIAL_SUFFIX)
        if partial.is_dir():
            col.problem(partial, f"shard {name} listed in {path} is unfinished (only {partial.name} exists)")
        else:
            col.problem(shard, f"shard listed in {path} is missing")
        return
    if not _shard_complete(shard):
        missing = [p for p in (INFO, SIDECAR) if not (shard / p).is_file()]
        col.problem(shard, f"shard listed in {path} is incomplete (missing {', '.join(missing)})")
        return
    try:
        info = json.loads((shard / INFO).read_text())
        side = json.loads((shard / SIDECAR).read_text())
    except (OSError, ValueError):
        return  # reported by the shard check
    if entry.get("frames") != info.get("total_frames"):
        col.problem(path, f"shard {name}: frames {entry.get('frames')!r}, expected {info.get('total_frames')!r} "
                          f"(total_frames of {shard / INFO})")
    listed_eps = entry.get("episodes", [])
    if len(listed_eps) != info.get("total_episodes"):
        col.problem(path, f"shard {name}: {len(listed_eps)} episodes, expected {info.get('total_episodes')!r} "
                          f"(total_episodes of {shard / INFO})")
    side_eps = side.get("episodes", [])
    if isinstance(side_eps, list) and all(isinstance(e, dict) for e in side_eps):
        for key, side_key in (("episodes", "episode"), ("seeds", "seed")):
            expected = [e.get(side_key) for e in side_eps]
            if entry.get(key) != expected:
                col.problem(path, f"shard {name}: {key} {entry.get(key)!r}, expected {expected} (from "
                                  f"{shard / SIDECAR})")
    for key in ("towns", "densities"):
        if entry.get(key) != side.get(key):
            col.problem(path, f"shard {name}: {key} {entry.get(key)!r}, expected {side.get(key)!r} (from "
                              f"{shard / SIDECAR})")


# ---------------------------------------------------------------------- one shard
@dataclass
class _Shard:
    """What the later checks of one shard need from info.json and the sidecar."""

    root: Path
    info: dict
    fps: int
    features: dict[str, dict]  # the contract (schema.build_features + LeRobot defaults), not info.json's copy
    lidar_max_range: float
    video_keys: list[str]
    total_tasks: int | None


def _check_shard(root: Path, col: _Collector, expected_name: str | None = None) -> None:
    info = _load_json(root / INFO, col)
    sidecar = _load_json(root / SIDECAR, col) if (root / SIDECAR).exists() else None
    if not (root / SIDECAR).exists():
        col.problem(root / SIDECAR, "missing (expected the mtarl sidecar with episodes and generate_config)")
    if info is None:
        return
    shard = _check_info(root, info, sidecar, col)
    if shard is None:
        return
    _check_tasks(shard, col)
    episodes = _read_episodes(shard, col)
    if sidecar is not None:
        _check_sidecar(shard, sidecar, episodes, col, expected_name)
    affordances = _check_data(shard, episodes, col)
    if sidecar is not None and affordances is not None and isinstance(sidecar.get("class_balance"), dict):
        computed = class_balance(affordances)
        for name, row in computed.items():
            recorded = sidecar["class_balance"].get(name, {})
            if recorded.get("positive") != row["positive"] or recorded.get("negative") != row["negative"]:
                col.problem(root / SIDECAR, f"class_balance.{name} is {recorded}, expected positive="
                                            f"{row['positive']} negative={row['negative']} (from the data parquet)")
    if episodes is not None:
        _check_videos(shard, episodes, col)


def _load_json(path: Path, col: _Collector) -> dict | None:
    try:
        value = json.loads(path.read_text())
    except FileNotFoundError:
        col.problem(path, "missing")
        return None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        col.problem(path, f"not readable JSON ({exc})")
        return None
    if not isinstance(value, dict):
        col.problem(path, f"expected a JSON object, got {type(value).__name__}")
        return None
    return value


def _sensor_configs(sidecar: dict | None) -> tuple[CameraConfig, LidarConfig] | None:
    """Camera / lidar configs the shard was generated with (the sidecar's generate_config)."""
    if sidecar is None:
        return None
    config = sidecar.get("generate_config")
    if not isinstance(config, dict):
        return None

    def build(cls: type, values: Any) -> Any:
        names = {f.name for f in fields(cls)}
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items() if k in names})

    try:
        return build(CameraConfig, config["camera"]), build(LidarConfig, config["lidar"])
    except (KeyError, TypeError, ValueError, AttributeError):
        return None


def _check_info(root: Path, info: dict, sidecar: dict | None, col: _Collector) -> _Shard | None:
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
    return _Shard(root=root, info=info, fps=fps, features=contract,
                  lidar_max_range=float(lidar.max_range),
                  video_keys=[k for k, f in expected.items() if f["dtype"] == "video" and k in features],
                  total_tasks=total_tasks if isinstance(total_tasks, int) else None)


def _check_tasks(shard: _Shard, col: _Collector) -> None:
    """meta/tasks.parquet must be readable and hold total_tasks rows (task_index points into it)."""
    path = shard.root / TASKS
    if not path.is_file():
        col.problem(path, "missing (expected the task strings of the episodes)")
        return
    try:
        rows = pq.read_metadata(path).num_rows
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({_short(exc)})")
        return
    if shard.total_tasks is None or rows != shard.total_tasks:
        col.problem(path, f"{rows} task rows, expected total_tasks = {shard.info.get('total_tasks')!r} (from "
                          f"{shard.root / INFO})")


def _read_parquet_columns(path: Path, columns: list[str], col: _Collector) -> dict[str, np.ndarray] | None:
    """Small scalar columns of a whole parquet file as numpy (None, with a problem, if unreadable)."""
    try:
        with pq.ParquetFile(path) as table:
            names = set(table.schema_arrow.names)
            missing = [c for c in columns if c not in names]
            data = None if missing else table.read(columns=columns)
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({_short(exc)})")
        return None
    if data is None:
        col.problem(path, f"missing columns {missing}")
        return None
    return {c: data.column(c).to_numpy() for c in columns}


def _read_episodes(shard: _Shard, col: _Collector) -> list[dict[str, Any]] | None:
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


def _check_sidecar(shard: _Shard, sidecar: dict, episodes: list[dict] | None, col: _Collector,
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


# ---------------------------------------------------------------------- frames
@dataclass(frozen=True)
class _Rule:
    """A value-range rule on one element of a feature (index None: the whole feature)."""

    label: str
    index: int | None
    bad: Callable[[np.ndarray], np.ndarray]
    expected: str


def _interval(lo: float, hi: float, tol: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda v: (v < lo - tol) | (v > hi + tol)


def _value_rules(shard: _Shard) -> dict[str, list[_Rule]]:
    """Physical ranges of the contract: what a correct recorder can produce, nothing looser."""
    rules: dict[str, list[_Rule]] = {"observation.affordances": []}
    for i, aff in enumerate(AFFORDANCES):
        if aff.name in CATEGORICAL_NAMES:
            rule = _Rule(aff.name, i, lambda v: (v != 0.0) & (v != 1.0), "{0, 1}")
        elif aff.name == "lateral_distance":
            rule = _Rule(aff.name, i, lambda v: np.abs(v) >= LATERAL_LIMIT, f"|x| < {LATERAL_LIMIT:g} m")
        elif aff.name == "relative_angle":
            rule = _Rule(aff.name, i, _interval(-math.pi, math.pi, ANGLE_TOL), "[-pi, pi]")
        elif not aff.symmetric:
            rule = _Rule(aff.name, i, _interval(0.0, aff.scale, DISTANCE_TOL), f"[0, {aff.scale:g}] {aff.unit}")
        else:
            continue
        rules["observation.affordances"].append(rule)
    rules["action"] = [_Rule(name, i, _interval(-1.0, 1.0, UNIT_TOL), "[-1, 1]")
                       for i, name in enumerate(("steer", "long"))]
    rules["observation.route"] = [_Rule("command", 2, lambda v: ~np.isin(v, list(ROAD_OPTIONS)),
                                        f"a RoadOption code {sorted(ROAD_OPTIONS)}")]
    rules["observation.lidar.range"] = [_Rule("range", None, _interval(0.0, shard.lidar_max_range, RANGE_TOL),
                                              f"[0, {shard.lidar_max_range:g}] m (0 = no return)")]
    if shard.total_tasks is not None:
        rules["task_index"] = [_Rule("task_index", None, _interval(0, shard.total_tasks - 1, 0),
                                     f"[0, {shard.total_tasks - 1}] (total_tasks)")]
    return rules


def _column_values(array: pa.Array, shape: list[int], dtype: str) -> np.ndarray:
    """A (rows, *shape) numpy view of a column; ValueError says how it deviates from (shape, dtype)."""
    rows = len(array)
    if isinstance(array, pa.ExtensionArray):
        array = array.storage
    depth = 0
    while pa.types.is_list(array.type) or pa.types.is_fixed_size_list(array.type) or pa.types.is_large_list(
            array.type):
        if array.null_count:
            raise ValueError(f"{array.null_count} null value(s)")
        if depth >= len(shape):
            raise ValueError(f"nested deeper than shape {shape}")
        lengths = pc.list_value_length(array).to_numpy(zero_copy_only=False)
        wrong = np.flatnonzero(lengths != shape[depth])
        if len(wrong):
            raise ValueError(f"dimension {depth} has length {lengths[wrong[0]]} at row {wrong[0]}, expected shape "
                             f"{shape}")
        array = array.flatten()
        depth += 1
    if depth != len(shape) and not (depth == 0 and shape == [1]):
        raise ValueError(f"arrow type has {depth} list level(s), expected shape {shape}")
    if array.type != ARROW_DTYPES.get(dtype):
        raise ValueError(f"values are {array.type}, expected {dtype}")
    if array.null_count:
        raise ValueError(f"{array.null_count} null value(s)")
    values = array.to_numpy(zero_copy_only=False)
    return values.reshape(rows) if depth == 0 else values.reshape(rows, *shape)


class _Tally:
    """Counts bad values per (column, element, kind) over batches, keeping the first offender."""

    def __init__(self) -> None:
        self.entries: dict[tuple[str, str, str], list[Any]] = {}

    def add(self, key: tuple[str, str, str], mask: np.ndarray, values: np.ndarray, row0: int) -> None:
        flat = mask.reshape(len(mask), -1).any(axis=1) if mask.ndim > 1 else mask
        rows = np.flatnonzero(flat)
        if not len(rows):
            return
        entry = self.entries.setdefault(key, [0, None, None])
        entry[0] += int(mask.sum())
        if entry[1] is None:
            first = rows[0]
            sample = values[first][mask[first]] if mask.ndim > 1 else values[first]
            entry[1], entry[2] = row0 + int(first), float(np.ravel(sample)[0])


def _data_files(shard: _Shard, episodes: list[dict] | None, col: _Collector) -> list[Path]:
    """Data files referenced by meta/episodes (reported when missing) plus any unreferenced ones on disk."""
    root = shard.root
    referenced: set[Path] = set()
    for r in episodes or []:
        try:
            referenced.add(root / shard.info["data_path"].format(chunk_index=r["data/chunk_index"],
                                                                 file_index=r["data/file_index"]))
        except (KeyError, IndexError, ValueError):
            col.problem(root / INFO, f"data_path {shard.info['data_path']!r} is not a chunk/file template")
            return []
    on_disk = set(root.glob(DATA_GLOB))
    for path in sorted(referenced - on_disk):
        col.problem(path, "missing data file (referenced by meta/episodes)")
    if episodes is not None:
        for path in sorted(on_disk - referenced):
            col.problem(path, "data file not referenced by any episode in meta/episodes")
    if not on_disk:
        col.problem(root / "data", f"no data files (expected {DATA_GLOB})")
    return sorted(on_disk & referenced) if episodes is not None else sorted(on_disk)


def _check_data(shard: _Shard, episodes: list[dict] | None, col: _Collector) -> np.ndarray | None:
    """Readability, types/shapes, NaN/inf, ranges and per-episode indices of every data parquet file.

    Returns the affordance column of all frames (for the class balance), or None when some file
    could not be read completely (then the totals are not checked either: the read problem says why).
    """
    files = _data_files(shard, episodes, col)
    rules = _value_rules(shard)
    numeric = {k: f for k, f in shard.features.items() if f.get("dtype") != "video"}
    all_ok = True
    rows_total = 0
    affordances: list[np.ndarray] = []
    for path in files:
        result = _check_data_file(path, shard, numeric, rules, episodes, col)
        if result is None:
            all_ok = False
            continue
        rows_total += result[0]
        if result[1] is not None:
            affordances.append(result[1])
        else:
            all_ok = False
    if not all_ok or not files or episodes is None:
        return None
    if rows_total != shard.info["total_frames"]:
        col.problem(shard.root / "data", f"data parquet files hold {rows_total} rows, expected total_frames = "
                                         f"{shard.info['total_frames']} (from {shard.root / INFO})")
        return None  # a class balance over the wrong frames would only repeat this problem
    return np.concatenate(affordances) if affordances else None


def _batches(path: Path, columns: list[str]) -> Iterator[pa.RecordBatch]:
    with pq.ParquetFile(path) as parquet:
        yield from parquet.iter_batches(batch_size=BATCH_ROWS, columns=columns)


def _check_data_file(path: Path, shard: _Shard, numeric: dict[str, dict], rules: dict[str, list[_Rule]],
                     episodes: list[dict] | None, col: _Collector) -> tuple[int, np.ndarray | None] | None:
    """(rows, affordances or None) of one data file; None if the file is unreadable."""
    try:
        schema_names = set(pq.read_schema(path).names)
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({_short(exc)})")
        return None
    missing = [k for k in numeric if k not in schema_names]
    if missing:
        col.problem(path, f"missing columns {missing} (expected every non-video feature)")
    columns = [k for k in numeric if k in schema_names]
    broken: set[str] = set()
    tally = _Tally()
    keep: dict[str, list[np.ndarray]] = {k: [] for k in (*DEFAULT_FEATURES, "observation.affordances")}
    rows = 0
    try:
        for batch in _batches(path, columns):
            for name in columns:
                if name in broken:
                    continue
                feature = numeric[name]
                try:
                    values = _column_values(batch.column(name), list(feature.get("shape") or [1]),
                                            str(feature.get("dtype")))
                except (ValueError, pa.ArrowException) as exc:
                    col.problem(path, f"column {name!r}: {exc} (expected {feature.get('dtype')} of shape "
                                      f"{feature.get('shape')})")
                    broken.add(name)
                    continue
                if name in keep:
                    keep[name].append(values)
                _tally_values(name, feature, values, rules.get(name, []), tally, rows)
            rows += batch.num_rows
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file after {rows} rows ({_short(exc)})")
        return None
    for (name, label, kind), (count, row, value) in tally.entries.items():
        element = f" [{label}]" if label != name else ""
        if kind == "nonfinite":
            col.problem(path, f"column {name!r}{element}: {count} NaN/inf value(s) (first at row {row}), expected "
                              "finite numbers")
        else:
            col.problem(path, f"column {name!r}{element}: {count} value(s) out of range (first at row {row}: "
                              f"{value:g}), expected {kind}")
    merged = {k: np.concatenate(v) for k, v in keep.items() if v and k not in broken}
    if episodes is not None and all(k in merged for k in ("timestamp", "frame_index", "episode_index", "index")):
        _check_episode_rows(path, shard, merged, episodes, col)
    return rows, merged.get("observation.affordances")


def _tally_values(name: str, feature: dict, values: np.ndarray, rules: list[_Rule], tally: _Tally,
                  row0: int) -> None:
    names = feature.get("names")
    per_element = values.ndim == 2 and isinstance(names, list) and len(names) == values.shape[1]
    if np.issubdtype(values.dtype, np.floating):
        finite = np.isfinite(values)
        if per_element:
            for i, label in enumerate(names):
                tally.add((name, str(label), "nonfinite"), ~finite[:, i], values[:, i], row0)
        else:
            tally.add((name, name, "nonfinite"), ~finite, values, row0)
    else:
        finite = np.ones(values.shape, bool)
    for rule in rules:
        v = values if rule.index is None else values[:, rule.index]
        ok = finite if rule.index is None else finite[:, rule.index]
        with np.errstate(invalid="ignore"):
            mask = rule.bad(v) & ok
        tally.add((name, rule.label if rule.index is not None else name, rule.expected), mask, v, row0)


def _check_episode_rows(path: Path, shard: _Shard, data: dict[str, np.ndarray], episodes: list[dict],
                        col: _Collector) -> None:
    """Frames of each episode in this file: count == length, contiguous frame_index/index, timestamps."""
    ep_col = data["episode_index"]
    assigned = []
    for r in episodes:
        try:
            target = shard.root / shard.info["data_path"].format(chunk_index=r["data/chunk_index"],
                                                                 file_index=r["data/file_index"])
        except (KeyError, IndexError, ValueError):
            return
        if target != path:
            continue
        e, length = r["episode_index"], r["length"]
        assigned.append(e)
        mask = ep_col == e
        count = int(mask.sum())
        if count != length:
            col.problem(path, f"episode {e} has {count} rows, expected its length {length} (from meta/episodes)")
            continue
        frame_index = data["frame_index"][mask]
        wrong = np.flatnonzero(frame_index != np.arange(length))
        if len(wrong):
            col.problem(path, f"episode {e}: frame_index not contiguous (row {wrong[0]} of the episode has "
                              f"{frame_index[wrong[0]]}, expected {wrong[0]})")
            continue
        index = data["index"][mask]
        wrong = np.flatnonzero(index != r["dataset_from_index"] + np.arange(length))
        if len(wrong):
            col.problem(path, f"episode {e}: index {index[wrong[0]]} at frame {wrong[0]}, expected "
                              f"{r['dataset_from_index'] + wrong[0]} (dataset_from_index + frame_index)")
        timestamp = data["timestamp"][mask].astype(np.float64)
        error = np.abs(timestamp - frame_index / shard.fps)
        error = np.where(np.isfinite(error), error, np.inf)
        if len(error) and error.max() > TIMESTAMP_TOL:
            k = int(np.argmax(error))
            col.problem(path, f"episode {e}: timestamp {timestamp[k]:.6f} at frame {k}, expected frame_index / fps "
                              f"= {k / shard.fps:.6f} (within {TIMESTAMP_TOL:g} s)")
    stray = sorted(set(np.unique(ep_col).tolist()) - set(assigned))
    if stray:
        col.problem(path, f"rows of episode(s) {stray[:10]} that meta/episodes does not place in this file")


# ---------------------------------------------------------------------- videos
@dataclass
class _Video:
    times: list[float]
    width: int
    height: int


def _decode_times(path: Path) -> _Video:
    """Presentation times of every decoded frame (decoding, not just demuxing: a corrupt packet must fail here)."""
    with av.open(str(path)) as container:
        if not container.streams.video:
            raise ValueError("no video stream")
        stream = container.streams.video[0]
        stream.thread_type = "AUTO"
        times: list[float] = []
        width = height = 0
        for frame in container.decode(stream):
            if frame.time is None:
                raise ValueError(f"frame {len(times)} has no timestamp")
            if not times:
                width, height = frame.width, frame.height
            times.append(float(frame.time))
    return _Video(times, width, height)


def _check_videos(shard: _Shard, episodes: list[dict], col: _Collector) -> None:
    """Each episode's segment [from_timestamp, to_timestamp) of each camera decodes to exactly `length` frames."""
    root, half = shard.root, 0.5 / shard.fps
    for key in shard.video_keys:
        shape = shard.features[key].get("shape") or []
        decoded: dict[Path, _Video | None] = {}
        for r in episodes:
            prefix = f"videos/{key}/"
            try:
                path = root / shard.info["video_path"].format(video_key=key, chunk_index=r[prefix + "chunk_index"],
                                                              file_index=r[prefix + "file_index"])
            except (KeyError, IndexError, ValueError):
                col.problem(root / INFO, f"video_path {shard.info['video_path']!r} is not a video_key/chunk/file "
                                         "template")
                return
            if path not in decoded:
                decoded[path] = None
                if not path.is_file():
                    col.problem(path, f"missing video file for camera {key!r} (referenced by meta/episodes)")
                    continue
                try:
                    video = _decode_times(path)
                except (av.FFmpegError, OSError, ValueError) as exc:
                    col.problem(path, f"video cannot be decoded ({_short(exc)})")
                    continue
                decoded[path] = video
                if len(shape) == 3 and video.times and (video.height, video.width) != (shape[0], shape[1]):
                    col.problem(path, f"frames are {video.height}x{video.width}, expected {shape[0]}x{shape[1]} "
                                      f"(feature {key!r})")
            video = decoded[path]
            if video is None:
                continue
            start, stop = r[prefix + "from_timestamp"], r[prefix + "to_timestamp"]
            times = np.asarray(video.times)
            count = int(np.sum((times >= start - half) & (times < stop - half)))
            if count != r["length"]:
                col.problem(path, f"episode {r['episode_index']} segment [{start:g}, {stop:g}) s decodes to {count} "
                                  f"frames, expected its length {r['length']} (at {shard.fps} fps)")


# ---------------------------------------------------------------------- helpers
def _read_affordances(root: Path) -> list[np.ndarray]:
    """Affordance column of every data file of a shard (for dataset_info's class balance)."""
    out = []
    for path in sorted(root.glob(DATA_GLOB)):
        table = pq.read_table(path, columns=["observation.affordances"])
        out.append(_column_values(table.column("observation.affordances").combine_chunks(),
                                  [len(AFFORDANCE_NAMES)], "float32"))
    return out


def _disk_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def _short(exc: BaseException) -> str:
    text = re.sub(r"\s+", " ", str(exc)).strip()
    text = text[:200] + "..." if len(text) > 200 else text
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


__all__ = ["ValidationReport", "class_balance", "dataset_info", "format_info", "validate", "validate_report"]
