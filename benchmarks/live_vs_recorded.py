"""Is the live perception path (the env's) the benchmark's? Re-drive recorded episodes, predict live, compare.

Agents on ``predicted`` observations read lane offsets as ~0 in the loop (lateral slope ~0,
``benchmarks/inloop_errors.py``) where the held-out benchmark reads them with a slope near 0.9. Either the agents
visit states unlike the data (covariate shift) or the live path (``SensorRig.read`` -> ``Predictor.predict``,
what ``DrivingEnv`` and the on-policy driver run) differs from the recorded one (LeRobot videos ->
``perception.data`` preprocessing -> the model, what the benchmark runs). The data engine re-drives an episode
exactly from its seed (same frames, same labels), so predicting live on the re-driven frames and comparing with the
benchmark's predictions of the recorded frames of the same episode separates the two:

    .venv/bin/python benchmarks/live_vs_recorded.py --checkpoint runs/p/best.pt \\
        --predictions reports/p-heldout --data data/paper-session-v4/town01 data/paper-session-v4/town03 \\
        --episodes 4 --out reports/policy/live_vs_recorded-p.json

Per affordance: MAE of live vs recorded predictions (video compression is the only legitimate difference), and
each path's MAE and least-squares slope against the truth; the labels of the re-drive against the recorded ones
(the determinism the comparison rests on).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import write_result

CONTINUOUS = ("lateral_distance", "relative_angle", "vehicle_distance", "traffic_light_distance")
FLAGS = ("red_light", "stop_sign", "hazard_stop")


def _slope(pred: np.ndarray, truth: np.ndarray) -> float | None:
    truth_c = truth - truth.mean()
    denom = float((truth_c ** 2).sum())
    return None if denom < 1e-9 else float((truth_c * (pred - pred.mean())).sum() / denom)


def _mean_or_none(values: list[float | None]) -> float | None:
    """Mean over the episodes that define it (a slope of a constant truth is None), never a JSON NaN."""
    kept = [v for v in values if v is not None]
    return float(np.mean(kept)) if kept else None


def _find_spec(generations: list[Path], town: str, vehicles: int, seed: int):
    from data_engine.dataset.config import GenerateConfig
    from data_engine.dataset.plan import plan_shards

    for gen in generations:
        manifest = json.loads((gen / "manifest.json").read_text())
        config = GenerateConfig.from_dict(manifest["config"])
        for shard in plan_shards(config):
            for spec in shard.episodes:
                if (spec.town, spec.vehicles, spec.seed) == (town, vehicles, seed):
                    return config, spec
    raise ValueError(f"episode {town}/v{vehicles}/s{seed}: not in the plan of any of {[str(g) for g in generations]}")


def _pick_episodes(frame, count: int) -> list[str]:
    """The ``count`` episodes whose true lateral distance varies most (lane-offset excursions, turns)."""
    spread = frame.groupby("episode_id")["true.lateral_distance"].std().sort_values(ascending=False)
    return list(spread.index[:count])


def compare_episode(predictor, config, spec, recorded) -> dict[str, Any]:
    from data_engine.affordances import AFFORDANCE_NAMES
    from data_engine.dataset.episode import EpisodeRunner
    from policy.env import predict_affordances

    runner = EpisodeRunner(config)
    _, rig, _ = runner.get(spec.town, spec.vehicles)
    live, labels = [], []

    def on_frame(frame, sensors, world, events) -> None:
        live.append(predict_affordances(predictor, rig, sensors, world.affordances().target_point))
        labels.append(np.asarray(frame["observation.affordances"], np.float64))

    try:
        runner.run(spec, on_frame)
    finally:
        runner.close()
    live_arr, label_arr = np.array(live), np.array(labels)
    recorded = recorded.sort_values("frame_index")
    index = recorded["frame_index"].to_numpy()
    names = list(AFFORDANCE_NAMES)
    out: dict[str, Any] = {"frames": len(index)}
    label_gap = max(float(np.abs(label_arr[index, names.index(n)] - recorded[f"true.{n}"].to_numpy()).max())
                    for n in CONTINUOUS)
    out["max_label_difference_redrive_vs_recorded"] = label_gap
    rows = {}
    for name in CONTINUOUS + FLAGS:
        k = names.index(name)
        lv, rec, truth = live_arr[index, k], recorded[f"pred.{name}"].to_numpy(), recorded[f"true.{name}"].to_numpy()
        rows[name] = {"live_vs_recorded_mae": float(np.abs(lv - rec).mean()),
                      "live_mae": float(np.abs(lv - truth).mean()), "recorded_mae": float(np.abs(rec - truth).mean()),
                      "live_slope": _slope(lv, truth), "recorded_slope": _slope(rec, truth)}
    out["affordances"] = rows
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--predictions", required=True, help="a benchmark report directory (predictions.parquet)")
    parser.add_argument("--data", nargs="+", required=True, help="generation directories the episodes come from")
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    import pandas as pd
    import torch

    from policy.env import load_predictor

    torch.set_num_threads(1)
    checkpoint = Path(args.checkpoint)
    predictor, _ = load_predictor(checkpoint)
    frame = pd.read_parquet(Path(args.predictions) / "predictions.parquet")
    generations = [Path(d) for d in args.data]
    towns = set()
    for gen in generations:
        towns |= set(json.loads((gen / "manifest.json").read_text())["config"]["towns"])
    frame = frame[frame["town"].isin(towns)]
    episodes = {}
    for episode_id in _pick_episodes(frame, args.episodes):
        town, vehicles, seed = episode_id.split("/")[:3]
        config, spec = _find_spec(generations, town, int(vehicles[1:]), int(seed[1:]))
        episodes[episode_id] = compare_episode(predictor, config, spec, frame[frame["episode_id"] == episode_id])
    pooled = {name: {key: _mean_or_none([e["affordances"][name][key] for e in episodes.values()])
                     for key in ("live_vs_recorded_mae", "live_mae", "recorded_mae", "live_slope", "recorded_slope")}
              for name in CONTINUOUS + FLAGS}
    from perception.evaluate import sha256_file

    payload = {"checkpoint": str(checkpoint), "checkpoint_sha256": sha256_file(checkpoint),
               "predictions": str(args.predictions), "data": [str(g) for g in generations],
               "mean_over_episodes": pooled, "episodes": episodes}
    write_result(args.out, payload, benchmark="live_vs_recorded",
                 reference="the benchmark's predictions of the same recorded frames (same checkpoint, same episode)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
