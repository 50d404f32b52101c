"""Error model: fitted values recover the structure planted in a hand-built predictions table."""

from __future__ import annotations

import json

import numpy as np
import pytest

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCE_NAMES, LOOKAHEAD_DISTANCE
from policy.env import DrivingEnv, EnvConfig
from policy.error_model import ErrorModel, ErrorModelError
from tests.policy.helpers import TINY, predictions_table


@pytest.fixture(scope="module")
def model() -> ErrorModel:
    return ErrorModel.fit(predictions_table(), fps=10.0, source="hand-built")


def test_flag_rates_and_persistence(model: ErrorModel) -> None:
    red = model.flags["red_light"]
    assert red[0].rate == 0.0  # no false positives planted
    # Planted chain: enter 0.05, stay 0.8 -> stationary 0.05 / 0.25 = 0.2 false negatives.
    assert red[1].enter == pytest.approx(0.05, abs=0.03) and red[1].stay == pytest.approx(0.8, abs=0.1)
    assert red[1].rate == pytest.approx(0.2, abs=0.08)
    stop = model.flags["stop_sign"][0]
    assert stop.rate == pytest.approx(0.02, abs=0.015) and stop.stay < 0.3  # rare, independent
    assert model.flags["hazard_stop"][0].rate == 0.0


def test_residual_bias_spread_and_autocorrelation(model: ErrorModel) -> None:
    bins = [b for b in model.residuals["vehicle_distance"] if b.frames >= 20]
    assert len(bins) >= 4
    for b in bins:
        assert b.mean == pytest.approx(1.0, abs=0.25) and b.std == pytest.approx(0.5, abs=0.15)
        assert b.rho == pytest.approx(0.8, abs=0.15)
    lateral = [b for b in model.residuals["lateral_distance"] if b.frames >= 20]
    assert all(abs(b.rho) < 0.3 and b.std == pytest.approx(0.1, abs=0.04) for b in lateral)
    # Nothing planted on the light distance: zero residuals.
    assert all(b.std < 1e-3 for b in model.residuals["traffic_light_distance"])


def test_rates_convert_to_10_hz() -> None:
    at_5hz = ErrorModel.fit(predictions_table(), fps=5.0)
    ref = ErrorModel.fit(predictions_table(), fps=10.0)
    rho5 = [b.rho for b in at_5hz.residuals["vehicle_distance"] if b.frames >= 20]
    rho10 = [b.rho for b in ref.residuals["vehicle_distance"] if b.frames >= 20]
    np.testing.assert_allclose(rho5, np.array(rho10) ** 0.5, rtol=1e-6)
    red5, red10 = at_5hz.flags["red_light"][1], ref.flags["red_light"][1]
    assert red5.stay > red10.stay  # 10 Hz frames of a 5 Hz chain persist longer per frame
    pi5, pi10 = (e.enter / (1 - e.stay + e.enter) for e in (red5, red10))
    assert pi5 == pytest.approx(pi10, rel=1e-6)  # the stationary error rate is kept


def test_save_load_round_trip_and_spec_check(model: ErrorModel, tmp_path) -> None:
    path = model.save(tmp_path / "error_model.json")
    again = ErrorModel.load(path)
    assert again.flags == model.flags and again.residuals == model.residuals
    data = json.loads(path.read_text())
    data["spec"]["fields"][0]["scale"] = 3.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(ErrorModelError, match="another affordance spec"):
        ErrorModel.load(bad)
    with pytest.raises(ErrorModelError, match="not found"):
        ErrorModel.load(tmp_path / "missing.json")
    with pytest.raises(ErrorModelError, match="missing column"):
        ErrorModel.fit(predictions_table().drop(columns=["pred.red_light"]))


def test_sampler_reproduces_the_fitted_statistics(model: ErrorModel) -> None:
    sampler = model.sampler(np.random.default_rng(0))
    truth = np.array([0.0, 0.0, 15.0, LOOKAHEAD_DISTANCE, LOOKAHEAD_DISTANCE, LOOKAHEAD_DISTANCE, 1, 0, 0], float)
    out = np.stack([sampler.apply(truth) for _ in range(4000)])
    red = out[:, AFFORDANCE_INDEX["red_light"]]
    assert 1.0 - red.mean() == pytest.approx(model.flags["red_light"][1].rate, abs=0.05)
    runs = np.diff(np.flatnonzero(np.diff(red) != 0))
    assert runs.mean() > 2.0  # misses come in runs, not single frames
    res = out[:, AFFORDANCE_INDEX["vehicle_distance"]] - 15.0
    b = model.residuals["vehicle_distance"][3]
    assert res.mean() == pytest.approx(b.mean, abs=0.1) and res.std() == pytest.approx(b.std, abs=0.1)
    assert np.corrcoef(res[:-1], res[1:])[0, 1] == pytest.approx(b.rho, abs=0.08)
    assert np.all(out[:, AFFORDANCE_INDEX["traffic_light_distance"]] <= LOOKAHEAD_DISTANCE)


def test_noisy_env_observes_through_the_model(model: ErrorModel, tmp_path) -> None:
    path = model.save(tmp_path / "em.json")
    env = DrivingEnv(EnvConfig(**TINY, num_vehicles=4, observation="noisy", error_model=str(path)))
    obs, info = env.reset(seed=1)
    diffs = []
    for _ in range(20):
        obs, *_, info = env.step(np.array([0.0, 0.4], dtype=np.float32))
        diffs.append(info["observed_affordances"]["lateral_distance"] - info["affordances"]["lateral_distance"])
        assert env.observation_space.contains(obs)
    assert 0.03 < np.std(diffs) < 0.3
    # Same seed, same noise.
    env2 = DrivingEnv(EnvConfig(**TINY, num_vehicles=4, observation="noisy", error_model=str(path)))
    a, _ = env.reset(seed=5)
    b, _ = env2.reset(seed=5)
    assert np.array_equal(a, b)


def test_fps_column_and_frame_gaps() -> None:
    table = predictions_table()
    table["fps"] = 2.0  # perception benchmarks record at 2 Hz by default
    at_2hz = ErrorModel.fit(table)
    assert at_2hz.meta["fps"] == 2.0
    ref = ErrorModel.fit(predictions_table(), fps=10.0)
    rho2 = [b.rho for b in at_2hz.residuals["vehicle_distance"] if b.frames >= 20]
    rho10 = [b.rho for b in ref.residuals["vehicle_distance"] if b.frames >= 20]
    np.testing.assert_allclose(rho2, np.array(rho10) ** 0.2, rtol=1e-6)  # 2 Hz lag-1 -> 10 Hz lag-1
    # Dropping every other frame leaves no consecutive pairs: no persistence can be fitted.
    sparse = predictions_table()
    sparse = sparse[sparse["frame_index"] % 2 == 0]
    model = ErrorModel.fit(sparse, fps=10.0)
    assert model.meta["pairs"] == 0
    red = model.flags["red_light"][1]
    assert red.enter == red.stay == pytest.approx(red.rate)  # independent flips at the fitted rate
    assert all(b.rho == 0.0 for b in model.residuals["vehicle_distance"])


def test_fit_from_a_report_directory(tmp_path) -> None:
    predictions_table().to_parquet(tmp_path / "predictions.parquet")
    model = ErrorModel.fit_parquet(tmp_path)
    assert model.meta["frames"] == 720 and model.meta["fps"] == 10.0


def test_flag_errors_depend_on_the_true_distance(tmp_path) -> None:
    # Red lights missed only beyond 20 m (as the main perception run's: IoU 92 % within 20 m, 47 % beyond).
    table = predictions_table(n_episodes=8, frames=120, seed=3)
    red = table["true.red_light"] == 1
    distance = np.where(red, 5.0 + (table["frame_index"] % 60) * (24.0 / 30.0), 30.0)  # 5 -> 29 m per red run
    table["true.traffic_light_distance"] = table["pred.traffic_light_distance"] = distance
    rng = np.random.default_rng(0)
    table.loc[red, "pred.red_light"] = np.where((distance[red] >= 20.0) & (rng.random(int(red.sum())) < 0.5), 0.0,
                                                1.0)
    model = ErrorModel.fit(table, fps=10.0)
    near, far = model.flags_by_distance["red_light"][1][0], model.flags_by_distance["red_light"][1][2]
    assert near.rate == 0.0 and far.rate == pytest.approx(0.5, abs=0.1)
    assert 0.0 < model.flags["red_light"][1].rate < far.rate  # the pooled rate sits in between
    loaded = ErrorModel.load(model.save(tmp_path / "em.json"))
    assert loaded.flags_by_distance == model.flags_by_distance
    sampler = loaded.sampler(np.random.default_rng(1))
    truth = np.zeros(len(AFFORDANCE_NAMES))
    truth[AFFORDANCE_INDEX["red_light"]] = 1.0
    misses = {}
    for d in (8.0, 25.0):
        truth[AFFORDANCE_INDEX["traffic_light_distance"]] = d
        out = [sampler.apply(truth)[AFFORDANCE_INDEX["red_light"]] for _ in range(3000)]
        misses[d] = 1.0 - float(np.mean(out))
    assert misses[8.0] == 0.0 and misses[25.0] == pytest.approx(0.5, abs=0.1)
    # A file written before flags_by_distance existed samples the pooled chains.
    data = json.loads((tmp_path / "em.json").read_text())
    del data["flags_by_distance"]
    assert ErrorModel.from_dict(data).flags_by_distance is None
