"""Semantic labels carried by scene geometry and LiDAR returns (CARLA-like classes)."""

from __future__ import annotations

from enum import IntEnum


class SemanticLabel(IntEnum):
    NONE = 0  # no return
    ROAD = 1
    SIDEWALK = 2
    BUILDING = 3
    VEHICLE = 4
    PEDESTRIAN = 5
    POLE = 6
    TRAFFIC_LIGHT = 7
    TRAFFIC_SIGN = 8
    TERRAIN = 9
    LANE_MARKING = 10


LABEL_NAMES = {label.value: label.name.lower() for label in SemanticLabel}
