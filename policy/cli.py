"""``mtarl-policy``: train | evaluate-quick | compare-sources | fit-error-model | plot | curve | demo (thin CLI)."""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from data_engine.config_cli import add_config_arguments, config_from_args
from data_engine.sim.planner import RouteError
from policy.env import EnvConfig
from policy.error_model import ErrorModelError
from policy.reward import RewardConfig

if TYPE_CHECKING:
    from policy.train import TrainConfig

BAD_INPUT = (ValueError, FileNotFoundError, RouteError, ErrorModelError)


_ENV = "env."  # namespace prefix of the EnvConfig options (EnvConfig.seed is --env-seed, apart from --seed)
_REWARD = "reward."
_REWARD_CLI = ("shaping",)  # RewardConfig fields on the command line (--reward); the coefficients stay in code


def _env_args(p: argparse.ArgumentParser) -> None:
    """One option per EnvConfig field and RewardConfig.shaping (help, names, defaults: the field metadata)."""
    add_config_arguments(p, EnvConfig, dest_prefix=_ENV)
    coefficients = [f.name for f in dataclasses.fields(RewardConfig) if f.name not in _REWARD_CLI]
    add_config_arguments(p, RewardConfig, exclude=coefficients, dest_prefix=_REWARD)


def _env_config(args: argparse.Namespace, **overrides: object) -> EnvConfig:
    from data_engine.sim.towns import load_town

    given = argparse.Namespace(**vars(args))
    for name, value in overrides.items():
        setattr(given, _ENV + name, value)
    if not hasattr(given, _ENV + "replan_min_length"):  # routes planned at the destination: no longer than random ones
        route_min_length = getattr(given, _ENV + "route_min_length", EnvConfig.route_min_length)
        setattr(given, _ENV + "replan_min_length", min(EnvConfig.replan_min_length, route_min_length))
    reward = config_from_args(RewardConfig, given, dest_prefix=_REWARD)
    cfg = config_from_args(EnvConfig, given, base=EnvConfig(reward=reward), dest_prefix=_ENV)
    load_town(cfg.town)  # unknown town / unreadable net -> one clear error before anything starts
    return cfg


def _check_sources(cfg: EnvConfig) -> None:
    """Fail before training starts (and before workers fork) on a bad checkpoint or error model."""
    if cfg.observation == "noisy":
        from policy.error_model import ErrorModel

        ErrorModel.load(Path(cfg.error_model))  # type: ignore[arg-type]
    if cfg.observation == "predicted":
        path = Path(cfg.perception_checkpoint)  # type: ignore[arg-type]
        if not path.is_file():
            raise FileNotFoundError(f"{path}: perception checkpoint not found")


def _train_config(args: argparse.Namespace) -> TrainConfig:
    """The TrainConfig of ``mtarl-policy train``; ``--resume`` without ``--backend`` keeps the run's backend (an
    ``auto`` that resolves differently since, e.g. sbx-rl installed later, must not refuse the resume)."""
    from policy.train import TrainConfig, saved_config

    env_cfg = _env_config(args)
    base = TrainConfig(env=env_cfg, out=args.out)
    saved = saved_config(Path(args.out)) if args.resume and not hasattr(args, "backend") else None
    if saved is not None and saved.get("backend") in ("sb3", "sbx"):
        base = dataclasses.replace(base, backend=saved["backend"])
    return config_from_args(TrainConfig, args, base=base)


def _cmd_train(args: argparse.Namespace) -> int:
    from policy.train import train

    cfg = _train_config(args)
    _check_sources(cfg.env)
    final = train(cfg, resume=args.resume)
    print(f"{final}: trained to {cfg.steps} steps; curves in {Path(args.out) / 'reward_curve.png'}")
    return 0


def _cmd_evaluate_quick(args: argparse.Namespace) -> int:
    from policy.quick_eval import QuickEvalConfig, evaluate_quick

    run = config_from_args(QuickEvalConfig, args)
    env_cfg = _env_config(args)
    result = evaluate_quick(env_cfg, run)
    s = result["summary"]
    print(f"{run.agent} on {env_cfg.town} ({env_cfg.observation}, {env_cfg.num_vehicles} vehicles), "
          f"{s['episodes']} episodes: "
          f"reward {s['mean_reward']:.1f}, distance {s['mean_distance_m']:.0f} m, progress "
          f"{s['mean_progress']:.2f} routes, speed {s['mean_speed_kmh']:.1f} km/h, ends {s['terminations']}")
    return 0


def _cmd_compare_sources(args: argparse.Namespace) -> int:
    from policy.quick_eval import CompareSourcesConfig, compare_sources

    run = config_from_args(CompareSourcesConfig, args)
    configs = {}
    for source in run.sources:
        configs[source] = _env_config(args, observation=source)
        _check_sources(configs[source])
    result = compare_sources(configs, run)
    for name, entry in result["sources"].items():
        d = entry["driving"]
        print(f"{name}: reward {d['mean_reward']:.1f}, distance {d['mean_distance_m']:.0f} m, progress "
              f"{d['mean_progress']:.2f}, ends {d['terminations']}")
    print(f"details: {run.out}")
    return 0


def _cmd_fit_error_model(args: argparse.Namespace) -> int:
    from policy.error_model import FitErrorModelConfig, fit_error_model

    model, path = fit_error_model(config_from_args(FitErrorModelConfig, args))
    summary = ", ".join(f"{k} {v:.3f}" for k, v in model.summary().items() if "rate" in k)
    print(f"{path}: fitted on {model.meta['frames']} frames / {model.meta['episodes']} episodes; {summary}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from policy.demo import PolicyDemoConfig, run_policy_demo

    config = config_from_args(PolicyDemoConfig, args)
    summary = run_policy_demo(config)
    for name, s in summary["agents"].items():
        print(f"{name:>7}: reward {s['mean_reward']:8.1f}  distance {s['mean_distance_m']:6.0f} m  "
              f"progress {s['mean_progress']:.2f}  ends {s['terminations']}")
    print(f"{config.out}/policy_demo.json, reward curve {summary['reward_curve']}")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from policy.train import PlotConfig, plot_runs

    config = config_from_args(PlotConfig, args, base=PlotConfig(out=args.out, runs=tuple(args.run)))
    out = plot_runs(config)
    if out is None:
        raise ValueError(f"--run: no episodes in {[r.partition('=')[2] for r in config.runs]} to plot")
    print(f"{out}: reward curves of {', '.join(r.partition('=')[0] for r in config.runs)}")
    return 0


def _cmd_curve(args: argparse.Namespace) -> int:
    from policy.progress import CurveConfig, curve_table

    print("\n".join(curve_table(config_from_args(CurveConfig, args))))
    return 0


def build_parser() -> argparse.ArgumentParser:
    from policy.demo import PolicyDemoConfig
    from policy.error_model import FitErrorModelConfig
    from policy.progress import CurveConfig
    from policy.quick_eval import CompareSourcesConfig, QuickEvalConfig
    from policy.train import PlotConfig, TrainConfig

    parser = argparse.ArgumentParser(prog="mtarl-policy", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("train", help="SAC on DrivingEnv (paper Table II defaults), resumable")
    _env_args(p)
    add_config_arguments(p, TrainConfig, exclude=("out",))  # one option per TrainConfig field
    p.add_argument("--out", required=True, help="run directory")  # the config's default suits the API, not a CLI
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its latest checkpoint")
    p.set_defaults(func=_cmd_train)

    p = sub.add_parser("evaluate-quick", help="a few seeded episodes of one agent (sanity check, not mtarl-eval)")
    _env_args(p)
    add_config_arguments(p, QuickEvalConfig)
    p.set_defaults(func=_cmd_evaluate_quick)

    p = sub.add_parser("compare-sources", help="one agent, same seeds, several sources (noisy vs predicted)")
    _env_args(p)
    add_config_arguments(p, CompareSourcesConfig)
    p.set_defaults(func=_cmd_compare_sources)

    p = sub.add_parser("fit-error-model", help="fit the noisy-observation error model from predictions.parquet")
    add_config_arguments(p, FitErrorModelConfig)
    p.set_defaults(func=_cmd_fit_error_model)

    p = sub.add_parser("demo", help="train a small SAC for a few minutes on a procedural town and compare agents")
    add_config_arguments(p, PolicyDemoConfig)
    p.set_defaults(func=_cmd_demo)

    p = sub.add_parser("plot", help="reward curves of several runs in one figure (Fig. 4 style)")
    add_config_arguments(p, PlotConfig)
    # PlotConfig.runs (cli=None): repeatable, which config_cli's one-option-per-field form does not express
    p.add_argument("--run", action="append", required=True, help="LABEL=RUN_DIR (repeatable)")
    p.set_defaults(func=_cmd_plot)

    p = sub.add_parser("curve", help="learning-curve table of a run's progress.csv (markdown, per env-step window)")
    add_config_arguments(p, CurveConfig)
    p.set_defaults(func=_cmd_curve)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    try:
        return args.func(args)
    except BAD_INPUT as exc:
        print(f"mtarl-policy {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
