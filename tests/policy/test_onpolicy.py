"""On-policy perception data: the rule agent on a frozen checkpoint drives a real generation (policy.onpolicy)."""

from __future__ import annotations

import hashlib
import json
from dataclasses import replace

import pytest

from data_engine.dataset.generate import generate, tiny_config
from data_engine.drivers import DriverConfig
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.rig import SensorConfig, SensorRig
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.world import World, WorldConfig
from policy.onpolicy import perception_driver

FACTORY = "policy.onpolicy:perception_driver"


def test_a_generation_driven_by_the_rule_agent_on_perception(tmp_path, tiny_checkpoint) -> None:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    config = tiny_config(str(tmp_path / "gen"), towns=("town01",), vehicles=(0,), episodes=1, frames_per_episode=12,
                         pedestrian_rate=0.0,
                         driver=DriverConfig(factory=FACTORY, options={"checkpoint": str(tiny_checkpoint)}))
    manifest = generate(config)
    assert manifest["frames"] == 12
    shard = tmp_path / "gen" / manifest["shards"][0]["name"]
    episode = json.loads((shard / "meta" / "mtarl.json").read_text())["episodes"][0]
    summary = episode["driver"]
    assert summary["factory"] == FACTORY and summary["steps"] > 12
    assert summary["driver"]["agent"] == "rule" and summary["driver"]["variant"] == "transfuser"
    assert summary["driver"]["checkpoint_sha256"] == hashlib.sha256(tiny_checkpoint.read_bytes()).hexdigest()
    assert set(summary["takeovers"]) == {"lane", "constraint", "standstill"}
    assert 0.0 <= summary["driver_fraction"] <= 1.0
    ds = LeRobotDataset(f"mtarl/{shard.name}", root=shard, video_backend="pyav")
    assert len(ds) == 12
    # A resume with another driver is another plan: refused, the data is not mixed.
    other = replace(config, resume=True, driver=replace(config.driver, max_lateral=0.5))
    with pytest.raises(ValueError, match="different plan"):
        generate(other)


def test_perception_driver_rejects_bad_options_and_other_sensors(tiny_checkpoint, tmp_path) -> None:
    world = World.from_config(WorldConfig(town="town01", traffic=TrafficConfig(num_vehicles=0)))
    base = tiny_config(str(tmp_path))
    rig = SensorRig(world, SensorConfig(camera=base.camera, lidar_config=base.lidar))
    try:
        with pytest.raises(ValueError, match="options need 'checkpoint'"):
            perception_driver(world, rig, {})
        with pytest.raises(ValueError, match=r"unknown option\(s\) \['seed'\]"):
            perception_driver(world, rig, {"checkpoint": str(tiny_checkpoint), "seed": 1})
        with pytest.raises(FileNotFoundError, match="not found"):
            perception_driver(world, rig, {"checkpoint": str(tmp_path / "none.pt")})
        with pytest.raises(ValueError, match="drives on the truth"):
            perception_driver(world, rig, {"checkpoint": str(tiny_checkpoint), "agent": "expert"})
        driver = perception_driver(world, rig, {"checkpoint": str(tiny_checkpoint)})
        world.reset(3)
        rig.reset(3)
        control = driver.act(None, 0.1)
        assert -1.0 <= control.steer <= 1.0 and -1.0 <= control.long <= 1.0
    finally:
        rig.close()
    wide = SensorRig(world, SensorConfig(camera=CameraConfig(width=96, height=32, composite_width=200),
                                         lidar_config=base.lidar))
    try:
        with pytest.raises(ValueError, match=r"sensors differ .* camera fields \['composite_width', 'width'\]"):
            perception_driver(world, wide, {"checkpoint": str(tiny_checkpoint)})
    finally:
        wide.close()
