"""Error gallery: the worst false negatives and false positives of each categorical head, as PNG sheets.

"Worst" is by the head's own confidence: a false negative with the lowest positive-class
probability, a false positive with the highest. Each row of a sheet is one frame: the network's
image input exactly as it saw it (the resized composite, and the signal view strip when the model
has one) and its LiDAR BEV (ground grey, obstacles red, route target green), with the frame's
identity, the truth and the prediction written on the image.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES
from perception.breakdown import CATEGORICAL_DISTANCE

GALLERY_SIZE = 6


def worst_errors(true: np.ndarray, pred: np.ndarray, prob: np.ndarray, name: str, kind: str,
                 count: int = GALLERY_SIZE) -> np.ndarray:
    """Indices of the ``count`` most confident ``kind`` ("fn" or "fp") errors of head ``name``, worst first
    (ties broken by index, so the gallery is deterministic)."""
    k = AFFORDANCE_INDEX[name]
    p = prob[:, CATEGORICAL_NAMES.index(name)]
    t, c = true[:, k].round().astype(int), pred[:, k].round().astype(int)
    if kind == "fn":
        idx = np.nonzero((t == 1) & (c == 0))[0]
        order = np.lexsort((idx, p[idx]))
    elif kind == "fp":
        idx = np.nonzero((t == 0) & (c == 1))[0]
        order = np.lexsort((idx, -p[idx]))
    else:
        raise ValueError(f"kind must be 'fn' or 'fp', got {kind!r}")
    return idx[order][:count]


def bev_rgb(bev_counts: np.ndarray, hist_max: int) -> np.ndarray:
    """uint8 BEV counts (3, S, S) -> an RGB picture (S, S, 3): ground grey, obstacles red, target green."""
    ground = np.clip(bev_counts[0].astype(np.float32) / hist_max, 0, 1)
    obstacle = np.clip(bev_counts[1].astype(np.float32) / hist_max, 0, 1)
    target = bev_counts[2].astype(np.float32) > 0
    rgb = np.stack([0.45 * ground + obstacle, 0.45 * ground, 0.45 * ground], axis=-1)
    rgb[target] = (0.1, 0.9, 0.1)
    return (np.clip(rgb, 0, 1) * 255).astype(np.uint8)


def _caption(i: int, name: str, frames: Mapping[str, np.ndarray], true: np.ndarray, pred: np.ndarray,
             prob: np.ndarray) -> str:
    k = AFFORDANCE_INDEX[name]
    dists = CATEGORICAL_DISTANCE[name]
    truth = ", ".join(f"{d.split('_')[0]} {true[i, AFFORDANCE_INDEX[d]]:.1f} m" for d in dists)
    guess = ", ".join(f"{d.split('_')[0]} {pred[i, AFFORDANCE_INDEX[d]]:.1f} m" for d in dists)
    extra = f"  light {frames['light_state'][i]}" if "light_state" in frames else ""
    return (f"{frames['episode_id'][i]}  frame {int(frames['frame_index'][i])}  {frames['town'][i]}  "
            f"v={float(frames['speed'][i]):.1f} m/s{extra}\n"
            f"TRUE {name}={true[i, k]:.0f} ({truth})   "
            f"PRED {name}={pred[i, k]:.0f} p={prob[i, CATEGORICAL_NAMES.index(name)]:.2f} ({guess})")


def write_gallery(out_dir: Path, frames: Mapping[str, np.ndarray], true: np.ndarray, pred: np.ndarray,
                  prob: np.ndarray, raw_frame: Callable[[int], tuple[np.ndarray, np.ndarray]], hist_max: int,
                  count: int = GALLERY_SIZE) -> dict[str, list[int]]:
    """``gallery_<name>_<fn|fp>.png`` for every head with such errors; returns ``{file: [sample indices]}``.

    ``raw_frame(i)`` -> (uint8 image (3, H, W), uint8 BEV counts (3, S, S)) of sample ``i``
    (``AffordanceDataset.raw_frame``); ``true`` / ``pred`` (N, 9) physical, ``prob`` (N, 3).
    """
    written: dict[str, list[int]] = {}
    for name in CATEGORICAL_NAMES:
        for kind, title in (("fn", "false negatives (lowest p first)"), ("fp", "false positives (highest p first)")):
            rows = worst_errors(true, pred, prob, name, kind, count)
            if not len(rows):
                continue
            fig = Figure(figsize=(13.0, 2.3 * len(rows)), dpi=100, layout="constrained")
            FigureCanvasAgg(fig)
            axes = fig.subplots(len(rows), 2, width_ratios=[4.5, 1], squeeze=False)
            for row, i in enumerate(rows):
                image, bev = raw_frame(int(i))
                ax_img, ax_bev = axes[row]
                ax_img.imshow(np.asarray(image).transpose(1, 2, 0), interpolation="nearest", aspect="auto")
                ax_img.text(0.005, 0.98, _caption(int(i), name, frames, true, pred, prob), transform=ax_img.transAxes,
                            va="top", ha="left", fontsize=7, color="white", family="monospace",
                            bbox={"facecolor": "black", "alpha": 0.6, "pad": 2, "linewidth": 0})
                ax_bev.imshow(bev_rgb(np.asarray(bev), hist_max), interpolation="nearest")
                for ax in (ax_img, ax_bev):
                    ax.set_xticks([])
                    ax.set_yticks([])
            fig.suptitle(f"{name}: worst {title}", fontsize=10)
            path = Path(out_dir) / f"gallery_{name}_{kind}.png"
            fig.savefig(path)
            written[path.name] = [int(i) for i in rows]
    return written
