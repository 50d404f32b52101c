"""benchmarks/perception_tables.py: the BENCHMARKS tables of the paper-data experiment, from report files."""

import importlib.util
import json
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "perception_tables.py"


@pytest.fixture(scope="module")
def tables():
    spec = importlib.util.spec_from_file_location("perception_tables", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _report(root: Path, name: str, red: float, lateral: float, **extra) -> None:
    metrics = {"iou.red_light": red, "count.red_light.1": 10, "iou.stop_sign": 50.0, "count.stop_sign.1": 0,
               "iou.hazard_stop": 70.0, "count.hazard_stop.1": 5, "mae.lateral_distance": lateral,
               "mae.relative_angle": 0.1, "mae_m_within_d.vehicle_distance": 3.0,
               "mae_m_within_d.traffic_light_distance": 2.0}
    (root / name).mkdir(parents=True)
    (root / name / "metrics.json").write_text(json.dumps({"metrics": metrics} | extra))


def test_seeded_ablation_rows_and_the_seed_spread(tables, tmp_path):
    _report(tmp_path, "ablation-transfuser-s0-heldout", 80.0, 0.10)
    _report(tmp_path, "ablation-transfuser-s1-heldout", 70.0, 0.20)
    _report(tmp_path, "ablation-latent-s0-heldout", 60.0, 0.30)
    text = tables.seeded_ablation_table(tmp_path, ["heldout"])
    rows = [line for line in text.splitlines() if line.startswith("| heldout")]
    assert len(rows) == 4  # 2 transfuser seeds + their mean, 1 latent
    mean = next(r for r in rows if "mean" in r)
    assert "**transfuser**" in mean and "75.0 ± 5.0" in mean and "0.150 ± 0.050" in mean
    assert "no positives" in mean  # stop_sign has no positives in either seed
    assert "| latent | 0 | 60.0 |" in text


def test_image_ab_table_reads_the_distance_breakdown(tables, tmp_path):
    breakdown = {"by_distance": {"red_light": [{"group": "0–10", "iou.red_light": 90.0},
                                               {"group": "10–20", "iou.red_light": 60.0},
                                               {"group": "20–30", "iou.red_light": 20.0}]}}
    _report(tmp_path, "ab-signal-view64-heldout", 65.0, 0.1, breakdown=breakdown,
            checkpoint_sha256="ab" * 32, git_sha="c" * 40, data_fingerprint={"sha256": "d" * 64},
            split={"sha256": "e" * 64, "subset": "test"})
    text = tables.image_ab_table(tmp_path, ["heldout"])
    assert "| heldout | ab-signal-view64 | 65.0 | 90.0 | 60.0 | 20.0 | 2.00 | 70.0 |" in text
    prov = tables.provenance_table(tmp_path, ["ab-signal-view64-heldout", "missing"])
    assert "| ab-signal-view64-heldout | abababababab | dddddddddddd | eeeeeeeeeeee (test) | cccccccccccc |" in prov


def test_light_table_splits_green_and_red_frames_by_standing(tables, tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    (tmp_path / "run-heldout").mkdir()
    pq.write_table(pa.table({
        "light_state": ["green", "green", "green", "red_or_yellow", "red_or_yellow", "none"],
        "speed": [0.0, 0.1, 5.0, 0.0, 6.0, 0.0],
        "pred.red_light": [1.0, 0.0, 0.0, 1.0, 0.0, 1.0]}), tmp_path / "run-heldout" / "predictions.parquet")
    text = tables.light_table(tmp_path, ["run-heldout"])
    row = text.splitlines()[-1]
    assert row == "| `run-heldout` | 50.0 % (n=2) | 0.0 % (n=1) | 100.0 % (n=1) | 0.0 % (n=1) |"
    with pytest.raises(FileNotFoundError, match=r"predictions\.parquet"):
        tables.light_table(tmp_path, ["missing"])
