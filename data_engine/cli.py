"""``mtarl-data``: thin command-line entry point; all logic lives in the library."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from data_engine.logs import configure_cli_logging
from data_engine.sim.sumo_net import NetworkLoadError


def _cmd_towns(args: argparse.Namespace) -> int:
    from data_engine.sim.towns import BUILTIN_TOWNS, load_town

    rows = [load_town(name).summary() for name in sorted(BUILTIN_TOWNS)]
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    header = f"{'town':<8} {'lanes':>5} {'lane km':>8} {'junctions':>9} {'lights':>6} {'stop signs':>10}"
    print(header)
    for r in rows:
        print(f"{r['name']:<8} {r['lanes']:>5} {r['lane_km']:>8.2f} {r['junctions']:>9} {r['traffic_lights']:>6} "
              f"{r['stop_signs']:>10}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from data_engine.bench import measure_sensor_speed, measure_world_speed
    from data_engine.sim.towns import load_town

    load_town(args.town)  # fail early with a clear message
    if args.sensors == "none":
        result = measure_world_speed(args.town, args.vehicles, args.steps, seed=args.seed)
        text = (f"{result['town']}: {result['vehicles']} vehicles, {result['steps_per_s']:.0f} sim steps/s "
                f"({result['realtime_factor']:.0f}x real time)")
    else:
        result = measure_sensor_speed(args.town, args.vehicles, args.steps, args.sensors, seed=args.seed)
        text = (f"{result['town']}: {result['vehicles']} vehicles, sensors={args.sensors}: "
                f"{result['frames_per_s']:.1f} frames/s, {result['rays_per_s'] / 1e6:.2f} M LiDAR rays/s")
    print(json.dumps(result) if args.json else text)
    return 0


def _cmd_snapshot(args: argparse.Namespace) -> int:
    from data_engine.sensors.snapshot import write_snapshot
    from data_engine.sim.towns import load_town

    load_town(args.town)
    summary = write_snapshot(Path(args.out), town=args.town, seed=args.seed, vehicles=args.vehicles,
                             warmup_steps=args.warmup_steps)
    print(f"snapshot: {summary['png']} ({summary['lidar_points']} LiDAR points)")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from data_engine.demo import run_full_demo, run_world_demo

    if args.world_only:
        vehicles = 60 if args.vehicles is None else args.vehicles
        summary = run_world_demo(Path(args.out), town=args.town, vehicles=vehicles, seconds=args.seconds,
                                 seed=args.seed)
    else:
        result = run_full_demo(Path(args.out), town=args.town, vehicles=args.vehicles, seconds=args.seconds,
                               seed=args.seed)
        summary = result["world"]
    bg = summary["background"]
    print(f"top-down view: {summary['topdown_png']}")
    print(f"background: {bg['vehicles']} vehicles, mean {bg['mean_distance_m']} m, collisions {bg['collisions']}, "
          f"red-light crossings {bg['red_light_crossings']}, respawns {bg['respawns']}")
    if args.world_only:
        return 0
    print(f"sensor snapshot: {result['snapshot']}")
    print(f"dataset: {result['dataset']} ({result['frames']} frames), valid: {result['valid']}")
    for problem in result["problems"]:
        print(f"  - {problem}")
    print(f"dataset card: {result['card']}")
    return 0 if result["valid"] else 1


def _generate_config(args: argparse.Namespace):
    from dataclasses import replace

    from data_engine.config_cli import apply_overrides, config_from_args
    from data_engine.dataset.generate import GenerateConfig, tiny_config

    base = tiny_config(args.out) if args.tiny else GenerateConfig(out=args.out)
    if args.expert:
        base = replace(base, expert=apply_overrides(base.expert, args.expert, "--expert"))
    if args.driver:
        base = replace(base, driver=apply_overrides(base.driver, args.driver, "--driver"))
    return config_from_args(GenerateConfig, args, base=base)


def _cmd_generate(args: argparse.Namespace) -> int:
    from data_engine.dataset.generate import generate

    try:
        config = _generate_config(args)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        manifest = generate(config)
    except (FileExistsError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"{args.out}: {len(manifest['shards'])} shards, {manifest['episodes']} episodes, {manifest['frames']} frames "
          f"in {manifest['seconds']:.0f} s")
    if manifest["shards"]:
        print(f"dataset card: {Path(args.out) / manifest['shards'][0]['name'] / 'README.md'}")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    from data_engine.dataset.validate import validate

    problems = validate(Path(args.path), max_problems=args.max_problems)
    if problems:
        print(f"{args.path}: INVALID ({len(problems)} problem(s) shown)")
        for problem in problems:
            print(f"  - {problem}")
        return 1
    print(f"{args.path}: valid")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    from data_engine.dataset.info import dataset_info, format_info
    from data_engine.jsonio import dumps

    info = dataset_info(Path(args.path))
    print(dumps(info) if args.json else format_info(info))
    return 0


def _cmd_merge(args: argparse.Namespace) -> int:
    from data_engine.dataset.merge import merge_shards

    try:
        out = merge_shards([Path(p) for p in args.sources], Path(args.out))
    except (FileNotFoundError, FileExistsError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"merged dataset: {out}")
    return 0


def _cmd_export_mcap(args: argparse.Namespace) -> int:
    from data_engine.dataset.mcap_log import export_episode_to_mcap

    try:
        out = export_episode_to_mcap(Path(args.dataset), args.episode, Path(args.out))
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"mcap: {out}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from data_engine.config_cli import add_config_arguments
    from data_engine.dataset.config import GenerateConfig

    parser = argparse.ArgumentParser(prog="mtarl-data", description="mta-rl data engine")
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("towns", help="list the built-in towns with lane km, junctions, lights and stop signs")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_towns)
    p = sub.add_parser("bench", help="measure simulation speed")
    p.add_argument("--town", default="town03", help="built-in name, procedural[:seed] or a .net.xml path")
    p.add_argument("--vehicles", type=int, default=60)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--sensors", choices=["none", "cameras", "lidar", "all"], default="none")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.set_defaults(func=_cmd_bench)
    p = sub.add_parser("snapshot", help="one PNG: composite, raw cameras, LiDAR BEV, map with affordances")
    p.add_argument("--town", default="town03")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--vehicles", type=int, default=40)
    p.add_argument("--warmup-steps", type=int, default=100, help="sim steps before the picture")
    p.add_argument("--out", default="frame.png")
    p.set_defaults(func=_cmd_snapshot)
    p = sub.add_parser("generate", help="expert driving -> sharded LeRobot v3.0 datasets")
    add_config_arguments(p, GenerateConfig)  # one option per GenerateConfig field
    p.add_argument("--tiny", action="store_true", help="tiny sensors (64x32 cameras, 8x128 LiDAR) for smoke tests")
    p.add_argument("--expert", action="append", default=[], metavar="KEY=VALUE",
                   help="an ExpertConfig field (JSON value), repeatable: --expert offset_rate=0.4")
    p.add_argument("--driver", action="append", default=[], metavar="KEY=VALUE",
                   help="a DriverConfig field (JSON value), repeatable; on-policy data (data_engine.drivers): "
                        "--driver factory=policy.onpolicy:perception_driver "
                        "--driver 'options={\"checkpoint\": \"runs/p/best.pt\"}'")
    p.set_defaults(func=_cmd_generate)
    p = sub.add_parser("validate", help="check a generation or shard: schema, values, files, frame counts")
    p.add_argument("path")
    p.add_argument("--max-problems", type=int, default=20)
    p.set_defaults(func=_cmd_validate)
    p = sub.add_parser("info", help="frames, episodes, towns, class balance, size on disk")
    p.add_argument("path")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_cmd_info)
    p = sub.add_parser("merge", help="combine shards into one dataset (lerobot aggregate_datasets)")
    p.add_argument("sources", nargs="+", help="generation directories or shard roots")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_merge)
    p = sub.add_parser("export-mcap", help="convert one episode of a dataset to an .mcap log (Foxglove)")
    p.add_argument("dataset", help="a shard / dataset root")
    p.add_argument("--episode", type=int, default=0)
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_export_mcap)
    p = sub.add_parser("demo", help="the main job: traffic run, sensor snapshot, small validated town03 dataset")
    p.add_argument("--out", default="out/demo")
    p.add_argument("--town", default="town03", help="town of the world run, the snapshot and the dataset")
    p.add_argument("--vehicles", type=int, default=None,
                   help="background vehicles of the world run and snapshot (default 60 / 40) and, when given, the "
                        "dataset's one density (default: 20 and 40)")
    p.add_argument("--seconds", type=float, default=60.0, help="sim seconds of the world run")
    p.add_argument("--seed", type=int, default=0, help="seed of the world run, the snapshot and the dataset")
    p.add_argument("--world-only", action="store_true", help="only the traffic run (PNG + JSON summary)")
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    configure_cli_logging(args.verbose)
    try:
        return int(args.func(args))
    except NetworkLoadError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
