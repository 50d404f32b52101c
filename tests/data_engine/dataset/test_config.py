"""Every config dataclass of the data engine round-trips through its saved JSON; the CLI options derive from them."""

from __future__ import annotations

import dataclasses
import importlib
import json
import pkgutil
from pathlib import Path

import pytest

import data_engine
from data_engine.cli import _generate_config, build_parser
from data_engine.config_cli import cli_fields
from data_engine.config_io import config_from_dict
from data_engine.dataset.config import GenerateConfig, tiny_config
from data_engine.drivers import DriverConfig
from data_engine.expert import ExpertConfig
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.lidar import LidarConfig
from data_engine.sensors.rig import SensorConfig
from data_engine.sensors.weather import WeatherConfig


def _config_classes() -> list[type]:
    found = {}
    for info in pkgutil.walk_packages(data_engine.__path__, "data_engine."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.endswith("Config") and dataclasses.is_dataclass(obj) and obj.__module__ == module.__name__:
                found[f"{obj.__module__}.{name}"] = obj
    return [found[k] for k in sorted(found)]


CONFIGS = _config_classes()


def test_the_package_has_the_expected_configs() -> None:
    names = {c.__name__ for c in CONFIGS}
    assert {"GenerateConfig", "CameraConfig", "LidarConfig", "SensorConfig", "WeatherConfig", "WorldConfig",
            "TrafficConfig", "ExpertConfig"} <= names


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_defaults_round_trip_through_json(cls: type) -> None:
    config = cls(out="/tmp/x") if cls is GenerateConfig else cls()
    saved = json.loads(json.dumps(dataclasses.asdict(config)))  # what config.json holds (tuples are lists)
    assert config_from_dict(cls, saved) == config
    if hasattr(cls, "from_dict"):
        assert cls.from_dict(saved) == config


@pytest.mark.parametrize("config", [
    tiny_config("/tmp/out", towns=("procedural:1", "town01"), vehicles=(3, 7), mcap=True, preset=None),
    SensorConfig(cameras=False, camera=CameraConfig(width=64, height=32, composite_width=140, yaws_deg=(-45.0, 0, 45)),
                 lidar_config=LidarConfig(channels=8, mount=(1.0, 0.0, 2.0)), weather=WeatherConfig(randomize=False)),
], ids=["generate", "sensors"])
def test_non_default_nested_configs_round_trip(config: object) -> None:
    saved = json.loads(json.dumps(config.to_dict()))
    again = type(config).from_dict(saved)
    assert again == config
    assert isinstance(again.to_dict(), dict) and json.loads(json.dumps(again.to_dict())) == saved


def test_from_dict_names_unknown_and_bad_fields() -> None:
    with pytest.raises(ValueError, match=r"manifest\.json: config\.camera: unknown field\(s\) \['fov'\]"):
        GenerateConfig.from_dict({"out": "x", "camera": {"fov": 90}}, where="manifest.json: config")
    with pytest.raises(ValueError, match=r"LidarConfig\.mount: expected 3 values, got 2"):
        LidarConfig.from_dict({"mount": [1.0, 2.0]})
    with pytest.raises(ValueError, match="out"):
        GenerateConfig.from_dict({"episodes": 3})  # the required field is missing
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        GenerateConfig.from_dict({"out": "x", "episodes": 0})  # __post_init__ still validates


def _generate_args(*argv: str):
    return build_parser().parse_args(["generate", *argv])


def test_generate_options_are_the_config_fields() -> None:
    sub = next(a for a in build_parser()._subparsers._group_actions if a.dest == "command").choices["generate"]
    options = {s for a in sub._actions for s in a.option_strings} - {"-h", "--help", "--tiny", "--expert", "--driver"}
    assert options == {flag for _, flag, _ in cli_fields(GenerateConfig)}
    assert "--town" in options and "--towns" not in options and "--camera" not in options
    help_text = sub.format_help()
    assert "record every k-th 10 Hz control step (default: 5)" in " ".join(help_text.split())


def test_generate_args_apply_on_top_of_the_base_config(tmp_path: Path) -> None:
    out = str(tmp_path / "g")
    tiny = _generate_config(_generate_args("--out", out, "--tiny", "--town", "procedural:1", "town01",
                                           "--vehicles", "3", "--mcap", "--crf", "30"))
    assert tiny == tiny_config(out, towns=("procedural:1", "town01"), vehicles=(3,), mcap=True, crf=30)
    assert tiny.warmup_seconds == 0.5 and tiny.camera.width == 64  # the --tiny preset keeps its own values
    full = _generate_config(_generate_args("--out", out, "--episodes", "3", "--weather", "fixed"))
    assert full == GenerateConfig(out=out, episodes=3, weather="fixed")
    with pytest.raises(SystemExit) as exc:
        _generate_args("--out", out, "--weather", "rainy")
    assert exc.value.code == 2
    offsets = _generate_config(_generate_args("--out", out, "--tiny", "--expert", "offset_rate=0.3",
                                              "--expert", "offset_hold=[1, 2]"))
    assert offsets.expert == ExpertConfig(offset_rate=0.3, offset_hold=(1.0, 2.0))
    on_policy = _generate_config(_generate_args("--out", out, "--driver", "factory=policy.onpolicy:perception_driver",
                                                "--driver", 'options={"checkpoint": "p.pt"}',
                                                "--driver", "max_lateral=0.9"))
    assert on_policy.driver == DriverConfig(factory="policy.onpolicy:perception_driver",
                                            options={"checkpoint": "p.pt"}, max_lateral=0.9)
    with pytest.raises(ValueError, match=r"package\.module:name"):
        _generate_config(_generate_args("--out", out, "--driver", "factory=nocolon"))
    assert offsets.camera.width == 64
