"""Episode records on disk: per-episode JSON files, ``episodes.csv`` and ``eval_info.json``.

Every finished episode is one file ``DIR/episodes/<key>.json`` (``{"record": {...}, "trajectory":
{...}}``) written to a temporary name and moved into place with ``os.replace``, so a killed run
leaves only complete records and ``--resume`` knows exactly what is done. ``episodes.csv`` and
``eval_info.json`` are derived from those files, in the grid's order.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from evaluation.metrics import INFRACTION_KINDS, TABLE_METRICS, aggregate, mean_std, repeat_metrics

EPISODES_DIR = "episodes"
# Column order of episodes.csv. The contract columns come first; wall-time columns (wall_*) are the
# only ones allowed to differ between two runs with the same arguments.
COLUMNS: tuple[str, ...] = (
    "town", "route_id", "density", "repeat", "seed", "agent", "termination", "distance_m", "route_completion",
    "avg_speed_kmh", "collision_speed_kmh",
    "observation", "checkpoint_sha256", "perception_sha256", "route_sha256", "route_length_m", "truncated",
    "max_speed_kmh", "collision_actor", "collision_impact_kmh",
    *(f"n_{k}" for k in INFRACTION_KINDS),
    "violations", "driving_score", "steps", "sim_seconds", "time_cap_steps", "safety_overrides", "git_sha",
    "wall_seconds", "wall_steps_per_s",
)
WALL_COLUMNS = tuple(c for c in COLUMNS if c.startswith("wall_"))
INT_COLUMNS = frozenset({"density", "repeat", "seed", "steps", "time_cap_steps", "violations", "safety_overrides",
                         *(f"n_{k}" for k in INFRACTION_KINDS)})
FLOAT_COLUMNS = frozenset({"distance_m", "route_completion", "avg_speed_kmh", "collision_speed_kmh",
                           "route_length_m", "max_speed_kmh", "collision_impact_kmh", "driving_score",
                           "sim_seconds", "wall_seconds", "wall_steps_per_s"})


def episode_filename(key: str) -> str:
    """File name of an episode key ``town/route_id/density/repeat`` (path-safe)."""
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in key.replace("/", "__"))
    return f"{safe}.json"


def write_json_atomic(path: Path, payload: Any) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(_jsonable(payload), indent=1, allow_nan=False) + "\n")
    os.replace(tmp, path)
    return path


def write_text_atomic(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


def write_episode(out_dir: Path, key: str, record: Mapping[str, Any], trajectory: Mapping[str, Any]) -> Path:
    return write_json_atomic(out_dir / EPISODES_DIR / episode_filename(key),
                             {"key": key, "record": dict(record), "trajectory": dict(trajectory)})


def read_episode(out_dir: Path, key: str) -> dict[str, Any] | None:
    """The stored episode of ``key``, or None when absent or unreadable (then it is rerun)."""
    path = out_dir / EPISODES_DIR / episode_filename(key)
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if not isinstance(data, dict) or data.get("key") != key or "record" not in data:
        return None
    return data


def read_all_episodes(out_dir: Path) -> list[dict[str, Any]]:
    """All episode files of a directory (any order; callers sort)."""
    folder = out_dir / EPISODES_DIR
    found = []
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ValueError(f"{path}: unreadable episode record ({exc})") from exc
        if not isinstance(data, dict) or "key" not in data or "record" not in data:
            raise ValueError(f"{path}: not an episode record (missing 'key' / 'record')")
        found.append(data)
    return found


def csv_text(records: Sequence[Mapping[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(COLUMNS), extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for rec in records:
        writer.writerow({k: _csv_value(rec.get(k)) for k in COLUMNS})
    return buf.getvalue()


def read_csv(path: Path) -> list[dict[str, Any]]:
    """episodes.csv back as typed records."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for row in rows:
        rec: dict[str, Any] = {}
        for key, value in row.items():
            if key in INT_COLUMNS:
                rec[key] = int(value)
            elif key in FLOAT_COLUMNS:
                rec[key] = float(value) if value != "" else math.nan
            elif key == "truncated":
                rec[key] = value == "True"
            else:
                rec[key] = value
        out.append(rec)
    return out


def eval_info(records: Sequence[Mapping[str, Any]], provenance: Mapping[str, Any]) -> dict[str, Any]:
    """LeRobot-style ``eval_info.json``: ``per_episode``, ``aggregated[town][density]`` and ``overall``."""
    agg = aggregate(records)
    overall = {}
    if records:
        # Overall: the table metrics per repeat pooled over towns and densities, then mean/std over repeats.
        by_repeat: dict[int, list[Mapping[str, Any]]] = {}
        for r in records:
            by_repeat.setdefault(int(r["repeat"]), []).append(r)
        per = [repeat_metrics(by_repeat[k]) for k in sorted(by_repeat)]
        overall = {name: mean_std([m[name] for m in per]) for name in (*TABLE_METRICS, "CS0", "DS")}
        overall["episodes"] = len(records)
    return {"per_episode": [dict(r) for r in records], "aggregated": agg, "overall": overall,
            "provenance": dict(provenance)}


def _csv_value(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(round(value, 6))
    return value


def _jsonable(value: Any) -> Any:
    """NaN / inf -> None (strict JSON), tuples -> lists, numpy scalars -> Python."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def sort_records(records: Iterable[Mapping[str, Any]], order: Mapping[str, int]) -> list[dict[str, Any]]:
    """Records in grid order (``order``: episode key -> grid index)."""
    return [dict(r) for r in sorted(records, key=lambda r: order[record_key(r)])]


def record_key(record: Mapping[str, Any]) -> str:
    return f"{record['town']}/{record['route_id']}/{int(record['density'])}/{int(record['repeat'])}"
