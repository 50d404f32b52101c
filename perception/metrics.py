"""Perception metrics in the units of the MTA-RL paper (Table I / Table III).

Categorical affordances (``red_light``, ``stop_sign``, ``hazard_stop``) are scored by the
positive-class IoU in percent, ``TP / (TP + FP + FN) * 100``, pooled over the whole test set
(never averaged per batch, which would weight small batches up). CAL reports the class-mean
IoU (mean of the class-0 and class-1 IoU), so that is kept next to it as ``iou_mean.<name>``.
An IoU whose denominator is 0 (no positive in the truth nor in the predictions) is undefined:
it is ``NaN`` here and ``null`` in any JSON written by :mod:`perception.report`, rather than a
made-up 0 or 100 that would silently move a comparison.

Regression affordances are scored by the mean absolute error in the *normalised* units of
:mod:`data_engine.affordances` (the paper's unit: distances ``min(x, D) / D`` with D = 30 m,
lateral ``x / 2 m``, angle ``x / (pi/4)``), plus the same error in metres / radians, obtained by
denormalising both sides with the spec, because a normalised 0.011 means little to a reader.

Keys of :func:`compute_metrics` (all floats, counts as ints)::

    n                              number of samples
    iou.<cat>                      positive-class IoU, %
    iou_mean.<cat>                 mean of class-0 and class-1 IoU, % (undefined classes ignored)
    acc.<cat>                      accuracy, %
    count.<cat>.0 / count.<cat>.1  true class counts
    mae.<reg>                      MAE, normalised units
    mae_m.<reg>                    MAE in metres (lateral_distance and the 4 distances)
    mae_rad.relative_angle         MAE in radians
    mae_within_d.<dist>            MAE (normalised) over the samples whose true distance is < D only
    mae_m_within_d.<dist>          the same in metres; count_within_d.<dist> how many samples that is

The ``within_d`` keys exist because "nothing within D" (truth exactly D) is most of any test set,
and a head that always predicts D scores a small overall MAE while never seeing a car.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from itertools import pairwise
from typing import Any

import numpy as np

from data_engine.affordances import (
    AFFORDANCE_INDEX,
    AFFORDANCE_NAMES,
    AFFORDANCES,
    CATEGORICAL_NAMES,
    REGRESSION_NAMES,
)

FIELDS = {f.name: f for f in AFFORDANCES}
DISTANCE_NAMES: tuple[str, ...] = tuple(n for n in REGRESSION_NAMES if not FIELDS[n].symmetric)
"""The four look-ahead distances (vehicle, traffic light, stop sign, pedestrian); lateral is signed, not one."""


def physical_mae_key(name: str) -> str:
    """``mae_m.<name>`` for metre-valued affordances, ``mae_rad.<name>`` for the angle (unit from the spec)."""
    unit = FIELDS[name].unit
    return f"mae_{unit}.{name}"


def to_numpy(value: Any) -> np.ndarray:
    """Torch tensors (any device, any float dtype incl. bf16) or array-likes -> numpy, without importing torch."""
    if hasattr(value, "detach"):
        tensor = value.detach().cpu()
        if tensor.is_floating_point():
            tensor = tensor.double()  # bf16 / fp16 have no (or lossy) numpy path
        return tensor.numpy()
    return np.asarray(value)


def _as_class(value: Any, what: str) -> np.ndarray:
    """Flatten to int64 and insist on 0/1, so a probability or a 0..255 mask is not silently scored."""
    arr = to_numpy(value).reshape(-1)
    if arr.size and np.issubdtype(arr.dtype, np.floating):
        rounded = np.rint(arr)
        if not np.allclose(arr, rounded):
            raise ValueError(f"{what}: class labels must be 0/1, got non-integer values")
        arr = rounded
    arr = arr.astype(np.int64)
    if arr.size and not np.isin(arr, (0, 1)).all():
        raise ValueError(f"{what}: class labels must be 0/1, got {sorted(np.unique(arr).tolist())[:5]}")
    return arr


def confusion(pred: Any, true: Any) -> np.ndarray:
    """2 x 2 confusion counts ``cm[true, pred]``: ``[[TN, FP], [FN, TP]]`` (rows truth, as sklearn lays it out)."""
    p = _as_class(pred, "pred")
    t = _as_class(true, "true")
    if p.shape != t.shape:
        raise ValueError(f"pred and true differ in length: {p.shape[0]} vs {t.shape[0]}")
    return np.bincount(t * 2 + p, minlength=4).reshape(2, 2).astype(np.int64)


def _iou_percent(tp: int, fp: int, fn: int) -> float:
    denom = tp + fp + fn
    return 100.0 * tp / denom if denom else math.nan


def iou_from_confusion(cm: np.ndarray) -> tuple[float, float]:
    """(class-0 IoU, class-1 IoU) in percent; NaN where a class is absent from both truth and prediction."""
    (tn, fp), (fn, tp) = np.asarray(cm, dtype=np.int64).tolist()
    return _iou_percent(tn, fn, fp), _iou_percent(tp, fp, fn)


def _nanmean(values: Sequence[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return sum(finite) / len(finite) if finite else math.nan


def _mae(pred: np.ndarray, true: np.ndarray) -> float:
    return float(np.mean(np.abs(pred - true))) if pred.size else math.nan


def _as_float(value: Any, what: str, n: int | None = None) -> np.ndarray:
    arr = to_numpy(value).astype(np.float64).reshape(-1)
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{what}: expected {n} values, got {arr.shape[0]}")
    return arr


def compute_metrics(pred_class: Mapping[str, Any], true_class: Mapping[str, Any], pred_reg: Mapping[str, Any],
                    true_reg: Mapping[str, Any]) -> dict[str, float]:
    """All Table I metrics from per-affordance arrays of length N (see the module docstring for the keys).

    ``pred_class`` / ``true_class`` hold 0/1 class ids (argmax of the logits, not the logits),
    ``pred_reg`` / ``true_reg`` normalised values. Predictions are scored as given (not clipped to
    the normalised range), so an over-shooting head shows up in the MAE instead of being hidden.
    """
    missing = [f"class:{n}" for n in CATEGORICAL_NAMES if n not in pred_class or n not in true_class]
    missing += [f"reg:{n}" for n in REGRESSION_NAMES if n not in pred_reg or n not in true_reg]
    if missing:
        raise KeyError(f"compute_metrics: missing affordances {missing}")
    n_samples = _as_class(true_class[CATEGORICAL_NAMES[0]], "true_class").shape[0]
    out: dict[str, float] = {"n": n_samples}
    for name in CATEGORICAL_NAMES:
        true = _as_class(true_class[name], f"true_class[{name}]")
        if true.shape[0] != n_samples:
            raise ValueError(f"true_class[{name}]: expected {n_samples} values, got {true.shape[0]}")
        cm = confusion(pred_class[name], true)
        iou0, iou1 = iou_from_confusion(cm)
        out[f"iou.{name}"] = iou1
        out[f"iou_mean.{name}"] = _nanmean((iou0, iou1))
        out[f"acc.{name}"] = 100.0 * float(np.trace(cm)) / n_samples if n_samples else math.nan
        out[f"count.{name}.0"] = int(cm[0].sum())
        out[f"count.{name}.1"] = int(cm[1].sum())
    for name in REGRESSION_NAMES:
        field = FIELDS[name]
        true = _as_float(true_reg[name], f"true_reg[{name}]", n_samples)
        pred = _as_float(pred_reg[name], f"pred_reg[{name}]", n_samples)
        out[f"mae.{name}"] = _mae(pred, true)
        out[physical_mae_key(name)] = _mae(field.denormalise(pred), field.denormalise(true))
        if name in DISTANCE_NAMES:
            near = true < 1.0  # normalised: min(x, D) / D < 1 <=> an object within D
            out[f"mae_within_d.{name}"] = _mae(pred[near], true[near])
            out[f"mae_m_within_d.{name}"] = _mae(field.denormalise(pred[near]), field.denormalise(true[near]))
            out[f"count_within_d.{name}"] = int(near.sum())
    return out


def mae_by_distance_bin(pred_m: Any, true_m: Any, bins: Sequence[float]) -> list[tuple[float, float, float, int]]:
    """MAE grouped by the *true* distance: ``[(lo, hi, mae, count), ...]`` for consecutive edges in ``bins``.

    Bins are half-open ``[lo, hi)`` except the last, which is closed ``[lo, hi]``. A repeated last
    edge, e.g. ``(0, 5, ..., 25, 30, 30)``, therefore gives a final bin holding exactly ``true == D``:
    the "nothing within D" samples, which are usually most of the data and would otherwise mask how
    well the near objects (the ones that matter for braking) are estimated. Empty bins: ``mae`` NaN.
    """
    pred = _as_float(pred_m, "pred_m")
    true = _as_float(true_m, "true_m", pred.shape[0])
    edges = [float(b) for b in bins]
    if len(edges) < 2 or any(hi < lo for lo, hi in pairwise(edges)):
        raise ValueError(f"bins must be >= 2 non-decreasing edges, got {edges}")
    out: list[tuple[float, float, float, int]] = []
    last = len(edges) - 2
    for i, (lo, hi) in enumerate(pairwise(edges)):
        mask = (true >= lo) & ((true <= hi) if i == last else (true < hi))
        count = int(mask.sum())
        out.append((lo, hi, _mae(pred[mask], true[mask]), count))
    return out


def _logits_to_class(value: Any, name: str, batch: int) -> np.ndarray:
    """(B, 2) logits -> argmax; (B,) / (B, 1) a single binary logit -> ``> 0`` (so sigmoid heads work too)."""
    arr = to_numpy(value)
    if arr.ndim == 2 and arr.shape[1] == 2:
        cls = np.argmax(arr, axis=1)
    elif arr.ndim == 1 or (arr.ndim == 2 and arr.shape[1] == 1):
        cls = (arr.reshape(-1) > 0).astype(np.int64)
    else:
        raise ValueError(f"logits[{name}]: expected shape (B, 2), (B, 1) or (B,), got {arr.shape}")
    if cls.shape[0] != batch:
        raise ValueError(f"logits[{name}]: batch {cls.shape[0]} != targets batch {batch}")
    return cls.astype(np.int64)


class MetricAccumulator:
    """Collects batches of network outputs so an evaluation loop never holds the whole set on device.

    Only the per-sample class ids and regression values are kept (15 numbers per sample, on the
    CPU), which also lets :func:`perception.report.write_report` plot confusion matrices, scatters
    and distance bins; :meth:`compute` on the concatenation is exactly the one-shot result.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Drop everything seen so far (e.g. between validation epochs)."""
        self._pred_class: dict[str, list[np.ndarray]] = {n: [] for n in CATEGORICAL_NAMES}
        self._true_class: dict[str, list[np.ndarray]] = {n: [] for n in CATEGORICAL_NAMES}
        self._pred_reg: dict[str, list[np.ndarray]] = {n: [] for n in REGRESSION_NAMES}
        self._true_reg: dict[str, list[np.ndarray]] = {n: [] for n in REGRESSION_NAMES}
        self._n = 0

    @property
    def n(self) -> int:
        """Samples accumulated so far."""
        return self._n

    def update(self, logits: Mapping[str, Any], regression: Mapping[str, Any] | Any, targets: Any) -> None:
        """Add one batch.

        ``logits``: ``{categorical name: (B, 2) logits}`` (torch or numpy; argmax is taken here).
        ``regression``: ``{regression name: (B,) or (B, 1) normalised}``, or one (B, 6) array in
        ``REGRESSION_NAMES`` order. ``targets``: (B, 9) normalised affordances in spec order, the
        categorical columns holding 0/1.
        """
        tgt = to_numpy(targets).astype(np.float64)
        if tgt.ndim != 2 or tgt.shape[1] != len(AFFORDANCE_NAMES):
            raise ValueError(f"targets: expected shape (B, {len(AFFORDANCE_NAMES)}), got {tgt.shape}")
        batch = tgt.shape[0]
        if not isinstance(regression, Mapping):
            reg = to_numpy(regression)
            if reg.ndim != 2 or reg.shape[1] != len(REGRESSION_NAMES):
                raise ValueError(f"regression: expected a dict or shape (B, {len(REGRESSION_NAMES)}), got {reg.shape}")
            regression = {n: reg[:, i] for i, n in enumerate(REGRESSION_NAMES)}
        missing = [n for n in CATEGORICAL_NAMES if n not in logits] + [n for n in REGRESSION_NAMES
                                                                      if n not in regression]
        if missing:
            raise KeyError(f"MetricAccumulator.update: missing outputs {missing}")
        pred_class = {n: _logits_to_class(logits[n], n, batch) for n in CATEGORICAL_NAMES}
        true_class = {n: _as_class(tgt[:, AFFORDANCE_INDEX[n]], f"targets[{n}]") for n in CATEGORICAL_NAMES}
        pred_reg = {n: _as_float(regression[n], f"regression[{n}]", batch) for n in REGRESSION_NAMES}
        for n in CATEGORICAL_NAMES:
            self._pred_class[n].append(pred_class[n])
            self._true_class[n].append(true_class[n])
        for n in REGRESSION_NAMES:
            self._pred_reg[n].append(pred_reg[n])
            self._true_reg[n].append(tgt[:, AFFORDANCE_INDEX[n]].copy())
        self._n += batch

    def predictions(self) -> dict[str, dict[str, np.ndarray]]:
        """``{"pred_class", "true_class", "pred_reg", "true_reg"}`` -> per-affordance arrays (the
        arguments of :func:`compute_metrics`, and the ``predictions`` of ``write_report``)."""

        def cat(parts: dict[str, list[np.ndarray]], dtype: type) -> dict[str, np.ndarray]:
            return {n: np.concatenate(p).astype(dtype) if p else np.zeros(0, dtype) for n, p in parts.items()}

        return {"pred_class": cat(self._pred_class, np.int64), "true_class": cat(self._true_class, np.int64),
                "pred_reg": cat(self._pred_reg, np.float64), "true_reg": cat(self._true_reg, np.float64)}

    def compute(self) -> dict[str, float]:
        """:func:`compute_metrics` over every batch seen since construction / :meth:`reset`."""
        p = self.predictions()
        return compute_metrics(p["pred_class"], p["true_class"], p["pred_reg"], p["true_reg"])
