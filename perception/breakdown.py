"""Where the perception errors are: metrics broken down by true distance, light state, weather and town.

Every group is scored with the same pooled metrics as Table I (:func:`group_scores`): the
positive-class IoU of the three categorical heads, the rate at which they predict the positive
class (the false-positive rate in a group without positives, e.g. green lights), and the MAE in
metres of the four distances over the samples with the object within D.

Light state. The dataset records ``observation.affordances`` only, whose ``red_light`` is 1 for
red *and* yellow, so the recorded data cannot tell them apart. :func:`light_states` derives what
it can: every signal programme of the built-in and procedural towns has 3 s yellow phases
(``data_engine.sim.procedural.YELLOW_TIME``, the CARLA nets' ``tlLogic``), so when ``red_light``
switches 0 -> 1 while the same light stays within D (its distance continuous from the previous
frame), the light turned yellow at that moment and the first ``yellow_time * fps`` frames of the
run are ``yellow`` (derived), the rest ``red``. A run that starts with the light entering D or
at the episode start has an unseen onset: ``red_or_yellow``. For the exact state the data engine
must record it per frame (``World.next_light_is_yellow()`` exists; e.g. an
``observation.light_state`` feature: 0 none within D, 1 green, 2 yellow, 3 red).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from itertools import pairwise
from typing import Any

import numpy as np

from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES, LOOKAHEAD_DISTANCE
from perception.metrics import DISTANCE_NAMES, confusion, iou_from_confusion

CATEGORICAL_DISTANCE: dict[str, tuple[str, ...]] = {
    "red_light": ("traffic_light_distance",),
    "stop_sign": ("stop_sign_distance",),
    "hazard_stop": ("vehicle_distance", "pedestrian_distance"),  # the nearer of the two
}
"""The true distance a categorical affordance is binned by."""
IOU_DISTANCE_BINS: tuple[float, ...] = (0.0, 10.0, 20.0, LOOKAHEAD_DISTANCE, LOOKAHEAD_DISTANCE)
"""Edges in metres; the repeated D makes a last group holding exactly D (nothing within D)."""
AMBIENT_BINS: tuple[float, ...] = (0.0, 0.55, 0.65, math.inf)  # WeatherConfig.ambient is U(0.45, 0.75): thirds
NOISE_BINS: tuple[float, ...] = (0.0, 1.0, 2.0, math.inf)  # WeatherConfig.noise_std is U(0, 3) 8-bit levels
SUN_BINS: tuple[float, ...] = (0.0, 35.0, 55.0, 90.0)  # WeatherConfig.sun_elevation_deg is U(20, 75)
LIGHT_STATES: tuple[str, ...] = ("none", "green", "yellow", "red", "red_or_yellow")
LATERAL_BINS: tuple[float, ...] = (0.0, 0.2, 0.5, 1.0, math.inf)  # |true lateral offset| (m)
ANGLE_BINS: tuple[float, ...] = (0.0, 0.03, 0.1, 0.3, math.inf)  # |true relative angle| (rad)
DETECTION_BINS: tuple[float, ...] = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, LOOKAHEAD_DISTANCE, LOOKAHEAD_DISTANCE)
"""True-distance edges (m) of :func:`distance_detection`; the repeated D is the group with nothing within D."""
ABSENT_MARGIN = 3.0
"""m: a predicted distance at or beyond D - 3 m reads as "nothing within D" (the label of an absent object is D)."""
CONTINUITY_M: tuple[float, float] = (-1.0, 8.0)  # d(prev) - d(now) of one light over one frame at <= 12 m/s, 2 Hz


@lru_cache(maxsize=64)
def yellow_time(town: str) -> float:
    """Shortest yellow phase (s) of the town's signal programmes; 0.0 when it has none (or cannot be loaded)."""
    try:
        from data_engine.sim.towns import load_town

        network = load_town(town)
    except Exception:  # an unknown town only loses the yellow / red distinction
        return 0.0
    times = [d for program in network.traffic_lights.values() for d, state in program.phases if "y" in state.lower()]
    return float(min(times)) if times else 0.0


def light_states(episode_id: np.ndarray, frame_index: np.ndarray, red_light: np.ndarray, light_distance: np.ndarray,
                 fps: np.ndarray, yellow_s: np.ndarray) -> np.ndarray:
    """Per frame one of :data:`LIGHT_STATES` (module docstring); inputs are per-frame arrays of equal length."""
    n = len(episode_id)
    out = np.full(n, "none", dtype=object)
    within = np.asarray(light_distance, dtype=np.float64) < LOOKAHEAD_DISTANCE
    red = np.asarray(red_light).astype(bool)
    out[within & ~red] = "green"
    order = np.lexsort((np.asarray(frame_index), np.asarray(episode_id)))
    prev = None
    run_state, run_left = "red_or_yellow", 0
    for i in order:
        same_episode = prev is not None and episode_id[prev] == episode_id[i] and \
            frame_index[i] == frame_index[prev] + 1
        if red[i] and within[i]:
            starts = not (same_episode and red[prev] and within[prev])
            if starts:
                continuous = same_episode and within[prev] and not red[prev] and \
                    CONTINUITY_M[0] <= light_distance[prev] - light_distance[i] <= CONTINUITY_M[1]
                run_left = math.ceil(float(yellow_s[i]) * float(fps[i])) if continuous and yellow_s[i] > 0 else 0
                run_state = "red" if continuous else "red_or_yellow"
            if run_left > 0:
                out[i] = "yellow"
                run_left -= 1
            else:
                out[i] = run_state
        prev = i
    return out.astype(str)


def group_scores(mask: np.ndarray, true: np.ndarray, pred: np.ndarray) -> dict[str, Any]:
    """Table I metrics over the samples in ``mask``; ``true`` / ``pred`` are (N, 9) in physical units."""
    out: dict[str, Any] = {"n": int(mask.sum())}
    for name in CATEGORICAL_NAMES:
        k = AFFORDANCE_INDEX[name]
        t, p = true[mask, k].round().astype(int), pred[mask, k].round().astype(int)
        cm = confusion(p, t) if len(t) else np.zeros((2, 2), dtype=np.int64)
        out[f"iou.{name}"] = iou_from_confusion(cm)[1]
        out[f"positives.{name}"] = int(cm[1].sum())
        out[f"predicted_positive_pct.{name}"] = 100.0 * float(p.mean()) if len(p) else math.nan
    for name in DISTANCE_NAMES:
        k = AFFORDANCE_INDEX[name]
        t, p = true[mask, k], pred[mask, k]
        near = t < LOOKAHEAD_DISTANCE
        out[f"mae_m_within_d.{name}"] = float(np.mean(np.abs(np.minimum(p[near], LOOKAHEAD_DISTANCE) - t[near]))) \
            if near.any() else math.nan
        out[f"count_within_d.{name}"] = int(near.sum())
    return out


def _binned(values: np.ndarray, edges: tuple[float, ...]) -> list[tuple[str, np.ndarray]]:
    groups, last = [], len(edges) - 2
    for i, (lo, hi) in enumerate(pairwise(edges)):
        mask = (values >= lo) & ((values <= hi) if i == last else (values < hi))
        label = f"= {lo:g} (none within D)" if lo == hi else f"{lo:g}–{hi:g}" if math.isfinite(hi) else f">= {lo:g}"
        groups.append((label, mask))
    return groups


def pose_scores(true: np.ndarray, pred: np.ndarray) -> dict[str, list[dict[str, Any]]]:
    """Lateral offset and heading error by the size of the true value, with how much of it the prediction
    follows: a head that always predicts ~0 has a small MAE where most frames are centred (the expert drives
    the lane centre) and an error as large as the offset itself where it matters. Per group: n, MAE,
    mean |true|, mean |pred|, the signed mean of pred - true relative to the truth's sign (negative:
    toward 0), and the slope of pred on true (1: follows it, 0: ignores it)."""
    true = np.asarray(true, dtype=np.float64)
    pred = np.asarray(pred, dtype=np.float64)
    out: dict[str, list[dict[str, Any]]] = {}
    for name, edges in (("lateral_distance", LATERAL_BINS), ("relative_angle", ANGLE_BINS)):
        k = AFFORDANCE_INDEX[name]
        t, p = true[:, k], pred[:, k]
        out[name] = [_pose_row(label, t[mask], p[mask])
                     for label, mask in [("all", np.ones(len(t), dtype=bool)), *_binned(np.abs(t), edges)]]
    return out


def _pose_row(label: str, tm: np.ndarray, pm: np.ndarray) -> dict[str, Any]:
    n = len(tm)
    slope = float(np.polyfit(tm, pm, 1)[0]) if n >= 3 and tm.std() > 1e-9 else math.nan
    return {"group": label, "n": n,
            "mae": float(np.mean(np.abs(pm - tm))) if n else math.nan,
            "mean_abs_true": float(np.mean(np.abs(tm))) if n else math.nan,
            "mean_abs_pred": float(np.mean(np.abs(pm))) if n else math.nan,
            "bias_outward": float(np.mean((pm - tm) * np.sign(tm))) if n else math.nan,
            "slope": slope}


def distance_detection(true: np.ndarray, pred: np.ndarray) -> dict[str, list[dict[str, Any]]]:
    """Per distance affordance and true-distance bin: is an object within D *ranged* or *missed*?

    A distance head trained with MSE on a target that is D for "nothing there" and the distance otherwise can
    hedge toward D where it cannot tell whether the object is there (the lead in the path corridor 15 m ahead),
    and its MAE then mixes two failures that need different cures: a ranging error and a missed object. Per
    group: n, MAE (prediction clipped to D, as Table I), the median absolute error, the share read as absent
    (prediction >= D - :data:`ABSENT_MARGIN`: for objects closer than D - 3 m a miss; in the last bin before D
    partly a correct reading; in the "none within D" group the correct reading, so 100 minus it is the phantom
    rate), the median prediction, and the MAE over the frames not read as absent.
    """
    true = np.asarray(true, dtype=np.float64)
    pred = np.asarray(pred, dtype=np.float64)
    absent_at = LOOKAHEAD_DISTANCE - ABSENT_MARGIN
    out: dict[str, list[dict[str, Any]]] = {}
    for name in DISTANCE_NAMES:
        k = AFFORDANCE_INDEX[name]
        rows = []
        for label, mask in _binned(true[:, k], DETECTION_BINS):
            t, p = true[mask, k], pred[mask, k]
            err = np.abs(np.minimum(p, LOOKAHEAD_DISTANCE) - t)
            ranged = p < absent_at
            n = int(mask.sum())
            rows.append({"group": label, "n": n,
                         "mae": float(err.mean()) if n else math.nan,
                         "median_abs_error": float(np.median(err)) if n else math.nan,
                         "read_absent_pct": 100.0 * float(np.mean(~ranged)) if n else math.nan,
                         "median_pred": float(np.median(p)) if n else math.nan,
                         "mae_ranged": float(err[ranged].mean()) if ranged.any() else math.nan})
        out[name] = rows
    return out


LANE_CHANGE_GROUPS: tuple[str, str] = ("inside a lane-change blend", "elsewhere")


def lane_change_scores(lane_change: np.ndarray, true: np.ndarray, pred: np.ndarray) -> dict[str, list[dict[str, Any]]]:
    """Lateral offset and heading error inside the route's lane-change blends and elsewhere (the
    :func:`pose_scores` columns). Over a blend the route the label is measured from moves across to the
    neighbour lane while the lane markings the cameras see stay where they are; the model can only read it from
    the route target point in the BEV, so this says whether it does."""
    inside = np.asarray(lane_change, dtype=bool)
    out: dict[str, list[dict[str, Any]]] = {}
    for name in ("lateral_distance", "relative_angle"):
        k = AFFORDANCE_INDEX[name]
        t, p = np.asarray(true, np.float64)[:, k], np.asarray(pred, np.float64)[:, k]
        out[name] = [_pose_row(label, t[mask], p[mask]) for label, mask in zip(LANE_CHANGE_GROUPS, (inside, ~inside),
                                                                               strict=True)]
    return out


def compute_breakdown(frames: Mapping[str, np.ndarray], true: np.ndarray, pred: np.ndarray) -> dict[str, Any]:
    """All breakdowns of one benchmark. ``frames``: ``AffordanceDataset.frame_table()`` (+ ``light_state``);
    ``true`` / ``pred``: (N, 9) physical units (categoricals 0/1). Predicted distances are clipped to D first,
    as the truth is."""
    true = np.asarray(true, dtype=np.float64)
    pred = np.asarray(pred, dtype=np.float64)
    out: dict[str, Any] = {"by_distance": {}, "by_light_state": [], "by_weather": {}, "by_town": []}
    for name, distances in CATEGORICAL_DISTANCE.items():
        d = np.min(true[:, [AFFORDANCE_INDEX[n] for n in distances]], axis=1)
        out["by_distance"][name] = [{"group": label} | group_scores(mask, true, pred)
                                    for label, mask in _binned(d, IOU_DISTANCE_BINS)]
    states = np.asarray(frames["light_state"]) if "light_state" in frames else None
    if states is not None:
        out["by_light_state"] = [{"group": s} | group_scores(states == s, true, pred) for s in LIGHT_STATES]
    for key, edges in (("weather.ambient", AMBIENT_BINS), ("weather.noise_std", NOISE_BINS),
                       ("weather.sun_elevation_deg", SUN_BINS)):
        if key in frames:
            out["by_weather"][key.split(".", 1)[1]] = [{"group": label} | group_scores(mask, true, pred)
                                                       for label, mask in _binned(np.asarray(frames[key]), edges)]
    towns = np.asarray(frames["town"])
    out["by_town"] = [{"group": str(t)} | group_scores(towns == t, true, pred) for t in sorted(set(towns.tolist()))]
    out["by_pose"] = pose_scores(true, pred)
    out["by_detection"] = distance_detection(true, pred)
    if "lane_change" in frames:
        out["by_lane_change"] = lane_change_scores(np.asarray(frames["lane_change"]), true, pred)
    return out


def breakdown_markdown(breakdown: Mapping[str, Any], digits: int = 2) -> list[str]:
    """Report sections (markdown lines) of :func:`compute_breakdown`'s result."""

    def cell(value: Any, n: int | None = None) -> str:
        text = "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"
        return text if n is None else f"{text} (n={n})"

    def table(rows: list[dict[str, Any]], title: str, cats: tuple[str, ...] = CATEGORICAL_NAMES,
              dists: tuple[str, ...] = DISTANCE_NAMES) -> list[str]:
        header = ["Group", "n"] + [f"{n} IoU %" for n in cats] + [f"{n} pred. + %" for n in cats] + \
            [f"{n} MAE m" for n in dists]
        lines = [f"### {title}", "", "| " + " | ".join(header) + " |", "|---|" + "---:|" * (len(header) - 1)]
        for row in rows:
            cells = [str(row["group"]), str(row["n"])]
            cells += [cell(row[f"iou.{n}"], row[f"positives.{n}"]) for n in cats]
            cells += [cell(row[f"predicted_positive_pct.{n}"]) for n in cats]
            cells += [cell(row[f"mae_m_within_d.{n}"], row[f"count_within_d.{n}"]) for n in dists]
            lines.append("| " + " | ".join(cells) + " |")
        return [*lines, ""]

    lines = ["## Breakdowns", "",
             "Each row pools the samples of one group. IoU %: positive-class IoU (in brackets the number of true "
             "positives); pred. + %: how often the head predicts the positive class (in a group without positives, "
             "e.g. green lights, that is its false-positive rate); MAE m: distance error in metres over the "
             "samples whose object is within D (their number in brackets).", ""]
    for name, rows in breakdown.get("by_distance", {}).items():
        basis = CATEGORICAL_DISTANCE[name]
        what = basis[0] if len(basis) == 1 else "nearer of " + " / ".join(basis)
        lines += table(rows, f"`{name}` by the true {what} (m)", (name,), basis)
    if breakdown.get("by_light_state"):
        lines += table(breakdown["by_light_state"], "`red_light` by light state (`yellow` derived, see below)",
                       ("red_light",), ("traffic_light_distance",))
        lines += ["The dataset records `red_light` = red or yellow only. `yellow`: the first 3 s (the towns' yellow "
                  "phase) of a red_light run that began while the same light was already within D; `red`: the rest "
                  "of such a run; `red_or_yellow`: runs whose onset was not seen (light entered D already red, or "
                  "episode start). For the exact state the data engine must record the light state per frame.", ""]
    for key, rows in breakdown.get("by_weather", {}).items():
        lines += table(rows, f"By weather: {key}")
    if breakdown.get("by_town"):
        lines += table(breakdown["by_town"], "By town")
    for name, rows in breakdown.get("by_pose", {}).items():
        unit = "m" if name == "lateral_distance" else "rad"
        lines += [f"### `{name}` by its true size ({unit})", "",
                  f"| abs(true) ({unit}) | n | MAE | mean abs(true) | mean abs(pred) | bias outward "
                  "| slope pred on true |",
                  "|---|---:|---:|---:|---:|---:|---:|"]
        lines += [f"| {r['group']} | {r['n']} | {cell(r['mae'])} | {cell(r['mean_abs_true'])} | "
                  f"{cell(r['mean_abs_pred'])} | {cell(r['bias_outward'])} | {cell(r['slope'])} |" for r in rows]
        lines += [""]
    if breakdown.get("by_pose"):
        lines += ["Bias outward: mean of (pred - true) x sign(true), negative when predictions fall toward 0; slope: "
                  "least-squares slope of pred on true within the group (1 follows the truth, 0 ignores it). A "
                  "small overall MAE can hide a head that predicts ~0: look at the large-offset rows.", ""]
    if breakdown.get("by_detection"):
        lines += detection_markdown(breakdown["by_detection"], digits)
    if breakdown.get("by_lane_change"):
        lines += ["### Lane pose inside the route's lane-change blends", "",
                  "| affordance | frames | n | MAE | mean abs(true) | mean abs(pred) | bias outward "
                  "| slope pred on true |",
                  "|---|---|---:|---:|---:|---:|---:|---:|"]
        for name, rows in breakdown["by_lane_change"].items():
            lines += [f"| `{name}` | {r['group']} | {r['n']} | {cell(r['mae'])} | {cell(r['mean_abs_true'])} | "
                      f"{cell(r['mean_abs_pred'])} | {cell(r['bias_outward'])} | {cell(r['slope'])} |" for r in rows]
        lines += ["", "Over a blend the route the label is measured from moves across to the neighbour lane while the "
                  "lane markings stay where they are; only the route target point in the BEV says so.", ""]
    return lines


def detection_markdown(detection: Mapping[str, list[Mapping[str, Any]]], digits: int = 2) -> list[str]:
    """The markdown section of :func:`distance_detection`'s result."""

    def cell(value: Any) -> str:
        return "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"

    lines = ["### Distances: ranged or missed, by the true distance (m)", "",
             "| affordance | true distance | n | MAE | median abs error | read as absent % | median prediction "
             "| MAE when not read as absent |",
             "|---|---|---:|---:|---:|---:|---:|---:|"]
    for name, rows in detection.items():
        lines += [f"| `{name}` | {r['group']} | {r['n']} | {cell(r['mae'])} | {cell(r['median_abs_error'])} | "
                  f"{cell(r['read_absent_pct'])} | {cell(r['median_pred'])} | {cell(r['mae_ranged'])} |"
                  for r in rows if r["n"]]
    lines += ["", f"Read as absent: predicted at or beyond D - {ABSENT_MARGIN:g} m (an absent object's label is D). "
              "Closer than that it is a missed object, not a ranging error; in the last bin before D it is partly a "
              "correct reading; in the group with nothing within D it is the correct reading (100 minus it: "
              "phantoms).", ""]
    return lines
