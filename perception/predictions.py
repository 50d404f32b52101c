"""``predictions.parquet``: the per-frame truths and predictions of a benchmark (CONTRACTS.md).

One row per benchmarked frame, what the policy's perception error model is fitted from:

=====================  ========  =====================================================================
column                 type      meaning
=====================  ========  =====================================================================
episode_id             string    global episode identity (``perception.episodes``)
frame_index            int64     order of the frame within its episode (0, 1, ...; 2 Hz by default)
town                   string    the episode's town
true.<name>            float64   the 9 affordances as recorded, physical units (m, rad; categorical 0/1)
pred.<name>            float64   the network's prediction, physical units (categorical: argmax 0/1)
prob.<name>            float64   positive-class softmax probability of the 3 categorical heads
speed                  float64   ego speed in m/s (``observation.state``)
fps                    float64   recorded frames per second of the episode (frame_index rate; 2 Hz by default)
vehicles               int64     background vehicles of the episode (20 / 40 / 60)
light_state            string    none / green / yellow / red / red_or_yellow (``perception.breakdown``)
weather.<field>        float64   the episode's weather: ambient, diffuse, noise_std, sun_elevation_deg
lane_change            bool      inside a lane-change blend of the route (data recorded since 2026-12-25 only)
=====================  ========  =====================================================================

Predicted distances are denormalised but not clipped (a head overshooting D shows as > 30 m).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from data_engine.affordances import AFFORDANCE_NAMES, AFFORDANCES, CATEGORICAL_NAMES

PREDICTIONS_FILE = "predictions.parquet"
REQUIRED_COLUMNS: tuple[str, ...] = ("episode_id", "frame_index", "town", *(f"true.{n}" for n in AFFORDANCE_NAMES),
                                     *(f"pred.{n}" for n in AFFORDANCE_NAMES),
                                     *(f"prob.{n}" for n in CATEGORICAL_NAMES), "speed")


def physical_predictions(pred_normalised: np.ndarray) -> np.ndarray:
    """(N, 9) network output (normalised regressions, 0/1 classes) -> physical units, unclipped."""
    pred = np.asarray(pred_normalised, dtype=np.float64)
    out = np.empty_like(pred)
    for k, field in enumerate(AFFORDANCES):
        out[:, k] = field.scale * pred[:, k] if field.kind == "regression" else np.rint(pred[:, k])
    return out


def predictions_table(frames: Mapping[str, np.ndarray], true: np.ndarray, pred: np.ndarray, prob: np.ndarray):
    """A pyarrow Table in the layout of the module docstring. ``frames``: ``AffordanceDataset.frame_table()``
    (+ ``light_state``); ``true`` / ``pred``: (N, 9) physical; ``prob``: (N, 3) in ``CATEGORICAL_NAMES`` order."""
    import pyarrow as pa

    n = len(frames["episode_id"])
    if true.shape != (n, len(AFFORDANCE_NAMES)) or pred.shape != true.shape or \
            prob.shape != (n, len(CATEGORICAL_NAMES)):
        raise ValueError(f"predictions_table: shapes {true.shape}, {pred.shape}, {prob.shape} do not match {n} frames")
    columns: dict[str, pa.Array] = {
        "episode_id": pa.array(np.asarray(frames["episode_id"]).astype(str), pa.string()),
        "frame_index": pa.array(np.asarray(frames["frame_index"], dtype=np.int64)),
        "town": pa.array(np.asarray(frames["town"]).astype(str), pa.string()),
    }
    for k, name in enumerate(AFFORDANCE_NAMES):
        columns[f"true.{name}"] = pa.array(true[:, k].astype(np.float64))
    for k, name in enumerate(AFFORDANCE_NAMES):
        columns[f"pred.{name}"] = pa.array(pred[:, k].astype(np.float64))
    for k, name in enumerate(CATEGORICAL_NAMES):
        columns[f"prob.{name}"] = pa.array(prob[:, k].astype(np.float64))
    columns["speed"] = pa.array(np.asarray(frames["speed"], dtype=np.float64))
    if "fps" in frames:
        columns["fps"] = pa.array(np.asarray(frames["fps"], dtype=np.float64))
    if "vehicles" in frames:
        columns["vehicles"] = pa.array(np.asarray(frames["vehicles"], dtype=np.int64))
    if "light_state" in frames:
        columns["light_state"] = pa.array(np.asarray(frames["light_state"]).astype(str), pa.string())
    for key in sorted(k for k in frames if k.startswith("weather.")):
        columns[key] = pa.array(np.asarray(frames[key], dtype=np.float64))
    if "lane_change" in frames:
        columns["lane_change"] = pa.array(np.asarray(frames["lane_change"], dtype=bool))
    return pa.table(columns)


def write_predictions(path: Path, table) -> Path:
    """Atomic write (temp file + rename) of :func:`predictions_table`'s result."""
    import pyarrow.parquet as pq

    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path


def read_predictions(path: Path | str):
    """The predictions of a report (directory or file) as a pandas DataFrame; checks the required columns."""
    import pyarrow.parquet as pq

    path = Path(path)
    if path.is_dir():
        path = path / PREDICTIONS_FILE
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no predictions (run mtarl-perception benchmark)")
    frame = pq.read_table(path).to_pandas()
    missing = [c for c in REQUIRED_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"{path}: missing columns {missing}")
    return frame


def affordance_matrices(frame) -> tuple[np.ndarray, np.ndarray]:
    """(true, pred): the (N, 9) float64 affordances of a :func:`read_predictions` frame, in the spec's order."""
    true, pred = (frame[[f"{side}.{n}" for n in AFFORDANCE_NAMES]].to_numpy(dtype=np.float64)
                  for side in ("true", "pred"))
    return true, pred
