"""Pedestrian crossing events: a walker waits at the curb, then crosses the road at 1-1.6 m/s."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from data_engine.sim.road_network import LaneKind, RoadNetwork

PEDESTRIAN_RADIUS = 0.3
TURN_BACK_AFTER = 1.5  # s a walker stands blocked by a car before walking back to its curb
CURB_OFFSET = 1.2  # m: crossings start this far outside the road edge (plan_crossing)
# A walker still at the curb does not step off in front of a car that could no longer stop for it
# (red team R4): conflict point closer ahead of the car's front than its stopping distance at a
# firm EGO_STOP_DECEL plus STEP_OFF_MARGIN. A car slower than CAR_STANDING_SPEED can always stop.
EGO_STOP_DECEL = 3.5  # m/s^2
STEP_OFF_MARGIN = 2.0  # m
CAR_STANDING_SPEED = 0.5  # m/s
# ... and a walker already on the road (it crossed other lanes first) does not step into the car's path
# corridor then either: it waits at the corridor's edge (red team R10: walkers 4-8 m into their crossing
# entered the corridor 0.5-1.8 m ahead of a 5 m/s bumper, first seen inside the braking distance). The
# corridor is the observation's (oracle.PEDESTRIAN_CORRIDOR 1.8 m + the walker's radius from the axis).
PATH_HALF_WIDTH = 1.8 + 0.3  # m: oracle.PEDESTRIAN_CORRIDOR + PEDESTRIAN_RADIUS (a test keeps them equal)
MAX_CAR_SPEED = 50.0  # m/s: a faster blocker displacement is a teleport, not driving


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
    holding: bool = False  # waiting at the curb for a car that could not stop any more (this step)

    @property
    def walking(self) -> bool:
        return self.wait <= 0.0 and not self.holding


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
                  curb_offset: float = CURB_OFFSET) -> tuple[float, float, float, float] | None:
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


def _too_close_to_stop(ped: Pedestrian, car: tuple[float, float, float, float, float], car_speed: float) -> bool:
    """Does the walker's remaining path cross ``car``'s axis ahead of its front, closer than the car's stopping
    distance at EGO_STOP_DECEL plus STEP_OFF_MARGIN (crossings run across the lane)?"""
    if car_speed < CAR_STANDING_SPEED:
        return False
    cx, cy, yaw, length, _ = car
    c, s = math.cos(yaw), math.sin(yaw)
    fx, fy = cx + c * length / 2, cy + s * length / 2  # front bumper centre
    hx, hy = math.cos(ped.heading), math.sin(ped.heading)
    denom = c * hy - s * hx  # cross(car axis, walker heading); 0: walking along the car
    if abs(denom) < 1e-6:
        return False
    rx, ry = ped.x - fx, ped.y - fy
    ahead = (rx * hy - ry * hx) / denom  # along the car's axis from the front to the conflict point
    along = (rx * s - ry * c) / denom  # along the walker's path to it
    if ahead < 0.0 or along < 0.0 or along > ped.remaining:
        return False
    return ahead < car_speed * car_speed / (2.0 * EGO_STOP_DECEL) + STEP_OFF_MARGIN


def car_cannot_stop_for(ped: Pedestrian, car: tuple[float, float, float, float, float], car_speed: float) -> bool:
    """Would a walker still at the curb step off in front of ``car`` (x, y, yaw, length, width) driving at
    ``car_speed`` closer than the car's stopping distance?"""
    return ped.walked < CURB_OFFSET and _too_close_to_stop(ped, car, car_speed)


def steps_into_path_of(ped: Pedestrian, car: tuple[float, float, float, float, float], car_speed: float,
                       step: float, path: CarPath | None = None) -> bool:
    """Would the walker's next ``step`` metres take it from outside the car's path corridor (PATH_HALF_WIDTH
    from the path) into it while the car could no longer stop before that point?

    ``path`` is the car's route ahead (:class:`CarPath`), the line the observation's corridor follows; without
    one the car's axis stands in for it, which is wrong in curves (red team, rule agent town03_07/40/1: a walker
    1.0 m off the axis but 3.3 m off the bending route walked on, entered the observed corridor 4.2 m ahead of
    a 12 m/s bumper and was hit).
    """
    if path is not None:
        here, ahead = path.locate(ped.x, ped.y)
        nx, ny = ped.x + step * math.cos(ped.heading), ped.y + step * math.sin(ped.heading)
        there, _ = path.locate(nx, ny)
        if here is None or there is None or abs(here) <= PATH_HALF_WIDTH or (
                abs(there) > PATH_HALF_WIDTH and here * there > 0.0):
            return False
        return car_speed >= CAR_STANDING_SPEED and 0.0 < ahead < car_speed * car_speed / (
            2.0 * EGO_STOP_DECEL) + STEP_OFF_MARGIN
    cx, cy, yaw = car[0], car[1], car[2]
    c, s = math.cos(yaw), math.sin(yaw)
    lateral = -s * (ped.x - cx) + c * (ped.y - cy)
    nx, ny = ped.x + step * math.cos(ped.heading), ped.y + step * math.sin(ped.heading)
    lateral_next = -s * (nx - cx) + c * (ny - cy)
    if abs(lateral) <= PATH_HALF_WIDTH or (abs(lateral_next) > PATH_HALF_WIDTH and lateral * lateral_next > 0.0):
        return False  # already inside, or still outside on the same side after the step
    return _too_close_to_stop(ped, car, car_speed)


@dataclass(frozen=True)
class CarPath:
    """The car's route ahead of its front: waypoints (about 1 m apart), their headings, and their distance
    along the route from the front (negative behind it)."""

    xy: np.ndarray  # (W, 2)
    heading: np.ndarray  # (W,)
    ahead: np.ndarray  # (W,) m along the route from the car's front

    def locate(self, x: float, y: float) -> tuple[float | None, float]:
        """(signed lateral offset from the path, distance along it ahead of the front) of a point; lateral
        None where the point is not beside the path (nearest waypoint farther than the corridor + 1.5 m, the
        observation's rule, or beyond the path's ends)."""
        d2 = (self.xy[:, 0] - x) ** 2 + (self.xy[:, 1] - y) ** 2
        k = int(np.argmin(d2))
        h = float(self.heading[k])
        dx, dy = x - float(self.xy[k, 0]), y - float(self.xy[k, 1])
        along = math.cos(h) * dx + math.sin(h) * dy
        lateral = -math.sin(h) * dx + math.cos(h) * dy
        beside = d2[k] <= (PATH_HALF_WIDTH + 1.5) ** 2 and not (
            (k == 0 and along < 0.0) or (k == len(self.xy) - 1 and along > 0.0))
        return (lateral if beside else None), float(self.ahead[k]) + along


class Pedestrians:
    def __init__(self, network: RoadNetwork, max_pedestrians: int) -> None:
        self.network = network
        self.max_pedestrians = max_pedestrians
        self.active: list[Pedestrian] = []
        self._next_id = 0
        self._last_blocker: tuple[float, float] | None = None

    def reset(self) -> None:
        self.active = []
        self._next_id = 0
        self._last_blocker = None

    def _blocker_speed(self, dt: float, blocker: tuple[float, float, float, float, float] | None) -> float:
        """The blocker's speed from its displacement since the last step (0 at the first step or a teleport)."""
        last = self._last_blocker
        self._last_blocker = None if blocker is None else (blocker[0], blocker[1])
        if blocker is None or last is None:
            return 0.0
        speed = math.hypot(blocker[0] - last[0], blocker[1] - last[1]) / dt
        return speed if speed <= MAX_CAR_SPEED else 0.0

    def spawn(self, x: float, y: float, heading: float, speed: float, distance: float, wait: float = 0.0,
              ego_triggered: bool = False) -> Pedestrian | None:
        if len(self.active) >= self.max_pedestrians:
            return None
        ped = Pedestrian(self._next_id, x, y, heading, speed, distance, wait, ego_triggered)
        self._next_id += 1
        self.active.append(ped)
        return ped

    def step(self, dt: float, blocker: tuple[float, float, float, float, float] | None = None,
             blocker_speed: float | None = None, path: CarPath | None = None) -> None:
        """Advance every walker by ``dt``.

        ``blocker`` = (x, y, yaw, length, width) of a car body (the ego) walkers do not walk into:
        one whose next position would touch it (``BLOCK_MARGIN``: radius + 0.2 m) stands still this
        step, as a person waits for a car standing across the crossing instead of walking into its
        side; after ``TURN_BACK_AFTER`` seconds blocked it walks back to the curb it came from (so
        neither the walker nor a car that waits for walkers waits for ever). A walker already
        within the margin (the car pulled up or drove past close to it) makes only moves that do
        not bring it closer to the body -- away or along it -- and stands otherwise: a car standing
        beside a walker is never walked into (red team R5: walkers 0.05-0.15 m outside the body
        walked into a standing ego's side, a collision charged to the car). A walker still at the
        curb waits while the blocker, driving at ``blocker_speed`` m/s (None: from its displacement
        since the last step), could not stop before its path any more (:func:`car_cannot_stop_for`),
        and crosses once the car has passed or slowed; a walker already on the road waits the same way
        at the edge of the car's path corridor (:func:`steps_into_path_of`; ``path``: the car's route ahead,
        else its axis). Neither waits for a car
        slower than CAR_STANDING_SPEED (a car that waits for it), so neither deadlocks.
        """
        estimated = self._blocker_speed(dt, blocker)
        if blocker_speed is None:
            blocker_speed = estimated
        keep = []
        for ped in self.active:
            ped.holding = False
            if ped.wait > 0.0:
                ped.wait -= dt
            elif blocker is not None and (car_cannot_stop_for(ped, blocker, blocker_speed) or steps_into_path_of(
                    ped, blocker, blocker_speed, min(ped.speed * dt, ped.remaining), path)):
                ped.holding = True  # waits at the curb / the corridor's edge for the car to pass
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
