"""``mtarl-data info``: a summary of a generation or one shard (frames, episodes, towns, class balance, size)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from data_engine.affordances import AFFORDANCE_NAMES
from data_engine.dataset.columns import class_balance, read_affordances
from data_engine.dataset.schema import (
    INFO,
    PARTIAL_SUFFIX,
    SIDECAR,
    is_dataset_root,
    is_generation,
    list_shards,
    read_json,
    shard_complete,
)

MIB = 1024 * 1024


def dataset_info(path: Path) -> dict[str, Any]:
    """Summary of a generation dir or one shard (frames, episodes, towns, class balance, sensors, size).

    Class balance is recomputed from the parquet affordance column rather than copied from the
    sidecars, so it describes the frames that are actually on disk. Meant for datasets that pass
    :func:`validate`: an unreadable file raises instead of being reported. In a generation dir only
    finished shards count (``unfinished_shards`` lists the ``.partial`` ones).
    """
    path = Path(path)
    if is_generation(path):
        kind = "generation"
        roots = [p for p in list_shards(path) if shard_complete(p)]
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
        info = read_json(root / INFO)
        frames += int(info.get("total_frames", 0))
        episodes += int(info.get("total_episodes", 0))
        fps.add(int(info["fps"]))
        for key, feature in info.get("features", {}).items():
            if feature.get("dtype") == "video":
                cameras[key.removeprefix("observation.images.")] = list(feature["shape"])
            elif key == "observation.lidar.range":
                lidar.add(tuple(feature["shape"]))
        if (root / SIDECAR).is_file():
            side = read_json(root / SIDECAR)
            towns.update(side.get("towns", []))
            densities.update(int(d) for d in side.get("densities", []))
        affordances.append(read_affordances(root))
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


def _disk_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())
