"""``.partial`` staging of dataset directories (one place): a shard or merged dataset is built in
``<name>.partial`` and renamed when complete, so an interrupted one stays visibly unfinished
(``--resume`` redoes it) and nothing half-written ever carries a final name. JSON files go through
``data_engine.jsonio.write_json`` (a temporary file, then ``os.replace``)."""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from data_engine.dataset.schema import PARTIAL_SUFFIX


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
