"""JSON as the data engine writes it (one place): strict (no NaN), numpy- and enum-aware, written atomically.

Nothing half-written ever carries a final name: :func:`write_json` writes ``<name>.tmp`` and moves
it over the final path with ``os.replace``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from enum import Enum
from pathlib import Path
from typing import Any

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
