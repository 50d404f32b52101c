"""Static scene geometry built from the world model: roads, junctions, markings, sidewalks, props.

One description feeds both the pybullet renderer (cameras) and the LiDAR ray caster, so
the two sensors always see the same scene. Meshes are split into square tiles so the
renderer can cull by distance (pybullet's TinyRenderer draws every triangle it is given).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from data_engine.sensors.semantics import SemanticLabel
from data_engine.sensors.shapes import BoxSet, TriangleMesh
from data_engine.sim.props import PropKind, StaticProps, outermost_lanes
from data_engine.sim.road_network import LaneKind, RoadNetwork

SIDEWALK_HEIGHT = 0.15
MARKING_Z = 0.02
MARKING_WIDTH = 0.15
DASH_ON, DASH_PERIOD = 3.0, 9.0

# RGBA colours per material (pybullet gives one colour per visual shape).
MATERIALS: dict[str, tuple[float, float, float, float]] = {
    "road": (0.27, 0.27, 0.28, 1.0),
    "parking": (0.33, 0.33, 0.34, 1.0),
    "junction": (0.28, 0.28, 0.29, 1.0),
    "marking_white": (0.92, 0.92, 0.90, 1.0),
    "marking_yellow": (0.90, 0.75, 0.20, 1.0),
    "sidewalk": (0.62, 0.60, 0.57, 1.0),
    "curb": (0.75, 0.74, 0.72, 1.0),
    "terrain": (0.36, 0.50, 0.26, 1.0),
    "pole": (0.25, 0.25, 0.27, 1.0),
    "light_housing": (0.10, 0.10, 0.10, 1.0),
    "stop_sign": (0.80, 0.08, 0.08, 1.0),
    "pedestrian": (0.20, 0.25, 0.55, 1.0),
    "glass": (0.12, 0.15, 0.20, 1.0),
}
BUILDING_COLOURS = [(0.62, 0.45, 0.35), (0.70, 0.66, 0.58), (0.50, 0.52, 0.56), (0.75, 0.70, 0.60),
                    (0.55, 0.35, 0.30), (0.80, 0.78, 0.72), (0.40, 0.42, 0.46), (0.68, 0.55, 0.42)]
VEHICLE_COLOURS = [(0.75, 0.10, 0.10), (0.10, 0.25, 0.65), (0.90, 0.90, 0.90), (0.10, 0.10, 0.10),
                   (0.55, 0.55, 0.58), (0.85, 0.65, 0.10), (0.15, 0.45, 0.20), (0.45, 0.20, 0.45),
                   (0.95, 0.45, 0.10), (0.30, 0.60, 0.75), (0.60, 0.40, 0.25), (0.80, 0.80, 0.30)]
LAMP_ON: dict[str, tuple[float, float, float, float]] = {
    "red": (1.0, 0.08, 0.05, 1.0), "yellow": (1.0, 0.80, 0.05, 1.0), "green": (0.10, 1.0, 0.25, 1.0)}
LAMP_OFF: dict[str, tuple[float, float, float, float]] = {
    "red": (0.25, 0.05, 0.05, 1.0), "yellow": (0.25, 0.20, 0.05, 1.0), "green": (0.05, 0.22, 0.08, 1.0)}
for _name, _rgba in LAMP_OFF.items():
    MATERIALS[f"lamp_{_name}"] = _rgba
for _k, _c in enumerate(BUILDING_COLOURS):
    MATERIALS[f"building_{_k}"] = (*_c, 1.0)
for _k, _c in enumerate(VEHICLE_COLOURS):
    MATERIALS[f"vehicle_{_k}"] = (*_c, 1.0)



@dataclass
class SignalLamp:
    """One lamp of a signal head: which light/links it shows, its colour and where it is."""

    tl_id: str
    links: list[int]
    colour: str  # red / yellow / green
    box_index: int  # index into StaticScene.lamps


@dataclass
class StaticScene:
    meshes: list[TriangleMesh]
    boxes: BoxSet  # buildings, poles, signs, parked cars (never change)
    lamps: BoxSet  # signal lamps (colour changes with the light state)
    lamp_info: list[SignalLamp]
    tile_size: float


def _strip(left: np.ndarray, right: np.ndarray, z_left: float, z_right: float) -> tuple[np.ndarray, np.ndarray]:
    """Quad strip between two polylines of equal length -> (vertices, triangles), facing +z."""
    n = len(left)
    verts = np.concatenate([np.column_stack([left, np.full(n, z_left)]),
                            np.column_stack([right, np.full(n, z_right)])])
    k = np.arange(n - 1)
    # (left[k], right[k], right[k+1]) and (left[k], right[k+1], left[k+1]): counter-clockwise seen from above
    tris = np.concatenate([np.stack([k, n + k, n + k + 1], axis=1), np.stack([k, n + k + 1, k + 1], axis=1)])
    return verts, tris


def _wall(base: np.ndarray, z0: float, z1: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertical strip standing on a polyline."""
    n = len(base)
    verts = np.concatenate([np.column_stack([base, np.full(n, z0)]), np.column_stack([base, np.full(n, z1)])])
    k = np.arange(n - 1)
    # Faces the left of the polyline's direction (the road side of a curb).
    tris = np.concatenate([np.stack([k, n + k + 1, k + 1], axis=1), np.stack([k, n + k, n + k + 1], axis=1)])
    return verts, tris


class _MeshAccumulator:
    """Collects triangles per (tile, material) and emits one TriangleMesh per group."""

    def __init__(self, tile_size: float) -> None:
        self.tile_size = tile_size
        self.parts: dict[tuple[tuple[int, int], str, int], list[tuple[np.ndarray, np.ndarray]]] = defaultdict(list)

    def add(self, verts: np.ndarray, tris: np.ndarray, material: str, label: SemanticLabel) -> None:
        if len(tris) == 0:
            return
        centroid = verts[tris].mean(axis=1)
        tiles = np.floor(centroid[:, :2] / self.tile_size).astype(np.int64)
        keys, inverse = np.unique(tiles, axis=0, return_inverse=True)
        for k, key in enumerate(keys):
            sel = tris[inverse.ravel() == k]
            used, remap = np.unique(sel, return_inverse=True)
            self.parts[((int(key[0]), int(key[1])), material, int(label))].append(
                (verts[used], remap.reshape(-1, 3)))

    def meshes(self) -> list[TriangleMesh]:
        out = []
        for (tile, material, label), pieces in sorted(self.parts.items()):
            offset = 0
            vs, ts = [], []
            for v, t in pieces:
                vs.append(v)
                ts.append(t + offset)
                offset += len(v)
            out.append(TriangleMesh(np.concatenate(vs), np.concatenate(ts), label, material, tile))
        return out


def _lane_polyline(net: RoadNetwork, lane_index: int) -> tuple[np.ndarray, np.ndarray]:
    lane = net.lanes[lane_index]
    sl = slice(lane.wp_start, lane.wp_start + lane.wp_count + 1)
    xy = net.wp_xy[sl]
    d = np.gradient(xy, axis=0) if len(xy) > 2 else np.repeat(np.diff(xy, axis=0), len(xy), axis=0)
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-9)
    normal = np.stack([-d[:, 1], d[:, 0]], axis=1)
    return xy, normal


def _dashes(xy: np.ndarray, spacing_s: np.ndarray) -> list[slice]:
    phase = np.mod(spacing_s, DASH_PERIOD) < DASH_ON
    runs, start = [], None
    for k, on in enumerate(phase):
        if on and start is None:
            start = k
        if (not on or k == len(phase) - 1) and start is not None:
            end = k if not on else k + 1
            if end - start >= 2:
                runs.append(slice(start, end))
            start = None
    return runs


def build_static_scene(net: RoadNetwork, props: StaticProps, stop_lines: np.ndarray, sidewalk_width: float,
                       tile_size: float = 40.0) -> StaticScene:
    """Triangle meshes (tiled) for the road network and boxes for the props."""
    acc = _MeshAccumulator(tile_size)
    half_marking = MARKING_WIDTH / 2
    for lane in net.lanes:
        xy, normal = _lane_polyline(net, lane.index)
        if len(xy) < 2:
            continue
        half = lane.width / 2
        left, right = xy + normal * half, xy - normal * half
        material = "parking" if lane.kind == LaneKind.PARKING else "road"
        z = 0.001 if lane.kind == LaneKind.PARKING else 0.0
        acc.add(*_strip(left, right, z, z), material, SemanticLabel.ROAD)
        if lane.kind != LaneKind.DRIVING:
            continue
        s = net.wp_s[lane.wp_start: lane.wp_start + lane.wp_count + 1]
        # Left boundary: dashed white between same-direction lanes, solid yellow against oncoming traffic.
        if lane.left is not None:
            for run in _dashes(xy, s):
                line = left[run]
                acc.add(*_strip(line + normal[run] * half_marking, line - normal[run] * half_marking, MARKING_Z,
                                MARKING_Z), "marking_white", SemanticLabel.LANE_MARKING)
        else:
            mid = xy[len(xy) // 2] + normal[len(xy) // 2] * lane.width
            heading = math.atan2(-normal[len(xy) // 2, 0], normal[len(xy) // 2, 1])
            other = net.locate(float(mid[0]), float(mid[1]), yaw=heading + math.pi, radius=2.5,
                               kinds=(LaneKind.DRIVING,))
            oncoming = other is not None and other.distance < 1.0 and other.lane != lane.index
            colour = "marking_yellow" if oncoming else "marking_white"
            acc.add(*_strip(left + normal * half_marking, left - normal * half_marking, MARKING_Z, MARKING_Z),
                    colour, SemanticLabel.LANE_MARKING)
        if lane.right is None:
            acc.add(*_strip(right + normal * (2 * half_marking), right, MARKING_Z, MARKING_Z), "marking_white",
                    SemanticLabel.LANE_MARKING)
    for junction in net.junctions.values():
        shape = junction.shape
        if len(shape) >= 3:
            centre = shape.mean(axis=0)
            verts = np.vstack([np.append(centre, -0.002), np.column_stack([shape, np.full(len(shape), -0.002)])])
            k = np.arange(len(shape))
            tris = np.stack([np.zeros_like(k), 1 + k, 1 + (k + 1) % len(shape)], axis=1)
            # Orient every triangle to face up.
            a, b, c = verts[tris[:, 0], :2], verts[tris[:, 1], :2], verts[tris[:, 2], :2]
            cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
            tris[cross < 0] = tris[cross < 0][:, [0, 2, 1]]
            acc.add(verts, tris, "junction", SemanticLabel.ROAD)
    # Stop lines across the lane ends.
    for x, y, dx, dy, half in stop_lines:
        nx, ny = -dy, dx
        p0 = np.array([x, y]) - np.array([dx, dy]) * 0.5
        quad_l = np.array([p0 + np.array([nx, ny]) * half, np.array([x, y]) + np.array([nx, ny]) * half])
        quad_r = np.array([p0 - np.array([nx, ny]) * half, np.array([x, y]) - np.array([nx, ny]) * half])
        acc.add(*_strip(quad_l, quad_r, MARKING_Z + 0.002, MARKING_Z + 0.002), "marking_white",
                SemanticLabel.LANE_MARKING)
    _sidewalks(net, acc, sidewalk_width)
    lo = net.wp_xy.min(axis=0) - 120.0
    hi = net.wp_xy.max(axis=0) + 120.0
    # Terrain: a coarse grid of quads slightly below the road, tiled like the rest.
    xs = np.arange(lo[0], hi[0] + tile_size, tile_size)
    ys = np.arange(lo[1], hi[1] + tile_size, tile_size)
    for x0 in xs[:-1]:
        for y0 in ys[:-1]:
            verts = np.array([[x0, y0, -0.02], [x0 + tile_size, y0, -0.02], [x0 + tile_size, y0 + tile_size, -0.02],
                              [x0, y0 + tile_size, -0.02]])
            acc.add(verts, np.array([[0, 1, 2], [0, 2, 3]]), "terrain", SemanticLabel.TERRAIN)
    boxes, lamps, lamp_info = _prop_boxes(props)
    return StaticScene(acc.meshes(), boxes, lamps, lamp_info, tile_size)


def _sidewalks(net: RoadNetwork, acc: _MeshAccumulator, width: float) -> None:
    """A raised sidewalk with a curb face along the outer (right) edge of every road edge."""
    if width <= 0:
        return
    for lane_index in outermost_lanes(net):  # the same edges the buildings line up along
        xy, normal = _lane_polyline(net, lane_index)
        if len(xy) < 2:
            continue
        edge = xy - normal * (net.lanes[lane_index].width / 2)
        far = edge - normal * width
        acc.add(*_strip(edge, far, SIDEWALK_HEIGHT, SIDEWALK_HEIGHT), "sidewalk", SemanticLabel.SIDEWALK)
        acc.add(*_wall(edge, 0.0, SIDEWALK_HEIGHT), "curb", SemanticLabel.SIDEWALK)


def _prop_boxes(props: StaticProps) -> tuple[BoxSet, BoxSet, list[SignalLamp]]:
    centers, halves, yaws, labels, materials = [], [], [], [], []
    lamp_c, lamp_h, lamp_yaw, lamp_labels, lamp_mats, lamp_info = [], [], [], [], [], []

    def box(cx: float, cy: float, z0: float, z1: float, length: float, width: float, yaw: float,
            label: SemanticLabel, material: str) -> None:
        centers.append((cx, cy, (z0 + z1) / 2))
        halves.append((length / 2, width / 2, (z1 - z0) / 2))
        yaws.append(yaw)
        labels.append(int(label))
        materials.append(material)

    for k in range(len(props)):
        kind = PropKind(int(props.kind[k]))
        x, y, yaw = float(props.x[k]), float(props.y[k]), float(props.yaw[k])
        length, width, height = float(props.length[k]), float(props.width[k]), float(props.height[k])
        if kind == PropKind.BUILDING:
            box(x, y, 0.0, height, length, width, yaw, SemanticLabel.BUILDING,
                f"building_{int(props.color[k]) % len(BUILDING_COLOURS)}")
        elif kind == PropKind.PARKED_CAR:
            colour = f"vehicle_{int(props.color[k]) % len(VEHICLE_COLOURS)}"
            box(x, y, 0.0, 0.62 * height, length, width, yaw, SemanticLabel.VEHICLE, colour)
            box(x - 0.08 * length * math.cos(yaw), y - 0.08 * length * math.sin(yaw), 0.62 * height, height,
                0.55 * length, 0.9 * width, yaw, SemanticLabel.VEHICLE, "glass")
        elif kind == PropKind.STOP_SIGN:
            box(x, y, 0.0, 2.0, 0.08, 0.08, yaw, SemanticLabel.POLE, "pole")
            # The plate faces approaching traffic (normal along -heading).
            box(x, y, 1.75, 2.5, 0.05, 0.75, yaw, SemanticLabel.TRAFFIC_SIGN, "stop_sign")
        elif kind == PropKind.TRAFFIC_LIGHT_POLE:
            box(x, y, 0.0, 5.6, 0.18, 0.18, yaw, SemanticLabel.POLE, "pole")
            head = props.signal_heads.get(k)
            if head is None:
                continue
            tl_id, links, facing = head
            # Arm over the road toward the lanes (left of the travel heading), head at its end.
            nx, ny = -math.sin(yaw), math.cos(yaw)
            hx, hy = x + nx * 2.5, y + ny * 2.5
            box(x + nx * 1.25, y + ny * 1.25, 5.45, 5.6, 0.12, 2.6, yaw, SemanticLabel.POLE, "pole")
            box(hx, hy, 4.1, 5.45, 0.35, 0.5, yaw, SemanticLabel.TRAFFIC_LIGHT, "light_housing")
            fx, fy = -math.cos(yaw), -math.sin(yaw)  # toward approaching traffic
            for colour, z in (("red", 5.15), ("yellow", 4.77), ("green", 4.39)):
                lamp_c.append((hx + fx * 0.2, hy + fy * 0.2, z))
                lamp_h.append((0.03, 0.16, 0.16))
                lamp_yaw.append(yaw)
                lamp_labels.append(int(SemanticLabel.TRAFFIC_LIGHT))
                lamp_mats.append(f"lamp_{colour}")
                lamp_info.append(SignalLamp(tl_id, list(links), colour, len(lamp_c) - 1))
            del facing
    boxes = BoxSet(np.array(centers, float).reshape(-1, 3), np.array(halves, float).reshape(-1, 3),
                   np.array(yaws, float), np.array(labels, dtype=np.int64), materials)
    lamps = BoxSet(np.array(lamp_c, float).reshape(-1, 3), np.array(lamp_h, float).reshape(-1, 3),
                   np.array(lamp_yaw, float), np.array(lamp_labels, dtype=np.int64), lamp_mats)
    return boxes, lamps, lamp_info


def lamp_states(lamp_info: list[SignalLamp], light_states: dict[str, str]) -> np.ndarray:
    """Whether each lamp is lit given the lights' state strings (a head shows its links' best state)."""
    lit = np.zeros(len(lamp_info), dtype=bool)
    for k, lamp in enumerate(lamp_info):
        state = light_states.get(lamp.tl_id, "")
        chars = {state[i] for i in lamp.links if i < len(state)}
        if chars & {"G", "g"}:
            shown = "green"
        elif chars & {"y", "Y"}:
            shown = "yellow"
        else:
            shown = "red"
        lit[k] = lamp.colour == shown
    return lit


def dynamic_boxes(snapshot_vehicles: np.ndarray, snapshot_pedestrians: np.ndarray) -> BoxSet:
    """Boxes for moving actors: vehicle chassis + cabin, pedestrians (what LiDAR and cameras see)."""
    parts = []
    v = snapshot_vehicles
    if len(v):
        x, y, yaw, _, length, width, height, colour = (v[:, k] for k in range(8))
        chassis_h = 0.62 * height
        c = np.stack([x, y, chassis_h / 2], axis=1)
        h = np.stack([length / 2, width / 2, chassis_h / 2], axis=1)
        cab_c = np.stack([x - 0.08 * length * np.cos(yaw), y - 0.08 * length * np.sin(yaw),
                          chassis_h + (height - chassis_h) / 2], axis=1)
        cab_h = np.stack([0.55 * length / 2, 0.9 * width / 2, (height - chassis_h) / 2], axis=1)
        mats = [f"vehicle_{int(k) % len(VEHICLE_COLOURS)}" for k in colour]
        parts.append(BoxSet(c, h, yaw.copy(), np.full(len(x), int(SemanticLabel.VEHICLE)), mats))
        parts.append(BoxSet(cab_c, cab_h, yaw.copy(), np.full(len(x), int(SemanticLabel.VEHICLE)),
                            ["glass"] * len(x)))
    p = snapshot_pedestrians
    if len(p):
        c = np.stack([p[:, 0], p[:, 1], np.full(len(p), 0.875)], axis=1)
        h = np.tile([0.22, 0.25, 0.875], (len(p), 1))
        parts.append(BoxSet(c, h, p[:, 2].copy(), np.full(len(p), int(SemanticLabel.PEDESTRIAN)),
                            ["pedestrian"] * len(p)))
    return BoxSet.concat(parts)
