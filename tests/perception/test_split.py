"""The split manifest: documented hash, stratified by town, zero-shot towns, read by training and benchmark."""

import hashlib
import json
import random

import pytest

from data_engine.dataset.generate import generate, tiny_config
from perception.cli import main
from perception.config import BEVConfig
from perception.episodes import EpisodeInfo
from perception.split import SplitConfig, assign_subsets, load_split
from perception.train import TrainConfig, build_datasets, train

TINY = {"image_height": 32, "image_width": 128, "bev": BEVConfig(size=64, target_radius_px=2), "img_anchors": (1, 4),
        "lidar_anchors": (2, 2)}


def _episode(town: str, seed: int, recording: str = "a") -> EpisodeInfo:
    key = f"{town}/v20/s{seed}"
    return EpisodeInfo(f"{key}/r{recording}", key, town, 20, seed, 100, "shard", 0)


def _documented_u(key: str) -> float:
    return int.from_bytes(hashlib.sha256(f"mtarl-split/1|{key}".encode()).digest()[:8], "big") / 2**64


def test_split_is_stratified_by_town_and_fixed_by_the_documented_hash():
    episodes = [_episode("town03", s) for s in range(20)] + [_episode("town01", s) for s in range(10)] + \
        [_episode("town02", s) for s in range(3)] + [_episode("procedural:9", s) for s in range(4)]
    config = SplitConfig(val_fraction=0.1, test_fraction=0.1, zero_shot_towns=("procedural:9",))
    subsets = assign_subsets(episodes, config)
    for town, (n_test, n_val, n_train) in {"town03": (2, 2, 16), "town01": (1, 1, 8), "town02": (1, 1, 1)}.items():
        keys = sorted((e.scene_key for e in episodes if e.town == town), key=_documented_u)
        assert [subsets[k] for k in keys] == ["test"] * n_test + ["val"] * n_val + ["train"] * n_train, town
    assert {subsets[e.scene_key] for e in episodes if e.town == "procedural:9"} == {"zero_shot"}
    shuffled = list(episodes)
    random.Random(0).shuffle(shuffled)
    assert assign_subsets(shuffled, config) == subsets  # order of discovery does not matter
    # A re-recording of a scene (other sensors / length) shares the scene key, hence the subset.
    assert assign_subsets([*episodes, _episode("town03", 5, recording="b")], config) == subsets
    assert assign_subsets(episodes, SplitConfig(salt="other")) != assign_subsets(episodes, SplitConfig())


def test_split_config_rejects_bad_fractions():
    with pytest.raises(ValueError, match="test_fraction"):
        SplitConfig(test_fraction=1.0)
    with pytest.raises(ValueError, match="val_fraction \\+ test_fraction"):
        SplitConfig(val_fraction=0.5, test_fraction=0.5)


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    out = tmp_path_factory.mktemp("split") / "gen"
    generate(tiny_config(str(out), towns=("procedural:1", "procedural:2"), episodes=8, frames_per_episode=3,
                         vehicles=(3,), episodes_per_shard=4, seed=11))
    return out


def test_split_cli_training_and_benchmark_use_the_manifest(data, tmp_path):
    path = tmp_path / "split.json"
    assert main(["split", "--data", str(data), "--out", str(path), "--val-fraction", "0.25", "--test-fraction",
                 "0.25", "--zero-shot-towns", "procedural:2"]) == 0
    manifest = json.loads(path.read_text())
    assert manifest["counts"]["procedural:1"] == {s: {"episodes": 1 if s != "train" else 2, "frames": 3 * (
        1 if s != "train" else 2)} for s in ("test", "train", "val")}
    assert manifest["totals"]["zero_shot"] == {"episodes": 4, "frames": 12}
    split = load_split(path)
    by_subset = {s: {r["episode_id"] for r in manifest["episodes"] if r["subset"] == s} for s in
                 ("train", "val", "test", "zero_shot")}
    cfg = TrainConfig(data=(str(data),), out=str(tmp_path / "run"), train_towns=None, split=str(path), epochs=1,
                      max_steps=1, batch_size=2, warmup_steps=1, model_overrides=TINY)
    train_set, val_set = build_datasets(cfg, cfg.model_config())
    assert train_set.episode_ids() == by_subset["train"] and val_set.episode_ids() == by_subset["val"]
    train(cfg)
    assert json.loads((tmp_path / "run" / "config.json").read_text())["split"]["sha256"] == split.sha256
    out = tmp_path / "report"
    assert main(["benchmark", "--checkpoint", str(tmp_path / "run" / "last.pt"), "--data", str(data), "--out",
                 str(out), "--split", str(path), "--subset", "zero_shot", "--gallery", "0"]) == 0
    payload = json.loads((out / "metrics.json").read_text())
    assert payload["metrics"]["n"] == 12 and payload["meta"]["towns"] == ["procedural:2"]
    assert payload["split"]["sha256"] == split.sha256 and payload["split"]["subset"] == "zero_shot"


def test_bad_split_files_give_one_clear_line(data, tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(ValueError, match=r"bad\.json: field 'format'"):
        load_split(bad)
    assert main(["split", "--data", str(data), "--out", str(tmp_path / "s.json"), "--zero-shot-towns", "town07"]) == 2
    assert "town07" in capsys.readouterr().err and not (tmp_path / "s.json").exists()
