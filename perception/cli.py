"""``mtarl-perception``: thin command-line entry point (train, benchmark, compare)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from data_engine.logs import configure_cli_logging


def _train_config(args: argparse.Namespace):
    """TrainConfig from the parsed options (fields on top of the defaults) and the model overrides."""
    from data_engine.config_cli import config_from_args
    from perception.config import TrainConfig

    given = argparse.Namespace(**vars(args))
    if getattr(given, "split", None) and not hasattr(given, "train_towns"):
        given.train_towns = None  # with a split file: every town of its train subset (else town03 only)
    overrides = {}
    if args.image_size:
        overrides["image_height"], overrides["image_width"] = args.image_size
    if args.signal_view_height:
        overrides["signal_view_height"] = args.signal_view_height
        overrides["signal_view_rows"] = tuple(args.signal_view_rows)
    if args.signal_branch:
        overrides["signal_branch"] = args.signal_branch
    if args.distance_presence:
        overrides["distance_presence"] = True
    return dataclasses.replace(config_from_args(TrainConfig, given), model_overrides=overrides)


def _cmd_train(args: argparse.Namespace) -> int:
    from perception.train import train

    try:
        result = train(_train_config(args))
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{args.out}: {result['steps']} steps, best val loss {result['best_val']:.4f}, "
          f"{result['train_frames']} train / {result['val_frames']} val frames, {result['seconds']:.0f} s")
    return 0


def _cmd_benchmark(args: argparse.Namespace) -> int:
    from perception.evaluate import benchmark, compare

    try:
        if args.compare:
            path = compare([Path(p) for p in args.compare], Path(args.out))
            print(f"comparison: {path}")
            return 0
        if not args.checkpoint or not args.data:
            print("error: --checkpoint and --data are required (or --compare RUN ...)", file=sys.stderr)
            return 2
        towns = tuple(args.towns) if args.towns else None
        metrics = benchmark(Path(args.checkpoint), args.data, Path(args.out), towns=towns,
                            cache_dir=Path(args.cache_dir) if args.cache_dir else None,
                            workers=args.num_workers, split=Path(args.split) if args.split else None,
                            subset=args.subset, gallery=args.gallery)
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps({k: v for k, v in metrics.items() if k.startswith(("iou.", "mae."))}, indent=1))
    print(f"report: {Path(args.out) / 'report.md'}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from data_engine.config_cli import config_from_args
    from perception.demo import PerceptionDemoConfig, run_perception_demo

    try:
        summary = run_perception_demo(config_from_args(PerceptionDemoConfig, args, base=PerceptionDemoConfig(args.out)))
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"perception: {summary['train_frames']} town03 frames, {summary['steps']} steps in "
          f"{summary['train_seconds']:.0f} s -> {summary['checkpoint']}")
    def shown(name: str, iou: float | None) -> str:
        if not summary["positives"].get(name):
            return f"{name} n/a (no positives)"
        return f"{name} {'n/a' if iou is None else f'{iou:.1f}'}"

    print("zero-shot town01 IoU %: " + ", ".join(shown(k, v) for k, v in summary["iou"].items()))
    print(f"perception report: {summary['report']}")
    return 0


def _cmd_split(args: argparse.Namespace) -> int:
    from data_engine.config_cli import config_from_args
    from perception.split import SplitConfig, make_split, write_split

    try:
        manifest = make_split(args.data, config_from_args(SplitConfig, args))
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_split(manifest, Path(args.out))
    totals = ", ".join(f"{k} {v['episodes']} episodes / {v['frames']} frames" for k, v in manifest["totals"].items())
    print(f"{args.out}: {totals}")
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    import subprocess

    from perception.plan import load_plan, run_plan, shell_lines

    try:
        plan = load_plan(args.plan)
        commands = run_plan(plan, Path(args.data), binary=args.mtarl_data, dry_run=not args.run,
                            extra=("--tiny",) if args.tiny else ())
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except subprocess.CalledProcessError as exc:
        print(f"error: generation failed (exit {exc.returncode}): {' '.join(exc.cmd)}", file=sys.stderr)
        return 1
    if not args.run:
        print("\n".join(shell_lines(commands)) if commands else f"# {args.data}: every generation is complete")
        dirs = " ".join(str(Path(args.data) / g.name) for g in plan.generations)
        print(f"# then: mtarl-perception split --data {dirs} --out {Path(args.data) / 'split.json'} "
              f"--zero-shot-towns {' '.join(plan.zero_shot_towns)}")
    else:
        print(f"{args.data}: plan {plan.name} complete ({plan.pool_frames} pool frames); split: "
              f"{Path(args.data) / 'split.json'}")
    return 0


def _image_size(text: str) -> tuple[int, int]:
    try:
        height, width = (int(v) for v in text.lower().split("x"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected HEIGHTxWIDTH, e.g. 96x448, got {text!r}") from exc
    return height, width


def build_parser() -> argparse.ArgumentParser:
    from data_engine.config_cli import add_config_arguments
    from perception.config import TrainConfig
    from perception.demo import PerceptionDemoConfig
    from perception.split import SplitConfig

    parser = argparse.ArgumentParser(prog="mtarl-perception", description="mta-rl perception")
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("train", help="train a TransFuser-style affordance network on data engine shards")
    add_config_arguments(p, TrainConfig)  # one option per TrainConfig field
    # ModelConfig.model_overrides (a dict, no generic form): the network input size and the signal view strip
    p.add_argument("--image-size", type=_image_size, default=None,
                   help="network input HEIGHTxWIDTH of the composite (default: the preset's; cpu 64x352)")
    p.add_argument("--signal-view-height", type=int, default=0,
                   help="rows of a front-camera signal-head strip stacked under the composite (multiple of 32; 0 off)")
    p.add_argument("--signal-view-rows", type=float, nargs=2, default=(0.0, 0.4), metavar=("TOP", "BOTTOM"),
                   help="the strip's rows as fractions of the front camera height")
    p.add_argument("--signal-branch", type=int, default=0, metavar="CHANNELS",
                   help="a small CNN of CHANNELS features on the signal view strip, feeding the red-light head "
                        "(needs --signal-view-height; 0 off)")
    p.add_argument("--distance-presence", action="store_true",
                   help="an 'object within D' head beside each distance head; the distance is D where it says "
                        "absent (ModelConfig.distance_presence)")
    p.set_defaults(func=_cmd_train)
    p = sub.add_parser("benchmark", help="metrics.json + report.md (paper Table I) + plots; --compare for Table III")
    p.add_argument("--checkpoint")
    p.add_argument("--data", nargs="+")
    p.add_argument("--towns", nargs="+", default=None, help="only these towns (default: all in --data)")
    p.add_argument("--out", required=True)
    p.add_argument("--cache-dir", default=None)
    p.add_argument("--num-workers", type=int, default=0, help="processes that build a missing cache")
    p.add_argument("--compare", nargs="+", default=None, help="benchmark report dirs to put in one ablation table")
    p.add_argument("--split", default=None, help="split manifest (with --subset): benchmark one of its subsets")
    p.add_argument("--subset", choices=["train", "val", "test", "zero_shot"], default=None)
    p.add_argument("--gallery", type=int, default=6, help="frames per error gallery sheet (0: none)")
    p.set_defaults(func=_cmd_benchmark)
    p = sub.add_parser("split", help="write the train/val/test split manifest (by episode, stratified by town)")
    p.add_argument("--data", nargs="+", required=True, help="generation directories and/or shard roots")
    p.add_argument("--out", required=True, help="split manifest to write (JSON)")
    add_config_arguments(p, SplitConfig)  # one option per SplitConfig field
    p.set_defaults(func=_cmd_split)
    p = sub.add_parser("plan", help="the generations of a data plan (perception/plans/*.json): print or --run them")
    p.add_argument("plan", help="plan file, e.g. perception/plans/paper.json")
    p.add_argument("--data", required=True, help="data root; generation i goes to DATA/<name>")
    p.add_argument("--run", action="store_true", help="run the missing generations (resumable), then write split.json")
    p.add_argument("--mtarl-data", default="mtarl-data", help="the data engine CLI to call")
    p.add_argument("--tiny", action="store_true", help="tiny sensors (smoke tests of the experiment script)")
    p.set_defaults(func=_cmd_plan)
    p = sub.add_parser("demo", help="make demo: generate, train the cpu preset on town03 for a few minutes, "
                                    "benchmark zero-shot on town01")
    p.add_argument("--out", default="out/demo/perception")
    add_config_arguments(p, PerceptionDemoConfig, exclude=("out",))  # one option per PerceptionDemoConfig field
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    configure_cli_logging(args.verbose)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
