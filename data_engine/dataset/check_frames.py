"""Validation of the frames of a shard: every data parquet file, batch by batch.

Readability, types and shapes, NaN / inf, the physical value ranges of the contract and the
per-episode row indices; returns the affordance column for the class-balance comparison.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from data_engine.affordances import AFFORDANCES, CATEGORICAL_NAMES
from data_engine.dataset.check_meta import ShardContext
from data_engine.dataset.columns import column_values
from data_engine.dataset.report import Collector, short_error
from data_engine.dataset.schema import DATA_GLOB, DEFAULT_FEATURES, INFO
from data_engine.sim.planner import RoadOption

TIMESTAMP_TOL = 1e-4  # s; LeRobot's own tolerance for timestamp == frame_index / fps
LATERAL_LIMIT = 10.0  # m; a larger lane offset means the ego left the road or the route is wrong
ANGLE_TOL = 1e-6  # float32(pi) is slightly above math.pi
UNIT_TOL = 1e-6  # actions in [-1, 1]
DISTANCE_TOL = 1e-4  # m; distances are min(x, D) in float32
RANGE_TOL = 1e-3  # m; lidar ranges are quantised to range_resolution
BATCH_ROWS = 1024  # parquet rows per batch: bounds memory for full-size lidar columns
ROAD_OPTIONS = frozenset(int(option) for option in RoadOption)
@dataclass(frozen=True)
class _Rule:
    """A value-range rule on one element of a feature (index None: the whole feature)."""

    label: str
    index: int | None
    bad: Callable[[np.ndarray], np.ndarray]
    expected: str


def _interval(lo: float, hi: float, tol: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda v: (v < lo - tol) | (v > hi + tol)


def _value_rules(shard: ShardContext) -> dict[str, list[_Rule]]:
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


def _data_files(shard: ShardContext, episodes: list[dict] | None, col: Collector) -> list[Path]:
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


def check_data(shard: ShardContext, episodes: list[dict] | None, col: Collector) -> np.ndarray | None:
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


def _check_data_file(path: Path, shard: ShardContext, numeric: dict[str, dict], rules: dict[str, list[_Rule]],
                     episodes: list[dict] | None, col: Collector) -> tuple[int, np.ndarray | None] | None:
    """(rows, affordances or None) of one data file; None if the file is unreadable."""
    try:
        schema_names = set(pq.read_schema(path).names)
    except (pa.ArrowException, OSError, ValueError) as exc:
        col.problem(path, f"unreadable parquet file ({short_error(exc)})")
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
                    values = column_values(batch.column(name), list(feature.get("shape") or [1]),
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
        col.problem(path, f"unreadable parquet file after {rows} rows ({short_error(exc)})")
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


def _check_episode_rows(path: Path, shard: ShardContext, data: dict[str, np.ndarray], episodes: list[dict],
                        col: Collector) -> None:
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
