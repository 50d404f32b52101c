"""benchmarks/inloop_errors.py's pooling and per-step CSV on hand-built steps (no env, no checkpoint)."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from inloop_errors import summarise, write_steps

from data_engine.affordances import AFFORDANCE_NAMES


def _step(lateral_true: float, lateral_pred: float, red_true: float, red_pred: float, junction: bool) -> dict:
    true = dict.fromkeys(AFFORDANCE_NAMES, 0.0) | {"lateral_distance": lateral_true, "red_light": red_true,
                                                 "traffic_light_distance": 20.0}
    pred = dict.fromkeys(AFFORDANCE_NAMES, 0.0) | {"lateral_distance": lateral_pred, "red_light": red_pred,
                                                 "traffic_light_distance": 20.0}
    return {"true": true, "pred": pred, "in_junction": junction, "speed": 0.2, "light_visible": True,
            "action": [0.0, 0.0], "x": 1.0, "y": 2.0, "route_progress": 3.0}


def test_summary_bias_slope_and_flag_rates(tmp_path: Path) -> None:
    # Off junctions the prediction reads half the offset, minus 0.1 m: slope 0.5, bias -0.1 - 0.5 * mean(truth).
    lane = [_step(t, 0.5 * t - 0.1, 0.0, 1.0 if k == 0 else 0.0, False) for k, t in enumerate((-0.4, 0.0, 0.4, 0.8))]
    junction = [_step(0.2, 0.2, 1.0, 0.0, True), _step(-0.2, -0.2, 1.0, 1.0, True)]
    episodes = [{"town": "town01", "seed": 3, "termination": None, "distance_m": 10.0, "_steps": lane + junction}]
    summary = summarise(episodes)
    lateral = summary["continuous"]["lateral_distance"]
    assert lateral["lane"]["slope"] == pytest.approx(0.5)
    assert lateral["lane"]["bias"] == pytest.approx(-0.1 - 0.5 * 0.2)
    assert lateral["junction"]["mae"] == pytest.approx(0.0)
    red = summary["flags"]["red_light"]
    assert red["false_positive"] == {"n": 4, "rate": 0.25}
    assert red["false_negative"] == {"n": 2, "rate": 0.5}
    assert red["false_positive_at_green_standing"]["rate"] == 0.25
    path = tmp_path / "steps.csv.gz"
    write_steps(path, episodes)
    frame = pd.read_csv(path)
    assert len(frame) == 6 and list(frame["step"]) == list(range(6))
    assert frame["pred.lateral_distance"].tolist()[:4] == pytest.approx([-0.3, -0.1, 0.1, 0.3])
