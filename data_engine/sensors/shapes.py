"""Scene geometry containers shared by the pybullet renderer and the LiDAR ray caster."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class TriangleMesh:
    """A static triangle mesh of one material (world frame, metres, z up)."""

    vertices: np.ndarray  # (V, 3) float32
    triangles: np.ndarray  # (T, 3) int32
    label: int  # SemanticLabel
    material: str  # key into the material colour table
    tile: tuple[int, int] = (0, 0)  # spatial tile (for culling)

    def __post_init__(self) -> None:
        self.vertices = np.ascontiguousarray(self.vertices, dtype=np.float32)
        self.triangles = np.ascontiguousarray(self.triangles, dtype=np.int32)


@dataclass
class BoxSet:
    """Oriented boxes standing on the ground: centre (x, y, z), half extents, yaw about z."""

    centers: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    half_extents: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    yaw: np.ndarray = field(default_factory=lambda: np.zeros(0))
    labels: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    materials: list[str] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.yaw)

    @staticmethod
    def concat(parts: list[BoxSet]) -> BoxSet:
        parts = [p for p in parts if len(p)]
        if not parts:
            return BoxSet()
        return BoxSet(np.concatenate([p.centers for p in parts]), np.concatenate([p.half_extents for p in parts]),
                      np.concatenate([p.yaw for p in parts]), np.concatenate([p.labels for p in parts]),
                      [m for p in parts for m in p.materials])

    def triangles(self) -> tuple[np.ndarray, np.ndarray]:
        """All boxes as one triangle soup: vertices (8B, 3) float32, triangles (12B, 3) int32."""
        n = len(self)
        if n == 0:
            return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.int32)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=np.float64)
        local = signs[None, :, :] * self.half_extents[:, None, :]
        c, s = np.cos(self.yaw)[:, None], np.sin(self.yaw)[:, None]
        verts = np.empty_like(local)
        verts[..., 0] = self.centers[:, None, 0] + c * local[..., 0] - s * local[..., 1]
        verts[..., 1] = self.centers[:, None, 1] + s * local[..., 0] + c * local[..., 1]
        verts[..., 2] = self.centers[:, None, 2] + local[..., 2]
        # Corner k = 4*ix + 2*iy + iz; 12 outward-facing triangles.
        faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                          [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], dtype=np.int32)
        tris = faces[None, :, :] + (8 * np.arange(n, dtype=np.int32))[:, None, None]
        return verts.reshape(-1, 3).astype(np.float32), tris.reshape(-1, 3)
