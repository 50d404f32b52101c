"""Fixed evaluation routes: selection, route files (JSON with hashes) and loading.

A route file holds, per route, the start and goal (lane id + arc-length offset), the planned
lane sequence, its length, a commands summary, the signalised junctions and stop signs it
passes, and two hashes:

* ``net_sha256`` (file level): sha256 of the ``.net.xml`` bytes (built-in towns and paths); a
  procedural town has no file, so its hash is over the generated network's content.
* ``route_sha256`` (per route): sha256 of the rebuilt route (lane ids, waypoints in cm, commands).

Loading rebuilds every route from its lane sequence with the current planner and refuses the
file (:class:`RouteFileError`, one line naming the file and the route) when the net's hash or a
rebuilt route's hash differs: a changed map, loader or planner would silently change the
benchmark otherwise.

Selection rule (:func:`select_routes`, seeded, deterministic):

1. Candidates: ``candidates_per_route * count`` seeded draws of a random start lane (a driving
   lane >= 20 m, the start offset drawn in its first half), a random via lane and a random goal
   lane; the A* lane path start -> via -> goal (just start -> goal when that is already long
   enough) is cut where it reaches the target length (the goal is moved onto the next driving
   lane when the cut falls inside a junction). Kept when its length is within
   [0.85, 1.2] x target, no lane repeats, it takes no U-turn, every lane allows >= 2 m/s
   (Town03's "bidirectional" lanes are not roads for cars) and no connector turns tighter than
   the ego car can (``RoadNetwork.connector_turn_radius`` below 0.9 x ``EgoVehicleConfig.min_turn_radius``,
   3.95 m: 12 connectors of netgen07, one of Town03 that no shipped route takes, none in Town01/02).
2. Feature filter: when the town has traffic lights, a route must pass at least one
   signalised junction; when at least one candidate passes a stop sign, the first
   ``ceil(count / 3)`` picks are taken among stop-sign routes.
3. Diversity: greedy, each pick maximises the share of its driving-lane length not already
   covered by the picked routes (ties: more signalised junctions + stop signs, then draw order).
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
from collections import Counter
from dataclasses import asdict, dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from data_engine.sim.planner import RoadOption, Route, RouteError, RoutePlanner, turn_option
from data_engine.sim.road_network import DRIVABLE_TURN_RADIUS, LaneKind, RoadNetwork
from data_engine.sim.towns import BUILTIN_TOWNS, PROCEDURAL_PREFIX, builtin_town_path, load_town, town_label

logger = logging.getLogger(__name__)

FORMAT = "mtarl-eval-routes/1"
# Per-route lengths implied by the paper's tables (TD / RC over 10 routes, research notes).
PAPER_ROUTE_LENGTH = {"town01": 570.0, "town02": 200.0, "town03": 380.0}
DEFAULT_ROUTE_LENGTH = 380.0
MIN_SPEED_LIMIT = 2.0  # m/s; lanes below this are not roads for cars (Town03 "bidirectional")
LENGTH_TOLERANCE = (0.85, 1.2)


class RouteFileError(ValueError):
    """A route file is missing, malformed, or does not match the current net / planner."""


@dataclass(frozen=True)
class RoutePoint:
    lane: str  # lane id (SUMO id)
    s: float  # arc length along that lane, m


@dataclass(frozen=True)
class RouteSpec:
    """One fixed route as stored in a route file."""

    route_id: str
    start: RoutePoint
    goal: RoutePoint
    lanes: tuple[str, ...]
    length_m: float
    commands: dict[str, int]
    signalised_junctions: int
    stop_signs: int
    route_sha256: str

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["lanes"] = list(self.lanes)
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RouteSpec:
        return cls(route_id=str(data["route_id"]), start=RoutePoint(str(data["start"]["lane"]),
                                                                   float(data["start"]["s"])),
                   goal=RoutePoint(str(data["goal"]["lane"]), float(data["goal"]["s"])),
                   lanes=tuple(str(x) for x in data["lanes"]), length_m=float(data["length_m"]),
                   commands={str(k): int(v) for k, v in data["commands"].items()},
                   signalised_junctions=int(data["signalised_junctions"]), stop_signs=int(data["stop_signs"]),
                   route_sha256=str(data["route_sha256"]))


@dataclass(frozen=True)
class RouteSet:
    """A loaded route file: the town, its routes as specs and as rebuilt planner Routes."""

    town: str
    label: str
    path: str
    net_sha256: str
    specs: tuple[RouteSpec, ...]
    routes: tuple[Route, ...] = field(repr=False)

    def __len__(self) -> int:
        return len(self.specs)


# --------------------------------------------------------------------------- hashes
def net_sha256(town: str, network: RoadNetwork | None = None) -> str:
    """sha256 of the town's ``.net.xml`` bytes; for a procedural town, of the network's content."""
    key = town.lower()
    if key in BUILTIN_TOWNS or not key.startswith(PROCEDURAL_PREFIX):
        path = builtin_town_path(key) if key in BUILTIN_TOWNS else Path(town).expanduser()
        h = hashlib.sha256()
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        return h.hexdigest()
    net = network if network is not None else load_town(town)
    return network_content_sha256(net)


def network_content_sha256(net: RoadNetwork) -> str:
    """Hash of lane ids, kinds, graph, speed limits, signals and waypoints (cm)."""
    h = hashlib.sha256()
    for lane in net.lanes:
        h.update(f"{lane.lane_id}|{int(lane.kind)}|{lane.speed_limit:.3f}|{lane.tl_id}|{lane.stop_sign}|"
                 f"{','.join(net.lanes[s].lane_id for s in lane.successors)};".encode())
    h.update(np.round(net.wp_xy * 100.0).astype(np.int64).tobytes())
    return h.hexdigest()


def route_sha256(net: RoadNetwork, route: Route) -> str:
    """Hash of a planned route: lane ids, waypoints rounded to cm, commands."""
    h = hashlib.sha256()
    h.update("|".join(net.lanes[i].lane_id for i in route.lanes).encode())
    h.update(np.round(route.xy * 100.0).astype(np.int64).tobytes())
    h.update(np.asarray(route.command, dtype=np.int64).tobytes())
    return h.hexdigest()


# --------------------------------------------------------------------------- route features
def route_features(net: RoadNetwork, route: Route) -> dict[str, Any]:
    """Commands summary (manoeuvres per kind), signalised junctions and stop signs passed."""
    commands: Counter[str] = Counter()
    lights = stops = 0
    for a, b in zip(route.lanes, route.lanes[1:], strict=False):
        lane_a = net.lanes[a]
        if b in (lane_a.left, lane_a.right):
            commands[RoadOption.CHANGELANELEFT.name if b == lane_a.left else RoadOption.CHANGELANERIGHT.name] += 1
    for index in route.lanes:
        lane = net.lanes[index]
        if lane.is_connector:
            commands[turn_option(net, index).name] += 1
            lights += lane.tl_id is not None
            stops += bool(lane.stop_sign)
    return {"commands": {k: commands[k] for k in sorted(commands)}, "signalised_junctions": lights,
            "stop_signs": stops}


def _spec(net: RoadNetwork, route_id: str, route: Route, start_s: float, goal_s: float) -> RouteSpec:
    feats = route_features(net, route)
    return RouteSpec(route_id=route_id, start=RoutePoint(net.lanes[route.lanes[0]].lane_id, start_s),
                     goal=RoutePoint(net.lanes[route.lanes[-1]].lane_id, goal_s),
                     lanes=tuple(net.lanes[i].lane_id for i in route.lanes), length_m=round(route.length, 3),
                     commands=feats["commands"], signalised_junctions=feats["signalised_junctions"],
                     stop_signs=feats["stop_signs"], route_sha256=route_sha256(net, route))


# --------------------------------------------------------------------------- selection
@dataclass(frozen=True)
class _Candidate:
    lanes: tuple[int, ...]
    start_s: float
    goal_s: float
    route: Route
    lights: int
    stops: int


def _lane_ok(net: RoadNetwork, index: int) -> bool:
    lane = net.lanes[index]
    return (lane.routable and lane.speed_limit >= MIN_SPEED_LIMIT and lane.direction.lower() != "t"
            and net.connector_turn_radius(index) >= DRIVABLE_TURN_RADIUS)


def _cut(net: RoadNetwork, planner: RoutePlanner, path: list[int], start_s: float,
         target: float) -> tuple[list[int], float] | None:
    """The prefix of ``path`` (and goal offset) whose route first reaches ``target`` metres."""
    full = planner.build_route(path, start_s=start_s)
    if full.length < target * LENGTH_TOLERANCE[0]:
        return None
    if full.length <= target:
        return path, net.lanes[path[-1]].length
    k = int(np.searchsorted(full.lane_entry_s, target, side="right") - 1)
    x, y, _ = full.point_at(target)
    # Inside a junction: end a little into the next driving lane instead.
    while k < len(path) and net.lanes[path[k]].is_connector:
        k += 1
        x, y, _ = net.lane_point(path[k], 5.0) if k < len(path) else (x, y, 0.0)
    if k >= len(path):
        return None
    # The goal's offset in the lane's own arc length (differs from route s after a lane change).
    goal_s = float(min(max(net.project_to_lane(path[k], x, y).s, 5.0), net.lanes[path[k]].length))
    if k == 0 and goal_s <= start_s + 5.0:
        return None
    return path[: k + 1], goal_s


def _draw_candidate(net: RoadNetwork, planner: RoutePlanner, rng: np.random.Generator, starts: list[int],
                    driving: list[int], target: float) -> _Candidate | None:
    start = int(rng.choice(starts))
    via = int(rng.choice(driving))
    goal = int(rng.choice(driving))
    start_s = round(float(rng.uniform(0.0, 0.5)) * net.lanes[start].length, 3)  # as stored in the file
    path = net.shortest_lane_path(start, goal)
    if path is not None:
        try:
            if planner.build_route(path, start_s=start_s).length < target:
                path = None
        except RouteError:
            path = None
    if path is None:
        first, second = net.shortest_lane_path(start, via), net.shortest_lane_path(via, goal)
        if first is None or second is None:
            return None
        path = first + second[1:]
    if len(path) < 2 or len(set(path)) != len(path) or not all(_lane_ok(net, i) for i in path):
        return None
    try:  # the planner refuses some lane sequences (e.g. a lane change too close to a junction)
        cut = _cut(net, planner, path, start_s, target)
        if cut is None:
            return None
        lanes, goal_s = cut[0], round(cut[1], 3)
        if net.lanes[lanes[-1]].kind != LaneKind.DRIVING:
            return None
        route = planner.build_route(lanes, start_s=start_s, goal_s=goal_s)
    except RouteError:
        return None
    lo, hi = LENGTH_TOLERANCE
    if not lo * target <= route.length <= hi * target:
        return None
    feats = route_features(net, route)
    return _Candidate(tuple(lanes), start_s, goal_s, route, feats["signalised_junctions"], feats["stop_signs"])


def select_routes(net: RoadNetwork, count: int, seed: int, target_length: float,
                  candidates_per_route: int = 40, planner: RoutePlanner | None = None) -> list[_Candidate]:
    """``count`` routes by the module's documented rule (seeded, deterministic)."""
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    if target_length <= 0:
        raise ValueError(f"target length must be > 0 m, got {target_length}")
    planner = planner or RoutePlanner(net)
    rng = np.random.default_rng(seed)
    driving = [ln.index for ln in net.lanes
               if ln.kind == LaneKind.DRIVING and ln.length > 8.0 and _lane_ok(net, ln.index)]
    starts = [i for i in driving if net.lanes[i].length >= 20.0] or driving
    if not driving:
        raise ValueError(f"{net.name}: no driving lanes to route on")
    has_lights = any(ln.tl_id is not None for ln in net.lanes if ln.is_connector and _lane_ok(net, ln.index))
    pool: dict[tuple[int, ...], _Candidate] = {}
    for _ in range(candidates_per_route * count):
        cand = _draw_candidate(net, planner, rng, starts, driving, target_length)
        if cand is None or (has_lights and cand.lights == 0):
            continue
        pool.setdefault(cand.lanes, cand)
    candidates = list(pool.values())
    if len(candidates) < count:
        raise ValueError(f"{net.name}: only {len(candidates)} routes of ~{target_length:.0f} m meet the selection "
                         f"rule (wanted {count}); try another --length or --seed")
    stop_quota = math.ceil(count / 3) if any(c.stops for c in candidates) else 0
    covered: set[int] = set()
    chosen: list[_Candidate] = []
    remaining = list(candidates)
    while len(chosen) < count:
        eligible = [c for c in remaining if c.stops > 0] if len(chosen) < stop_quota else remaining
        if not eligible:
            eligible = remaining

        def novelty(c: _Candidate) -> float:
            drive = [i for i in c.lanes if not net.lanes[i].is_connector]
            total = sum(net.lanes[i].length for i in drive)
            new = sum(net.lanes[i].length for i in drive if i not in covered)
            return new / max(total, 1e-6)

        best = max(eligible, key=lambda c: (round(novelty(c), 6), c.lights + c.stops, -remaining.index(c)))
        chosen.append(best)
        remaining.remove(best)
        covered.update(best.lanes)
    return chosen


# --------------------------------------------------------------------------- files
def _write_json_atomic(path: Path, payload: dict[str, Any]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(payload, indent=1) + "\n")
    os.replace(tmp, path)
    return path


def make_routes(town: str, count: int = 10, seed: int = 0, out: str | Path | None = None,
                target_length: float | None = None) -> dict[str, Any]:
    """Select ``count`` routes on ``town`` (built-in, ``procedural:N`` or a ``.net.xml`` path) and write a route file.

    Returns the file's payload. ``target_length`` defaults to the paper's per-route length of the
    town (:data:`PAPER_ROUTE_LENGTH`), else :data:`DEFAULT_ROUTE_LENGTH`.
    """
    net = load_town(town)
    label = town_label(town)
    target = float(target_length if target_length is not None else PAPER_ROUTE_LENGTH.get(label,
                                                                                         DEFAULT_ROUTE_LENGTH))
    planner = RoutePlanner(net)
    chosen = select_routes(net, count, seed, target, planner=planner)
    specs = [_spec(net, f"{label.replace(':', '')}_{k:02d}", c.route, c.start_s, c.goal_s)
             for k, c in enumerate(chosen)]
    town_field = town.lower() if town.lower() in BUILTIN_TOWNS or town.lower().startswith(PROCEDURAL_PREFIX) \
        else str(Path(town).expanduser().resolve())
    payload = {
        "format": FORMAT,
        "town": town_field,
        "label": label,
        "net_sha256": net_sha256(town, net),
        "planner": {"lane_change_length": planner.lane_change_length, "smoothing_sigma": planner.smoothing_sigma},
        "selection": {"seed": seed, "count": count, "target_length_m": target,
                      "length_tolerance": list(LENGTH_TOLERANCE), "min_speed_limit_mps": MIN_SPEED_LIMIT,
                      "rule": "seeded candidates start->via->goal cut to the target length; >= 1 signalised "
                              "junction when the town has lights; first ceil(count/3) picks pass a stop sign when "
                              "any candidate does; greedy by uncovered driving-lane share (evaluation/routes.py)"},
        "summary": {"mean_length_m": round(float(np.mean([s.length_m for s in specs])), 1),
                    "signalised_junctions": sum(s.signalised_junctions for s in specs),
                    "stop_signs": sum(s.stop_signs for s in specs),
                    "routes_with_stop_sign": sum(1 for s in specs if s.stop_signs)},
        "routes": [s.to_dict() for s in specs],
    }
    if out is not None:
        _write_json_atomic(Path(out), payload)
        logger.info("%s: %d routes, mean %.0f m -> %s", label, len(specs), payload["summary"]["mean_length_m"], out)
    return payload


def shipped_route_file(town: str) -> Path | None:
    """The route file shipped with the package for a built-in town, or None."""
    key = town.lower()
    if key not in BUILTIN_TOWNS:
        return None
    path = Path(str(resources.files("evaluation") / "routes" / f"{key}.json"))
    return path if path.is_file() else None


def load_routes(path: str | Path, network: RoadNetwork | None = None) -> RouteSet:
    """Read a route file, rebuild each route with the planner and check both hashes."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError as exc:
        raise RouteFileError(f"{path}: route file not found") from exc
    except (OSError, json.JSONDecodeError) as exc:
        raise RouteFileError(f"{path}: not a readable route file ({exc})") from exc
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        got = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise RouteFileError(f"{path}: field 'format' must be {FORMAT!r}, got {got!r}")
    for key in ("town", "net_sha256", "routes"):
        if key not in data:
            raise RouteFileError(f"{path}: missing field {key!r}")
    town = str(data["town"])
    try:
        net = network if network is not None else load_town(town)
        current = net_sha256(town, net)
    except (OSError, ValueError) as exc:
        raise RouteFileError(f"{path}: town {town!r} does not load ({exc})") from exc
    if current != data["net_sha256"]:
        raise RouteFileError(f"{path}: the net of {town} changed (net_sha256 {str(data['net_sha256'])[:12]} in the "
                             f"file, {current[:12]} now); regenerate with `mtarl-eval make-routes --town {town}`")
    planner = RoutePlanner(net, **data.get("planner", {}))
    specs, routes = [], []
    for k, raw in enumerate(data["routes"]):
        try:
            spec = RouteSpec.from_dict(raw)
        except (KeyError, TypeError, ValueError) as exc:
            raise RouteFileError(f"{path}: routes[{k}] is malformed (missing or bad field {exc})") from exc
        missing = [lane for lane in spec.lanes if lane not in net.lane_by_id]
        if missing:
            raise RouteFileError(f"{path}: route {spec.route_id} uses lane {missing[0]!r}, which {town} no longer "
                                 f"has; regenerate with `mtarl-eval make-routes --town {town}`")
        try:
            route = planner.build_route([net.lane_by_id[lane] for lane in spec.lanes], start_s=spec.start.s,
                                        goal_s=spec.goal.s)
        except RouteError as exc:
            raise RouteFileError(f"{path}: route {spec.route_id} no longer builds ({exc}: the planner changed); "
                                 f"regenerate with `mtarl-eval make-routes --town {town}`") from exc
        got = route_sha256(net, route)
        if got != spec.route_sha256:
            raise RouteFileError(f"{path}: route {spec.route_id} rebuilds differently (route_sha256 "
                                 f"{spec.route_sha256[:12]} in the file, {got[:12]} now: the planner or the loader "
                                 f"changed); regenerate with `mtarl-eval make-routes --town {town}`")
        specs.append(spec)
        routes.append(route)
    ids = [s.route_id for s in specs]
    if len(set(ids)) != len(ids):
        raise RouteFileError(f"{path}: duplicate route_id values")
    if not specs:
        raise RouteFileError(f"{path}: field 'routes' is empty")
    return RouteSet(town=town, label=str(data.get("label", town_label(town))), path=str(path),
                    net_sha256=current, specs=tuple(specs), routes=tuple(routes))
