"""Driving metrics as pure functions over episode records (the paper's AS RC TD CR CS DPV, and more).

An episode record is a mapping with at least the fields of :data:`RECORD_FIELDS_USED` (the
runner's ``episodes.csv`` rows). Metrics of one *repeat* (the routes of one town x density run
once) come from :func:`repeat_metrics`; :func:`aggregate` groups records by town, density and
repeat and reports mean and sample standard deviation (ddof = 1, as the paper's tables: e.g.
Roach's CS 8.10 +- 14.03 in Town01 / 60 vehicles is one repeat at 24.3 km/h and two at 0) over
the repeats.

Definitions (also printed in the report next to the numbers, :data:`DEFINITIONS`):

* AS: km/h, mean over the episode's control steps of the ego speed; then mean over episodes.
* RC: fraction of the route's length passed (route progress / route length, in [0, 1]; 1 for an
  episode that reached the destination, which the world signals with the front bumper within 5 m of the end,
  ``world.DESTINATION_DISTANCE``); mean over episodes.
* TD: metres driven, **summed** over the episodes of the repeat (as VLM-RL sums over its 10 routes).
* CR: fraction of episodes that end in a collision (vehicle, pedestrian or other object).
* CS: ego speed (km/h) at the collision that ended the episode, mean over the collision episodes;
  0 when the repeat has none (the paper prints 0.00 for CR = 0). CS0 (VLM-RL's variant, labelled
  "zero-diluted"): the same speed with 0 for episodes without a collision, mean over all episodes.
* Violations: collisions + red-light + stop-sign + off-road (leaving the road surface or driving
  against the traffic, "off_lane"); DPV = TD / violations, and TD / 1 when there are none (a
  lower bound, marked in the table).
* Infractions per km: count of each type / (TD / 1000).
* DS (CARLA leaderboard driving score): per episode RC x 0.5^pedestrian x 0.6^vehicle x
  0.65^other x 0.7^red x 0.8^stop collisions / violations (leaderboard penalties); off-road and
  off-lane end our episodes at once, so their leaderboard factor (1 - share of the route driven
  off-road) is ~1 and only RC pays for them; no minimum-speed factor (as Bench2Drive). Mean over episodes.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

MS_TO_KMH = 3.6

COLLISION_TERMINATIONS = ("collision_vehicle", "collision_pedestrian", "collision_other")
# Event kinds counted per episode (columns n_<kind> of the episode records).
INFRACTION_KINDS = ("collision_vehicle", "collision_pedestrian", "collision_other", "red_light_violation",
                    "stop_sign_violation", "off_road", "off_lane")
VIOLATION_KINDS = INFRACTION_KINDS  # all of them count towards DPV (see module docstring)
# CARLA leaderboard multiplicative penalties (leaderboard/utils/statistics_manager.py).
LEADERBOARD_PENALTY = {"collision_pedestrian": 0.5, "collision_vehicle": 0.6, "collision_other": 0.65,
                       "red_light_violation": 0.7, "stop_sign_violation": 0.8}
TABLE_METRICS = ("AS", "RC", "TD", "CR", "CS", "DPV")
EXTRA_METRICS = ("CS0", "DS", "violations", "episodes", "km_driven")
RECORD_FIELDS_USED = ("termination", "distance_m", "route_completion", "avg_speed_kmh", "collision_speed_kmh",
                      *(f"n_{k}" for k in INFRACTION_KINDS))

DEFINITIONS = {
    "AS": "average speed, km/h: mean ego speed over the episode's control steps, mean over episodes",
    "RC": "route completion: route length passed / route length, in [0, 1] (1 at the destination), mean over "
          "episodes",
    "TD": "total distance, m: metres driven summed over the routes of one repeat",
    "CR": "collision rate: share of episodes ending in a collision (vehicle, pedestrian, object)",
    "CS": "collision speed, km/h: ego speed at the ending collision, mean over collision episodes (0 if none)",
    "CS0": "VLM-RL's zero-diluted collision speed: as CS with 0 for collision-free episodes, mean over all",
    "DPV": "distance per violation, m: TD / (collisions + red-light + stop-sign + off-road/off-lane); "
           "TD / 1 when there is none (marked >=)",
    "DS": "CARLA leaderboard driving score: RC x 0.5^ped x 0.6^veh x 0.65^object x 0.7^red x 0.8^stop, "
          "mean over episodes (off-road ends the episode; no minimum-speed factor)",
    "per_km": "infractions per km: count of each type / (TD / 1000)",
}


def _num(record: Mapping[str, Any], key: str) -> float:
    value = record[key]
    return 0.0 if value is None or value == "" else float(value)


def is_collision(record: Mapping[str, Any]) -> bool:
    return str(record["termination"]) in COLLISION_TERMINATIONS


def violation_count(record: Mapping[str, Any]) -> int:
    return int(sum(_num(record, f"n_{k}") for k in VIOLATION_KINDS))


def average_speed(records: Sequence[Mapping[str, Any]]) -> float:
    return _mean([_num(r, "avg_speed_kmh") for r in records])


def route_completion(records: Sequence[Mapping[str, Any]]) -> float:
    return _mean([min(max(_num(r, "route_completion"), 0.0), 1.0) for r in records])


def total_distance(records: Sequence[Mapping[str, Any]]) -> float:
    return float(sum(_num(r, "distance_m") for r in records))


def collision_rate(records: Sequence[Mapping[str, Any]]) -> float:
    return _mean([1.0 if is_collision(r) else 0.0 for r in records])


def collision_speed(records: Sequence[Mapping[str, Any]]) -> float:
    """Mean ego speed at impact over the collision episodes; 0.0 when there are none."""
    speeds = [_num(r, "collision_speed_kmh") for r in records if is_collision(r)]
    return _mean(speeds) if speeds else 0.0


def collision_speed_zero_diluted(records: Sequence[Mapping[str, Any]]) -> float:
    """VLM-RL's CS: impact speed, 0 for episodes without a collision, mean over all episodes."""
    return _mean([_num(r, "collision_speed_kmh") if is_collision(r) else 0.0 for r in records])


def distance_per_violation(records: Sequence[Mapping[str, Any]]) -> float:
    """TD / number of violations; TD / 1 when there are none (a lower bound)."""
    return total_distance(records) / max(1, sum(violation_count(r) for r in records))


def infractions_per_km(records: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """Count of each infraction type per km driven (NaN when nothing was driven)."""
    km = total_distance(records) / 1000.0
    return {k: (sum(_num(r, f"n_{k}") for r in records) / km if km > 0 else math.nan) for k in INFRACTION_KINDS}


def driving_score(record: Mapping[str, Any]) -> float:
    """CARLA leaderboard driving score of one episode (route completion x infraction penalties)."""
    penalty = 1.0
    for kind, factor in LEADERBOARD_PENALTY.items():
        penalty *= factor ** _num(record, f"n_{kind}")
    return min(max(_num(record, "route_completion"), 0.0), 1.0) * penalty


def repeat_metrics(records: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """All metrics of one group of episodes (normally one repeat of a town x density)."""
    if not records:
        raise ValueError("repeat_metrics needs at least one episode record")
    out = {"AS": average_speed(records), "RC": route_completion(records), "TD": total_distance(records),
           "CR": collision_rate(records), "CS": collision_speed(records), "DPV": distance_per_violation(records),
           "CS0": collision_speed_zero_diluted(records), "DS": _mean([driving_score(r) for r in records]),
           "violations": float(sum(violation_count(r) for r in records)), "episodes": float(len(records)),
           "km_driven": total_distance(records) / 1000.0}
    for kind, value in infractions_per_km(records).items():
        out[f"per_km.{kind}"] = value
    return out


def mean_std(values: Sequence[float]) -> dict[str, float]:
    """Mean and sample standard deviation (ddof = 1; 0 for a single value), NaNs ignored."""
    vals = [float(v) for v in values if not math.isnan(float(v))]
    if not vals:
        return {"mean": math.nan, "std": math.nan}
    mean = sum(vals) / len(vals)
    std = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1)) if len(vals) > 1 else 0.0
    return {"mean": mean, "std": std}


def group_records(records: Iterable[Mapping[str, Any]]) -> dict[str, dict[int, dict[int, list[Mapping[str, Any]]]]]:
    """records -> {town: {density: {repeat: [records]}}}, keys in first-seen order."""
    groups: dict[str, dict[int, dict[int, list[Mapping[str, Any]]]]] = defaultdict(lambda: defaultdict(dict))
    for r in records:
        groups[str(r["town"])][int(r["density"])].setdefault(int(r["repeat"]), []).append(r)
    return {t: dict(d) for t, d in groups.items()}


def aggregate(records: Iterable[Mapping[str, Any]]) -> dict[str, dict[str, dict[str, Any]]]:
    """{town: {str(density): {metric: {"mean", "std"}, ..., "repeats": n, "zero_violation_repeats": k}}}.

    Each metric is computed per repeat (over that repeat's routes) and then summarised over repeats.
    """
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for town, by_density in group_records(records).items():
        out[town] = {}
        for density in sorted(by_density):
            per_repeat = [repeat_metrics(by_density[density][rep]) for rep in sorted(by_density[density])]
            cell: dict[str, Any] = {name: mean_std([m[name] for m in per_repeat]) for name in per_repeat[0]}
            cell["repeats"] = len(per_repeat)
            cell["zero_violation_repeats"] = sum(1 for m in per_repeat if m["violations"] == 0)
            out[town][str(density)] = cell
    return out


def _mean(values: Sequence[float]) -> float:
    return float(sum(values) / len(values)) if values else math.nan
