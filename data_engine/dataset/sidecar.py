"""What the shard sidecars (``meta/mtarl.json``) must agree on when shards are combined.

A dataset is one sensor rig: shards whose ``sensors`` (configs, intrinsics, mounts, LiDAR angles)
differ cannot be merged or validated as one generation, and the error names both shards and
the differing fields. Maps are per town, so a merge takes the union of the shards' ``map``
entries (a town described two different ways is an error too).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

MAX_LISTED = 8  # differing fields named in a message


def differing_fields(a: Any, b: Any, prefix: str = "") -> list[str]:
    """Dotted paths (``config.camera.width``, ``lidar.elevations_rad``) where two JSON values differ."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        out: list[str] = []
        for key in sorted(set(a) | set(b), key=str):
            path = f"{prefix}.{key}" if prefix else str(key)
            if key not in a or key not in b:
                out.append(path)
            else:
                out += differing_fields(a[key], b[key], path)
        return out
    return [] if a == b else [prefix or "(value)"]


def _listed(names: list[str]) -> str:
    more = f" and {len(names) - MAX_LISTED} more" if len(names) > MAX_LISTED else ""
    return ", ".join(names[:MAX_LISTED]) + more


def sensor_mismatch(sidecars: Sequence[tuple[Path, Mapping[str, Any]]]) -> str | None:
    """None when every sidecar has the first one's ``sensors``; else a message naming both shards and the fields."""
    if not sidecars:
        return None
    first_root, first = sidecars[0]
    for root, side in sidecars[1:]:
        diff = differing_fields(first.get("sensors"), side.get("sensors"))
        if diff:
            return (f"{first_root} and {root}: sensor configs differ ({_listed(['sensors.' + d for d in diff])}); "
                    "shards of one dataset must share one sensor rig")
    return None


def union_maps(sidecars: Sequence[tuple[Path, Mapping[str, Any]]]) -> dict[str, Any]:
    """The union of the shards' ``map`` entries (town -> summary); ValueError if a town's summary differs."""
    maps: dict[str, Any] = {}
    owner: dict[str, Path] = {}
    for root, side in sidecars:
        for town, summary in (side.get("map") or {}).items():
            if town in maps and maps[town] != summary:
                raise ValueError(f"{owner[town]} and {root}: map {town!r} differs "
                                 f"({_listed(differing_fields(maps[town], summary))})")
            maps.setdefault(town, summary)
            owner.setdefault(town, root)
    return dict(sorted(maps.items()))
