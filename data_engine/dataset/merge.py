"""``mtarl-data merge``: combine the shards of a generation with lerobot's ``aggregate_datasets``."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from data_engine.dataset.card import write_card
from data_engine.dataset.columns import class_balance, read_affordances
from data_engine.dataset.files import staged_dir
from data_engine.dataset.schema import LIDAR_KEY, SIDECAR, find_shards, read_json, repo_id_for
from data_engine.dataset.sidecar import sensor_mismatch, union_maps
from data_engine.jsonio import dumps


def merge_shards(sources: list[Path], out: Path, repo_id: str | None = None) -> Path:
    """Merge shard roots (or generation directories holding shards) into one LeRobot dataset at ``out``."""
    from lerobot.datasets.aggregate import aggregate_datasets

    roots = find_shards(sources)
    if out.exists():
        raise FileExistsError(f"{out}: already exists; choose a new --out for the merged dataset")
    located = [(r / SIDECAR, read_json(r / SIDECAR)) for r in roots]
    mismatch = sensor_mismatch(located)
    if mismatch is not None:
        raise ValueError(mismatch)
    maps = union_maps(located)  # before any work: a conflict is an error
    sidecars = [side for _, side in located]
    repo_id = repo_id or repo_id_for(out.name)
    with staged_dir(out) as partial:
        with _typed_array_parquet(roots[0]):
            # concatenate_data=False: one data file per source file (the pandas concat path breaks on 2-D arrays).
            aggregate_datasets([repo_id_for(r.name) for r in roots], repo_id, roots=roots, aggr_root=partial,
                               concatenate_data=False)
        episodes = []
        for side in sidecars:
            for ep in side.get("episodes", []):
                episodes.append(dict(ep, episode_index=len(episodes), source_shard=side.get("shard")))
        affordances = read_affordances(partial)
        merged = dict(sidecars[0]) if sidecars else {}
        merged.update({"shard": out.name, "merged_from": [r.name for r in roots], "episodes": episodes,
                       "towns": sorted({t for s in sidecars for t in s.get("towns", [])}),
                       "densities": sorted({d for s in sidecars for d in s.get("densities", [])}),
                       "map": maps,
                       "class_balance": class_balance(affordances)})
        (partial / SIDECAR).write_text(dumps(merged))
        write_card(partial, merged, affordances)
    return out


@contextlib.contextmanager
def _typed_array_parquet(root: Path) -> Iterator[None]:
    """Work around lerobot 0.6.1's aggregate for 2-D array features (our LiDAR range image).

    ``aggregate_data`` writes frames through ``pa.Table.from_pandas``, which cannot convert
    pandas object cells holding 2-D numpy arrays ("Did not pass numpy.dtype object"). We
    route those writes through ``datasets`` with the dataset's own HF features, which
    produces the same Array2D column type lerobot wrote in the first place.
    """
    import datasets
    import pyarrow.parquet as pq
    from lerobot.datasets import aggregate
    from lerobot.datasets.io_utils import write_table_one_row_group_per_episode

    first = next(iter(sorted((root / "data").rglob("*.parquet"))))
    hf_features = datasets.Features.from_arrow_schema(pq.read_schema(first))  # exactly what lerobot wrote
    original = aggregate.to_parquet_one_row_group_per_episode

    def typed(df, path: Path) -> None:
        if LIDAR_KEY not in df.columns:
            return original(df, path)
        features = datasets.Features({c: hf_features[c] for c in df.columns if c in hf_features})
        columns = {}
        for c in df.columns:
            cells = df[c].tolist()
            if c == LIDAR_KEY:
                cells = np.stack([np.stack(list(cell)).astype(np.float32) for cell in cells])
            elif cells and isinstance(cells[0], np.ndarray):
                cells = np.stack(cells)
            columns[c] = cells
        table = datasets.Dataset.from_dict(columns, features=features).data.table
        write_table_one_row_group_per_episode(table, path)
        return None

    aggregate.to_parquet_one_row_group_per_episode = typed
    try:
        yield
    finally:
        aggregate.to_parquet_one_row_group_per_episode = original
