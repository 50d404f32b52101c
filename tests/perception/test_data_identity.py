"""Regression tests: the preprocessing cache is keyed by content, the split by the global episode identity."""

import shutil

import numpy as np
import pytest

from data_engine.dataset.generate import generate, tiny_config
from perception.config import BEVConfig, ModelConfig
from perception.data import AffordanceDataset, find_shards, preprocess_shard
from perception.episodes import shard_episodes, shard_fingerprint
from perception.train import TrainConfig, build_datasets

TINY = {"image_height": 32, "image_width": 128, "bev": BEVConfig(size=64, target_radius_px=2), "img_anchors": (1, 4),
        "lidar_anchors": (2, 2)}


def _generate(out, seed: int, episodes: int = 2, per_shard: int = 2, frames: int = 6):
    generate(tiny_config(str(out), towns=("procedural:1",), episodes=episodes, frames_per_episode=frames,
                         vehicles=(3,), episodes_per_shard=per_shard, seed=seed))
    return out


@pytest.fixture(scope="module")
def six(tmp_path_factory):
    """The same 6 episodes (seed 7) stored in one shard and in three shards."""
    root = tmp_path_factory.mktemp("six")
    return _generate(root / "one", 7, episodes=6, per_shard=6, frames=3), \
        _generate(root / "three", 7, episodes=6, per_shard=2, frames=3)


def test_regenerated_dataset_at_the_same_path_is_preprocessed_again(tmp_path):
    cfg = ModelConfig.from_preset("cpu", **TINY)
    data = _generate(tmp_path / "gen", seed=1)
    first = AffordanceDataset(find_shards([data]), cfg, cache_dir=tmp_path / "cache").targets()
    shutil.rmtree(data)
    _generate(tmp_path / "gen", seed=2)  # same path, same shard names and frame counts, other episodes
    roots = find_shards([data])
    again = AffordanceDataset(roots, cfg, cache_dir=tmp_path / "cache").targets()
    fresh = preprocess_shard(roots[0], cfg)["targets"]
    assert not np.array_equal(first, fresh)  # the two generations differ ...
    assert np.array_equal(again, fresh)  # ... and the cache serves the new one, not stale tensors


def test_a_copy_shares_the_cache_entry_and_a_new_preprocessing_config_does_not(six, tmp_path, monkeypatch):
    import perception.data as data_module

    one, _ = six
    cfg = ModelConfig.from_preset("cpu", **TINY)
    AffordanceDataset(find_shards([one]), cfg, cache_dir=tmp_path / "cache")
    copy = shutil.copytree(one, tmp_path / "copy")
    assert shard_fingerprint(find_shards([copy])[0])["sha256"] == shard_fingerprint(find_shards([one])[0])["sha256"]
    original = data_module.preprocess_shard
    monkeypatch.setattr(data_module, "preprocess_shard", lambda *a, **k: pytest.fail("cache miss for a copy"))
    assert len(AffordanceDataset(find_shards([copy]), cfg, cache_dir=tmp_path / "cache")) == 18
    calls = []
    monkeypatch.setattr(data_module, "preprocess_shard", lambda *a, **k: calls.append(1) or original(*a, **k))
    wider = ModelConfig.from_preset("cpu", **(TINY | {"signal_view_height": 32}))
    ds = AffordanceDataset(find_shards([copy]), wider, cache_dir=tmp_path / "cache")
    assert calls == [1] and tuple(ds[0]["image"].shape) == (3, 64, 128)


def test_episode_identity_does_not_depend_on_the_storage_layout(six):
    one, three = six
    ids_one = [e.episode_id for r in find_shards([one]) for e in shard_episodes(r)]
    ids_three = [e.episode_id for r in find_shards([three]) for e in shard_episodes(r)]
    assert len(set(ids_one)) == 6 and sorted(ids_one) == sorted(ids_three)
    assert all(i.startswith("procedural:1/v3/s") for i in ids_one)


def _val_targets(data, seed: int) -> np.ndarray:
    cfg = TrainConfig(data=(str(data),), out="unused", train_towns=("procedural:1",), val_fraction=0.5, seed=seed,
                      model_overrides=TINY)
    _, val = build_datasets(cfg, cfg.model_config())
    targets = val.targets()
    return targets[np.lexsort(targets.T[::-1])]


def test_validation_split_ignores_the_seed_and_the_shard_layout(six):
    one, three = six
    reference = _val_targets(one, seed=0)
    assert 0 < len(reference) < 18  # some but not all of the 6 episodes (3 frames each) are validation
    assert np.array_equal(_val_targets(one, seed=1), reference)  # --seed seeds the model, not the split
    # The same episodes in other shards (other shard-local names) are split the same way.
    assert np.array_equal(_val_targets(three, seed=0), reference)


def test_frame_table_marks_the_recorded_lane_change_frames_and_old_data_has_no_column(tmp_path):
    import json

    from data_engine.dataset.schema import SIDECAR

    cfg = ModelConfig.from_preset("cpu", **TINY)
    data = _generate(tmp_path / "gen", seed=3, episodes=2, per_shard=2, frames=4)
    [root] = find_shards([data])
    side = json.loads((root / SIDECAR).read_text())
    assert [len(e["lane_change_frames"]) <= 4 for e in side["episodes"]] == [True, True]
    side["episodes"][0]["lane_change_frames"] = [1, 2]  # as if the ego was inside a blend at frames 1 and 2
    side["episodes"][1]["lane_change_frames"] = []
    (root / SIDECAR).write_text(json.dumps(side))
    table = AffordanceDataset([root], cfg, cache_dir=tmp_path / "cache").frame_table()
    expected = [(ep == table["episode_id"][0]) and f in (1, 2)
                for ep, f in zip(table["episode_id"], table["frame_index"], strict=True)]
    assert table["lane_change"].tolist() == expected and sum(expected) == 2
    for episode in side["episodes"]:
        del episode["lane_change_frames"]  # data written before the field
    (root / SIDECAR).write_text(json.dumps(side))
    assert "lane_change" not in AffordanceDataset([root], cfg, cache_dir=tmp_path / "cache").frame_table()
