"""Benchmark reports of the perception network, laid out like the MTA-RL paper's tables.

:func:`write_report` turns one evaluation (the output of :func:`perception.metrics.compute_metrics`
or :meth:`~perception.metrics.MetricAccumulator.compute`) into ``metrics.json``, ``report.md``
(Table I layout, our numbers next to the paper's) and PNG plots; :func:`write_comparison` puts
several runs side by side (Table III layout, the ablation of fusion variants).

Both write into ``<out_dir>.partial`` and rename it to ``out_dir`` only when every file is
written, so a crash never leaves a report whose markdown and JSON disagree or whose plots are
missing. NaN metrics (an IoU with no positive in truth nor prediction) are ``null`` in JSON, never
the non-standard ``NaN`` token that strict JSON readers reject.

Plots are drawn on :class:`matplotlib.figure.Figure` with the Agg canvas directly, not through
``pyplot``: no global backend switch (harmless inside notebooks), no figure leak in long runs.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from data_engine.affordances import CATEGORICAL_NAMES, LOOKAHEAD_DISTANCE, REGRESSION_NAMES, spec_as_dict
from perception.metrics import (
    DISTANCE_NAMES,
    FIELDS,
    confusion,
    iou_from_confusion,
    mae_by_distance_bin,
    physical_mae_key,
)

PAPER_TABLE_I: dict[str, float] = {
    "iou.red_light": 99.13,
    "iou.stop_sign": 92.25,
    "iou.hazard_stop": 98.76,
    "mae.lateral_distance": 0.124,
    "mae.relative_angle": 0.019,
    "mae.vehicle_distance": 0.011,
    "mae.traffic_light_distance": 0.312,
    "mae.stop_sign_distance": 0.264,
    "mae.pedestrian_distance": 0.236,
}
"""MTA-RL paper, Table I: positive-class IoU in %, MAE in normalised units."""

DISPLAY_NAMES: dict[str, str] = {
    "lateral_distance": "Lateral distance",
    "relative_angle": "Relative angle",
    "vehicle_distance": "Vehicle distance",
    "traffic_light_distance": "Traffic light distance",
    "stop_sign_distance": "Stop sign distance",
    "pedestrian_distance": "Pedestrian distance",
    "red_light": "Red light",
    "stop_sign": "Stop sign",
    "hazard_stop": "Hazard stop",
}
VARIANT_DISPLAY_NAMES: dict[str, str] = {
    "transfuser": "TransFuser",
    "latent": "Latent TF",
    "geometric": "Geometric",
    "image_only": "Image-only",
}
"""Run names that are perception variants are shown as the paper's Table III names them."""

DEFAULT_DISTANCE_BINS: tuple[float, ...] = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, LOOKAHEAD_DISTANCE, LOOKAHEAD_DISTANCE)
"""5 m bins plus a last bin holding exactly ``true == D`` (nothing within D; see ``mae_by_distance_bin``)."""

COMPARISON_COLUMNS: tuple[str, ...] = (tuple(f"iou.{n}" for n in CATEGORICAL_NAMES)
                                       + tuple(f"mae.{n}" for n in REGRESSION_NAMES))
IOU_DIGITS = 2
MAE_DIGITS = 3  # the paper's precision; full precision stays in the JSON
PARTIAL_SUFFIX = ".partial"
SCATTER_MAX_POINTS = 20_000  # more points only make the PNG bigger, not more readable
REPORT_MARKER = "metrics.json"
COMPARISON_MARKER = "comparison.json"


# ----------------------------------------------------------------------------- JSON


def to_jsonable(obj: Any) -> Any:
    """Strict-JSON form: NaN / +-inf -> None, numpy -> Python, dataclasses -> dicts, Paths -> str, tuples -> lists."""
    if obj is None or isinstance(obj, bool | str):
        return obj
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, int):
        return obj
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, Path):
        return str(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return to_jsonable(dataclasses.asdict(obj))
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple | set | frozenset):
        return [to_jsonable(v) for v in obj]
    return str(obj)


def _dump_json(obj: Any) -> str:
    return json.dumps(to_jsonable(obj), indent=2, allow_nan=False) + "\n"


def _metrics_from_json(data: Mapping[str, Any]) -> dict[str, float]:
    """``null`` -> NaN again, so a loaded metrics dict compares and formats like a fresh one."""
    return {k: (math.nan if v is None else v) for k, v in data.items()}


def read_metrics(path: Path | str) -> dict[str, float]:
    """The ``metrics`` of a ``metrics.json`` written by :func:`write_report` (file or report directory)."""
    path = Path(path)
    if path.is_dir():
        path = path / REPORT_MARKER
    data = json.loads(path.read_text())
    return _metrics_from_json(data["metrics"] if isinstance(data.get("metrics"), Mapping) else data)


def _resolve_config(config: Any) -> Any:
    """Config objects of this package have ``to_dict``; accept those, dataclasses, mappings or nothing."""
    if config is None:
        return None
    if hasattr(config, "to_dict"):
        return to_jsonable(config.to_dict())
    return to_jsonable(config)


# ----------------------------------------------------------------------------- atomic directories


@contextmanager
def _staged_dir(out_dir: Path, marker: str, overwrite: bool) -> Iterator[Path]:
    """Yield ``<out_dir>.partial``; on success it replaces ``out_dir``, on error it is removed.

    An existing ``out_dir`` is replaced only if it is empty or a previous report of the same kind
    (holds ``marker``), so a mistyped ``--out`` cannot wipe an unrelated directory.
    """
    out_dir = Path(out_dir)
    if out_dir.exists():
        if not out_dir.is_dir():
            raise FileExistsError(f"{out_dir}: exists and is not a directory")
        if any(out_dir.iterdir()):
            if not (out_dir / marker).is_file():
                raise FileExistsError(f"{out_dir}: not empty and not a previous report (no {marker}); "
                                      "choose another output directory")
            if not overwrite:
                raise FileExistsError(f"{out_dir}: a report already exists (overwrite=False)")
    partial = out_dir.with_name(out_dir.name + PARTIAL_SUFFIX)
    if partial.exists():
        shutil.rmtree(partial)
    partial.mkdir(parents=True)
    try:
        yield partial
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    if out_dir.exists():
        old = out_dir.with_name(out_dir.name + ".old")
        if old.exists():
            shutil.rmtree(old)
        out_dir.rename(old)
        partial.rename(out_dir)
        shutil.rmtree(old)
    else:
        partial.rename(out_dir)


# ----------------------------------------------------------------------------- formatting


def _fmt(value: Any, digits: int) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    return f"{float(value):.{digits}f}"


def _label(name: str) -> str:
    return f"{DISPLAY_NAMES.get(name, name)} (`{name}`)"


def _physical(metrics: Mapping[str, Any], name: str) -> str:
    value = metrics.get(physical_mae_key(name))
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if FIELDS[name].unit == "rad":
        return f"{value:.4f} rad ({math.degrees(value):.2f}°)"
    return f"{value:.3f} m"


def _meta_cell(value: Any) -> str:
    """Lists inline; nested dicts would make an unreadable cell, so they are only in metrics.json."""
    if isinstance(value, Mapping):
        return "(see metrics.json)"
    if isinstance(value, list | tuple):
        return ", ".join(map(str, value))
    return str(value)


def _run_label(name: str) -> str:
    """``transfuser`` or ``transfuser (run-3)`` -> the paper's variant name, other names unchanged."""
    head, sep, tail = name.partition(" (")
    return VARIANT_DISPLAY_NAMES.get(head, head) + sep + tail


def _bin_label(lo: float, hi: float) -> str:
    if lo == hi:
        return f"= {lo:g} (none within D)"
    return f"{lo:g}–{hi:g}"


def _table(header: list[str], align: list[str], rows: list[list[str]]) -> list[str]:
    """Markdown table lines, ending with the blank line that must follow a table."""
    sep = ["---:" if a == "r" else "---" for a in align]
    return ["| " + " | ".join(header) + " |", "| " + " | ".join(sep) + " |",
            *("| " + " | ".join(r) + " |" for r in rows), ""]


# ----------------------------------------------------------------------------- plots


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _plot_confusion(path: Path, cm: np.ndarray, name: str) -> None:
    fig = _new_figure(3.8, 3.4)
    ax = fig.add_subplot()
    rows = cm.sum(axis=1, keepdims=True)
    frac = np.divide(cm, rows, out=np.zeros_like(cm, dtype=np.float64), where=rows > 0)
    ax.imshow(frac, cmap="Blues", vmin=0.0, vmax=1.0)
    for t in range(2):
        for p in range(2):
            ax.text(p, t, f"{cm[t, p]}\n{100 * frac[t, p]:.1f}%", ha="center", va="center",
                    color="white" if frac[t, p] > 0.5 else "black", fontsize=9)
    ax.set_xticks([0, 1], ["0", "1"])
    ax.set_yticks([0, 1], ["0", "1"])
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    iou = iou_from_confusion(cm)[1]
    ax.set_title(f"{DISPLAY_NAMES[name]}  IoU {_fmt(iou, IOU_DIGITS)} %", fontsize=10)
    fig.savefig(path)


def _plot_mae_by_distance(path: Path, by_bin: Mapping[str, list[tuple[float, float, float, int]]]) -> None:
    fig = _new_figure(9.0, 3.8)
    ax = fig.add_subplot()
    names = list(by_bin)
    labels = [_bin_label(lo, hi) for lo, hi, _, _ in by_bin[names[0]]] if names else []
    x = np.arange(len(labels))
    width = 0.8 / max(len(names), 1)
    for i, name in enumerate(names):
        values = [mae for _, _, mae, _ in by_bin[name]]
        ax.bar(x + (i - (len(names) - 1) / 2) * width, values, width, label=DISPLAY_NAMES[name])
    ax.set_xticks(x, [label.replace(" (", "\n(") for label in labels], fontsize=8)
    ax.set_xlabel("true distance bin (m)")
    ax.set_ylabel("MAE (m)")
    ax.set_title("MAE by true distance (empty bins left blank)", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: bars reach the top
    fig.savefig(path)


def plot_detection(path: Path, detection: Mapping[str, list[Mapping[str, Any]]], title: str = "") -> None:
    """Share of the objects within D read as absent, by true distance, one line per distance head
    (:func:`perception.breakdown.distance_detection`'s rows)."""
    from perception.breakdown import ABSENT_MARGIN

    fig = _new_figure(7.0, 4.0)
    ax = fig.add_subplot(1, 1, 1)
    for name, rows in detection.items():
        within = [r for r in rows if r["n"] and "none" not in str(r["group"])]
        ax.plot([str(r["group"]) for r in within], [r["read_absent_pct"] for r in within], marker="o",
                label=f"{name} (n={sum(r['n'] for r in within)})")
    ax.set_xlabel("true distance (m)")
    ax.set_ylabel(f"read as absent % (pred >= D - {ABSENT_MARGIN:g} m)")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    fig.savefig(path)


def _plot_scatter(path: Path, pred: np.ndarray, true: np.ndarray, name: str) -> None:
    field = FIELDS[name]
    pred_p, true_p = field.denormalise(pred), field.denormalise(true)
    if pred_p.size > SCATTER_MAX_POINTS:  # fixed seed: the same report twice gives the same PNG
        keep = np.random.default_rng(0).choice(pred_p.size, SCATTER_MAX_POINTS, replace=False)
        pred_p, true_p = pred_p[keep], true_p[keep]
    fig = _new_figure(4.0, 4.0)
    ax = fig.add_subplot()
    ax.scatter(true_p, pred_p, s=3, alpha=0.3, linewidths=0)
    lim = field.scale
    lo = -lim if field.symmetric else 0.0
    ax.plot([lo, lim], [lo, lim], color="black", linewidth=0.8)
    ax.set_xlabel(f"true ({field.unit})")
    ax.set_ylabel(f"predicted ({field.unit})")
    ax.set_title(DISPLAY_NAMES[name], fontsize=10)
    fig.savefig(path)


# ----------------------------------------------------------------------------- write_report


def _has(predictions: Mapping[str, Any] | None, group: str, name: str) -> bool:
    return bool(predictions) and isinstance(predictions.get(group), Mapping) and name in predictions[group]


def _within_d(metrics: Mapping[str, Any], name: str) -> str:
    """``0.214 (6.4 m, n=169)``: the distance MAE over samples with the object inside D only."""
    key = f"mae_within_d.{name}"
    if key not in metrics:
        return ""
    count = metrics.get(f"count_within_d.{name}", 0)
    if not count:
        return "n/a (n=0)"
    return f"{_fmt(metrics[key], MAE_DIGITS)} ({_fmt(metrics.get(f'mae_m_within_d.{name}'), 1)} m, n={count})"


def write_report(out_dir: Path, metrics: Mapping[str, Any], predictions: Mapping[str, Mapping[str, Any]] | None,
                 meta: Mapping[str, Any], *, overwrite: bool = True, provenance: Mapping[str, Any] | None = None,
                 breakdown: Mapping[str, Any] | None = None,
                 write_extra: Callable[[Path], Mapping[str, Any]] | None = None) -> Path:
    """Write ``metrics.json``, ``report.md`` and the plots of one evaluation into ``out_dir``; return ``out_dir``.

    ``metrics``: from :func:`~perception.metrics.compute_metrics`. ``predictions``: the arrays
    behind them, ``{"pred_class", "true_class", "pred_reg", "true_reg"}`` -> ``{name: (N,)}``
    (what :meth:`~perception.metrics.MetricAccumulator.predictions` returns); plots whose arrays
    are missing are skipped and report.md lists only the plots written. ``meta``: free-form
    (checkpoint, data, split, towns, ...), with the run's config under ``"config"`` (or
    ``"model_config"``; a config object with ``to_dict``, a dataclass or a dict), saved resolved as
    the top-level ``config`` of ``metrics.json``.

    ``provenance``: what produced the figures (``train_config``, ``checkpoint_sha256``,
    ``data_fingerprint``, ``git_sha``, ``split``), stored as top-level keys of ``metrics.json``.
    ``breakdown``: :func:`perception.breakdown.compute_breakdown`'s result (JSON and report sections).
    ``write_extra(stage_dir)`` writes further files into the staged report (galleries,
    ``predictions.parquet``) and returns ``{file name: details}``; they are listed in the report and
    are as atomic as the rest.
    """
    out_dir = Path(out_dir)
    metrics = dict(metrics)
    meta = dict(meta)
    config = _resolve_config(meta.pop("config") if "config" in meta else meta.pop("model_config", None))
    predictions = predictions or {}

    confusions: dict[str, np.ndarray] = {}
    for name in CATEGORICAL_NAMES:
        if _has(predictions, "pred_class", name) and _has(predictions, "true_class", name):
            confusions[name] = confusion(predictions["pred_class"][name], predictions["true_class"][name])
    regressions: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for name in REGRESSION_NAMES:
        if _has(predictions, "pred_reg", name) and _has(predictions, "true_reg", name):
            regressions[name] = (np.asarray(predictions["pred_reg"][name], dtype=np.float64).reshape(-1),
                                 np.asarray(predictions["true_reg"][name], dtype=np.float64).reshape(-1))
    by_bin = {name: mae_by_distance_bin(FIELDS[name].denormalise(regressions[name][0]),
                                        FIELDS[name].denormalise(regressions[name][1]), DEFAULT_DISTANCE_BINS)
              for name in DISTANCE_NAMES if name in regressions}

    with _staged_dir(out_dir, REPORT_MARKER, overwrite) as stage:
        plots: list[str] = []
        for name, cm in confusions.items():
            _plot_confusion(stage / f"confusion_{name}.png", cm, name)
            plots.append(f"confusion_{name}.png")
        if by_bin:
            _plot_mae_by_distance(stage / "mae_by_distance.png", by_bin)
            plots.append("mae_by_distance.png")
        for name, (pred, true) in regressions.items():
            _plot_scatter(stage / f"scatter_{name}.png", pred, true, name)
            plots.append(f"scatter_{name}.png")
        if breakdown and breakdown.get("by_detection"):
            plot_detection(stage / "distance_detection.png", breakdown["by_detection"])
            plots.append("distance_detection.png")

        extra = dict(write_extra(stage)) if write_extra is not None else {}
        payload = {
            **{k: v for k, v in (provenance or {}).items()},
            "metrics": metrics,
            "meta": meta,
            "config": config,
            "paper_table_i": PAPER_TABLE_I,
            "confusion": {n: {"tn": cm[0, 0], "fp": cm[0, 1], "fn": cm[1, 0], "tp": cm[1, 1]}
                          for n, cm in confusions.items()},
            "mae_by_distance_m": {n: [{"lo": lo, "hi": hi, "mae_m": mae, "count": count}
                                      for lo, hi, mae, count in bins] for n, bins in by_bin.items()},
            "plots": plots,
            "breakdown": breakdown,
            "files": extra,
            "affordance_spec": spec_as_dict(),
            "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
        }
        (stage / "metrics.json").write_text(_dump_json(payload))
        (stage / "report.md").write_text(_report_markdown(metrics, meta, config, confusions, by_bin, plots,
                                                          provenance or {}, breakdown, extra))
    return out_dir


def _report_markdown(metrics: Mapping[str, Any], meta: Mapping[str, Any], config: Any,
                     confusions: Mapping[str, np.ndarray], by_bin: Mapping[str, list[tuple[float, float, float, int]]],
                     plots: list[str], provenance: Mapping[str, Any] | None = None,
                     breakdown: Mapping[str, Any] | None = None, extra: Mapping[str, Any] | None = None) -> str:
    lines = ["# Perception report", ""]
    about = [[str(k), _meta_cell(v)] for k, v in meta.items()]
    provenance = provenance or {}
    for key in ("checkpoint_sha256", "git_sha"):
        if key in provenance:
            about.append([key, str(provenance[key])])
    if isinstance(provenance.get("data_fingerprint"), Mapping):
        fp = provenance["data_fingerprint"]
        about.append(["data_fingerprint", f"{fp.get('sha256', '')[:16]} ({fp.get('shards')} shards, "
                                          f"{fp.get('frames')} frames)"])
    if isinstance(config, Mapping):
        about += [[f"config.{k}", str(config[k])] for k in ("variant", "preset") if k in config]
    about.append(["samples (n)", str(metrics.get("n", "n/a"))])
    lines += _table(["", ""], ["l", "l"], about)

    lines += ["## Table I: affordance prediction", ""]
    rows = []
    for name in CATEGORICAL_NAMES:
        key = f"iou.{name}"
        counts = f"{metrics.get(f'count.{name}.0', 'n/a')} / {metrics.get(f'count.{name}.1', 'n/a')}"
        rows.append([_label(name), "IoU %", _fmt(metrics.get(key), IOU_DIGITS),
                     _fmt(PAPER_TABLE_I.get(key), IOU_DIGITS), "", counts])
    for name in REGRESSION_NAMES:
        key = f"mae.{name}"
        rows.append([_label(name), "MAE", _fmt(metrics.get(key), MAE_DIGITS),
                     _fmt(PAPER_TABLE_I.get(key), MAE_DIGITS), _physical(metrics, name), _within_d(metrics, name)])
    lines += _table(["Affordance", "Metric", "Ours", "Paper (Table I)", "Ours, physical MAE",
                     "Class counts (0 / 1); distances: MAE with the object within D"],
                    ["l", "l", "r", "r", "r", "r"], rows)

    lines += ["## Categorical affordances in detail", ""]
    rows = []
    for name in CATEGORICAL_NAMES:
        cm = confusions.get(name)
        cells = [str(int(c)) for c in cm.reshape(-1)] if cm is not None else ["n/a"] * 4
        rows.append([_label(name), _fmt(metrics.get(f"iou.{name}"), IOU_DIGITS),
                     _fmt(metrics.get(f"iou_mean.{name}"), IOU_DIGITS), _fmt(metrics.get(f"acc.{name}"), IOU_DIGITS),
                     *cells])
    lines += _table(["Affordance", "IoU % (class 1)", "Mean IoU % (CAL)", "Accuracy %", "TN", "FP", "FN", "TP"],
                    ["l", "r", "r", "r", "r", "r", "r", "r"], rows)

    if by_bin:
        lines += ["## MAE (m) by true distance", ""]
        first = next(iter(by_bin.values()))
        header = ["Affordance"] + [_bin_label(lo, hi) for lo, hi, _, _ in first]
        rows = [[_label(name)] + [f"{_fmt(mae, 2)} (n={count})" for _, _, mae, count in bins]
                for name, bins in by_bin.items()]
        lines += _table(header, ["l"] + ["r"] * (len(header) - 1), rows)

    if breakdown:
        from perception.breakdown import breakdown_markdown

        lines += breakdown_markdown(breakdown)
    galleries = [f for f in (extra or {}) if f.startswith("gallery_")]
    if galleries:
        lines += ["## Error gallery", "", "The most confident misses (false negatives, lowest positive probability "
                  "first) and false alarms (false positives, highest first) of each categorical head: the network's "
                  "input image with truth and prediction written on it, and the LiDAR BEV.", ""]
        lines += [f"![{f}]({f})" for f in galleries] + [""]
    others = [f for f in (extra or {}) if not f.startswith("gallery_")]
    if others:
        lines += ["## Files", ""] + [f"- [`{f}`]({f})" for f in others] + [""]
    lines += ["## Plots", ""]
    lines += [f"- [`{p}`]({p})" for p in plots] or ["- none (no per-sample predictions were given)"]
    lines += ["", "## How computed", "",
              "All metrics are pooled over every test sample (not averaged per batch). A categorical "
              "prediction is the argmax of the head's two logits. IoU is the positive-class IoU "
              "TP / (TP + FP + FN) x 100, as in the paper's Table I; mean IoU is the mean of the class-0 and "
              "class-1 IoU, as CAL reports it (an undefined class is left out). An IoU whose denominator is 0 "
              "(no positive in truth nor prediction) is undefined: shown as n/a here and stored as null in "
              "metrics.json. MAE is the mean |prediction - truth| in the normalised units of "
              "`data_engine.affordances`, the paper's unit: distances min(x, D) / D with D = "
              f"{LOOKAHEAD_DISTANCE:g} m (\"nothing within D\" is D, so those samples count too), lateral "
              "distance x / 2 m and relative angle x / (pi/4), both clipped to [-1, 1]. Predictions are scored "
              "unclipped. The physical MAE denormalises prediction and truth with the same spec (so it is the "
              "normalised MAE times 30 m, 2 m or pi/4 rad). The distance-bin table groups samples by the true "
              "distance in half-open 5 m bins; the last bin holds exactly D. \"MAE with the object within D\" is "
              "the same MAE over the samples whose true distance is below D only (n of them). Tables round to "
              "the paper's precision; metrics.json keeps full precision.", ""]
    return "\n".join(lines)


# ----------------------------------------------------------------------------- write_comparison


def _comparison_header(column: str) -> str:
    kind, name = column.split(".", 1)
    return f"{DISPLAY_NAMES.get(name, name)} IoU % ↑" if kind == "iou" else f"{DISPLAY_NAMES.get(name, name)} MAE ↓"


def _resolve_run(run: Mapping[str, Any] | Path | str) -> dict[str, float]:
    if isinstance(run, Path | str):
        return read_metrics(run)
    if isinstance(run.get("metrics"), Mapping):  # a loaded metrics.json payload
        return _metrics_from_json(run["metrics"])
    return _metrics_from_json(run)


def _value(metrics: Mapping[str, Any], column: str) -> float:
    value = metrics.get(column)
    return math.nan if value is None else float(value)


def no_positives(metrics: Mapping[str, Any], column: str) -> bool:
    """An IoU column on a test set without a single positive (e.g. stop signs in CARLA Town01): the
    IoU is 0 as soon as there is one false positive, which ranks nothing, so it is not ranked."""
    return column.startswith("iou.") and metrics.get(f"count.{column[4:]}.1", 1) == 0


def best_per_column(runs: Mapping[str, Mapping[str, Any]]) -> dict[str, list[str]]:
    """Runs holding the best value of each column (highest IoU, lowest MAE), compared at the displayed
    precision so two numbers that read the same are both bold; NaN and IoUs of test sets without
    positives never win."""
    best: dict[str, list[str]] = {}
    for column in COMPARISON_COLUMNS:
        digits = IOU_DIGITS if column.startswith("iou.") else MAE_DIGITS
        shown = {run: round(_value(m, column), digits) for run, m in runs.items() if not no_positives(m, column)}
        finite = {run: v for run, v in shown.items() if not math.isnan(v)}
        if not finite:
            best[column] = []
            continue
        target = max(finite.values()) if column.startswith("iou.") else min(finite.values())
        best[column] = [run for run, v in finite.items() if v == target]
    return best


def write_comparison(runs: Mapping[str, Mapping[str, Any] | Path | str], out_dir: Path, *,
                     reference: Mapping[str, float] | None = None, reference_name: str = "Paper (Table I)",
                     overwrite: bool = True) -> Path:
    """Ablation table over runs (Table III layout): ``comparison.md``, ``comparison.json``, ``comparison.png``.

    ``runs``: run name -> metrics dict (from ``compute_metrics``, a loaded ``metrics.json`` payload,
    or the path of a report / its ``metrics.json``), rows in the given order; variant names
    (``transfuser``, ``latent``, ...) are shown as the paper names them. The best value per column
    is bold. ``reference`` (e.g. :data:`PAPER_TABLE_I`) adds an italic row that is never bolded:
    the paper's numbers come from another simulator and data, so they are context, not a contender.
    """
    out_dir = Path(out_dir)
    resolved = {name: _resolve_run(run) for name, run in runs.items()}
    if not resolved:
        raise ValueError("write_comparison: no runs given")
    best = best_per_column(resolved)

    header = ["Run"] + [_comparison_header(c) for c in COMPARISON_COLUMNS]
    rows = []
    for name, metrics in resolved.items():
        cells = []
        for column in COMPARISON_COLUMNS:
            text = _fmt(_value(metrics, column), IOU_DIGITS if column.startswith("iou.") else MAE_DIGITS)
            if no_positives(metrics, column):
                text += " (no positives)"
            cells.append(f"**{text}**" if name in best[column] else text)
        rows.append([_run_label(name), *cells])
    if reference is not None:
        rows.append([f"*{reference_name}*"] + [
            f"*{_fmt(_value(reference, c), IOU_DIGITS if c.startswith('iou.') else MAE_DIGITS)}*"
            for c in COMPARISON_COLUMNS])
    lines = ["# Perception ablation", ""]
    lines += _table(header, ["l"] + ["r"] * len(COMPARISON_COLUMNS), rows)
    lines += ["IoU: positive-class IoU in % (higher is better); MAE in normalised units (lower is better), "
              "as in the paper's Tables I and III. Bold: the best run per column at the shown precision "
              + ("(the italic reference row is not ranked). " if reference is not None else ". ")
              + "n/a: undefined (0/0 IoU) or missing; \"no positives\": the test set has no positive of that "
              "class, so the IoU only counts false positives and is not ranked.", "",
              "![comparison](comparison.png)", ""]

    payload = {
        "columns": list(COMPARISON_COLUMNS),
        "lower_is_better": {c: c.startswith("mae.") for c in COMPARISON_COLUMNS},
        "runs": {name: {c: _value(m, c) for c in COMPARISON_COLUMNS} | {"n": m.get("n")}
                 for name, m in resolved.items()},
        "best": best,
        "reference": dict(reference) if reference is not None else None,
        "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
    }
    with _staged_dir(out_dir, COMPARISON_MARKER, overwrite) as stage:
        _plot_comparison(stage / "comparison.png", resolved)
        (stage / "comparison.md").write_text("\n".join(lines))
        (stage / "comparison.json").write_text(_dump_json(payload))
    return out_dir


def _plot_comparison(path: Path, runs: Mapping[str, Mapping[str, Any]]) -> None:
    fig = _new_figure(12.0, 4.0)
    groups = (("iou.", "IoU % (higher is better)"), ("mae.", "MAE, normalised (lower is better)"))
    axes = fig.subplots(1, 2, width_ratios=[1, 2])
    for ax, (prefix, title) in zip(axes, groups, strict=True):
        columns = [c for c in COMPARISON_COLUMNS if c.startswith(prefix)]
        x = np.arange(len(columns))
        width = 0.8 / len(runs)
        for i, (name, metrics) in enumerate(runs.items()):
            ax.bar(x + (i - (len(runs) - 1) / 2) * width, [_value(metrics, c) for c in columns], width,
                   label=_run_label(name))
        ax.set_xticks(x, [DISPLAY_NAMES[c.split(".", 1)[1]].replace(" distance", "\ndistance") for c in columns],
                      fontsize=8)
        ax.set_title(title, fontsize=10)
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: bars reach the top
    fig.savefig(path)
