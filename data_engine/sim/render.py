"""Top-down matplotlib view of a world state: lanes, junctions, props, actors, lights and the route.

Takes plain data (network, static props, a snapshot, the route), so it does not depend on ``World``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from data_engine.sim.geometry import box_corners
from data_engine.sim.planner import Route
from data_engine.sim.props import PropKind, StaticProps
from data_engine.sim.road_network import LaneKind, RoadNetwork
from data_engine.sim.snapshot import Snapshot

LIGHT_COLOURS = {"G": "#1db954", "g": "#7ddc8c", "y": "#f2c200", "Y": "#f2c200", "r": "#e03131", "R": "#e03131",
                 "u": "#e03131", "o": "#999999", "O": "#999999", "s": "#e03131"}


def render_topdown(path: Path, net: RoadNetwork, props: StaticProps, snap: Snapshot, route: Route | None,
                   center: tuple[float, float] | None = None, extent: float | None = None,
                   title: str | None = None, dpi: int = 110) -> Path:
    """Write a PNG of ``snap`` on ``net`` with ``props`` (``signal_heads`` coloured by the snapshot's lights)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PolyCollection

    fig, ax = plt.subplots(figsize=(9, 9))
    ax.set_facecolor("#d8e3c8")
    for junction in net.junctions.values():
        if len(junction.shape) >= 3:
            ax.add_collection(PolyCollection([junction.shape], facecolors="#8c8c8c", edgecolors="none", zorder=1))
    segments, widths, colours = [], [], []
    for lane in net.lanes:
        pts = net.wp_xy[lane.wp_start: lane.wp_start + lane.wp_count + 1]
        segments.append(pts)
        widths.append(lane.width)
        colours.append("#9a9a9a" if lane.kind == LaneKind.PARKING else "#7a7a7a")
    # Line widths in points: convert lane width in metres using the axis scale after limits are set.
    lanes_coll = LineCollection(segments, colors=colours, linewidths=1.0, zorder=2, capstyle="butt")
    ax.add_collection(lanes_coll)
    centre_lines = LineCollection([s for s, lane in zip(segments, net.lanes, strict=True)
                                   if lane.kind == LaneKind.DRIVING], colors="#f5f5f5", linewidths=0.4,
                                  linestyles=(0, (3, 4)), zorder=3)
    ax.add_collection(centre_lines)
    prop_colours = {PropKind.BUILDING: "#b5651d", PropKind.TRAFFIC_LIGHT_POLE: "#222222",
                    PropKind.STOP_SIGN: "#c92a2a", PropKind.PARKED_CAR: "#5c7cfa", PropKind.TREE: "#2b8a3e"}
    if len(props):
        boxes = box_corners(props.x, props.y, props.yaw, props.length, props.width)
        ax.add_collection(PolyCollection(list(boxes), facecolors=[prop_colours[PropKind(int(k))] for k in props.kind],
                                         edgecolors="#333333", linewidths=0.3, zorder=4))
    states = snap.light_states
    for k, (tl_id, links, _) in props.signal_heads.items():
        state = states.get(tl_id, "")
        chars = [state[i] for i in links if i < len(state)]
        ch = "G" if "G" in chars or "g" in chars else ("y" if "y" in chars else "r")
        ax.scatter([props.x[k]], [props.y[k]], s=28, c=LIGHT_COLOURS[ch], edgecolors="black", linewidths=0.5,
                   zorder=7)
    if route is not None:
        ax.plot(route.xy[:, 0], route.xy[:, 1], color="#4263eb", linewidth=1.2, alpha=0.7, zorder=5)
        ax.scatter(*route.xy[-1], marker="*", s=90, color="#4263eb", zorder=8)
    if len(snap.vehicles):
        v = snap.vehicles
        boxes = box_corners(v[:, 0], v[:, 1], v[:, 2], v[:, 4], v[:, 5])
        ax.add_collection(PolyCollection(list(boxes), facecolors="#fab005", edgecolors="black", linewidths=0.4,
                                         zorder=6))
    if len(snap.pedestrians):
        ax.scatter(snap.pedestrians[:, 0], snap.pedestrians[:, 1], s=14, c="#e8590c", zorder=7)
    e = snap.ego
    ego_box = box_corners(e[0], e[1], e[2], e[4], e[5])
    ax.add_collection(PolyCollection(list(ego_box), facecolors="#e03131", edgecolors="black", linewidths=0.6,
                                     zorder=9))
    if center is None:
        xmin, ymin, xmax, ymax = net.bounds
        pad = 15.0
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.set_ylim(ymin - pad, ymax + pad)
    else:
        half = (extent or 80.0) / 2
        ax.set_xlim(center[0] - half, center[0] + half)
        ax.set_ylim(center[1] - half, center[1] + half)
    ax.set_aspect("equal")
    fig.canvas.draw()
    # Scale lane line widths to metres now that the data->pixel transform is fixed.
    x0, x1 = ax.get_xlim()
    points_per_metre = ax.get_window_extent().width / (x1 - x0) * 72.0 / fig.dpi
    lanes_coll.set_linewidths(np.asarray(widths) * points_per_metre)
    ax.set_title(title or f"{net.name}  t={snap.time:.1f}s  vehicles={len(snap.vehicles)}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return path
