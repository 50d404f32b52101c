"""benchmarks/distance_detection.py on a predictions.parquet written by perception's own writer."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from distance_detection import main

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCE_NAMES, CATEGORICAL_NAMES
from perception.predictions import PREDICTIONS_FILE, predictions_table, write_predictions


def test_writes_the_table_the_plot_and_the_reports_provenance(tmp_path: Path, capsys) -> None:
    n = 8
    true = np.zeros((n, len(AFFORDANCE_NAMES)))
    true[:, [AFFORDANCE_INDEX[a] for a in AFFORDANCE_NAMES[2:6]]] = 30.0
    true[:4, AFFORDANCE_INDEX["vehicle_distance"]] = [2.0, 6.0, 16.0, 22.0]
    pred = true.copy()
    pred[2:4, AFFORDANCE_INDEX["vehicle_distance"]] = 28.5  # the two far leads missed
    frames = {"episode_id": np.array([f"e{i // 4}" for i in range(n)]), "frame_index": np.arange(n) % 4,
              "town": np.array(["town01"] * n), "speed": np.ones(n)}
    prob = np.zeros((n, len(CATEGORICAL_NAMES)))
    write_predictions(tmp_path / PREDICTIONS_FILE, predictions_table(frames, true, pred, prob))
    (tmp_path / "metrics.json").write_text(json.dumps({"checkpoint_sha256": "ab" * 32, "git_sha": "1234567"}))
    assert main([str(tmp_path)]) == 0
    out = json.loads((tmp_path / "distance_detection.json").read_text())
    assert out["report_provenance"]["checkpoint_sha256"] == "ab" * 32 and out["frames"] == n
    rows = {r["group"]: r for r in out["by_distance"]["vehicle_distance"]}
    assert rows["15–20"]["read_absent_pct"] == 100.0 and rows["0–5"]["read_absent_pct"] == 0.0
    assert (tmp_path / "distance_detection.png").stat().st_size > 1000
    assert "| `vehicle_distance` | 15–20 | 1 |" in capsys.readouterr().out
    assert main([str(tmp_path / "missing")]) == 2
