"""mtarl-eval run's options derive from EvalConfig (data_engine.config_cli); the documented lines still parse."""

from __future__ import annotations

import argparse
import json

from data_engine.config_cli import cli_fields, config_from_args
from evaluation.cli import build_parser
from evaluation.config import EvalConfig


def _run_parser() -> argparse.ArgumentParser:
    return next(a for a in build_parser()._subparsers._group_actions if a.dest == "command").choices["run"]


def _config(*argv: str) -> EvalConfig:
    """What _cmd_run builds (--routes alone: only those files)."""
    args = build_parser().parse_args(["run", *argv])
    if hasattr(args, "routes") and not hasattr(args, "towns"):
        args.towns = ()
    return config_from_args(EvalConfig, args, base=EvalConfig(out=args.out))


def test_run_options_are_the_config_fields() -> None:
    options = {s for a in _run_parser()._actions for s in a.option_strings} - {"-h", "--help"}
    negations = {"--no-" + flag[2:] for f, flag, hint in cli_fields(EvalConfig) if hint is bool and f.default is True}
    assert options == {flag for _, flag, _ in cli_fields(EvalConfig)} | negations | {"--quiet"}
    assert {"--time-cap-base", "--time-cap-min-speed", "--record-episode", "--no-pedestrians", "--no-report"} <= options
    help_text = " ".join(_run_parser().format_help().split())
    assert "base seed of the episode seed formula (default: 0)" in help_text
    assert "background vehicles (default: 20 40 60)" in help_text


def test_documented_lines_give_the_configs_they_meant() -> None:
    demo = _config("--agent", "sac:out/demo/policy/sac/final.zip", "--towns", "town01", "town02", "town03",
                   "--max-routes", "1", "--densities", "20", "--repeats", "1", "--workers", "2",
                   "--out", "out/demo/eval/sac-ground_truth")  # Makefile demo
    assert demo == EvalConfig(out="out/demo/eval/sac-ground_truth", agent="sac:out/demo/policy/sac/final.zip",
                              max_routes=1, densities=(20,), repeats=1, workers=2)
    shard = _config("--routes", "routes.json", "--out", "o", "--shard-index", "3", "--num-shards", "8", "--resume",
                    "--record-episode", "town03/town03_00/60/0", "--no-pedestrians", "--no-report",
                    "--time-cap-base", "5", "--time-cap-min-speed", "1.5", "--observation", "predicted",
                    "--perception", "runs/cpu/best.pt")
    assert shard == EvalConfig(out="o", towns=(), routes=("routes.json",), shard_index=3, num_shards=8, resume=True,
                               record_episodes=("town03/town03_00/60/0",), pedestrians=False, report=False,
                               time_cap_base_s=5.0, time_cap_min_speed_mps=1.5, observation="predicted",
                               perception="runs/cpu/best.pt")
    assert EvalConfig.from_dict(json.loads(json.dumps(shard.to_dict()))) == shard
    assert _config("--out", "o") == EvalConfig(out="o")
    both = _config("--routes", "r.json", "--towns", "town01", "--out", "o")
    assert both.towns == ("town01",) and both.routes == ("r.json",)
