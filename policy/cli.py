"""``mtarl-policy``: train | evaluate-quick | compare-sources | fit-error-model | plot | demo (thin CLI)."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from data_engine.config_cli import add_config_arguments, config_from_args
from data_engine.sim.planner import RouteError
from policy.env import OBSERVATION_SOURCES, EnvConfig
from policy.error_model import ErrorModelError
from policy.reward import RewardConfig

BAD_INPUT = (ValueError, FileNotFoundError, RouteError, ErrorModelError)


def _env_args(p: argparse.ArgumentParser) -> None:
    """One option per EnvConfig field (help, names, defaults: the field metadata), plus --reward."""
    add_config_arguments(p, EnvConfig, dest_prefix=_ENV)
    p.add_argument("--reward", choices=("dense", "sparse"), default="dense",
                   help="RewardConfig.shaping: sparse drops R_rule (Table VII)")


_ENV = "env."  # namespace prefix of the EnvConfig options (EnvConfig.seed is --env-seed, apart from --seed)


def _env_config(args: argparse.Namespace, **overrides: object) -> EnvConfig:
    from data_engine.sim.towns import load_town

    given = argparse.Namespace(**vars(args))
    for name, value in overrides.items():
        setattr(given, _ENV + name, value)
    if not hasattr(given, _ENV + "replan_min_length"):  # routes planned at the destination: no longer than random ones
        route_min_length = getattr(given, _ENV + "route_min_length", EnvConfig.route_min_length)
        setattr(given, _ENV + "replan_min_length", min(EnvConfig.replan_min_length, route_min_length))
    cfg = config_from_args(EnvConfig, given, base=EnvConfig(reward=RewardConfig(shaping=args.reward)),
                           dest_prefix=_ENV)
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


def _cmd_train(args: argparse.Namespace) -> int:
    from policy.train import TrainConfig, train

    env_cfg = _env_config(args)
    _check_sources(env_cfg)
    cfg = config_from_args(TrainConfig, args, base=TrainConfig(env=env_cfg, out=args.out))
    final = train(cfg, resume=args.resume)
    print(f"{final}: trained to {cfg.steps} steps; curves in {Path(args.out) / 'reward_curve.png'}")
    return 0


def _cmd_evaluate_quick(args: argparse.Namespace) -> int:
    from policy.quick_eval import evaluate_quick

    env_cfg = _env_config(args)
    result = evaluate_quick(env_cfg, args.agent, args.episodes, args.seed, args.max_steps,
                            Path(args.out) if args.out else None)
    s = result["summary"]
    print(f"{args.agent} on {env_cfg.town} ({env_cfg.observation}, {env_cfg.num_vehicles} vehicles), "
          f"{s['episodes']} episodes: "
          f"reward {s['mean_reward']:.1f}, distance {s['mean_distance_m']:.0f} m, progress "
          f"{s['mean_progress']:.2f} routes, speed {s['mean_speed_kmh']:.1f} km/h, ends {s['terminations']}")
    return 0


def _cmd_compare_sources(args: argparse.Namespace) -> int:
    from policy.quick_eval import compare_sources

    configs = {}
    for source in args.sources:
        configs[source] = _env_config(args, observation=source)
        _check_sources(configs[source])
    result = compare_sources(configs, args.agent, args.episodes, args.seed, args.max_steps, Path(args.out))
    for name, entry in result["sources"].items():
        d = entry["driving"]
        print(f"{name}: reward {d['mean_reward']:.1f}, distance {d['mean_distance_m']:.0f} m, progress "
              f"{d['mean_progress']:.2f}, ends {d['terminations']}")
    print(f"details: {args.out}")
    return 0


def _cmd_fit_error_model(args: argparse.Namespace) -> int:
    from policy.error_model import ErrorModel

    model = ErrorModel.fit_parquet(Path(args.predictions), fps=args.fps)
    path = model.save(Path(args.out))
    summary = ", ".join(f"{k} {v:.3f}" for k, v in model.summary().items() if "rate" in k)
    print(f"{path}: fitted on {model.meta['frames']} frames / {model.meta['episodes']} episodes; {summary}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from policy.demo import PolicyDemoConfig, run_policy_demo

    summary = run_policy_demo(PolicyDemoConfig(out=args.out, steps=args.steps, seed=args.seed))
    for name, s in summary["agents"].items():
        print(f"{name:>7}: reward {s['mean_reward']:8.1f}  distance {s['mean_distance_m']:6.0f} m  "
              f"progress {s['mean_progress']:.2f}  ends {s['terminations']}")
    print(f"{args.out}/policy_demo.json, reward curve {summary['reward_curve']}")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from policy.train import plot_reward_curves

    runs = {}
    for item in args.run:
        label, sep, path = item.partition("=")
        if not sep:
            raise ValueError(f"--run {item!r}: expected LABEL=DIR")
        csv_path = Path(path) / "progress.csv"
        if not csv_path.is_file():
            raise FileNotFoundError(f"{csv_path}: no progress.csv in that run directory")
        runs[label] = csv_path
    out = plot_reward_curves(runs, Path(args.out), window=args.window)
    print(f"{out}: reward curves of {', '.join(runs)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from policy.train import TrainConfig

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
    p.add_argument("--agent", required=True, help="expert | rule | random | sac:PATH")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=0, help="first episode seed")
    p.add_argument("--max-steps", type=int, default=None, help="stop each episode after this many steps")
    p.add_argument("--out", help="JSON with the per-episode records and the summary")
    p.set_defaults(func=_cmd_evaluate_quick)

    p = sub.add_parser("compare-sources", help="one agent, same seeds, several sources (noisy vs predicted)")
    _env_args(p)
    p.add_argument("--sources", nargs="+", choices=OBSERVATION_SOURCES, default=["noisy", "predicted"])
    p.add_argument("--agent", required=True, help="expert | rule | random | sac:PATH")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=0, help="first episode seed")
    p.add_argument("--max-steps", type=int, default=None)
    p.add_argument("--out", required=True, help="JSON with driving summaries and observation errors per source")
    p.set_defaults(func=_cmd_compare_sources)

    p = sub.add_parser("fit-error-model", help="fit the noisy-observation error model from predictions.parquet")
    p.add_argument("--predictions", required=True,
                   help="predictions.parquet of a perception benchmark (or its report directory)")
    p.add_argument("--out", required=True, help="error-model JSON (put it next to the checkpoint)")
    p.add_argument("--fps", type=float, default=None,
                   help="frame rate of frame_index (default: the table's fps column, else 10)")
    p.set_defaults(func=_cmd_fit_error_model)

    p = sub.add_parser("demo", help="train a small SAC for a few minutes on a procedural town and compare agents")
    p.add_argument("--out", required=True)
    p.add_argument("--steps", type=int, default=5000)
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=_cmd_demo)

    p = sub.add_parser("plot", help="reward curves of several runs in one figure (Fig. 4 style)")
    p.add_argument("--run", action="append", required=True, help="LABEL=RUN_DIR (repeatable)")
    p.add_argument("--out", required=True, help="PNG path")
    p.add_argument("--window", type=int, default=20, help="rolling-mean window (episodes)")
    p.set_defaults(func=_cmd_plot)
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
