"""mtarl-perception train's options derive from TrainConfig (data_engine.config_cli); documented lines still parse."""

from __future__ import annotations

import json

import pytest

from data_engine.config_cli import cli_fields
from perception.cli import _train_config, build_parser
from perception.config import ModelConfig, TrainConfig


def _config(*argv: str) -> TrainConfig:
    return _train_config(build_parser().parse_args(["train", *argv]))


def test_train_options_are_the_config_fields() -> None:
    sub = next(a for a in build_parser()._subparsers._group_actions if a.dest == "command").choices["train"]
    options = {s for a in sub._actions for s in a.option_strings} - {"-h", "--help"}
    assert options == {flag for _, flag, _ in cli_fields(TrainConfig)} | {
        "--image-size", "--signal-view-height", "--signal-view-rows", "--signal-branch", "--distance-presence"}
    assert "--towns" in options and "--train-towns" not in options and "--model-overrides" not in options
    assert "lambda of each categorical (CE) head (default: 1.0)" in " ".join(sub.format_help().split())


def test_documented_lines_give_the_configs_they_meant() -> None:
    readme = _config("--data", "data/town03", "--out", "runs/cpu-transfuser", "--preset", "cpu", "--variant",
                     "transfuser", "--epochs", "6", "--cache-dir", "data/cache")
    assert readme == TrainConfig(data=("data/town03",), out="runs/cpu-transfuser", epochs=6, cache_dir="data/cache")
    assert readme.train_towns == ("town03",)
    split = _config("--data", "a", "b", "--split", "s.json", "--out", "r", "--batch-size", "16", "--lr", "3e-4",
                    "--num-workers", "2", "--resume", "--variant", "latent", "--epochs", "1000", "--max-steps", "90",
                    "--seed", "1", "--image-size", "128x576", "--augment", "--patience", "2")
    assert split == TrainConfig(data=("a", "b"), out="r", split="s.json", train_towns=None, num_workers=2, resume=True,
                                variant="latent", epochs=1000, max_steps=90, seed=1, augment=True, patience=2,
                                model_overrides={"image_height": 128, "image_width": 576})
    assert split.model_config().image_width == 576
    assert TrainConfig.from_dict(json.loads(json.dumps(split.to_dict()))) == split
    towns = _config("--data", "a", "--split", "s.json", "--towns", "town01", "town02", "--out", "r",
                    "--signal-view-height", "64")
    assert towns.train_towns == ("town01", "town02")
    assert towns.model_overrides == {"signal_view_height": 64, "signal_view_rows": (0.0, 0.4)}
    branch = _config("--data", "a", "--out", "r", "--signal-view-height", "64", "--signal-branch", "32")
    assert branch.model_overrides["signal_branch"] == 32 and branch.model_config().signal_branch == 32


def test_model_config_round_trips_through_json() -> None:
    config = ModelConfig.from_preset("cpu", "latent", signal_view_height=32, signal_view_rows=(0.1, 0.5))
    assert ModelConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config
    with pytest.raises(ValueError, match="unknown field"):
        ModelConfig.from_dict(config.to_dict() | {"layers": 3})


def test_bad_values_are_one_clear_error(capsys) -> None:
    from perception.cli import main

    assert main(["train", "--data", "a", "--out", "r", "--batch-size", "0"]) == 2
    err = capsys.readouterr().err
    assert "TrainConfig.batch_size must be >= 1" in err and err.count("\n") == 1
    with pytest.raises(SystemExit) as exc:
        _config("--data", "a", "--out", "r", "--variant", "resnet")
    assert exc.value.code == 2
