"""Learning-curve tables from a training run's ``progress.csv`` (``mtarl-policy curve``).

One row per window of env steps: training episodes that ended in it, mean return, mean return without
``R_rule`` (the part a dense and a sparse run share, so Table VII's two curves can be read side by side),
metres driven, routes completed per episode and the commonest terminations. The tables in
``reports/policy/<run>/README.md`` are this function's output.
"""

from __future__ import annotations

import csv
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from data_engine.config_cli import option
from data_engine.config_io import DictConfig

REQUIRED_COLUMNS = ("timesteps", "reward", "reward_rule", "distance_m", "routes_completed", "termination")


@dataclass(frozen=True)
class CurveConfig(DictConfig):
    """``mtarl-policy curve``: the learning-curve table of one run (help / cli: its options)."""

    run: str = option(help="run directory holding progress.csv (or the CSV itself)")
    window: int = option(50_000, "env steps per table row")
    top: int = option(4, "terminations listed per row")

    def __post_init__(self) -> None:
        for name in ("window", "top"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"CurveConfig.{name} must be an integer >= 1, got {value!r}")

    @property
    def csv_path(self) -> Path:
        path = Path(self.run)
        return path if path.suffix == ".csv" else path / "progress.csv"


def read_progress(path: Path) -> list[dict[str, str]]:
    """The episode rows of a progress.csv; FileNotFoundError / ValueError name the file and what is missing."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no progress.csv there (a run directory of mtarl-policy train)")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED_COLUMNS if c not in (reader.fieldnames or ())]
        if missing:
            raise ValueError(f"{path}: not a training progress.csv, columns {missing} missing")
        return list(reader)


def learning_curve(rows: list[dict[str, str]], window: int) -> list[dict[str, Any]]:
    """Per window ``[k * window, (k + 1) * window)`` of env steps (an episode counts where it ended)."""
    buckets: dict[int, list[dict[str, str]]] = {}
    for row in rows:
        buckets.setdefault(int(row["timesteps"]) // window, []).append(row)
    out = []
    for k in sorted(buckets):
        w = buckets[k]
        n = len(w)
        out.append({
            "from_step": k * window, "to_step": (k + 1) * window, "episodes": n,
            "mean_return": sum(float(r["reward"]) for r in w) / n,
            "mean_return_without_rule": sum(float(r["reward"]) - float(r["reward_rule"]) for r in w) / n,
            "mean_distance_m": sum(float(r["distance_m"]) for r in w) / n,
            "routes_per_episode": sum(int(r["routes_completed"]) for r in w) / n,
            "terminations": dict(Counter(r["termination"] for r in w).most_common()),
        })
    return out


def _steps(value: int) -> str:
    if value >= 1_000_000 and value % 100_000 == 0:
        return f"{value / 1e6:g}M"
    return f"{value / 1000:g}k" if value >= 1000 else str(value)


def learning_curve_markdown(curve: list[dict[str, Any]], top: int = 4) -> list[str]:
    lines = ["| env steps | episodes | mean return | return without R_rule | mean distance m | routes / episode "
             "| terminations (commonest) |", "|---|---:|---:|---:|---:|---:|---|"]
    for row in curve:
        ends = ", ".join(f"{k} {v}" for k, v in list(row["terminations"].items())[:top])
        lines.append(f"| {_steps(row['from_step'])}-{_steps(row['to_step'])} | {row['episodes']} | "
                     f"{row['mean_return']:,.0f} | {row['mean_return_without_rule']:,.0f} | "
                     f"{row['mean_distance_m']:,.0f} | {row['routes_per_episode']:.2f} | {ends} |")
    return lines


def curve_table(config: CurveConfig) -> list[str]:
    return learning_curve_markdown(learning_curve(read_progress(config.csv_path), config.window), config.top)
