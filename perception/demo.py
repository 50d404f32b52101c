"""``make demo``, perception part: train the ``cpu`` preset on town03 for a few minutes, then benchmark it
zero-shot on a small town01 set (the paper's protocol in miniature).

It generates its own two small datasets with the data engine (training on the data demo's 160
frames would say little), trains with the same :func:`perception.train.train` the CLI uses and
writes the same report as ``mtarl-perception benchmark``.
"""

from __future__ import annotations

import json
import logging
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

from data_engine.config_io import DictConfig

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PerceptionDemoConfig(DictConfig):  # to_dict / from_dict; the demo CLI options come from its fields
    out: str
    train_episodes: int = 12
    test_episodes: int = 4
    frames_per_episode: int = 60
    steps: int = 240  # ~4-5 min of cpu-preset training on 2 cores
    batch_size: int = 16
    workers: int = 2
    seed: int = 0
    tiny: bool = False  # tiny sensors and a tiny network (tests)

    def __post_init__(self) -> None:
        for name in ("train_episodes", "test_episodes", "frames_per_episode", "steps", "batch_size", "workers"):
            if getattr(self, name) < 1:
                raise ValueError(f"PerceptionDemoConfig.{name} must be >= 1, got {getattr(self, name)}")


def run_perception_demo(config: PerceptionDemoConfig) -> dict:
    """Generate town03 (train) + town01 (test), train, benchmark; returns paths and headline metrics."""
    from data_engine.dataset.generate import GenerateConfig, generate, tiny_config
    from perception.evaluate import benchmark
    from perception.train import TrainConfig, train

    out = Path(config.out)
    for sub in ("town03", "town01", "run", "report", "cache"):
        if (out / sub).exists():
            shutil.rmtree(out / sub)  # the demo always starts over
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.json").write_text(json.dumps(asdict(config), indent=2))

    def generation(name: str, town: str, episodes: int, seed: int) -> Path:
        kwargs = dict(towns=(town,), episodes=episodes, frames_per_episode=config.frames_per_episode,
                      vehicles=(20, 40), workers=config.workers,
                      episodes_per_shard=max(1, -(-episodes // config.workers)), seed=seed)
        target = out / name
        generate(tiny_config(str(target), **kwargs) if config.tiny else GenerateConfig(out=str(target), **kwargs))
        return target

    train_dir = generation("town03", "town03", config.train_episodes, config.seed + 1)
    test_dir = generation("town01", "town01", config.test_episodes, config.seed + 2)
    overrides = {}
    if config.tiny:
        from perception.config import BEVConfig

        overrides = {"image_height": 32, "image_width": 128, "bev": BEVConfig(size=64, target_radius_px=2),
                     "img_anchors": (1, 4), "lidar_anchors": (2, 2)}
    run = out / "run"
    result = train(TrainConfig(data=(str(train_dir),), out=str(run), preset="cpu", variant="transfuser",
                               epochs=1000, max_steps=config.steps, batch_size=config.batch_size,
                               warmup_steps=min(50, max(1, config.steps // 10)), seed=config.seed,
                               num_workers=min(config.workers, 2), cache_dir=str(out / "cache"), augment=False,
                               model_overrides=overrides))
    metrics = benchmark(run / "best.pt", [str(test_dir)], out / "report", cache_dir=out / "cache",
                        workers=config.workers)
    summary = {"train_frames": result["train_frames"], "steps": result["steps"],
               "train_seconds": round(result["seconds"], 1), "best_val_loss": result["best_val"],
               "checkpoint": str(run / "best.pt"), "report": str(out / "report" / "report.md"),
               "iou": {k[4:]: v for k, v in metrics.items() if k.startswith("iou.")},
               "positives": {k[6:-2]: v for k, v in metrics.items() if k.startswith("count.") and k.endswith(".1")},
               "mae": {k[4:]: v for k, v in metrics.items() if k.startswith("mae.")}}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    logger.info("perception demo: %d steps in %.0f s, report %s", result["steps"], result["seconds"],
                summary["report"])
    return summary
