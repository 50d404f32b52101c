"""``mtarl-data``: thin command-line entry point; all logic lives in the library."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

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
    from data_engine.demo import run_world_demo

    summary = run_world_demo(Path(args.out), town=args.town, vehicles=args.vehicles, seconds=args.seconds,
                             seed=args.seed)
    bg = summary["background"]
    print(f"top-down view: {summary['topdown_png']}")
    print(f"summary: {Path(args.out) / 'summary.json'}")
    print(f"background: {bg['vehicles']} vehicles, mean {bg['mean_distance_m']} m, collisions {bg['collisions']}, "
          f"red-light crossings {bg['red_light_crossings']}, respawns {bg['respawns']}")
    return 0


def build_parser() -> argparse.ArgumentParser:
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
    p = sub.add_parser("demo", help="run traffic and write a top-down PNG + JSON summary")
    p.add_argument("--out", default="out/demo")
    p.add_argument("--town", default="town03")
    p.add_argument("--vehicles", type=int, default=60)
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO, stream=sys.stderr,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args))
    except NetworkLoadError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
