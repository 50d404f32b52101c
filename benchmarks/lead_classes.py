"""Which leads the vehicle-distance head misses: every benchmarked frame's lead, by kind, from a replay.

    .venv/bin/python benchmarks/lead_classes.py reports/perception-v4-lane10-signal64-sb32-heldout \\
        --plan perception/plans/paper-session-v4.json

The data engine's episodes are seeded, so the world and expert of a benchmarked episode can be replayed without
the sensors (``EpisodeRunner.run(render=False)``), from its generation in the plan (the episode id names town,
vehicles and seed). Per recorded frame with a lead within D the replay names the lead's kind:

- ``parked``: a parked car;
- ``crossing_or_oncoming``: a background car heading more than 45 deg off the route where it is;
- ``past_a_junction``: the route from the ego's front to the lead runs through a junction connector (the lead
  stands in or beyond a junction the route takes, which the cameras see as one of several roads);
- ``same_road``: the rest, a lead on the road ahead.

and whether it stands (< 0.5 m/s). Joined with the report's ``predictions.parquet`` on (episode, frame): per kind
and true-distance bin, n, MAE, the share read as absent (``perception.breakdown.ABSENT_MARGIN``) and the median
prediction. The replay is checked against the recording: the replayed ``vehicle_distance`` must equal the
recorded truth (``replay_check`` in the JSON; a frame that differs by more than 0.05 m is left out and counted).
The same replay says for every frame whether the ego is inside a lane-change blend of its route
(``data_engine.dataset.episode.in_lane_change``), which data recorded before 2026-12-25 lacks: ``lane_change``
holds :func:`perception.breakdown.lane_change_scores` of the report's lateral and heading predictions.
Writes ``<report>/lead_classes.json``.
"""

from __future__ import annotations

import argparse
import collections
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import report_provenance, write_result
from data_engine.affordances import LOOKAHEAD_DISTANCE
from perception.breakdown import ABSENT_MARGIN, lane_change_scores
from perception.predictions import affordance_matrices, read_predictions

LEAD_KINDS = ("same_road", "past_a_junction", "crossing_or_oncoming", "parked")
CROSSING_ANGLE = math.radians(45.0)
STANDING_SPEED = 0.5  # m/s
DISTANCE_BINS = ((0.0, 10.0), (10.0, 20.0), (20.0, LOOKAHEAD_DISTANCE))
MATCH_TOLERANCE = 0.05  # m between the replayed and the recorded vehicle_distance


def episode_sources(plan_path: Path) -> dict[tuple[str, int, int], tuple[Any, Any]]:
    """(town, vehicles, seed) -> (GenerateConfig, EpisodeSpec) of every episode the plan generates."""
    from data_engine.cli import _generate_config, build_parser
    from data_engine.dataset.plan import plan_shards
    from perception.plan import load_plan

    parser = build_parser()
    out: dict[tuple[str, int, int], tuple[Any, Any]] = {}
    for generation in load_plan(plan_path).generations:
        args = parser.parse_args(generation.command(Path("/nonexistent"), binary="mtarl-data")[1:])
        config = _generate_config(args)
        for shard in plan_shards(config):
            for spec in shard.episodes:
                out[(spec.town, spec.vehicles, spec.seed)] = (config, spec)
    return out


def parse_episode_id(episode_id: str) -> tuple[str, int, int]:
    """``town/v<vehicles>/s<seed>/r<recording>`` -> (town, vehicles, seed)."""
    parts = episode_id.split("/")
    if len(parts) != 4 or not parts[1].startswith("v") or not parts[2].startswith("s"):
        raise ValueError(f"episode id {episode_id!r} is not town/v<vehicles>/s<seed>/r<recording>")
    return parts[0], int(parts[1][1:]), int(parts[2][1:])


def lead_kind(world) -> dict[str, Any] | None:
    """The lead's kind (module docstring) and speed; None without a lead within D."""
    oracle = world.oracle
    aff = world.affordances()
    lead = oracle.lead_index()
    if lead is None or aff.vehicle_distance >= LOOKAHEAD_DISTANCE:
        return None
    tr = world.traffic
    if lead >= tr.n:
        return {"kind": "parked", "lead_speed": 0.0}
    route = world.extended_route
    x, y, yaw, speed = float(tr.x[lead]), float(tr.y[lead]), float(tr.yaw[lead]), float(tr.speed[lead])
    k = int(np.argmin((route.xy[:, 0] - x) ** 2 + (route.xy[:, 1] - y) ** 2))
    off = abs(math.remainder(yaw - float(route.heading[k]), 2.0 * math.pi))
    if off > CROSSING_ANGLE:
        return {"kind": "crossing_or_oncoming", "lead_speed": speed}
    s_front = float(world.route_frame().s) + world.ego.cfg.length / 2.0
    between = (route.s >= s_front - world.ego.cfg.length) & (route.s <= s_front + aff.vehicle_distance + 1.0)
    lanes = world.network.lanes
    through_junction = any(lanes[int(lane)].is_connector for lane in np.unique(route.lane[between]))
    return {"kind": "past_a_junction" if through_junction else "same_road", "lead_speed": speed}


def replay_episode(config, spec, frame_indices: set[int]) -> dict[int, dict[str, Any]]:
    """Per wanted recorded frame: the replayed vehicle_distance, the lead's kind and whether the ego is inside
    a lane-change blend."""
    from data_engine.dataset.episode import EpisodeRunner, in_lane_change

    runner = EpisodeRunner(config)
    out: dict[int, dict[str, Any]] = {}
    counter = iter(range(config.frames_per_episode))

    def on_frame(frame, sensors, world, events) -> None:
        index = next(counter)
        if index in frame_indices:
            out[index] = {"vehicle_distance": float(world.affordances().vehicle_distance), "lead": lead_kind(world),
                          "lane_change": in_lane_change(world)}

    try:
        runner.run(spec, on_frame, render=False)
    finally:
        runner.close()
    return out


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per lead kind (and standing / moving), per true-distance bin: n, MAE, read-as-absent %, median pred."""
    absent_at = LOOKAHEAD_DISTANCE - ABSENT_MARGIN

    def stats(group: list[dict[str, Any]]) -> dict[str, Any]:
        if not group:
            return {"n": 0}
        true = np.array([r["true"] for r in group])
        pred = np.array([r["pred"] for r in group])
        return {"n": len(group), "mae": float(np.mean(np.abs(np.minimum(pred, LOOKAHEAD_DISTANCE) - true))),
                "read_absent_pct": 100.0 * float(np.mean(pred >= absent_at)),
                "median_pred": float(np.median(pred)), "median_true": float(np.median(true))}

    out: dict[str, Any] = {}
    for kind in LEAD_KINDS:
        mine = [r for r in rows if r["kind"] == kind]
        entry: dict[str, Any] = {"all": stats(mine)}
        for lo, hi in DISTANCE_BINS:
            entry[f"{lo:g}-{hi:g}"] = stats([r for r in mine if lo <= r["true"] < hi])
        entry["standing"] = stats([r for r in mine if r["lead_speed"] < STANDING_SPEED])
        entry["moving"] = stats([r for r in mine if r["lead_speed"] >= STANDING_SPEED])
        out[kind] = entry
    return out


def markdown(summary: dict[str, Any]) -> list[str]:
    groups = ["all", *(f"{lo:g}-{hi:g}" for lo, hi in DISTANCE_BINS), "standing", "moving"]
    lines = ["| lead | " + " | ".join(groups) + " |", "|---|" + "---:|" * len(groups)]
    for kind, entry in summary.items():
        cells = [f"{e['n']}: {e['read_absent_pct']:.0f} % absent, MAE {e['mae']:.1f}" if e["n"] else "0"
                 for e in (entry[g] for g in groups)]
        lines.append(f"| {kind} | " + " | ".join(cells) + " |")
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report", type=Path, help="a perception report directory with predictions.parquet")
    parser.add_argument("--plan", type=Path, required=True, help="the data plan the report's episodes come from")
    args = parser.parse_args(argv)
    try:
        frame = read_predictions(args.report)
        sources = episode_sources(args.plan)
        wanted: dict[str, set[int]] = collections.defaultdict(set)
        for episode_id, index in zip(frame["episode_id"], frame["frame_index"], strict=True):
            wanted[str(episode_id)].add(int(index))
        missing = [e for e in wanted if parse_episode_id(e) not in sources]
        if missing:
            raise ValueError(f"{args.plan}: no generation makes episodes {missing[:3]} (of {len(missing)})")
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    replayed: dict[tuple[str, int], dict[str, Any]] = {}
    for episode_id in tqdm(sorted(wanted), desc="replaying episodes", unit="episode"):
        config, spec = sources[parse_episode_id(episode_id)]
        for index, value in replay_episode(config, spec, wanted[episode_id]).items():
            replayed[(episode_id, index)] = value
    rows, mismatched, deviations = [], 0, []
    lane_change = np.array([replayed[(str(e), int(i))]["lane_change"]
                            for e, i in zip(frame["episode_id"], frame["frame_index"], strict=True)], dtype=bool)
    for episode_id, index, true, pred in zip(frame["episode_id"], frame["frame_index"],
                                             frame["true.vehicle_distance"], frame["pred.vehicle_distance"],
                                             strict=True):
        value = replayed[(str(episode_id), int(index))]
        if true >= LOOKAHEAD_DISTANCE:
            continue
        deviations.append(abs(value["vehicle_distance"] - float(true)))
        if deviations[-1] > MATCH_TOLERANCE or value["lead"] is None:
            mismatched += 1
            continue
        rows.append({"true": float(true), "pred": float(pred), **value["lead"]})
    summary = summarise(rows)
    true, pred = affordance_matrices(frame)
    result = {"report": str(args.report), "plan": str(args.plan), "absent_margin_m": ABSENT_MARGIN,
              "report_provenance": report_provenance(args.report),
              "replay_check": {"frames_with_a_lead": len(deviations), "matched": len(rows), "left_out": mismatched,
                               "max_abs_deviation_m": float(max(deviations, default=0.0))},
              "by_kind": summary,
              "lane_change": {"frames_inside": int(lane_change.sum()), "frames": len(lane_change),
                              **lane_change_scores(lane_change, true, pred)}}
    write_result(args.report / "lead_classes.json", result, benchmark="lead_classes",
                 reference="the report's own frames; the replay reproduces their recorded vehicle_distance")
    print("\n".join(markdown(summary)))
    for name, rows_ in result["lane_change"].items():
        if isinstance(rows_, list):
            print(name, [(r["group"], r["n"], round(r["mae"], 3), round(r["slope"], 2)) for r in rows_])
    return 0


if __name__ == "__main__":
    sys.exit(main())
