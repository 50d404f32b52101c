"""Reading columns of a shard's data parquet files, and the class balance of its affordances (one place each)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from data_engine.affordances import AFFORDANCE_NAMES
from data_engine.dataset.schema import DATA_GLOB

BALANCE_NAMES = ("red_light", "stop_sign", "hazard_stop")
ARROW_DTYPES: dict[str, pa.DataType] = {"float32": pa.float32(), "float64": pa.float64(), "int64": pa.int64(),
                                        "int32": pa.int32(), "bool": pa.bool_()}


def column_values(array: pa.Array, shape: list[int], dtype: str) -> np.ndarray:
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


def read_affordances(root: Path) -> np.ndarray:
    """The ``observation.affordances`` column of every data file of a shard root, ``(frames, 9)`` float32."""
    parts = []
    for path in sorted(root.glob(DATA_GLOB)):
        table = pq.read_table(path, columns=["observation.affordances"])
        parts.append(column_values(table.column("observation.affordances").combine_chunks(),
                                   [len(AFFORDANCE_NAMES)], "float32"))
    return np.concatenate(parts) if parts else np.zeros((0, len(AFFORDANCE_NAMES)), np.float32)


def class_balance(affordances: np.ndarray) -> dict[str, dict[str, float | int]]:
    """Positives / negatives / positive fraction of the categorical affordances (same format as the sidecar)."""
    out: dict[str, dict[str, float | int]] = {}
    for name in BALANCE_NAMES:
        column = np.asarray(affordances)[:, AFFORDANCE_NAMES.index(name)] > 0.5 if len(affordances) else np.zeros(
            0, bool)
        out[name] = {"positive": int(column.sum()), "negative": int((~column).sum()),
                     "positive_fraction": round(float(column.mean()), 4) if len(column) else 0.0}
    return out
