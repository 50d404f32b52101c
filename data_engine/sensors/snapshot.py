"""``mtarl-data snapshot``: one PNG with the composite, the raw cameras, a LiDAR BEV and the map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from data_engine.affordances import AFFORDANCES
from data_engine.jsonio import write_json
from data_engine.sensors.rig import SensorConfig, SensorFrame, SensorRig
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig


def lidar_bev(frame: SensorFrame, extent: float = 40.0, pixels: int = 400) -> np.ndarray:
    """Top-down image of the LiDAR points (ego frame, x up the image), coloured by height."""
    import matplotlib

    img = np.full((pixels, pixels, 3), 18, dtype=np.uint8)
    if frame.lidar is None or len(frame.lidar.points) == 0:
        return img
    pts = frame.lidar.points
    scale = pixels / (2 * extent)
    col = ((extent - pts[:, 1]) * scale).astype(np.int64)  # +y (left) to the image's left
    row = ((extent - pts[:, 0]) * scale).astype(np.int64)  # +x (forward) up
    ok = (row >= 0) & (row < pixels) & (col >= 0) & (col < pixels)
    z = np.clip((pts[ok, 2] + 0.5) / 6.0, 0.0, 1.0)
    colours = (matplotlib.colormaps["turbo"](z)[:, :3] * 255).astype(np.uint8)
    img[row[ok], col[ok]] = colours
    centre = pixels // 2
    img[centre - 3: centre + 3, centre - 2: centre + 2] = (255, 255, 255)
    return img


def write_snapshot(out: Path, town: str = "town03", seed: int = 0, vehicles: int = 40, warmup_steps: int = 100,
                   sensor_config: SensorConfig | None = None) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    config = WorldConfig(town=town, traffic=TrafficConfig(num_vehicles=vehicles))
    world = World.from_config(config)
    world.reset(seed)
    for _ in range(warmup_steps):  # let traffic and lights move before the picture
        world.step(EgoControl(0.0, -1.0))
    rig = SensorRig(world, sensor_config)
    rig.reset(seed)
    frame = rig.read()
    rig.close()
    aff = world.affordances()
    out.parent.mkdir(parents=True, exist_ok=True)
    map_png = out.with_name(out.stem + "_map_tmp.png")
    world.render_topdown(map_png, center=(world.ego.x, world.ego.y), extent=120.0, dpi=80)
    fig = plt.figure(figsize=(14, 9.5))
    grid = fig.add_gridspec(3, 3, height_ratios=[1.0, 1.0, 2.4])
    ax = fig.add_subplot(grid[0, :])
    if frame.images:
        ax.imshow(frame.composite(rig.config.camera.composite_width))
    ax.set_title(f"composite {rig.config.camera.composite_width}x{rig.config.camera.height} (132 deg)")
    ax.axis("off")
    for k, (name, image) in enumerate(frame.images.items()):
        ax = fig.add_subplot(grid[1, k])
        ax.imshow(image)
        ax.set_title(name)
        ax.axis("off")
    ax = fig.add_subplot(grid[2, 0])
    ax.imshow(lidar_bev(frame))
    n_points = len(frame.lidar.points) if frame.lidar is not None else 0
    ax.set_title(f"LiDAR BEV, 80 m x 80 m, {n_points} points (colour = height)")
    ax.axis("off")
    ax = fig.add_subplot(grid[2, 1])
    ax.imshow(plt.imread(map_png))
    ax.set_title("top-down map: actors and route")
    ax.axis("off")
    map_png.unlink()
    ax = fig.add_subplot(grid[2, 2])
    ax.axis("off")
    lines = [f"{town}  seed {seed}  step {frame.step}  t={frame.time:.1f}s", ""]
    for field in AFFORDANCES:
        value = getattr(aff, field.name)
        unit = "" if field.kind == "categorical" else f" {field.unit}"
        lines.append(f"{field.name:<24}{value:>8.3f}{unit}" if field.kind == "regression"
                     else f"{field.name:<24}{int(value):>8d}")
    lines += ["", f"command {aff.command}  speed limit {aff.speed_limit:.1f} m/s", f"in junction {aff.in_junction}",
              f"ego speed {world.ego.speed:.2f} m/s"]
    ax.text(0.0, 1.0, "\n".join(lines), family="monospace", fontsize=10, va="top")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
    summary = {"png": str(out), "town": town, "seed": seed, "step": frame.step, "affordances": aff.as_dict(),
               "weather": frame.weather.as_dict(), "lidar_points": n_points}
    write_json(out.with_suffix(".json"), summary)
    return summary
