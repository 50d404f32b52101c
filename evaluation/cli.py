"""``mtarl-eval``: thin command-line entry point (run, merge, compare, make-routes, report)."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path


def _fail(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return 2


def _cmd_run(args: argparse.Namespace) -> int:
    from data_engine.config_cli import config_from_args
    from evaluation.config import EvalConfig
    from evaluation.runner import EvalInputError, run

    try:
        given = argparse.Namespace(**vars(args))
        if hasattr(given, "routes") and not hasattr(given, "towns"):  # --routes alone: not the paper's towns too
            given.towns = ()
        config = config_from_args(EvalConfig, given, base=EvalConfig(out=args.out))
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
    from data_engine.config_cli import add_config_arguments
    from evaluation.config import EvalConfig

    parser = argparse.ArgumentParser(prog="mtarl-eval", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="evaluate an agent on the fixed routes (town x route x density x repeat)")
    add_config_arguments(p, EvalConfig, exclude=("out",))  # one option per EvalConfig field
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--out", required=True, help="output directory")  # required here, a default for the API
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
