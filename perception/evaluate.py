"""``mtarl-perception benchmark``: evaluate a checkpoint on shards and write the Table I style report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from torch.utils.data import DataLoader
from tqdm import tqdm

from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.data import AffordanceDataset, build_cache, find_shards
from perception.predictor import Predictor


def predict_dataset(predictor: Predictor, dataset: AffordanceDataset, batch_size: int = 32) -> tuple[np.ndarray,
                                                                                                     np.ndarray]:
    """(predictions, targets), both (N, 9) normalised in spec order (categoricals as 0/1)."""
    preds, targets = [], []
    for batch in tqdm(DataLoader(dataset, batch_size=batch_size, shuffle=False), desc="evaluate", leave=False):
        preds.append(predictor.predict_tensors(batch["image"], batch["bev"]))
        targets.append(batch["target"].numpy())
    if not preds:
        raise ValueError("no frames to evaluate (check --data and --towns)")
    return np.concatenate(preds), np.concatenate(targets)


def benchmark(checkpoint: Path, data: list[str], out: Path, towns: tuple[str, ...] | None = None,
              cache_dir: Path | None = None, batch_size: int = 32, workers: int = 0) -> dict:
    from perception.metrics import compute_metrics
    from perception.report import write_report

    predictor = Predictor.from_checkpoint(checkpoint)
    roots = find_shards(data)
    if cache_dir is not None:
        build_cache(roots, predictor.config, cache_dir, workers)
    dataset = AffordanceDataset(roots, predictor.config, towns=towns, cache_dir=cache_dir)
    pred, true = predict_dataset(predictor, dataset, batch_size)
    pred_class = {n: pred[:, AFFORDANCE_INDEX[n]].round().astype(int) for n in CATEGORICAL_NAMES}
    true_class = {n: true[:, AFFORDANCE_INDEX[n]].round().astype(int) for n in CATEGORICAL_NAMES}
    pred_reg = {n: pred[:, AFFORDANCE_INDEX[n]] for n in REGRESSION_NAMES}
    true_reg = {n: true[:, AFFORDANCE_INDEX[n]] for n in REGRESSION_NAMES}
    metrics = compute_metrics(pred_class, true_class, pred_reg, true_reg)
    evaluated_towns = sorted({str(t) for part in dataset.parts for t in np.unique(part["town"])})
    meta = {"checkpoint": str(checkpoint), "data": [str(d) for d in data], "towns": list(towns or evaluated_towns),
            "frames": len(dataset), "model_config": predictor.config.to_dict()}
    write_report(out, metrics, {"pred_class": pred_class, "true_class": true_class, "pred_reg": pred_reg,
                                "true_reg": true_reg}, meta)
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

