"""The benchmark report's provenance, predictions.parquet (CONTRACTS.md), breakdowns and error gallery."""

import hashlib
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from data_engine.affordances import AFFORDANCE_NAMES, CATEGORICAL_NAMES
from data_engine.affordances import LOOKAHEAD_DISTANCE as D
from data_engine.dataset.generate import generate, tiny_config
from perception.config import BEVConfig
from perception.data import find_shards
from perception.episodes import data_fingerprint
from perception.evaluate import benchmark
from perception.predictions import REQUIRED_COLUMNS, read_predictions
from perception.train import TrainConfig, train

TINY = {"image_height": 32, "image_width": 128, "bev": BEVConfig(size=64, target_radius_px=2), "img_anchors": (1, 4),
        "lidar_anchors": (2, 2)}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    root = tmp_path_factory.mktemp("bench")
    data = root / "gen"
    generate(tiny_config(str(data), towns=("procedural:1",), episodes=2, frames_per_episode=10, vehicles=(3,),
                         episodes_per_shard=2, seed=4))
    run = root / "run"
    train(TrainConfig(data=(str(data),), out=str(run), preset="cpu", train_towns=("procedural:1",), val_fraction=0.0,
                      epochs=5, max_steps=2, batch_size=4, warmup_steps=1, model_overrides=TINY))
    out = root / "report"
    benchmark(run / "last.pt", [str(data)], out, cache_dir=root / "cache", gallery=3)
    return data, run, out


def test_metrics_json_says_what_produced_it(report):
    data, run, out = report
    payload = json.loads((out / "metrics.json").read_text())
    for key in ("train_config", "checkpoint_sha256", "data_fingerprint", "git_sha"):
        assert key in payload, key
    assert payload["checkpoint_sha256"] == hashlib.sha256((run / "last.pt").read_bytes()).hexdigest()
    assert payload["data_fingerprint"]["sha256"] == data_fingerprint(find_shards([data]))["sha256"]
    assert payload["data_fingerprint"]["frames"] == 20
    assert payload["train_config"]["max_steps"] == 2 and payload["train_config"]["data"] == [str(data)]
    assert payload["git_sha"] is None or len(payload["git_sha"].split("+")[0]) == 40
    assert "checkpoint_sha256" in (out / "report.md").read_text()


def test_predictions_parquet_follows_the_contract(report):
    data, _, out = report
    frame = read_predictions(out)
    assert set(REQUIRED_COLUMNS) <= set(frame.columns)
    assert len(frame) == 20
    assert sorted(frame.groupby("episode_id")["frame_index"].apply(list).tolist()) == [list(range(10))] * 2
    assert set(frame["town"]) == {"procedural:1"}
    assert frame["weather.sun_elevation_deg"].between(20.0, 75.0).all() and (frame["fps"] == 2.0).all()
    assert frame["episode_id"].str.startswith("procedural:1/v3/s").all()
    # The truths are the recorded affordances in physical units, frame for frame.
    recorded = np.concatenate([pq.read_table(f, columns=["observation.affordances"]).column(0).to_pylist()
                               for f in sorted((find_shards([data])[0] / "data").rglob("*.parquet"))])
    truth = frame[[f"true.{n}" for n in AFFORDANCE_NAMES]].to_numpy()
    assert np.allclose(np.sort(truth, axis=0), np.sort(recorded, axis=0), atol=1e-5)
    files = sorted((find_shards([data])[0] / "data").rglob("*.parquet"))
    state_speed = np.concatenate([np.asarray(pq.read_table(f, columns=["observation.state"]).column(0).to_pylist())
                                  for f in files])[:, 0]
    assert np.allclose(np.sort(frame["speed"]), np.sort(state_speed), atol=1e-5)
    for name in CATEGORICAL_NAMES:
        prob, pred = frame[f"prob.{name}"].to_numpy(), frame[f"pred.{name}"].to_numpy()
        assert ((prob >= 0) & (prob <= 1)).all() and set(np.unique(pred)) <= {0.0, 1.0}
        assert np.array_equal(pred == 1, prob > 0.5)  # argmax of two logits <=> softmax > 0.5
    # Predicted distances are in metres: the network's normalised output times D, unclipped.
    payload = json.loads((out / "metrics.json").read_text())
    mae_m = np.mean(np.abs(frame["pred.vehicle_distance"].to_numpy() - np.minimum(frame["true.vehicle_distance"], D)))
    assert mae_m == pytest.approx(payload["metrics"]["mae_m.vehicle_distance"], rel=1e-4)


def test_report_has_breakdowns_and_an_error_gallery(report):
    _, _, out = report
    payload = json.loads((out / "metrics.json").read_text())
    frame = read_predictions(out)
    breakdown = payload["breakdown"]
    assert sum(row["n"] for row in breakdown["by_town"]) == 20
    assert sum(row["n"] for row in breakdown["by_distance"]["red_light"]) == 20
    assert sum(row["n"] for row in breakdown["by_light_state"]) == 20
    assert sum(row["n"] for row in breakdown["by_weather"]["ambient"]) == 20
    assert sum(row["n"] for row in breakdown["by_weather"]["sun_elevation_deg"]) == 20
    # The per-town IoU is the pooled IoU of that town (one town here).
    assert breakdown["by_town"][0]["positives.hazard_stop"] == payload["metrics"]["count.hazard_stop.1"]
    text = (out / "report.md").read_text()
    assert "## Breakdowns" in text and "by light state" in text and "By weather: ambient" in text
    # ranged or missed: every frame in one bin per distance head, and its plot in the report
    assert sum(row["n"] for row in breakdown["by_detection"]["vehicle_distance"]) == 20
    assert "### Distances: ranged or missed" in text and "distance_detection.png" in text
    assert (out / "distance_detection.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in CATEGORICAL_NAMES:
        t, p = frame[f"true.{name}"].to_numpy(), frame[f"pred.{name}"].to_numpy()
        for kind, count in (("fn", int(((t == 1) & (p == 0)).sum())), ("fp", int(((t == 0) & (p == 1)).sum()))):
            png = out / f"gallery_{name}_{kind}.png"
            assert png.exists() == (count > 0), png.name
            if count:
                assert len(payload["files"][png.name]["frames"]) == min(count, 3)
                assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
