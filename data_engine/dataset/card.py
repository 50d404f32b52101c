"""Dataset card (README.md) and affordance histograms for a shard root."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from data_engine.affordances import AFFORDANCES

HISTOGRAM_PNG = "meta/affordance_histograms.png"


def plot_histograms(affordances: np.ndarray, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 3, figsize=(11, 8))
    for ax, (k, field) in zip(axes.ravel(), enumerate(AFFORDANCES), strict=True):
        values = affordances[:, k] if len(affordances) else np.zeros(0)
        if field.kind == "categorical":
            counts = [int(np.sum(values < 0.5)), int(np.sum(values >= 0.5))]
            ax.bar(["0", "1"], counts, color=["#adb5bd", "#e03131"])
        else:
            ax.hist(values, bins=30, color="#4263eb")
        ax.set_title(f"{field.name} [{field.unit}]", fontsize=9)
    fig.suptitle(f"affordance distributions ({len(affordances)} frames)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def write_card(root: Path, sidecar: dict, affordances: np.ndarray) -> Path:
    plot_histograms(affordances, root / HISTOGRAM_PNG)
    sensors = sidecar.get("sensors", {})
    cams = sensors.get("cameras", {})
    lidar = sensors.get("config", {}).get("lidar_config", {})
    episodes = sidecar.get("episodes", [])
    lines = [
        "---",
        "license: mit",
        "task_categories: [robotics]",
        "tags: [LeRobot, autonomous-driving, affordances, mta-rl]",
        "---",
        f"# {sidecar.get('shard', root.name)}",
        "",
        "Synthetic urban driving data recorded by `mtarl-data generate` (mta-rl "
        f"{sidecar.get('code_version', '?')}): a privileged expert driving the embedded simulator on CARLA town "
        "road networks, with three RGB cameras, a LiDAR range image and the 9 MTA-RL ground-truth affordances. "
        "LeRobot v3.0 format; open with `LeRobotDataset(repo_id, root=..., video_backend='pyav')`.",
        "",
        "| | |",
        "|---|---|",
        f"| towns | {', '.join(sidecar.get('towns', []))} |",
        f"| background vehicles | {', '.join(str(d) for d in sidecar.get('densities', []))} |",
        f"| episodes | {len(episodes)} |",
        f"| frames | {len(affordances)} at {sidecar.get('fps')} fps (every {sidecar.get('record_every')}th "
        "10 Hz control step) |",
        "",
        "## Class balance",
        "",
        "| affordance | positive | negative | positive fraction |",
        "|---|---:|---:|---:|",
    ]
    for name, row in sidecar.get("class_balance", {}).items():
        lines.append(f"| {name} | {row['positive']} | {row['negative']} | {row['positive_fraction']:.3f} |")
    lines += ["", f"![affordance histograms]({HISTOGRAM_PNG})", "", "## Sensors", ""]
    for name, cam in cams.items():
        lines.append(f"- `{name}`: {cam['width']}x{cam['height']}, {cam['hfov_deg']:.0f} deg horizontal FOV, "
                     f"yaw {cam['yaw_deg']:+.0f} deg (CARLA sign), mount {cam['mount']} m")
    if lidar:
        lines.append(f"- LiDAR: {lidar.get('channels')} x {lidar.get('azimuth_steps')}, "
                     f"{lidar.get('fov_up_deg')} to {lidar.get('fov_down_deg')} deg, range {lidar.get('max_range')} m, "
                     f"mount {lidar.get('mount')} m; `observation.lidar.range` in metres (0 = no return); angles in "
                     "`meta/mtarl.json`")
    lines += ["", "## Features", "",
              "`observation.images.cam_left|cam_front|cam_right` (video), `observation.lidar.range`, "
              "`observation.state` (speed, yaw rate, acceleration, previous steer, previous long), "
              "`observation.pose` (x, y, z, yaw), `observation.route` (target point in the ego frame + command), "
              "`observation.affordances` (9, physical units, names in `meta/info.json`), "
              "`action` (steer > 0 left, long > 0 throttle; the expert's clean action, noise only executed).", ""]
    path = root / "README.md"
    path.write_text("\n".join(lines))
    return path
