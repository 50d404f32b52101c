"""Shared fixtures: a tiny randomly initialised perception checkpoint, a hand-built predictions table."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import torch

from data_engine.affordances import AFFORDANCE_NAMES, CATEGORICAL_NAMES, LOOKAHEAD_DISTANCE

TINY_TOWN = "procedural"
TINY = dict(town=TINY_TOWN, route_min_length=150.0, replan_min_length=100.0)


@pytest.fixture(autouse=True)
def single_thread() -> Iterator[None]:
    """Tiny tensors gain nothing from intra-op threads on the shared cores."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="session")
def tiny_checkpoint(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A randomly initialised cpu-preset TransFuser on small inputs, saved by perception's own writer."""
    from perception.config import BEVConfig, ModelConfig
    from perception.models import build_model
    from perception.train import TrainConfig, save_checkpoint

    torch.manual_seed(0)
    cfg = ModelConfig.from_preset("cpu", "transfuser", image_height=64, image_width=128, bev=BEVConfig(size=64),
                                  n_layer=1)
    model = build_model(cfg)
    optimizer = torch.optim.SGD(model.parameters(), lr=0.0)
    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, lambda _: 1.0)
    path = tmp_path_factory.mktemp("perception") / "tiny.pt"
    out = path.parent
    save_checkpoint(path, model, optimizer, scheduler, 0, 0, TrainConfig(data=("none",), out=str(out)), cfg, 0.0, {})
    return path


def predictions_table(n_episodes: int = 6, frames: int = 120, seed: int = 0):
    """A predictions.parquet-shaped table with known error structure: persistent red-light false negatives,
    rare stop-sign false positives, a +1 m vehicle-distance bias with std 0.5 and AR(1) rho 0.8."""
    import pandas as pd

    rng = np.random.default_rng(seed)
    rows = []
    for e in range(n_episodes):
        wrong_red = False
        z = 0.0
        for t in range(frames):
            true = {name: 0.0 for name in AFFORDANCE_NAMES}
            true["lateral_distance"] = float(rng.normal(0, 0.3))
            true["relative_angle"] = float(rng.normal(0, 0.05))
            true["vehicle_distance"] = float(rng.uniform(2, 28))
            for name in ("traffic_light_distance", "stop_sign_distance", "pedestrian_distance"):
                true[name] = LOOKAHEAD_DISTANCE
            true["red_light"] = float(t % 60 < 30)
            pred = dict(true)
            if true["red_light"] == 1:
                wrong_red = rng.random() < (0.8 if wrong_red else 0.05)
                pred["red_light"] = 0.0 if wrong_red else 1.0
            else:
                wrong_red = False
            if rng.random() < 0.02:
                pred["stop_sign"] = 1.0
            z = 0.8 * z + 0.6 * rng.standard_normal()
            pred["vehicle_distance"] = true["vehicle_distance"] + 1.0 + 0.5 * z
            pred["lateral_distance"] = true["lateral_distance"] + 0.1 * rng.standard_normal()
            row = {"episode_id": f"ep{e}", "frame_index": t, "town": "procedural", "speed": 5.0}
            row.update({f"true.{k}": v for k, v in true.items()})
            row.update({f"pred.{k}": v for k, v in pred.items()})
            row.update({f"prob.{k}": pred[k] for k in CATEGORICAL_NAMES})
            rows.append(row)
    return pd.DataFrame(rows)
