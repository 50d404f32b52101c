"""``mtarl-data validate``: check a generation (or one shard) against the dataset contract.

A generation is only useful for training if every shard is exactly what ``schema`` promises:
LeRobot would load a truncated parquet or a short video lazily and fail (or silently misalign
frames) hours into training, so this module reads everything once up front and reports each
problem with the file it is in and what was expected. It reads parquet with pyarrow and decodes
video with PyAV only (no torchcodec, no LeRobot loader), so it also runs where those are broken.

``validate`` returns the problems as strings (empty = valid); ``validate_report`` also returns
the warnings (interrupted ``.partial`` shards, which ``--resume`` redoes and which are not part
of the dataset). The checks live by concern: ``check_generation`` (manifest vs shards),
``check_shard`` -> ``check_meta`` (info.json, tasks, meta/episodes, sidecar), ``check_frames``
(parquet values) and ``check_videos``; ``report`` collects the problems. ``info`` summarises a
valid dataset.
"""

from __future__ import annotations

from pathlib import Path

from data_engine.dataset.check_generation import check_generation
from data_engine.dataset.check_shard import check_shard
from data_engine.dataset.report import Collector, ProblemLimit, ValidationReport
from data_engine.dataset.schema import INFO, MANIFEST, is_dataset_root, is_generation


def validate(path: Path, max_problems: int = 20) -> list[str]:
    """Problems of a generation dir or a single shard root (empty list = valid); stops after max_problems."""
    return validate_report(path, max_problems).problems


def validate_report(path: Path, max_problems: int = 20) -> ValidationReport:
    """Like :func:`validate`, also returning warnings (unfinished ``.partial`` shards) and whether it stopped early."""
    if max_problems < 1:
        raise ValueError(f"max_problems must be >= 1, got {max_problems}")
    path = Path(path)
    col = Collector(max_problems)
    try:
        if not path.exists():
            col.problem(path, "does not exist")
        elif is_generation(path):
            check_generation(path, col)
        elif is_dataset_root(path):
            check_shard(path, col)
        else:
            col.problem(path, f"neither a generation directory (no {MANIFEST}, no shard-WWW-IIII dirs) nor a "
                              f"LeRobot dataset root (no {INFO})")
    except ProblemLimit:
        pass
    return col.report


__all__ = ["ValidationReport", "validate", "validate_report"]
