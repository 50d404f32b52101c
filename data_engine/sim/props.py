"""Static props as world-model footprints: buildings, signal poles and heads, stop signs, parked cars.

They live in the world (not the renderer) so collisions and affordances need no
renderer; ``data_engine.sensors`` only draws them. Placement is seeded by the map seed,
so a town looks the same across episodes, like a CARLA map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from data_engine.config_io import DictConfig
from data_engine.sim.road_network import LaneKind, RoadNetwork


class PropKind(IntEnum):
    BUILDING = 0
    TRAFFIC_LIGHT_POLE = 1
    STOP_SIGN = 2
    PARKED_CAR = 3
    TREE = 4


@dataclass
class StaticProps:
    """Oriented boxes, one row per prop."""

    kind: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    yaw: np.ndarray = field(default_factory=lambda: np.zeros(0))
    length: np.ndarray = field(default_factory=lambda: np.zeros(0))
    width: np.ndarray = field(default_factory=lambda: np.zeros(0))
    height: np.ndarray = field(default_factory=lambda: np.zeros(0))
    color: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    # Signal heads: prop index -> (tl_id, link indices whose state the lamp shows, facing yaw).
    signal_heads: dict[int, tuple[str, list[int], float]] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.kind)

    def append(self, kind: PropKind, x: float, y: float, yaw: float, length: float, width: float, height: float,
               color: int = 0) -> int:
        self.kind = np.append(self.kind, int(kind))
        self.x = np.append(self.x, x)
        self.y = np.append(self.y, y)
        self.yaw = np.append(self.yaw, yaw)
        self.length = np.append(self.length, length)
        self.width = np.append(self.width, width)
        self.height = np.append(self.height, height)
        self.color = np.append(self.color, color)
        return len(self.kind) - 1

    def extend(self, rows: list[tuple]) -> None:
        if not rows:
            return
        arr = list(zip(*rows, strict=True))
        self.kind = np.concatenate([self.kind, np.asarray(arr[0], dtype=np.int64)])
        self.x = np.concatenate([self.x, arr[1]])
        self.y = np.concatenate([self.y, arr[2]])
        self.yaw = np.concatenate([self.yaw, arr[3]])
        self.length = np.concatenate([self.length, arr[4]])
        self.width = np.concatenate([self.width, arr[5]])
        self.height = np.concatenate([self.height, arr[6]])
        self.color = np.concatenate([self.color, np.asarray(arr[7], dtype=np.int64)])


@dataclass(frozen=True)
class PropsConfig(DictConfig):
    buildings: bool = True
    sidewalk_width: float = 2.5
    building_setback: tuple[float, float] = (1.0, 4.0)
    building_frontage: tuple[float, float] = (10.0, 22.0)
    building_depth: tuple[float, float] = (8.0, 18.0)
    building_height: tuple[float, float] = (6.0, 30.0)
    building_gap: tuple[float, float] = (2.0, 8.0)
    parked_car_probability: float = 0.5  # per 7 m slot on parking lanes

    def __post_init__(self) -> None:
        if self.sidewalk_width < 0:
            raise ValueError(f"PropsConfig.sidewalk_width must be >= 0, got {self.sidewalk_width}")
        if not 0.0 <= self.parked_car_probability <= 1.0:
            raise ValueError("PropsConfig.parked_car_probability must be in [0, 1], "
                             f"got {self.parked_car_probability}")


class _Raster:
    """Boolean occupancy raster at 1 m used to keep props off roads and each other."""

    def __init__(self, bounds: tuple[float, float, float, float], margin: float = 40.0, cell: float = 1.0) -> None:
        self.x0, self.y0 = bounds[0] - margin, bounds[1] - margin
        self.cell = cell
        self.w = math.ceil((bounds[2] - bounds[0] + 2 * margin) / cell) + 1
        self.h = math.ceil((bounds[3] - bounds[1] + 2 * margin) / cell) + 1
        self.grid = np.zeros((self.w, self.h), dtype=bool)

    def _ij(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i = np.floor((pts[:, 0] - self.x0) / self.cell).astype(np.int64)
        j = np.floor((pts[:, 1] - self.y0) / self.cell).astype(np.int64)
        return i, j

    def mark_disks(self, centres: np.ndarray, radius: np.ndarray) -> None:
        r_max = math.ceil(float(np.max(radius)) / self.cell)
        offs = np.arange(-r_max, r_max + 1) * self.cell
        ox, oy = np.meshgrid(offs, offs, indexing="ij")
        ox, oy = ox.ravel(), oy.ravel()
        for start in range(0, len(centres), 2048):
            c = centres[start:start + 2048]
            r = radius[start:start + 2048]
            inside = (ox[None, :] ** 2 + oy[None, :] ** 2) <= (r[:, None] ** 2)
            px = (c[:, 0:1] + ox[None, :])[inside]
            py = (c[:, 1:2] + oy[None, :])[inside]
            i, j = self._ij(np.stack([px, py], axis=1))
            ok = (i >= 0) & (i < self.w) & (j >= 0) & (j < self.h)
            self.grid[i[ok], j[ok]] = True

    def box_samples(self, x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
        u = np.linspace(-length / 2, length / 2, max(2, int(length / self.cell) + 1))
        v = np.linspace(-width / 2, width / 2, max(2, int(width / self.cell) + 1))
        uu, vv = np.meshgrid(u, v, indexing="ij")
        c, s = math.cos(yaw), math.sin(yaw)
        return np.stack([x + uu.ravel() * c - vv.ravel() * s, y + uu.ravel() * s + vv.ravel() * c], axis=1)

    def free(self, pts: np.ndarray) -> bool:
        i, j = self._ij(pts)
        if np.any((i < 0) | (i >= self.w) | (j < 0) | (j >= self.h)):
            return False
        return not self.grid[i, j].any()

    def mark(self, pts: np.ndarray) -> None:
        i, j = self._ij(pts)
        ok = (i >= 0) & (i < self.w) & (j >= 0) & (j < self.h)
        self.grid[i[ok], j[ok]] = True


def outermost_lanes(network: RoadNetwork) -> list[int]:
    """The outermost (SUMO index 0 side) surface lane of every edge."""
    best: dict[str, int] = {}
    for lane in network.lanes:
        if lane.kind == LaneKind.CONNECTOR:
            continue
        cur = best.get(lane.edge_id)
        if cur is None or lane.lane_offset < network.lanes[cur].lane_offset:
            best[lane.edge_id] = lane.index
    return sorted(best.values())


def generate_props(network: RoadNetwork, config: PropsConfig, seed: int) -> StaticProps:
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7741]))
    props = StaticProps()
    raster = _Raster(network.bounds)
    # Roads + sidewalks are off limits for buildings.
    raster.mark_disks(network.wp_xy, network.wp_width / 2.0 + config.sidewalk_width + 0.5)
    for junction in network.junctions.values():
        if len(junction.shape):
            raster.mark_disks(junction.shape, np.full(len(junction.shape), config.sidewalk_width + 1.0))
    _signal_props(network, props, config)
    _parked_cars(network, props, config, rng)
    for k in range(len(props)):
        raster.mark(raster.box_samples(props.x[k], props.y[k], props.yaw[k], props.length[k] + 1, props.width[k] + 1))
    if config.buildings:
        _buildings(network, props, config, rng, raster)
    return props


def _side_point(network: RoadNetwork, lane_index: int, s: float, offset: float) -> tuple[float, float, float]:
    """Point ``offset`` metres to the right of a lane's right edge at arc length s."""
    x, y, h = network.lane_point(lane_index, s)
    d = network.lanes[lane_index].width / 2.0 + offset
    return x + d * math.sin(h), y - d * math.cos(h), h


def _signal_props(network: RoadNetwork, props: StaticProps, config: PropsConfig) -> None:
    """One pole per signalised approach (right curb at the stop line) and one sign per stop approach."""
    by_edge: dict[tuple[str, str], list[int]] = {}
    for lane in network.lanes:
        if lane.kind != LaneKind.DRIVING:
            continue
        conns = [network.lanes[c] for c in lane.successors if network.lanes[c].is_connector]
        lit = [c for c in conns if c.tl_id is not None]
        if lit:
            by_edge.setdefault((lane.edge_id, lit[0].tl_id), []).append(lane.index)
    for (_, tl_id), lanes in sorted(by_edge.items()):
        rightmost = min(lanes, key=lambda i: network.lanes[i].lane_offset)
        lane = network.lanes[rightmost]
        x, y, h = _side_point(network, rightmost, lane.length - 0.5, 1.0)
        links = sorted({network.lanes[c].link_index for ln in lanes for c in network.lanes[ln].successors
                        if network.lanes[c].tl_id == tl_id})
        k = props.append(PropKind.TRAFFIC_LIGHT_POLE, x, y, h, 0.3, 0.3, 5.0)
        props.signal_heads[k] = (tl_id, links, float(h + math.pi))
    seen: set[str] = set()
    for sign in network.stop_signs:
        lane = network.lanes[sign.lane]
        if lane.edge_id in seen:
            continue
        seen.add(lane.edge_id)
        edge_lanes = [ln for ln in network.lanes if ln.edge_id == lane.edge_id and ln.kind == LaneKind.DRIVING]
        rightmost = min(edge_lanes, key=lambda ln: ln.lane_offset)
        x, y, h = _side_point(network, rightmost.index, rightmost.length - 0.5, 0.8)
        props.append(PropKind.STOP_SIGN, x, y, h, 0.15, 0.15, 2.2)


def _parked_cars(network: RoadNetwork, props: StaticProps, config: PropsConfig, rng: np.random.Generator) -> None:
    rows = []
    for lane in network.lanes:
        if lane.kind != LaneKind.PARKING or lane.width < 2.0:
            continue
        slots = int(lane.length // 7.0)
        for k in range(slots):
            if rng.random() >= config.parked_car_probability:
                continue
            x, y, h = network.lane_point(lane.index, 3.5 + 7.0 * k)
            length = float(rng.uniform(3.9, 5.0))
            rows.append((int(PropKind.PARKED_CAR), x, y, h, length, 1.85, 1.5, int(rng.integers(0, 12))))
    props.extend(rows)


def _buildings(network: RoadNetwork, props: StaticProps, config: PropsConfig, rng: np.random.Generator,
               raster: _Raster) -> None:
    rows = []
    for lane_index in outermost_lanes(network):
        lane = network.lanes[lane_index]
        s = float(rng.uniform(0.0, 6.0))
        while s < lane.length:
            frontage = float(rng.uniform(*config.building_frontage))
            depth = float(rng.uniform(*config.building_depth))
            setback = config.sidewalk_width + float(rng.uniform(*config.building_setback))
            centre_s = min(s + frontage / 2.0, lane.length)
            x, y, h = _side_point(network, lane_index, centre_s, setback + depth / 2.0)
            pts = raster.box_samples(x, y, h, frontage, depth)
            if raster.free(pts):
                raster.mark(raster.box_samples(x, y, h, frontage + 2.0, depth + 2.0))
                height = float(rng.uniform(*config.building_height))
                rows.append((int(PropKind.BUILDING), x, y, h, frontage, depth, height, int(rng.integers(0, 8))))
            s += frontage + float(rng.uniform(*config.building_gap))
    props.extend(rows)
