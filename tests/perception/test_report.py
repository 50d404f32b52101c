"""Reports: every file written, paper numbers next to ours, JSON round trip, atomic output, bold best."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCE_NAMES, CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.config import ModelConfig
from perception.metrics import MetricAccumulator
from perception.report import (
    COMPARISON_COLUMNS,
    PAPER_TABLE_I,
    read_metrics,
    write_comparison,
    write_report,
)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _evaluation(n: int = 200, seed: int = 0, no_stop_signs: bool = False) -> MetricAccumulator:
    rng = np.random.default_rng(seed)
    targets = rng.uniform(0, 1, (n, len(AFFORDANCE_NAMES)))
    targets[: n // 3, AFFORDANCE_INDEX["vehicle_distance"]] = 1.0  # "nothing within D"
    for name in CATEGORICAL_NAMES:
        targets[:, AFFORDANCE_INDEX[name]] = rng.integers(0, 2, n)
    logits = {name: rng.normal(size=(n, 2)) for name in CATEGORICAL_NAMES}
    if no_stop_signs:  # 0/0 positive-class IoU
        targets[:, AFFORDANCE_INDEX["stop_sign"]] = 0
        logits["stop_sign"][:, 0] = 5.0
        logits["stop_sign"][:, 1] = -5.0
    reg = {name: targets[:, AFFORDANCE_INDEX[name]] + rng.normal(0, 0.05, n) for name in REGRESSION_NAMES}
    acc = MetricAccumulator()
    acc.update(logits, reg, targets)
    return acc


META = {"checkpoint": "ckpt/best.pt", "data": "data/test", "split": "test", "towns": ["town05"],
        "config": ModelConfig.from_preset("cpu")}


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(
        (math.isnan(a[k]) and math.isnan(b[k])) if isinstance(a[k], float) and math.isnan(a[k]) else a[k] == b[k]
        for k in a)


def test_write_report_writes_all_files(tmp_path: Path):
    acc = _evaluation()
    metrics = acc.compute()
    out = write_report(tmp_path / "report", metrics, acc.predictions(), META)
    assert out == tmp_path / "report"
    names = {p.name for p in out.iterdir()}
    expected = {"metrics.json", "report.md", "mae_by_distance.png"}
    expected |= {f"confusion_{n}.png" for n in CATEGORICAL_NAMES} | {f"scatter_{n}.png" for n in REGRESSION_NAMES}
    assert names == expected
    for name in names:
        if name.endswith(".png"):
            assert (out / name).read_bytes()[:8] == PNG_MAGIC
    assert not (tmp_path / "report.partial").exists()

    md = (out / "report.md").read_text()
    for key, value in PAPER_TABLE_I.items():
        digits = 2 if key.startswith("iou.") else 3
        assert f"{value:.{digits}f}" in md
        assert f"{metrics[key]:.{digits}f}" in md
    for name in expected - {"metrics.json", "report.md"}:
        assert name in md  # every plot is named in the report
    assert "m |" in md and "rad (" in md  # physical-unit column
    assert f"{metrics['count.red_light.0']} / {metrics['count.red_light.1']}" in md
    within, metres = metrics["mae_within_d.vehicle_distance"], metrics["mae_m_within_d.vehicle_distance"]
    assert f"{within:.3f} ({metres:.1f} m, n={metrics['count_within_d.vehicle_distance']})" in md
    assert "How computed" in md and "ckpt/best.pt" in md and "town05" in md


def test_metrics_json_round_trips(tmp_path: Path):
    acc = _evaluation()
    metrics = acc.compute()
    out = write_report(tmp_path / "r", metrics, acc.predictions(), META)
    data = json.loads((out / "metrics.json").read_text())
    assert data["metrics"] == metrics
    assert _same(read_metrics(out), metrics)
    assert data["meta"]["checkpoint"] == "ckpt/best.pt" and data["meta"]["towns"] == ["town05"]
    assert data["config"] == json.loads(json.dumps(ModelConfig.from_preset("cpu").to_dict()))
    assert ModelConfig.from_dict(data["config"]) == ModelConfig.from_preset("cpu")
    assert data["paper_table_i"] == PAPER_TABLE_I
    counts = data["mae_by_distance_m"]["vehicle_distance"]
    assert counts[-1]["lo"] == counts[-1]["hi"] == 30.0 and counts[-1]["count"] >= 200 // 3
    assert sum(b["count"] for b in counts) == 200


def test_nan_iou_is_null_in_json(tmp_path: Path):
    acc = _evaluation(no_stop_signs=True)
    metrics = acc.compute()
    assert math.isnan(metrics["iou.stop_sign"])
    out = write_report(tmp_path / "r", metrics, acc.predictions(), META)
    text = (out / "metrics.json").read_text()
    assert "NaN" not in text
    data = json.loads(text)
    assert data["metrics"]["iou.stop_sign"] is None
    assert math.isnan(read_metrics(out / "metrics.json")["iou.stop_sign"])
    assert "n/a" in (out / "report.md").read_text()


def test_report_without_predictions_skips_plots(tmp_path: Path):
    metrics = _evaluation().compute()
    cfg = ModelConfig.from_preset("cpu", variant="geometric")
    out = write_report(tmp_path / "r", metrics, None, {"checkpoint": "x", "model_config": cfg.to_dict()})
    assert {p.name for p in out.iterdir()} == {"metrics.json", "report.md"}
    data = json.loads((out / "metrics.json").read_text())
    assert ModelConfig.from_dict(data["config"]) == cfg and "model_config" not in data["meta"]
    md = (out / "report.md").read_text()
    assert "config.variant | geometric" in md and "none (no per-sample predictions" in md


def test_report_replaces_previous_report_but_not_other_dirs(tmp_path: Path):
    acc = _evaluation()
    out = write_report(tmp_path / "r", acc.compute(), acc.predictions(), META)
    acc2 = _evaluation(seed=1)
    write_report(out, acc2.compute(), None, META)
    assert read_metrics(out) == acc2.compute()
    assert not (out / "scatter_lateral_distance.png").exists()  # the old report is gone, not mixed in
    with pytest.raises(FileExistsError):
        write_report(out, acc2.compute(), None, META, overwrite=False)
    other = tmp_path / "other"
    other.mkdir()
    (other / "keep.txt").write_text("x")
    with pytest.raises(FileExistsError):
        write_report(other, acc2.compute(), None, META)
    assert [p.name for p in other.iterdir()] == ["keep.txt"] and (other / "keep.txt").read_text() == "x"
    empty = tmp_path / "empty"
    empty.mkdir()
    write_report(empty, acc2.compute(), None, META)
    assert read_metrics(empty) == acc2.compute()


def test_failed_report_leaves_nothing(tmp_path: Path):
    acc = _evaluation()
    bad = acc.predictions()
    bad["pred_class"]["red_light"] = bad["pred_class"]["red_light"] + 5  # not 0/1 -> confusion raises
    with pytest.raises(ValueError):
        write_report(tmp_path / "r", acc.compute(), bad, META)
    assert not (tmp_path / "r").exists() and not (tmp_path / "r.partial").exists()

    class Boom:
        def __str__(self) -> str:
            raise RuntimeError("boom")

    with pytest.raises(RuntimeError):
        write_report(tmp_path / "r", acc.compute(), acc.predictions(), {"checkpoint": Boom()})
    assert list(tmp_path.iterdir()) == []


def _run(iou: float, mae: float) -> dict:
    out: dict = {"n": 10}
    for c in COMPARISON_COLUMNS:
        out[c] = iou if c.startswith("iou.") else mae
    return out


def test_write_comparison_bolds_best_per_column(tmp_path: Path):
    runs = {"transfuser": _run(90.0, 0.100), "latent": _run(80.0, 0.200), "geometric": _run(85.0, 0.050),
            "image_only": _run(70.0, 0.300)}
    runs["latent"]["iou.stop_sign"] = 95.0  # best IoU in one column only
    runs["image_only"]["mae.relative_angle"] = 0.001
    runs["geometric"]["iou.hazard_stop"] = math.nan  # NaN never wins, shown n/a
    out = write_comparison(runs, tmp_path / "cmp", reference=PAPER_TABLE_I)
    assert {p.name for p in out.iterdir()} == {"comparison.md", "comparison.json", "comparison.png"}
    assert (out / "comparison.png").read_bytes()[:8] == PNG_MAGIC

    md = (out / "comparison.md").read_text()
    rows = {line.split(" | ")[0].lstrip("| ").strip(): line.split(" | ")[1:] for line in md.splitlines()
            if line.startswith("| ") and "---" not in line}
    header = rows.pop("Run")
    assert len(header) == 9
    assert set(rows) == {"TransFuser", "Latent TF", "Geometric", "Image-only", "*Paper (Table I)*"}
    col = {c: i for i, c in enumerate(COMPARISON_COLUMNS)}

    def cell(run: str, column: str) -> str:
        return rows[run][col[column]].strip(" |")

    assert cell("TransFuser", "iou.red_light") == "**90.00**"
    assert cell("Latent TF", "iou.red_light") == "80.00"
    assert cell("Latent TF", "iou.stop_sign") == "**95.00**"
    assert cell("TransFuser", "iou.stop_sign") == "90.00"
    assert cell("TransFuser", "iou.hazard_stop") == "**90.00**"
    assert cell("Geometric", "iou.hazard_stop") == "n/a"
    assert cell("Geometric", "mae.lateral_distance") == "**0.050**"
    assert cell("TransFuser", "mae.lateral_distance") == "0.100"
    assert cell("Image-only", "mae.relative_angle") == "**0.001**"
    assert cell("Geometric", "mae.relative_angle") == "0.050"
    assert cell("*Paper (Table I)*", "iou.red_light") == "*99.13*"  # reference: never bold even if best
    assert sum(c.count("**") for r in rows.values() for c in r) == 2 * len(COMPARISON_COLUMNS)

    data = json.loads((out / "comparison.json").read_text())
    assert data["best"]["iou.stop_sign"] == ["latent"]
    assert data["best"]["mae.vehicle_distance"] == ["geometric"]
    assert data["runs"]["geometric"]["iou.hazard_stop"] is None
    assert data["reference"] == PAPER_TABLE_I


def test_write_comparison_does_not_rank_iou_without_positives(tmp_path: Path):
    runs = {"transfuser": _run(0.0, 0.1), "latent": _run(0.0, 0.2)}
    for run in runs.values():
        run["count.stop_sign.1"] = 0  # e.g. CARLA Town01: no stop signs, IoU 0 from false positives only
        run["count.red_light.1"] = 12
    runs["latent"]["iou.red_light"] = 40.0
    out = write_comparison(runs, tmp_path / "cmp")
    data = json.loads((out / "comparison.json").read_text())
    assert data["best"]["iou.stop_sign"] == [] and data["best"]["iou.red_light"] == ["latent"]
    md = (out / "comparison.md").read_text()
    assert "0.00 (no positives)" in md and "**0.00 (no positives)**" not in md


def test_write_comparison_ties_and_report_paths(tmp_path: Path):
    a, b = _evaluation(seed=0), _evaluation(seed=0)
    ra = write_report(tmp_path / "a", a.compute(), None, META)
    rb = write_report(tmp_path / "b", b.compute(), None, META)
    loaded = json.loads((rb / "metrics.json").read_text())  # a payload with nulls, as evaluate.compare passes
    out = write_comparison({"run a": ra, "run b": rb / "metrics.json", "latent (run c)": loaded}, tmp_path / "cmp")
    data = json.loads((out / "comparison.json").read_text())
    assert all(v == ["run a", "run b", "latent (run c)"] for v in data["best"].values())  # identical: all bold
    md = (out / "comparison.md").read_text()
    assert "| Latent TF (run c) |" in md
    assert "Paper" not in md.split("\n\n")[1]
