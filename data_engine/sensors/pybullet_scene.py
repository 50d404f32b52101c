"""The pybullet scene (DIRECT mode, no GUI): static tiles and props built once, actors synced per frame.

Only visual shapes are created: cameras render them with the TinyRenderer, while LiDAR rays
go to open3d's ray caster over the same geometry (see ``lidar.py``). TinyRenderer draws
every triangle it is given, so static tiles and props farther than ``cull_distance`` (or
behind the rig) get alpha 0 before each render; only changed bodies are touched.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from data_engine.sensors.cameras import CameraConfig, camera_poses
from data_engine.sensors.scene_geometry import LAMP_OFF, LAMP_ON, MATERIALS, StaticScene
from data_engine.sensors.shapes import BoxSet, TriangleMesh
from data_engine.sensors.weather import Weather

MAX_MESH_VERTICES = 8000  # keep each createVisualShape call well inside pybullet's command buffers
HIDDEN_Z = -50.0


def _vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    normals = np.zeros_like(vertices, dtype=np.float64)
    for k in range(3):
        np.add.at(normals, triangles[:, k], face)
    norm = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.where(norm > 1e-12, normals / np.maximum(norm, 1e-12), np.array([0.0, 0.0, 1.0]))
    return normals


def _quat(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


class PybulletScene:
    """Owns one pybullet DIRECT client with the scene of one town."""

    def __init__(self, static: StaticScene, camera: CameraConfig) -> None:
        self.camera = camera
        self.client = p.connect(p.DIRECT)
        self.static = static
        cid = self.client
        p.resetSimulation(physicsClientId=cid)
        self._bodies: list[int] = []
        self._body_rgba: list[tuple[float, float, float, float]] = []
        self._body_xy: list[tuple[float, float]] = []
        self._body_radius: list[float] = []
        for mesh in static.meshes:
            self._add_mesh(mesh)
        for k in range(len(static.boxes)):
            self._add_static_box(static.boxes, k)
        self._body_xy_arr = np.array(self._body_xy, dtype=np.float64).reshape(-1, 2)
        self._body_radius_arr = np.array(self._body_radius, dtype=np.float64)
        self._visible = np.ones(len(self._bodies), dtype=bool)
        self._lamp_bodies = [self._add_box(static.lamps.centers[k], static.lamps.half_extents[k],
                                           static.lamps.yaw[k], MATERIALS[static.lamps.materials[k]])
                             for k in range(len(static.lamps))]
        self._lamp_lit = np.zeros(len(self._lamp_bodies), dtype=bool)
        self._actor_bodies: list[int] = []
        self._actor_key: list[tuple] = []

    def close(self) -> None:
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    # ------------------------------------------------------------------ building
    def _add_mesh(self, mesh: TriangleMesh) -> None:
        rgba = MATERIALS[mesh.material]
        verts, tris = mesh.vertices.astype(np.float64), mesh.triangles
        if len(verts) <= MAX_MESH_VERTICES:
            self._add_mesh_chunk(verts, tris, rgba)
            return
        # Split large meshes into chunks of whole triangles.
        start = 0
        while start < len(tris):
            chunk = []
            used: dict[int, int] = {}
            k = start
            while k < len(tris) and len(used) < MAX_MESH_VERTICES - 3:
                for v in tris[k]:
                    if int(v) not in used:
                        used[int(v)] = len(used)
                chunk.append([used[int(v)] for v in tris[k]])
                k += 1
            start = k
            idx = np.fromiter(used.keys(), dtype=np.int64, count=len(used))
            self._add_mesh_chunk(verts[idx], np.asarray(chunk, dtype=np.int32), rgba)

    def _add_mesh_chunk(self, v: np.ndarray, t: np.ndarray, rgba: tuple[float, float, float, float]) -> None:
        normals = _vertex_normals(v, t)
        vs = p.createVisualShape(p.GEOM_MESH, vertices=v.tolist(), indices=t.ravel().tolist(),
                                 normals=normals.tolist(), rgbaColor=rgba, physicsClientId=self.client)
        body = p.createMultiBody(baseMass=0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=vs,
                                 physicsClientId=self.client)
        centre = v[:, :2].mean(axis=0)
        radius = float(np.linalg.norm(v[:, :2] - centre, axis=1).max())
        self._register(body, rgba, (float(centre[0]), float(centre[1])), radius)

    def _add_box(self, centre: np.ndarray, half: np.ndarray, yaw: float,
                 rgba: tuple[float, float, float, float]) -> int:
        vs = p.createVisualShape(p.GEOM_BOX, halfExtents=[float(h) for h in half], rgbaColor=rgba,
                                 physicsClientId=self.client)
        return p.createMultiBody(baseMass=0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=vs,
                                 basePosition=[float(c) for c in centre], baseOrientation=_quat(float(yaw)),
                                 physicsClientId=self.client)

    def _add_static_box(self, boxes: BoxSet, k: int) -> None:
        rgba = MATERIALS[boxes.materials[k]]
        body = self._add_box(boxes.centers[k], boxes.half_extents[k], boxes.yaw[k], rgba)
        self._register(body, rgba, (float(boxes.centers[k, 0]), float(boxes.centers[k, 1])),
                       float(np.hypot(boxes.half_extents[k, 0], boxes.half_extents[k, 1])))

    def _register(self, body: int, rgba: tuple, xy: tuple[float, float], radius: float) -> None:
        self._bodies.append(body)
        self._body_rgba.append(rgba)
        self._body_xy.append(xy)
        self._body_radius.append(radius)

    # ------------------------------------------------------------------ per-frame sync
    def set_actors(self, boxes: BoxSet, ego_xy: tuple[float, float] | None = None) -> None:
        """Place actor boxes; bodies are reused when a box keeps its size and material.

        Actors beyond the cull distance of ``ego_xy`` are parked below the ground instead.
        """
        cid = self.client
        far = np.zeros(len(boxes), dtype=bool)
        if ego_xy is not None and len(boxes):
            d = boxes.centers[:, :2] - ego_xy
            far = (d[:, 0] ** 2 + d[:, 1] ** 2) > (self.camera.cull_distance + 5.0) ** 2
        for k in range(len(boxes)):
            key = (tuple(np.round(boxes.half_extents[k], 4)), boxes.materials[k])
            if k >= len(self._actor_bodies):
                self._actor_bodies.append(self._add_box(boxes.centers[k], boxes.half_extents[k], boxes.yaw[k],
                                                        MATERIALS[boxes.materials[k]]))
                self._actor_key.append(key)
            elif self._actor_key[k] != key:
                p.removeBody(self._actor_bodies[k], physicsClientId=cid)
                self._actor_bodies[k] = self._add_box(boxes.centers[k], boxes.half_extents[k], boxes.yaw[k],
                                                      MATERIALS[boxes.materials[k]])
                self._actor_key[k] = key
            if far[k]:
                p.resetBasePositionAndOrientation(self._actor_bodies[k], [0.0, 0.0, HIDDEN_Z], _quat(0.0),
                                                  physicsClientId=cid)
                continue
            p.resetBasePositionAndOrientation(self._actor_bodies[k], boxes.centers[k].tolist(),
                                              _quat(float(boxes.yaw[k])), physicsClientId=cid)
        for k in range(len(boxes), len(self._actor_bodies)):  # unused pool bodies go below the ground
            p.resetBasePositionAndOrientation(self._actor_bodies[k], [0.0, 0.0, HIDDEN_Z], _quat(0.0),
                                              physicsClientId=cid)

    def set_lamps(self, lit: np.ndarray) -> None:
        changed = np.nonzero(lit != self._lamp_lit)[0]
        for k in changed:
            colour = self.static.lamp_info[k].colour
            rgba = LAMP_ON[colour] if lit[k] else LAMP_OFF[colour]
            p.changeVisualShape(self._lamp_bodies[k], -1, rgbaColor=rgba, physicsClientId=self.client)
        self._lamp_lit = lit.copy()

    def cull(self, x: float, y: float, yaw: float, half_fov: float = math.pi) -> None:
        """Hide static bodies outside one camera's view: too far, or outside its horizontal field of view.

        Visibility changes are applied as alpha 0/1, touching only bodies whose state changes.
        """
        if len(self._bodies) == 0:
            return
        d = self._body_xy_arr - (x, y)
        dist = np.hypot(d[:, 0], d[:, 1])
        radius = self._body_radius_arr
        visible = dist - radius < self.camera.cull_distance
        if half_fov < math.pi:
            bearing = np.abs(np.arctan2(d[:, 1], d[:, 0]) - yaw)
            bearing = np.minimum(bearing, 2 * math.pi - bearing)
            spread = np.arcsin(np.clip(radius / np.maximum(dist, 1e-6), 0.0, 1.0))
            visible &= (bearing - spread < half_fov + math.radians(4.0)) | (dist < radius + 3.0)
        for k in np.nonzero(visible != self._visible)[0]:
            r, g, b, _ = self._body_rgba[k]
            p.changeVisualShape(self._bodies[k], -1, rgbaColor=(r, g, b, 1.0 if visible[k] else 0.0),
                                physicsClientId=self.client)
        self._visible = visible

    # ------------------------------------------------------------------ rendering
    def render(self, ego_x: float, ego_y: float, ego_yaw: float, weather: Weather,
               rng: np.random.Generator | None) -> list[np.ndarray]:
        """RGB uint8 images (H, W, 3), one per camera, in CameraConfig order."""
        cfg = self.camera
        projection = p.computeProjectionMatrixFOV(cfg.vfov_deg, cfg.width / cfg.height, cfg.near, cfg.far)
        images = []
        sky = _sky_gradient(cfg.height, weather)
        # Diagonal half field of view bounds what a camera can see horizontally (pitch is zero).
        half_fov = math.atan(math.tan(math.radians(cfg.hfov_deg) / 2.0) * math.hypot(1.0, cfg.height / cfg.width))
        for eye, yaw in camera_poses(cfg, ego_x, ego_y, ego_yaw):
            self.cull(float(eye[0]), float(eye[1]), yaw, half_fov if cfg.frustum_culling else math.pi)
            target = eye + np.array([math.cos(yaw), math.sin(yaw), 0.0])
            view = p.computeViewMatrix(eye.tolist(), target.tolist(), [0.0, 0.0, 1.0])
            _, _, rgba, depth, _ = p.getCameraImage(
                cfg.width, cfg.height, view, projection, renderer=p.ER_TINY_RENDERER,
                flags=p.ER_NO_SEGMENTATION_MASK, lightDirection=list(weather.sun_direction),
                lightColor=[1.0, 1.0, 1.0], lightAmbientCoeff=weather.ambient, lightDiffuseCoeff=weather.diffuse,
                lightSpecularCoeff=0.05, shadow=0, physicsClientId=self.client)
            rgb = np.asarray(rgba, dtype=np.uint8).reshape(cfg.height, cfg.width, 4)[:, :, :3]
            depth = np.asarray(depth, dtype=np.float32).reshape(cfg.height, cfg.width)
            images.append(_post_process(rgb, depth, sky, weather, rng))
        return images


def _sky_gradient(height: int, weather: Weather) -> np.ndarray:
    t = np.linspace(0.0, 1.0, height)[:, None]
    top, horizon = np.array(weather.sky_top, float), np.array(weather.sky_horizon, float)
    return (top[None, :] * (1 - t) + horizon[None, :] * t).astype(np.float32)  # (H, 3)


def _post_process(rgb: np.ndarray, depth: np.ndarray, sky: np.ndarray, weather: Weather,
                  rng: np.random.Generator | None) -> np.ndarray:
    img = rgb.astype(np.float32)
    background = depth >= 0.9999
    img = np.where(background[:, :, None], sky[:, None, :], img)
    img *= np.asarray(weather.tint, dtype=np.float32)
    if weather.noise_std > 0:
        if rng is None:
            raise ValueError("camera noise is configured (noise_std > 0) but no rng was given")
        noise = rng.standard_normal(size=img.shape, dtype=np.float32)
        noise *= np.float32(weather.noise_std)
        img += noise
    img += np.float32(0.5)
    np.clip(img, 0, 255, out=img)
    return img.astype(np.uint8)
