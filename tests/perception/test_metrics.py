"""Perception metrics against hand-computed values (IoU, MAE, physical units, streaming)."""

import math

import numpy as np
import pytest
import torch

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCE_NAMES, CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.metrics import (
    MetricAccumulator,
    compute_metrics,
    confusion,
    iou_from_confusion,
    mae_by_distance_bin,
)

PRED = np.array([1, 1, 0, 0, 1])
TRUE = np.array([1, 0, 0, 1, 1])


def _inputs(n: int = 5, seed: int = 0) -> tuple[dict, dict, dict, dict]:
    rng = np.random.default_rng(seed)
    pred_c = {name: rng.integers(0, 2, n) for name in CATEGORICAL_NAMES}
    true_c = {name: rng.integers(0, 2, n) for name in CATEGORICAL_NAMES}
    pred_r = {name: rng.uniform(-1, 1, n) for name in REGRESSION_NAMES}
    true_r = {name: rng.uniform(-1, 1, n) for name in REGRESSION_NAMES}
    return pred_c, true_c, pred_r, true_r


def _nan_equal(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = float(a[k]), float(b[k])
        if not ((math.isnan(x) and math.isnan(y)) or x == pytest.approx(y, rel=1e-12, abs=1e-12)):
            return False
    return True


def test_confusion_layout():
    cm = confusion(PRED, TRUE)
    # rows truth, cols prediction: [[TN, FP], [FN, TP]]
    assert cm.tolist() == [[1, 1], [1, 2]]
    assert cm.dtype == np.int64


def test_confusion_rejects_non_binary():
    with pytest.raises(ValueError):
        confusion(np.array([0, 2]), np.array([0, 1]))
    with pytest.raises(ValueError):
        confusion(np.array([0.3, 1.0]), np.array([0, 1]))
    with pytest.raises(ValueError):
        confusion(np.array([0, 1, 1]), np.array([0, 1]))


def test_hand_computed_iou_and_accuracy():
    pred_c, true_c, pred_r, true_r = _inputs()
    pred_c["red_light"], true_c["red_light"] = PRED, TRUE
    m = compute_metrics(pred_c, true_c, pred_r, true_r)
    # TP 2, FP 1, FN 1 -> 2 / 4; class 0: TN 1, FN 1, FP 1 -> 1 / 3
    assert m["iou.red_light"] == pytest.approx(50.0)
    assert m["iou_mean.red_light"] == pytest.approx((50.0 + 100.0 / 3.0) / 2.0)
    assert round(m["iou_mean.red_light"], 2) == 41.67
    assert m["acc.red_light"] == pytest.approx(60.0)
    assert m["count.red_light.0"] == 2 and m["count.red_light.1"] == 3
    assert m["n"] == 5
    assert iou_from_confusion(confusion(PRED, TRUE)) == pytest.approx((100.0 / 3.0, 50.0))


def test_hand_computed_mae_and_physical_units():
    pred_c, true_c, _, _ = _inputs()
    true_r = {name: np.array([0.0, 0.5, 1.0, 0.2]) for name in REGRESSION_NAMES}
    pred_r = {name: np.array([0.1, 0.3, 1.0, 0.6]) for name in REGRESSION_NAMES}  # |err| 0.1 0.2 0 0.4
    pred_c = {k: v[:4] for k, v in pred_c.items()}
    true_c = {k: v[:4] for k, v in true_c.items()}
    m = compute_metrics(pred_c, true_c, pred_r, true_r)
    for name in REGRESSION_NAMES:
        assert m[f"mae.{name}"] == pytest.approx(0.175)
    assert m["mae_m.lateral_distance"] == pytest.approx(0.175 * 2.0)
    assert m["mae_rad.relative_angle"] == pytest.approx(0.175 * math.pi / 4.0)
    for name in ("vehicle_distance", "traffic_light_distance", "stop_sign_distance", "pedestrian_distance"):
        assert m[f"mae_m.{name}"] == pytest.approx(0.175 * 30.0)
        # Only the 3 samples with the object inside D (truth < 1): |err| 0.1 0.2 0.4.
        assert m[f"count_within_d.{name}"] == 3
        assert m[f"mae_within_d.{name}"] == pytest.approx(0.7 / 3)
        assert m[f"mae_m_within_d.{name}"] == pytest.approx(0.7 / 3 * 30.0)
    assert "mae_within_d.lateral_distance" not in m and "mae_within_d.relative_angle" not in m
    assert "mae_m.relative_angle" not in m and "mae_rad.lateral_distance" not in m


def test_key_set():
    m = compute_metrics(*_inputs())
    expected = {"n"}
    for name in CATEGORICAL_NAMES:
        expected |= {f"iou.{name}", f"iou_mean.{name}", f"acc.{name}", f"count.{name}.0", f"count.{name}.1"}
    for name in REGRESSION_NAMES:
        expected |= {f"mae.{name}", ("mae_rad." if name == "relative_angle" else "mae_m.") + name}
        if name.endswith("_distance") and name != "lateral_distance":
            expected |= {f"mae_within_d.{name}", f"mae_m_within_d.{name}", f"count_within_d.{name}"}
    assert set(m) == expected


def test_zero_over_zero_iou_is_nan():
    pred_c, true_c, pred_r, true_r = _inputs()
    pred_c["stop_sign"] = np.zeros(5, dtype=int)
    true_c["stop_sign"] = np.zeros(5, dtype=int)
    m = compute_metrics(pred_c, true_c, pred_r, true_r)
    assert math.isnan(m["iou.stop_sign"])
    assert m["iou_mean.stop_sign"] == pytest.approx(100.0)  # the undefined class is left out
    assert m["acc.stop_sign"] == pytest.approx(100.0)


def test_missing_affordance_raises():
    pred_c, true_c, pred_r, true_r = _inputs()
    del pred_r["relative_angle"]
    with pytest.raises(KeyError, match="relative_angle"):
        compute_metrics(pred_c, true_c, pred_r, true_r)


def test_mae_by_distance_bin_half_open_and_last_bin_exactly_d():
    true = np.array([0.0, 4.9, 5.0, 12.0, 29.0, 30.0, 30.0])
    pred = true + np.array([1.0, 1.0, 2.0, 4.0, 1.0, 3.0, 5.0])
    out = mae_by_distance_bin(pred, true, [0, 5, 10, 15, 30, 30])
    assert [(lo, hi, c) for lo, hi, _, c in out] == [(0, 5, 2), (5, 10, 1), (10, 15, 1), (15, 30, 1), (30, 30, 2)]
    assert [mae for _, _, mae, _ in out] == pytest.approx([1.0, 2.0, 4.0, 1.0, 4.0])
    empty = mae_by_distance_bin(pred, true, [40, 50])
    assert empty[0][3] == 0 and math.isnan(empty[0][2])
    with pytest.raises(ValueError):
        mae_by_distance_bin(pred, true, [10, 5])


def _batch(rng: np.random.Generator, size: int, torch_out: bool) -> tuple[dict, dict, np.ndarray]:
    targets = rng.uniform(0, 1, (size, len(AFFORDANCE_NAMES)))
    for name in CATEGORICAL_NAMES:
        targets[:, AFFORDANCE_INDEX[name]] = rng.integers(0, 2, size)
    logits = {name: rng.normal(size=(size, 2)) for name in CATEGORICAL_NAMES}
    reg = {name: rng.uniform(-1, 1, (size, 1)) for name in REGRESSION_NAMES}
    if torch_out:
        logits = {k: torch.from_numpy(v).to(torch.bfloat16 if k == "red_light" else torch.float32)
                  for k, v in logits.items()}
        reg = {k: torch.from_numpy(v) for k, v in reg.items()}
    return logits, reg, targets


def test_accumulator_two_batches_equals_one_shot():
    rng = np.random.default_rng(3)
    b1 = _batch(rng, 7, torch_out=True)
    b2 = _batch(rng, 5, torch_out=False)
    acc = MetricAccumulator()
    acc.update(*b1)
    acc.update(b2[0], b2[1], torch.from_numpy(b2[2]))
    assert acc.n == 12

    def np_(x):
        return x.double().numpy() if isinstance(x, torch.Tensor) else x

    targets = np.concatenate([b1[2], b2[2]])
    pred_c = {n: np.concatenate([np_(b1[0][n]).argmax(1), b2[0][n].argmax(1)]) for n in CATEGORICAL_NAMES}
    true_c = {n: targets[:, AFFORDANCE_INDEX[n]].astype(int) for n in CATEGORICAL_NAMES}
    pred_r = {n: np.concatenate([np_(b1[1][n]), b2[1][n]]).reshape(-1) for n in REGRESSION_NAMES}
    true_r = {n: targets[:, AFFORDANCE_INDEX[n]] for n in REGRESSION_NAMES}
    one_shot = compute_metrics(pred_c, true_c, pred_r, true_r)
    assert _nan_equal(acc.compute(), one_shot)

    preds = acc.predictions()
    assert set(preds) == {"pred_class", "true_class", "pred_reg", "true_reg"}
    assert preds["pred_reg"]["lateral_distance"].shape == (12,)

    acc.reset()
    assert acc.n == 0


def test_accumulator_accepts_regression_array_and_binary_logit():
    rng = np.random.default_rng(4)
    logits, reg, targets = _batch(rng, 6, torch_out=False)
    stacked = np.concatenate([reg[n] for n in REGRESSION_NAMES], axis=1)
    a, b = MetricAccumulator(), MetricAccumulator()
    a.update(logits, reg, targets)
    b.update(logits, stacked, targets)
    assert _nan_equal(a.compute(), b.compute())
    single = {n: v[:, 1] - v[:, 0] for n, v in logits.items()}  # logit of class 1 vs 0: same decision as argmax
    c = MetricAccumulator()
    c.update(single, reg, targets)
    assert _nan_equal(a.compute(), c.compute())


def test_accumulator_rejects_bad_shapes():
    rng = np.random.default_rng(5)
    logits, reg, targets = _batch(rng, 4, torch_out=False)
    acc = MetricAccumulator()
    with pytest.raises(ValueError):
        acc.update(logits, reg, targets[:, :8])
    with pytest.raises(ValueError):
        acc.update({**logits, "red_light": logits["red_light"][:3]}, reg, targets)
    with pytest.raises(KeyError):
        acc.update({k: v for k, v in logits.items() if k != "hazard_stop"}, reg, targets)
    assert acc.n == 0
