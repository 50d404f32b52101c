"""``mtarl-eval``: thin command-line entry point (run, merge, compare, make-routes, report)."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path


def _fail(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return 2


def _towns(args: argparse.Namespace) -> tuple[str, ...]:
    """--towns as given; without --towns and --routes, the paper's three towns."""
    if args.towns is not None:
        return tuple(args.towns)
    return () if args.routes else ("town01", "town02", "town03")


def _cmd_run(args: argparse.Namespace) -> int:
    from evaluation.config import EvalConfig
    from evaluation.runner import EvalInputError, run

    try:
        config = EvalConfig(out=args.out, agent=args.agent, observation=args.observation, perception=args.perception,
                            error_model=args.error_model,
                            towns=_towns(args), routes=tuple(args.routes or ()),
                            densities=tuple(args.densities), repeats=args.repeats, max_routes=args.max_routes,
                            pedestrians=not args.no_pedestrians, seed=args.seed, time_cap_base_s=args.time_cap_base,
                            time_cap_min_speed_mps=args.time_cap_min_speed, workers=args.workers,
                            torch_threads=args.torch_threads,
                            shard_index=args.shard_index, num_shards=args.num_shards, resume=args.resume,
                            record_episodes=tuple(args.record_episode or ()), report=not args.no_report)
        info = run(config, progress=not args.quiet)
    except (EvalInputError, ValueError, FileNotFoundError) as exc:
        return _fail(str(exc).splitlines()[0])
    done = info["provenance"].get("complete")
    print(f"{len(info['per_episode'])} episodes -> {args.out}/episodes.csv"
          f"{'' if done else ' (this shard; join shards with mtarl-eval merge)'}; report: {args.out}/report.md")
    return 0


def _cmd_merge(args: argparse.Namespace) -> int:
    from evaluation.runner import EvalInputError, merge

    try:
        info = merge(args.dirs, args.out)
    except (EvalInputError, ValueError, FileNotFoundError) as exc:
        return _fail(str(exc).splitlines()[0])
    print(f"{len(info['per_episode'])} episodes -> {args.out}/episodes.csv; report: {args.out}/report.md")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from evaluation.report import compare

    try:
        path = compare([Path(d) for d in args.dirs], Path(args.out), density=args.density, names=args.names)
    except (ValueError, FileNotFoundError) as exc:
        return _fail(str(exc).splitlines()[0])
    print(f"comparison: {path}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from evaluation.report import write_report

    try:
        path = write_report(Path(args.dir))
    except (ValueError, FileNotFoundError) as exc:
        return _fail(str(exc).splitlines()[0])
    print(f"report: {path}")
    return 0


def _cmd_make_routes(args: argparse.Namespace) -> int:
    from data_engine.sim.sumo_net import NetworkLoadError
    from evaluation.routes import make_routes

    try:
        payload = make_routes(args.town, count=args.count, seed=args.seed, out=args.out, target_length=args.length)
    except (NetworkLoadError, ValueError, OSError) as exc:
        return _fail(str(exc).splitlines()[0])
    s = payload["summary"]
    print(f"{args.out}: {len(payload['routes'])} routes on {payload['label']}, mean {s['mean_length_m']:.0f} m, "
          f"{s['signalised_junctions']} signalised junctions, {s['routes_with_stop_sign']} routes with a stop sign")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mtarl-eval", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="evaluate an agent on the fixed routes (town x route x density x repeat)")
    p.add_argument("--agent", default="expert", help="expert | rule | random | sac:PATH")
    p.add_argument("--observation", default="ground_truth", help="ground_truth | noisy | predicted")
    p.add_argument("--perception", help="perception checkpoint (with --observation predicted)")
    p.add_argument("--error-model", help="fitted perception error model JSON (with --observation noisy)")
    p.add_argument("--towns", nargs="*",
                   help="built-in towns (shipped routes) or route files (.json); default town01 town02 town03")
    p.add_argument("--routes", nargs="*", help="route files made by make-routes")
    p.add_argument("--densities", nargs="+", type=int, default=[20, 40, 60], help="background vehicles")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--max-routes", type=int, help="only the first N routes of each file (smoke runs)")
    p.add_argument("--no-pedestrians", action="store_true")
    p.add_argument("--seed", type=int, default=0, help="base seed of the episode seed formula")
    p.add_argument("--time-cap-base", type=float, default=60.0, help="s; cap = base + length / min speed")
    p.add_argument("--time-cap-min-speed", type=float, default=2.0, help="m/s")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--torch-threads", type=int, default=1, help="torch threads per worker (SAC / perception)")
    p.add_argument("--shard-index", type=int, default=0)
    p.add_argument("--num-shards", type=int, default=1)
    p.add_argument("--resume", action="store_true", help="skip episodes whose records exist in --out")
    p.add_argument("--record-episode", nargs="*", help="episode keys town/route_id/density/repeat to film (MP4)")
    p.add_argument("--no-report", action="store_true")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("merge", help="join shard directories of one evaluation")
    p.add_argument("dirs", nargs="+")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_merge)

    p = sub.add_parser("compare", help="side-by-side table of evaluation directories (Table VII layout)")
    p.add_argument("dirs", nargs="+")
    p.add_argument("--names", nargs="*", help="row names (default: each directory's agent)")
    p.add_argument("--density", type=int, default=60)
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("make-routes", help="select fixed evaluation routes on a town or a SUMO net")
    p.add_argument("--town", required=True, help="town01 | town02 | town03 | procedural[:seed] | PATH.net.xml")
    p.add_argument("--count", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--length", type=float, help="target route length in m (default: the paper's for the town)")
    p.add_argument("--out", required=True)
    p.set_defaults(func=_cmd_make_routes)

    p = sub.add_parser("report", help="(re)write report.md and plots of an evaluation directory")
    p.add_argument("dir")
    p.set_defaults(func=_cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
