"""Pedestrian crossing events: a walker waits at the curb, then crosses the road at 1-1.6 m/s."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from data_engine.sim.road_network import LaneKind, RoadNetwork

PEDESTRIAN_RADIUS = 0.3
TURN_BACK_AFTER = 1.5  # s a walker stands blocked by a car before walking back to its curb


@dataclass
class Pedestrian:
    ped_id: int
    x: float
    y: float
    heading: float
    speed: float
    remaining: float  # metres left to walk
    wait: float  # seconds to stand at the curb before stepping off
    ego_triggered: bool
    walked: float = 0.0  # metres walked on the crossing so far
    blocked: float = 0.0  # seconds standing in front of a car body across the path

    @property
    def walking(self) -> bool:
        return self.wait <= 0.0


def road_cross_section(network: RoadNetwork, x: float, y: float, heading: float,
                       max_half_width: float = 25.0, step: float = 0.5) -> tuple[float, float] | None:
    """Signed offsets (right < 0 < left) of the drivable surface edges along the normal at (x, y)."""
    nx, ny = -math.sin(heading), math.cos(heading)
    kinds = (LaneKind.DRIVING, LaneKind.PARKING)

    def on_road(offset: float) -> bool:
        lanes = network.surface_lanes_at(x + nx * offset, y + ny * offset)
        return any(network.lanes[int(ln)].kind in kinds for ln in lanes)

    if not on_road(0.0):
        return None
    right = 0.0
    while right > -max_half_width and on_road(right - step):
        right -= step
    left = 0.0
    while left < max_half_width and on_road(left + step):
        left += step
    return right, left


def plan_crossing(network: RoadNetwork, x: float, y: float, heading: float, from_right: bool,
                  curb_offset: float = 1.2) -> tuple[float, float, float, float] | None:
    """Start point, walking heading and distance for a crossing through (x, y) across the road."""
    section = road_cross_section(network, x, y, heading)
    if section is None:
        return None
    right, left = section
    nx, ny = -math.sin(heading), math.cos(heading)
    start_off, end_off = (right - curb_offset, left + curb_offset) if from_right else (left + curb_offset,
                                                                                          right - curb_offset)
    sx, sy = x + nx * start_off, y + ny * start_off
    walk_heading = math.atan2(ny, nx) if from_right else math.atan2(-ny, -nx)
    return sx, sy, walk_heading, abs(end_off - start_off)


def _touches(box: tuple[float, float, float, float, float], x: float, y: float, margin: float) -> bool:
    bx, by, yaw, length, width = box
    dx, dy = x - bx, y - by
    c, s = math.cos(yaw), math.sin(yaw)
    return abs(c * dx + s * dy) <= length / 2 + margin and abs(-s * dx + c * dy) <= width / 2 + margin


def box_distance(box: tuple[float, float, float, float, float], x: float, y: float) -> float:
    """Signed distance from (x, y) to the box's outline: > 0 outside, < 0 inside (minus the depth)."""
    bx, by, yaw, length, width = box
    dx, dy = x - bx, y - by
    c, s = math.cos(yaw), math.sin(yaw)
    ex = abs(c * dx + s * dy) - length / 2
    ey = abs(-s * dx + c * dy) - width / 2
    if ex <= 0.0 and ey <= 0.0:
        return max(ex, ey)
    return math.hypot(max(ex, 0.0), max(ey, 0.0))


BLOCK_MARGIN = PEDESTRIAN_RADIUS + 0.2  # m between a walker's centre and a car body it stops short of


class Pedestrians:
    def __init__(self, network: RoadNetwork, max_pedestrians: int) -> None:
        self.network = network
        self.max_pedestrians = max_pedestrians
        self.active: list[Pedestrian] = []
        self._next_id = 0

    def reset(self) -> None:
        self.active = []
        self._next_id = 0

    def spawn(self, x: float, y: float, heading: float, speed: float, distance: float, wait: float = 0.0,
              ego_triggered: bool = False) -> Pedestrian | None:
        if len(self.active) >= self.max_pedestrians:
            return None
        ped = Pedestrian(self._next_id, x, y, heading, speed, distance, wait, ego_triggered)
        self._next_id += 1
        self.active.append(ped)
        return ped

    def step(self, dt: float, blocker: tuple[float, float, float, float, float] | None = None) -> None:
        """Advance every walker by ``dt``.

        ``blocker`` = (x, y, yaw, length, width) of a car body (the ego) walkers do not walk into:
        one whose next position would touch it (``BLOCK_MARGIN``: radius + 0.2 m) stands still this
        step, as a person waits for a car standing across the crossing instead of walking into its
        side; after ``TURN_BACK_AFTER`` seconds blocked it walks back to the curb it came from (so
        neither the walker nor a car that waits for walkers waits for ever). A walker already
        within the margin (the car pulled up or drove past close to it) makes only moves that do
        not bring it closer to the body -- away or along it -- and stands otherwise: a car standing
        beside a walker is never walked into (red team R5: walkers 0.05-0.15 m outside the body
        walked into a standing ego's side, a collision charged to the car).
        """
        keep = []
        for ped in self.active:
            if ped.wait > 0.0:
                ped.wait -= dt
            else:
                d = min(ped.speed * dt, ped.remaining)
                nx = ped.x + d * math.cos(ped.heading)
                ny = ped.y + d * math.sin(ped.heading)
                if blocker is None or not _touches(blocker, nx, ny, BLOCK_MARGIN) or (
                        _touches(blocker, ped.x, ped.y, BLOCK_MARGIN)
                        and box_distance(blocker, nx, ny) >= box_distance(blocker, ped.x, ped.y)):
                    ped.x, ped.y = nx, ny
                    ped.remaining -= d
                    ped.walked += d
                    ped.blocked = 0.0
                else:
                    ped.blocked += dt
                    if ped.blocked >= TURN_BACK_AFTER:
                        ped.heading = math.remainder(ped.heading + math.pi, 2.0 * math.pi)
                        ped.remaining, ped.walked = ped.walked, ped.remaining
                        ped.blocked = 0.0
            if ped.remaining > 1e-6:
                keep.append(ped)
        self.active = keep

    def positions(self) -> np.ndarray:
        if not self.active:
            return np.zeros((0, 2))
        return np.array([[p.x, p.y] for p in self.active])

    def occupancy_marks(self, first_id: int, radius: float = 2.0) -> list[tuple[int, np.ndarray]]:
        """Waypoints a pedestrian blocks for background vehicles (occupant ids from ``first_id``)."""
        marks = []
        for k, ped in enumerate(self.active):
            gids = self.network.nearby_waypoints(ped.x, ped.y, radius)
            if len(gids):
                marks.append((first_id + k, gids))
        return marks
