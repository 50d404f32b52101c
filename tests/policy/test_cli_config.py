"""mtarl-policy's options derive from EnvConfig / TrainConfig (data_engine.config_cli); documented lines still parse."""

from __future__ import annotations

import json

import pytest

from data_engine.config_cli import cli_fields, config_from_args
from policy.cli import _env_config, build_parser
from policy.env import EnvConfig
from policy.reward import RewardConfig
from policy.train import TrainConfig


def _sub(name: str):
    return next(a for a in build_parser()._subparsers._group_actions if a.dest == "command").choices[name]


def _options(name: str) -> set[str]:
    return {s for a in _sub(name)._actions for s in a.option_strings} - {"-h", "--help"}


def _negations(cls: type) -> set[str]:
    """The --no-X of the bool fields whose default is True (argparse.BooleanOptionalAction)."""
    return {"--no-" + flag[2:] for f, flag, hint in cli_fields(cls) if hint is bool and f.default is True}


def _train_config(*argv: str) -> TrainConfig:
    args = build_parser().parse_args(["train", *argv])
    return config_from_args(TrainConfig, args, base=TrainConfig(env=_env_config(args), out=args.out))


def test_train_options_are_the_config_fields() -> None:
    env = {flag for _, flag, _ in cli_fields(EnvConfig)} | _negations(EnvConfig)
    train = {flag for _, flag, _ in cli_fields(TrainConfig)} | _negations(TrainConfig)
    assert _options("train") == env | train | {"--reward", "--resume"}
    # the names the READMEs and tests use, where they differ from the field names
    assert {"--vehicles", "--env-seed", "--lr", "--no-pedestrians", "--no-progress", "--net-arch"} <= _options("train")
    assert "--num-vehicles" not in _options("train") and "--sensors" not in _options("train")
    help_text = " ".join(_sub("train").format_help().split())
    assert "background vehicles (default: 60)" in help_text
    assert "hidden layer widths, comma separated (default: 256,256)" in help_text
    assert {"--no-replan", "--seed", "--agent"} <= _options("evaluate-quick")


def test_defaults_are_the_configs_defaults() -> None:
    assert _train_config("--out", "runs/x") == TrainConfig(out="runs/x")


def test_documented_train_line_gives_the_same_config_as_before() -> None:
    cfg = _train_config("--town", "town03", "--vehicles", "60", "--observation", "noisy", "--error-model", "em.json",
                        "--steps", "1000000", "--out", "runs/policy/sac-noisy-sparse", "--reward", "sparse",
                        "--safety-wrapper", "--no-pedestrians", "--env-seed", "4", "--route-min-length", "150",
                        "--seed", "9", "--lr", "1e-3", "--net-arch", "16,16", "--no-progress", "--backend", "sb3")
    env = EnvConfig(town="town03", num_vehicles=60, observation="noisy", error_model="em.json", seed=4,
                    pedestrians=False, reward=RewardConfig(shaping="sparse"), safety_wrapper=True,
                    route_min_length=150.0, replan_min_length=150.0)  # replanned routes no longer than random ones
    assert cfg == TrainConfig(env=env, out="runs/policy/sac-noisy-sparse", steps=1_000_000, seed=9,
                              learning_rate=1e-3, net_arch=(16, 16), progress_bar=False, backend="sb3")
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    assert _train_config("--net-arch", "8", "8", "--out", "x").net_arch == (8, 8)
    assert _train_config("--replan-min-length", "90", "--out", "x").env.replan_min_length == 90.0


def test_evaluate_quick_keeps_its_own_seed_and_no_replan() -> None:
    args = build_parser().parse_args(["evaluate-quick", "--agent", "rule", "--seed", "3", "--no-replan"])
    env = _env_config(args)
    assert args.seed == 3 and env.seed == 0 and env.replan_at_destination is False
    sources = build_parser().parse_args(["compare-sources", "--agent", "rule", "--out", "c.json",
                                         "--error-model", "em.json", "--perception-checkpoint", "p.pt"])
    assert _env_config(sources, observation="predicted").observation == "predicted"


@pytest.mark.parametrize("argv, field", [
    (["--ent-coef", "lots"], "TrainConfig.ent_coef"),
    (["--observation", "predicted"], "EnvConfig.perception_checkpoint"),
    (["--batch-size", "0"], "TrainConfig.batch_size"),
])
def test_bad_values_name_the_field(argv: list[str], field: str) -> None:
    with pytest.raises(ValueError, match=field):
        _train_config(*argv, "--out", "x")
