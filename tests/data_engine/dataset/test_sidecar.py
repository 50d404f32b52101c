"""The shard sidecar describes each episode's world; merges union the maps and refuse mixed sensor rigs."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from data_engine.dataset.generate import generate, tiny_config
from data_engine.dataset.merge import merge_shards
from data_engine.dataset.schema import SIDECAR
from data_engine.dataset.sidecar import differing_fields
from data_engine.dataset.validate import validate
from data_engine.sensors.lidar import LidarConfig
from data_engine.version import code_version, package_version


@pytest.fixture(scope="module")
def generations(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("sidecar")
    # Two densities in one shard (episodes 0 and 1) and a second shard (episode 2).
    mixed = base / "mixed"
    generate(tiny_config(str(mixed), towns=("procedural:1",), episodes=3, frames_per_episode=3, vehicles=(2, 3),
                         episodes_per_shard=2))
    other_town = base / "other_town"
    generate(tiny_config(str(other_town), towns=("procedural:2",), episodes=1, frames_per_episode=3, vehicles=(2,)))
    other_lidar = base / "other_lidar"
    generate(tiny_config(str(other_lidar), towns=("procedural:1",), episodes=1, frames_per_episode=3, vehicles=(2,),
                         lidar=LidarConfig(channels=4, azimuth_steps=128)))
    return {"mixed": mixed, "other_town": other_town, "other_lidar": other_lidar}


def _sidecar(root: Path) -> dict:
    return json.loads((root / SIDECAR).read_text())


def test_each_episode_carries_its_own_world_config(generations: dict[str, Path]) -> None:
    side = _sidecar(generations["mixed"] / "shard-000-0000")
    assert side["code_version"] == code_version() and side["code_version"].startswith(package_version())
    assert json.loads((generations["mixed"] / "manifest.json").read_text())["code_version"] == code_version()
    assert side["densities"] == [2, 3] and "world" not in side
    assert [e["vehicles"] for e in side["episodes"]] == [2, 3]
    assert [e["world"]["traffic"]["num_vehicles"] for e in side["episodes"]] == [2, 3]
    assert {e["world"]["town"] for e in side["episodes"]} == {"procedural:1"}
    assert validate(generations["mixed"]) == []


def test_validate_reports_an_episode_world_that_does_not_match(generations: dict[str, Path], tmp_path: Path) -> None:
    copy = tmp_path / "gen"
    shutil.copytree(generations["mixed"], copy)
    path = copy / "shard-000-0000" / SIDECAR
    side = json.loads(path.read_text())
    side["episodes"][1]["world"]["traffic"]["num_vehicles"] = 2  # what the old sidecar claimed for every episode
    path.write_text(json.dumps(side))
    problems = validate(copy)
    assert len(problems) == 1 and problems[0].startswith(str(path)), problems
    assert "episodes[1].world" in problems[0] and "with 2 vehicles" in problems[0] and "with 3" in problems[0]


def test_merge_takes_the_union_of_the_maps(generations: dict[str, Path], tmp_path: Path) -> None:
    merged = merge_shards([generations["mixed"], generations["other_town"]], tmp_path / "merged")
    side = _sidecar(merged)
    assert sorted(side["map"]) == ["procedural:1", "procedural:2"] == side["towns"]
    assert side["map"]["procedural:2"] == _sidecar(generations["other_town"] / "shard-000-0000")["map"]["procedural:2"]
    assert [e["world"]["town"] for e in side["episodes"]] == ["procedural:1"] * 3 + ["procedural:2"]
    assert validate(merged) == []


def test_merge_refuses_shards_with_different_sensors(generations: dict[str, Path], tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="sensor configs differ") as exc:
        merge_shards([generations["mixed"], generations["other_lidar"]], tmp_path / "merged")
    message = str(exc.value)
    assert str(generations["mixed"] / "shard-000-0000") in message
    assert str(generations["other_lidar"] / "shard-000-0000") in message
    assert "sensors.config.lidar_config.channels" in message and "sensors.lidar.elevations_rad" in message
    assert not (tmp_path / "merged").exists() and not (tmp_path / "merged.partial").exists()


def test_validate_reports_shards_of_one_generation_with_different_sensors(generations: dict[str, Path],
                                                                          tmp_path: Path) -> None:
    copy = tmp_path / "gen"
    shutil.copytree(generations["mixed"], copy)
    path = copy / "shard-000-0001" / SIDECAR
    side = json.loads(path.read_text())
    side["sensors"]["cameras"]["cam_left"]["fx"] += 1.0
    path.write_text(json.dumps(side))
    problems = validate(copy)
    assert len(problems) == 1 and problems[0].startswith(str(copy)), problems
    assert "shard-000-0000" in problems[0] and "shard-000-0001" in problems[0]
    assert "sensors.cameras.cam_left.fx" in problems[0]


def test_differing_fields_names_dotted_paths() -> None:
    a = {"config": {"camera": {"width": 64, "names": ["l", "r"]}, "lidar": 1}, "x": 0}
    b = {"config": {"camera": {"width": 32, "names": ["l", "r"]}}, "x": 0, "y": 1}
    assert differing_fields(a, b) == ["config.camera.width", "config.lidar", "y"]
    assert differing_fields(a, a) == []
