"""Writing the data engine's files: JSON sanitising, atomic JSON writes and ``.partial`` staging (one place each).

Nothing half-written ever carries a final name: a JSON file goes to ``<name>.tmp`` and is moved
over the final path with ``os.replace``; a shard or merged dataset is built in ``<name>.partial``
and renamed when complete, so an interrupted one stays visibly unfinished (``--resume`` redoes it).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
from collections.abc import Iterator, Mapping
from enum import Enum
from pathlib import Path
from typing import Any

from data_engine.dataset.schema import PARTIAL_SUFFIX

TMP_SUFFIX = ".tmp"


def jsonable(value: Any) -> Any:
    """numpy scalars / arrays, enums and tuples as JSON types; NaN / inf as null (they are not valid JSON)."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, Enum):
        return jsonable(value.value)
    if hasattr(value, "tolist") and not isinstance(value, str):  # numpy arrays and scalars
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value: Any, *, compact: bool = False) -> str:
    """Strict JSON text of ``value`` (through :func:`jsonable`): indented, or compact for log messages."""
    if compact:
        return json.dumps(jsonable(value), separators=(",", ":"), allow_nan=False)
    return json.dumps(jsonable(value), indent=2, allow_nan=False)


def write_json(path: Path, value: Any) -> Path:
    """Write ``value`` as indented JSON to ``path`` atomically (a temporary file, then ``os.replace``)."""
    path = Path(path)
    tmp = path.with_name(path.name + TMP_SUFFIX)
    tmp.write_text(dumps(value))
    os.replace(tmp, path)
    return path


def partial_path(final: Path) -> Path:
    """Where ``final`` is built until it is complete."""
    return final.with_name(final.name + PARTIAL_SUFFIX)


@contextlib.contextmanager
def staged_dir(final: Path) -> Iterator[Path]:
    """Build a directory under ``<final>.partial`` (emptied of an earlier attempt first) and rename it to
    ``final`` when the block completes; on an exception the ``.partial`` is left as the marker of an
    unfinished attempt."""
    partial = partial_path(final)
    if partial.exists():
        shutil.rmtree(partial)
    yield partial
    os.replace(partial, final)
