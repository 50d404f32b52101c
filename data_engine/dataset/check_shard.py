"""Validation of one shard root: metadata (``check_meta``), frames (``check_frames``), videos (``check_videos``).

Also compares the sidecar's class balance with the one recomputed from the frames on disk.
"""

from __future__ import annotations

from pathlib import Path

from data_engine.dataset.check_frames import check_data
from data_engine.dataset.check_meta import check_info, check_sidecar, check_tasks, read_episodes
from data_engine.dataset.check_videos import check_videos
from data_engine.dataset.columns import class_balance
from data_engine.dataset.report import Collector, load_json
from data_engine.dataset.schema import INFO, SIDECAR


def check_shard(root: Path, col: Collector, expected_name: str | None = None) -> None:
    info = load_json(root / INFO, col)
    sidecar = load_json(root / SIDECAR, col) if (root / SIDECAR).exists() else None
    if not (root / SIDECAR).exists():
        col.problem(root / SIDECAR, "missing (expected the mtarl sidecar with episodes and generate_config)")
    if info is None:
        return
    shard = check_info(root, info, sidecar, col)
    if shard is None:
        return
    check_tasks(shard, col)
    episodes = read_episodes(shard, col)
    if sidecar is not None:
        check_sidecar(shard, sidecar, episodes, col, expected_name)
    affordances = check_data(shard, episodes, col)
    if sidecar is not None and affordances is not None and isinstance(sidecar.get("class_balance"), dict):
        computed = class_balance(affordances)
        for name, row in computed.items():
            recorded = sidecar["class_balance"].get(name, {})
            if recorded.get("positive") != row["positive"] or recorded.get("negative") != row["negative"]:
                col.problem(root / SIDECAR, f"class_balance.{name} is {recorded}, expected positive="
                                            f"{row['positive']} negative={row['negative']} (from the data parquet)")
    if episodes is not None:
        check_videos(shard, episodes, col)
