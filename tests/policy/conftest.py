"""Shared fixtures: single-threaded torch, a tiny randomly initialised perception checkpoint."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
import torch

from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig
from data_engine.sensors.rig import SensorConfig

# The sensors the tiny checkpoint's "training data" was recorded with (read back from its sidecar).
TINY_SENSORS = SensorConfig(camera=CameraConfig(width=64, height=32, composite_width=140),
                            lidar_config=LidarConfig(channels=8, azimuth_steps=128))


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
    root = tmp_path_factory.mktemp("perception")
    shard = root / "data" / "shard-000-0000"
    (shard / "meta").mkdir(parents=True)
    (shard / "meta" / "mtarl.json").write_text(json.dumps({"sensors": {"config": TINY_SENSORS.to_dict()}}))
    path = root / "tiny.pt"
    save_checkpoint(path, model, optimizer, scheduler, 0, 0, TrainConfig(data=(str(root / "data"),), out=str(root)),
                    cfg, 0.0, {})
    return path
