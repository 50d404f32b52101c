"""Small planar geometry helpers shared by the road network, traffic and affordances."""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * np.pi


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to (-pi, pi]."""
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=np.float64), TWO_PI)
    if np.ndim(wrapped) == 0:
        return float(wrapped)
    return wrapped


def polyline_length(points: np.ndarray) -> float:
    if len(points) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def dedupe_polyline(points: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Drop consecutive duplicate vertices (SUMO shapes of chained internal lanes share ends)."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) < 2:
        return points
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(points, axis=0), axis=1) > eps
    return points[keep]


def resample_polyline(points: np.ndarray, max_spacing: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Resample a polyline at equal arc-length steps no longer than ``max_spacing``.

    Returns ``(xy, s, spacing)`` with both end points included, so ``len(xy) = n + 1``
    for ``n = ceil(length / max_spacing)`` segments.
    """
    points = dedupe_polyline(points)
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(cum[-1])
    n = max(1, int(np.ceil(length / max_spacing - 1e-9)))
    s = np.linspace(0.0, length, n + 1)
    xy = np.stack([np.interp(s, cum, points[:, 0]), np.interp(s, cum, points[:, 1])], axis=1)
    return xy, s, length / n


def polyline_headings(xy: np.ndarray) -> np.ndarray:
    """Heading of each vertex: direction of the outgoing segment (incoming one for the last)."""
    d = np.diff(xy, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    return np.concatenate([h, h[-1:]])


def offset_polyline(points: np.ndarray, offset: float) -> np.ndarray:
    """Offset a polyline sideways (+ = left of travel direction) using vertex normals."""
    points = np.asarray(points, dtype=np.float64)
    d = np.diff(points, axis=0)
    seg_dir = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-9)
    vert_dir = np.vstack([seg_dir[:1], seg_dir[:-1] + seg_dir[1:], seg_dir[-1:]])
    vert_dir /= np.maximum(np.linalg.norm(vert_dir, axis=1, keepdims=True), 1e-9)
    normal = np.stack([-vert_dir[:, 1], vert_dir[:, 0]], axis=1)
    return points + offset * normal


def box_corners(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, length: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Corners of oriented boxes, shape (N, 4, 2), counter-clockwise from front-left."""
    x, y, yaw, length, width = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64).reshape(-1)
                                                      for a in (x, y, yaw, length, width)))
    c, s = np.cos(yaw), np.sin(yaw)
    hl_c, hl_s = 0.5 * length * c, 0.5 * length * s
    hw_c, hw_s = 0.5 * width * c, 0.5 * width * s
    out = np.empty((len(x), 4, 2))
    out[:, 0, 0] = x + hl_c - hw_s
    out[:, 0, 1] = y + hl_s + hw_c
    out[:, 1, 0] = x - hl_c - hw_s
    out[:, 1, 1] = y - hl_s + hw_c
    out[:, 2, 0] = x - hl_c + hw_s
    out[:, 2, 1] = y - hl_s - hw_c
    out[:, 3, 0] = x + hl_c + hw_s
    out[:, 3, 1] = y + hl_s - hw_c
    return out


def boxes_overlap(corners_a: np.ndarray, corners_b: np.ndarray) -> np.ndarray:
    """Separating-axis test for pairs of rectangles, shapes (P, 4, 2) each -> bool (P,).

    Rectangles have two edge directions each, so 4 candidate axes per pair suffice.
    """
    axes = np.concatenate([corners_a[:, 1:3] - corners_a[:, 0:2], corners_b[:, 1:3] - corners_b[:, 0:2]], axis=1)
    proj_a = np.einsum("pkd,pjd->pkj", axes, corners_a)
    proj_b = np.einsum("pkd,pjd->pkj", axes, corners_b)
    separated = (proj_a.max(axis=2) < proj_b.min(axis=2)) | (proj_b.max(axis=2) < proj_a.min(axis=2))
    return ~separated.any(axis=1)


def oriented_boxes_overlap(xa: np.ndarray, ya: np.ndarray, yawa: np.ndarray, la: np.ndarray, wa: np.ndarray,
                           xb: np.ndarray, yb: np.ndarray, yawb: np.ndarray, lb: np.ndarray,
                           wb: np.ndarray) -> np.ndarray:
    """Exact rectangle-rectangle overlap (separating axes of both boxes) without building corners."""
    ca, sa, cb, sb = np.cos(yawa), np.sin(yawa), np.cos(yawb), np.sin(yawb)
    tx, ty = xb - xa, yb - ya
    hla, hwa, hlb, hwb = la / 2, wa / 2, lb / 2, wb / 2
    # |cos| of the angle between each box's axes: uA.uB, uA.vB, vA.uB, vA.vB
    c_uu = np.abs(ca * cb + sa * sb)
    c_uv = np.abs(-ca * sb + sa * cb)
    sep = np.abs(tx * ca + ty * sa) > hla + hlb * c_uu + hwb * c_uv  # axis uA
    sep |= np.abs(-tx * sa + ty * ca) > hwa + hlb * c_uv + hwb * c_uu  # axis vA
    sep |= np.abs(tx * cb + ty * sb) > hlb + hla * c_uu + hwa * c_uv  # axis uB
    sep |= np.abs(-tx * sb + ty * cb) > hwb + hla * c_uv + hwa * c_uu  # axis vB
    return ~sep


def point_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd rule point-in-polygon for (N, 2) points and one (M, 2) polygon."""
    points = np.atleast_2d(points)
    x, y = points[:, 0:1], points[:, 1:2]
    px, py = polygon[:, 0][None, :], polygon[:, 1][None, :]
    qx, qy = np.roll(px, -1, axis=1), np.roll(py, -1, axis=1)
    cond = (py > y) != (qy > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xint = px + (y - py) * (qx - px) / (qy - py)
    crossings = cond & (x < xint)
    return (crossings.sum(axis=1) % 2) == 1


def segments_min_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Minimum distance between two densely sampled polylines (vertex-to-vertex)."""
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return float(d.min())


#: A point is dropped when the step to it turns more than 90 deg from the route's running direction.
BACKWARD_COS = 0.0


#: m of polyline a skipped (backward) piece may span before it counts as a real sharp turn and is kept.
MAX_BACKWARD_SKIP = 25.0


def forward_points(points: np.ndarray, min_cos: float = BACKWARD_COS, initial_heading: float | None = None,
                   max_skip: float = MAX_BACKWARD_SKIP) -> np.ndarray:
    """Mask of the points that keep a polyline going forward.

    A point is kept when the step from the last kept point is longer than 1 mm and turns less than
    ``arccos(min_cos)`` from the last kept step (from ``initial_heading`` before the first step, when
    given); so a piece that doubles back (a reversed SUMO joint lane) is skipped until the polyline
    passes the point where it turned. A skipped piece longer than ``max_skip`` m (along the polyline)
    is a real turn (a hairpin drawn with one sharp vertex, a turnaround) and is kept after all. The
    first point is always kept. Sequential by nature (each decision depends on the last kept point),
    so a loop.
    """
    points = np.asarray(points, dtype=np.float64)
    keep = np.zeros(len(points), dtype=bool)
    if len(points) == 0:
        return keep
    keep[0] = True
    last_x, last_y = float(points[0, 0]), float(points[0, 1])
    prev_x, prev_y = last_x, last_y
    have_dir = initial_heading is not None
    dir_x, dir_y = (0.0, 0.0) if initial_heading is None else (math.cos(initial_heading), math.sin(initial_heading))
    pending: list[int] = []
    skipped = 0.0
    for k, (x, y) in enumerate(points[1:].tolist(), start=1):
        raw_step = math.hypot(x - prev_x, y - prev_y)
        prev_x, prev_y = x, y
        dx, dy = x - last_x, y - last_y
        step = math.hypot(dx, dy)
        if step <= 1e-3:
            continue
        if have_dir and dx * dir_x + dy * dir_y < min_cos * step:
            pending.append(k)
            skipped += raw_step
            if skipped <= max_skip:
                continue
            keep[pending] = True  # not a joint lane doubling back: the road really turns this way
            before = points[pending[-2]] if len(pending) > 1 else (last_x, last_y)
            dx, dy = x - float(before[0]), y - float(before[1])
            step = math.hypot(dx, dy)
            if step > 1e-9:
                dir_x, dir_y = dx / step, dy / step
            last_x, last_y = x, y
            pending, skipped = [], 0.0
            continue
        keep[k] = True
        dir_x, dir_y, have_dir = dx / step, dy / step, True
        last_x, last_y = x, y
        pending, skipped = [], 0.0
    return keep


def smooth_polyline(xy: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian smoothing of a polyline with ~1 m spacing (``sigma`` in metres ~ vertices).

    Odd reflection at both ends keeps the end points and a straight end straight; the end points
    are pinned, so consecutive routes (the planner's ``extend_route``) still meet.
    """
    xy = np.asarray(xy, dtype=np.float64)
    if sigma <= 0.0 or len(xy) < 3:
        return xy.copy()
    radius = math.ceil(3.0 * sigma)
    weights = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    weights /= weights.sum()
    reach = min(radius, len(xy) - 1)
    head = 2.0 * xy[0] - xy[reach:0:-1]
    tail = 2.0 * xy[-1] - xy[-2:-2 - reach:-1]
    padded = np.vstack([head, xy, tail])
    if reach < radius:  # very short routes: hold the reflected ends
        padded = np.vstack([np.repeat(padded[:1], radius - reach, axis=0), padded,
                            np.repeat(padded[-1:], radius - reach, axis=0)])
    out = np.stack([np.convolve(padded[:, 0], weights, mode="valid"),
                    np.convolve(padded[:, 1], weights, mode="valid")], axis=1)
    out[0], out[-1] = xy[0], xy[-1]
    return out
