"""The LeRobot v3.0 dataset contract of the data engine (DESIGN.md "Datasets").

One place defines the feature dict, the per-frame vectors, the shard layout and the sidecar,
so the recorder, ``validate``, ``info``, mcap export and perception's reader agree.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from data_engine.affordances import AFFORDANCE_NAMES
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig

CODEBASE_VERSION = "v3.0"
ROBOT_TYPE = "mtarl_ego"
REPO_PREFIX = "mtarl"
SIDECAR = "meta/mtarl.json"
MANIFEST = "manifest.json"
MANIFEST_FORMAT = "mtarl-generation/1"
INFO = "meta/info.json"
TASKS = "meta/tasks.parquet"
EPISODES_GLOB = "meta/episodes/chunk-*/file-*.parquet"
DATA_GLOB = "data/chunk-*/file-*.parquet"
CARD = "README.md"
PARTIAL_SUFFIX = ".partial"  # a shard that did not finish: never valid, removed by --resume
SHARD_RE = re.compile(r"^shard-(?P<worker>\d{3})-(?P<index>\d{4})$")

STATE_NAMES = ("speed", "yaw_rate", "acceleration", "previous_steer", "previous_long")
POSE_NAMES = ("x", "y", "z", "yaw")
ROUTE_NAMES = ("target_x", "target_y", "command")
ACTION_NAMES = ("steer", "long")
CAMERA_KEYS = tuple(f"observation.images.{name}" for name in CameraConfig().names)
LIDAR_KEY = "observation.lidar.range"
# Columns LeRobot adds to every dataset (name -> dtype), all of shape [1].
DEFAULT_FEATURES: dict[str, str] = {"timestamp": "float32", "frame_index": "int64", "episode_index": "int64",
                                    "index": "int64", "task_index": "int64"}


def shard_name(worker: int, index: int) -> str:
    return f"shard-{worker:03d}-{index:04d}"


def repo_id_for(shard: str) -> str:
    return f"{REPO_PREFIX}/{shard}"


def build_features(camera: CameraConfig, lidar: LidarConfig) -> dict[str, dict[str, Any]]:
    """LeRobot feature dict (dtype / shape / names) for one shard."""
    cam = {"dtype": "video", "shape": [camera.height, camera.width, 3], "names": ["height", "width", "channels"]}
    features: dict[str, dict[str, Any]] = {f"observation.images.{name}": dict(cam) for name in camera.names}
    features[LIDAR_KEY] = {"dtype": "float32", "shape": [lidar.channels, lidar.azimuth_steps],
                           "names": ["channel", "azimuth"]}
    features["observation.state"] = {"dtype": "float32", "shape": [len(STATE_NAMES)], "names": list(STATE_NAMES)}
    features["observation.pose"] = {"dtype": "float32", "shape": [len(POSE_NAMES)], "names": list(POSE_NAMES)}
    features["observation.route"] = {"dtype": "float32", "shape": [len(ROUTE_NAMES)], "names": list(ROUTE_NAMES)}
    features["observation.affordances"] = {"dtype": "float32", "shape": [len(AFFORDANCE_NAMES)],
                                           "names": list(AFFORDANCE_NAMES)}
    features["action"] = {"dtype": "float32", "shape": [len(ACTION_NAMES)], "names": list(ACTION_NAMES)}
    return features


def read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError as exc:
        raise FileNotFoundError(f"{path}: missing") from exc
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc


def list_shards(root: Path) -> list[Path]:
    """Finished shard roots under a generation output directory, sorted by name."""
    return sorted(p for p in root.iterdir() if p.is_dir() and SHARD_RE.match(p.name))


def is_dataset_root(path: Path) -> bool:
    return (path / INFO).is_file()


def shard_complete(path: Path) -> bool:
    """A finished shard: LeRobot's info.json and our sidecar (both written before the rename from .partial)."""
    return (path / SIDECAR).is_file() and (path / INFO).is_file()


def is_generation(path: Path) -> bool:
    if not path.is_dir():
        return False
    if (path / MANIFEST).is_file():
        return True
    return not is_dataset_root(path) and any(
        p.is_dir() and (SHARD_RE.match(p.name) or SHARD_RE.match(p.name.removesuffix(PARTIAL_SUFFIX)))
        for p in path.iterdir())


def find_shards(paths: list[str | Path]) -> list[Path]:
    """Finished shard roots from a list of shard roots and/or generation directories."""
    roots: list[Path] = []
    for raw in paths:
        path = Path(raw)
        if is_dataset_root(path):
            roots.append(path)
        elif path.is_dir():
            found = [p for p in list_shards(path) if shard_complete(p)]
            if not found:
                raise FileNotFoundError(f"{path}: no finished shards (shard-*/meta/mtarl.json) found")
            roots.extend(found)
        else:
            raise FileNotFoundError(f"{path}: not a dataset root or a directory of shards")
    return roots
