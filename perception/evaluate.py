"""``mtarl-perception benchmark``: evaluate a checkpoint on shards and write the Table I style report."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
from torch.utils.data import DataLoader
from tqdm import tqdm

from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.data import AffordanceDataset, build_cache, find_shards
from perception.episodes import data_fingerprint
from perception.gallery import GALLERY_SIZE
from perception.predictor import Predictor
from perception.train import load_checkpoint


def predict_dataset(predictor: Predictor, dataset: AffordanceDataset, batch_size: int = 32,
                    with_probabilities: bool = False):
    """(predictions, targets), both (N, 9) normalised in spec order (categoricals as 0/1); with
    ``with_probabilities`` also the (N, 3) positive-class probabilities of the categorical heads."""
    preds, probs, targets = [], [], []
    for batch in tqdm(DataLoader(dataset, batch_size=batch_size, shuffle=False), desc="evaluate", leave=False):
        pred, prob = predictor.predict_with_probabilities(batch["image"], batch["bev"])
        preds.append(pred)
        probs.append(prob)
        targets.append(batch["target"].numpy())
    if not preds:
        raise ValueError("no frames to evaluate (check --data, --towns and --split/--subset)")
    if with_probabilities:
        return np.concatenate(preds), np.concatenate(targets), np.concatenate(probs)
    return np.concatenate(preds), np.concatenate(targets)


def sha256_file(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def git_sha() -> str | None:
    """HEAD of the repository this package runs from, ``+dirty`` when tracked files differ; None outside git."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True,
                             timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, check=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return sha + ("+dirty" if dirty else "")


def benchmark(checkpoint: Path, data: list[str], out: Path, towns: tuple[str, ...] | None = None,
              cache_dir: Path | None = None, batch_size: int = 32, workers: int = 0, split: Path | None = None,
              subset: str | None = None, gallery: int = GALLERY_SIZE) -> dict:
    """Evaluate ``checkpoint`` on ``data`` (optionally one ``subset`` of a ``split`` manifest) into ``out``:
    metrics.json (with its provenance: train_config, checkpoint_sha256, data_fingerprint, git_sha),
    report.md with the breakdowns, plots, the error gallery and predictions.parquet."""
    from perception.breakdown import compute_breakdown, light_states, yellow_time
    from perception.metrics import compute_metrics
    from perception.predictions import PREDICTIONS_FILE, physical_predictions, predictions_table, write_predictions
    from perception.report import write_report

    if (split is None) != (subset is None):
        raise ValueError("--split and --subset go together")
    checkpoint = Path(checkpoint)
    predictor = Predictor.from_checkpoint(checkpoint)
    state = load_checkpoint(checkpoint)
    roots = find_shards(data)
    if cache_dir is not None:
        build_cache(roots, predictor.config, cache_dir, workers)
    episode_filter, split_info = None, None
    if split is not None:
        from perception.split import load_split

        loaded = load_split(split)
        episode_filter, split_info = loaded.filter(subset), loaded.describe() | {"subset": subset}
    dataset = AffordanceDataset(roots, predictor.config, towns=towns, episode_filter=episode_filter,
                                cache_dir=cache_dir)
    pred, true, prob = predict_dataset(predictor, dataset, batch_size, with_probabilities=True)
    pred_class = {n: pred[:, AFFORDANCE_INDEX[n]].round().astype(int) for n in CATEGORICAL_NAMES}
    true_class = {n: true[:, AFFORDANCE_INDEX[n]].round().astype(int) for n in CATEGORICAL_NAMES}
    pred_reg = {n: pred[:, AFFORDANCE_INDEX[n]] for n in REGRESSION_NAMES}
    true_reg = {n: true[:, AFFORDANCE_INDEX[n]] for n in REGRESSION_NAMES}
    metrics = compute_metrics(pred_class, true_class, pred_reg, true_reg)

    frames = dataset.frame_table()
    true_m = np.asarray(frames["affordances"], dtype=np.float64)
    pred_m = physical_predictions(pred)
    frames["light_state"] = light_states(
        frames["episode_id"], frames["frame_index"], true_m[:, AFFORDANCE_INDEX["red_light"]],
        true_m[:, AFFORDANCE_INDEX["traffic_light_distance"]], frames["fps"],
        np.array([yellow_time(str(t)) for t in frames["town"]]))
    breakdown = compute_breakdown(frames, true_m, pred_m)
    hist_max = predictor.config.bev.hist_max_per_pixel

    def extra(stage: Path) -> dict:
        from perception.gallery import write_gallery

        files: dict = {}
        table = predictions_table(frames, true_m, pred_m, prob)
        write_predictions(stage / PREDICTIONS_FILE, table)
        files[PREDICTIONS_FILE] = {"rows": table.num_rows, "columns": table.column_names}
        if gallery > 0:
            shown = write_gallery(stage, frames, true_m, pred_m, prob, dataset.raw_frame, hist_max, gallery)
            files |= {name: {"frames": [f"{frames['episode_id'][i]}#{int(frames['frame_index'][i])}" for i in rows]}
                      for name, rows in shown.items()}
        return files

    evaluated_towns = sorted({str(t) for t in frames["town"]})
    meta = {"checkpoint": str(checkpoint), "data": [str(d) for d in data], "towns": list(towns or evaluated_towns),
            "frames": len(dataset), "episodes": len(set(frames["episode_id"].tolist())),
            "model_config": predictor.config.to_dict()}
    if split_info is not None:
        meta["split"] = f"{split_info['path']} ({subset})"
    provenance = {"train_config": state["train_config"], "checkpoint_sha256": sha256_file(checkpoint),
                  "data_fingerprint": data_fingerprint(roots), "git_sha": git_sha(), "split": split_info}
    write_report(out, metrics, {"pred_class": pred_class, "true_class": true_class, "pred_reg": pred_reg,
                                "true_reg": true_reg}, meta, provenance=provenance, breakdown=breakdown,
                 write_extra=extra)
    return metrics


def compare(runs: list[Path], out: Path) -> Path:
    """Ablation table from several benchmark report directories (their metrics.json)."""
    from perception.report import write_comparison

    tables = {}
    for run in runs:
        path = run / "metrics.json" if run.is_dir() else run
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no metrics.json (run mtarl-perception benchmark first)")
        data = json.loads(path.read_text())
        variant = (data.get("config") or {}).get("variant") or data.get("meta", {}).get("model_config", {}).get(
            "variant")
        tables[f"{variant} ({run.name})" if variant else run.name] = data.get("metrics", data)
    return write_comparison(tables, out)

