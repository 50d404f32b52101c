"""Markdown tables (and one summary plot) for BENCHMARKS.md from the perception reports.

Reads ``REPORTS/<run>-<test>/metrics.json`` written by ``mtarl-perception benchmark`` (see
``benchmarks/perception_experiment.sh``), so the numbers in BENCHMARKS.md are copied by a
script, not by hand.

    .venv/bin/python benchmarks/perception_tables.py --reports reports --run cpu-transfuser \
        --tests town01 town02 town03-test procedural7-test
    # the paper data setting (benchmarks/perception_paper_experiment.sh):
    .venv/bin/python benchmarks/perception_tables.py --layout paper --reports reports \
        --tests heldout procedural91 procedural92
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from data_engine.affordances import CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.metrics import DISTANCE_NAMES
from perception.report import PAPER_TABLE_I, no_positives

VARIANTS = ("transfuser", "latent", "geometric", "image_only")


def _load(path: Path) -> dict:
    if not path.is_file():
        raise FileNotFoundError(f"{path}: missing (run benchmarks/perception_experiment.sh first)")
    return json.loads(path.read_text())["metrics"]


def _fmt(value, digits: int) -> str:
    return "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"


def main_table(reports: Path, run: str, tests: list[str]) -> str:
    return columns_table(reports, {t: f"{run}-{t}" for t in tests})


def columns_table(reports: Path, columns: dict[str, str]) -> str:
    """Table I rows, one column per report directory (``{header: directory under reports}``)."""
    metrics = {label: _load(reports / name / "metrics.json") for label, name in columns.items()}
    tests = list(columns)
    lines = ["| affordance | metric | paper (Table I) | " + " | ".join(tests) + " |",
             "|---|---|---:|" + "---:|" * len(tests)]
    for name in CATEGORICAL_NAMES:
        cells = []
        for t in tests:
            m = metrics[t]
            cells.append(_fmt(m.get(f"iou.{name}"), 2) + (" (no positives)" if no_positives(m, f"iou.{name}") else ""))
        lines.append(f"| {name} | IoU % | {PAPER_TABLE_I[f'iou.{name}']:.2f} | " + " | ".join(cells) + " |")
    for name in REGRESSION_NAMES:
        cells = [_fmt(metrics[t].get(f"mae.{name}"), 3) for t in tests]
        lines.append(f"| {name} | MAE (norm.) | {PAPER_TABLE_I[f'mae.{name}']:.3f} | " + " | ".join(cells) + " |")
    for name in DISTANCE_NAMES:
        cells = []
        for t in tests:
            m = metrics[t]
            cells.append(f"{_fmt(m.get(f'mae_within_d.{name}'), 3)} ({_fmt(m.get(f'mae_m_within_d.{name}'), 1)} m, "
                         f"n={m.get(f'count_within_d.{name}', 0)})")
        lines.append(f"| {name} | MAE, object within D | | " + " | ".join(cells) + " |")
    frames = [str(metrics[t].get("n")) for t in tests]
    lines.append("| frames | | | " + " | ".join(frames) + " |")
    return "\n".join(lines)


def _predictions(reports: Path, name: str, columns: list[str] | None = None):
    """A report's ``predictions.parquet`` as a pyarrow table (``columns``: only those)."""
    import pyarrow.parquet as pq

    path = reports / name / "predictions.parquet"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: missing (mtarl-perception benchmark writes it)")
    return pq.read_table(path, columns=columns)


def pose_table(reports: Path, reports_dirs: list[str]) -> str:
    """Lateral offset and heading: how much of the truth each run's head follows (slope of pred on true), from
    the ``predictions.parquet`` of each report (``perception.breakdown.pose_scores``, so reports benchmarked
    before ``by_pose`` existed get the same figures)."""
    import numpy as np

    from data_engine.affordances import AFFORDANCE_NAMES
    from perception.breakdown import pose_scores

    lines = ["| report | frames | lateral MAE m | mean abs true | mean abs pred | lateral slope | heading MAE "
             "| heading slope | lateral MAE, true offset 0.5-1 m |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name in reports_dirs:
        table = _predictions(reports, name)
        true = np.stack([table[f"true.{a}"].to_numpy() for a in AFFORDANCE_NAMES], axis=1)
        pred = np.stack([table[f"pred.{a}"].to_numpy() for a in AFFORDANCE_NAMES], axis=1)
        scores = pose_scores(true, pred)
        lat, ang = scores["lateral_distance"][0], scores["relative_angle"][0]
        wide = next((r for r in scores["lateral_distance"] if r["group"] == "0.5–1"), None)
        wide_mae = f"{_fmt(wide['mae'], 3)} (n={wide['n']})" if wide else "n/a"
        lines.append(f"| `{name}` | {lat['n']} | {_fmt(lat['mae'], 3)} | {_fmt(lat['mean_abs_true'], 3)} | "
                     f"{_fmt(lat['mean_abs_pred'], 3)} | {_fmt(lat['slope'], 2)} | {_fmt(ang['mae'], 3)} | "
                     f"{_fmt(ang['slope'], 2)} | {wide_mae} |")
    return "\n".join(lines)


STANDING_SPEED = 0.5  # m/s: below it a frame counts as the car standing


def light_table(reports: Path, reports_dirs: list[str]) -> str:
    """The red flag at visible lights, split by whether the car stands: how often a green light is called red
    (the shortcut "standing at the line -> red" shows as a high rate when standing) and how often a red one is
    seen, from each report's ``predictions.parquet`` (``light_state``, ``speed``, ``true.*`` / ``pred.*``)."""
    import numpy as np

    def rate(mask, called):
        n = int(mask.sum())
        return f"{100.0 * float(called[mask].mean()):.1f} % (n={n})" if n else "n/a"

    lines = ["| report | green called red, standing | green called red, moving | red seen, standing | "
             "red seen, moving |", "|---|---:|---:|---:|---:|"]
    for name in reports_dirs:
        table = _predictions(reports, name, ["light_state", "speed", "pred.red_light"])
        state = np.asarray(table["light_state"].to_pylist())
        standing = table["speed"].to_numpy() < STANDING_SPEED
        called = table["pred.red_light"].to_numpy() >= 0.5
        green, red = state == "green", state == "red_or_yellow"
        lines.append(f"| `{name}` | {rate(green & standing, called)} | {rate(green & ~standing, called)} | "
                     f"{rate(red & standing, called)} | {rate(red & ~standing, called)} |")
    return "\n".join(lines)


def ablation_table(reports: Path, tests: list[str]) -> str:
    cols = [("iou.red_light", "red IoU", 1), ("iou.stop_sign", "stop IoU", 1), ("iou.hazard_stop", "hazard IoU", 1),
            ("mae.lateral_distance", "lateral", 3), ("mae.relative_angle", "angle", 3),
            ("mae_within_d.vehicle_distance", "vehicle (within D)", 3),
            ("mae_within_d.traffic_light_distance", "light (within D)", 3)]
    lines = ["| test set | variant | " + " | ".join(c[1] for c in cols) + " |", "|---|---|" + "---:|" * len(cols)]
    for t in tests:
        for variant in VARIANTS:
            path = reports / f"ablation-{variant}-{t}" / "metrics.json"
            if not path.is_file():
                continue
            m = _load(path)
            cells = []
            for key, _, digits in cols:
                cells.append("no positives" if no_positives(m, key) else _fmt(m.get(key), digits))
            lines.append(f"| {t} | {variant} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def seeded_ablation_table(reports: Path, tests: list[str], seeds: tuple[int, ...] = (0, 1)) -> str:
    """Table III at equal budget with seeds: ``ablation-<variant>-s<seed>-<test>``, one row per run and a
    mean +- half-range row for a variant with several seeds (is the ordering larger than the seed noise?)."""
    cols = [("iou.red_light", "red IoU", 1), ("iou.stop_sign", "stop IoU", 1), ("iou.hazard_stop", "hazard IoU", 1),
            ("mae.lateral_distance", "lateral", 3), ("mae.relative_angle", "angle", 3),
            ("mae_m_within_d.vehicle_distance", "vehicle m (within D)", 2),
            ("mae_m_within_d.traffic_light_distance", "light m (within D)", 2)]
    lines = ["| test set | variant | seed | " + " | ".join(c[1] for c in cols) + " |",
             "|---|---|---|" + "---:|" * len(cols)]
    for t in tests:
        for variant in VARIANTS:
            runs = {seed: reports / f"ablation-{variant}-s{seed}-{t}" / "metrics.json" for seed in seeds}
            found = {seed: _load(path) for seed, path in runs.items() if path.is_file()}
            for seed, m in found.items():
                cells = ["no positives" if no_positives(m, key) else _fmt(m.get(key), digits)
                         for key, _, digits in cols]
                lines.append(f"| {t} | {variant} | {seed} | " + " | ".join(cells) + " |")
            if len(found) > 1:
                cells = []
                for key, _, digits in cols:
                    if all(no_positives(m, key) for m in found.values()):
                        cells.append("no positives")
                        continue
                    values = [m.get(key) for m in found.values()]
                    values = [v for v in values if v is not None and not math.isnan(v)]
                    if not values:
                        cells.append("n/a")
                        continue
                    mean, half = sum(values) / len(values), (max(values) - min(values)) / 2
                    cells.append(f"{_fmt(mean, digits)} ± {_fmt(half, digits)}")
                lines.append(f"| {t} | **{variant}** | mean | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def image_ab_table(reports: Path, tests: list[str],
                   runs: tuple[str, ...] = ("ablation-transfuser-s0", "ab-image128x576", "ab-signal-view64")) -> str:
    """The equal-budget image-input A/B: red-light IoU overall and by true light distance, light distance error."""
    lines = ["| test set | run | red IoU | red IoU 0-10 m | 10-20 m | 20-30 m | light m (within D) | hazard IoU |",
             "|---|---|---:|---:|---:|---:|---:|---:|"]
    for t in tests:
        for run in runs:
            path = reports / f"{run}-{t}" / "metrics.json"
            if not path.is_file():
                continue
            payload = json.loads(path.read_text())
            m = payload["metrics"]
            by_distance = {row["group"]: row for row in (payload.get("breakdown") or {}).get("by_distance", {}).get(
                "red_light", [])}
            bins = [_fmt(by_distance.get(label, {}).get("iou.red_light"), 1) for label in ("0–10", "10–20", "20–30")]
            lines.append(f"| {t} | {run} | {_fmt(m.get('iou.red_light'), 1)} | " + " | ".join(bins) +
                         f" | {_fmt(m.get('mae_m_within_d.traffic_light_distance'), 2)} | "
                         f"{_fmt(m.get('iou.hazard_stop'), 1)} |")
    return "\n".join(lines)


def provenance_table(reports: Path, names: list[str]) -> str:
    """Where each report's figures come from (metrics.json top-level keys), for tracing BENCHMARKS.md rows."""
    lines = ["| report | checkpoint sha256 | data fingerprint | split sha256 | git |", "|---|---|---|---|---|"]
    for name in names:
        path = reports / name / "metrics.json"
        if not path.is_file():
            continue
        payload = json.loads(path.read_text())
        split = payload.get("split") or {}
        lines.append(f"| {name} | {str(payload.get('checkpoint_sha256'))[:12]} | "
                     f"{str((payload.get('data_fingerprint') or {}).get('sha256'))[:12]} | "
                     f"{str(split.get('sha256'))[:12]} ({split.get('subset', '-')}) | "
                     f"{str(payload.get('git_sha'))[:12]} |")
    return "\n".join(lines)


def breakdown_excerpt(report: Path) -> str:
    """Red light by true distance and by light state, hazard by distance: what limits accuracy."""
    payload = json.loads((report / "metrics.json").read_text())
    breakdown = payload.get("breakdown") or {}
    lines = ["| head | group | n | positives | IoU % | predicted + % |", "|---|---|---:|---:|---:|---:|"]
    rows = [("red_light", r) for r in breakdown.get("by_distance", {}).get("red_light", [])]
    rows += [("red_light", r | {"group": f"light {r['group']}"}) for r in breakdown.get("by_light_state", [])]
    rows += [("hazard_stop", r) for r in breakdown.get("by_distance", {}).get("hazard_stop", [])]
    rows += [("red_light", r | {"group": f"town {r['group']}"}) for r in breakdown.get("by_town", [])]
    for head, r in rows:
        lines.append(f"| {head} | {r['group']} | {r['n']} | {r.get(f'positives.{head}', 0)} | "
                     f"{_fmt(r.get(f'iou.{head}'), 1)} | {_fmt(r.get(f'predicted_positive_pct.{head}'), 1)} |")
    return "\n".join(lines)


def summary_plot(reports: Path, run: str, tests: list[str], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    metrics = {t: _load(reports / f"{run}-{t}" / "metrics.json") for t in tests}
    fig, ax = plt.subplots(figsize=(9.5, 4))
    width = 0.8 / (len(tests) + 1)
    x = np.arange(len(CATEGORICAL_NAMES))
    ax.bar(x, [PAPER_TABLE_I[f"iou.{n}"] for n in CATEGORICAL_NAMES], width, label="paper (Table I)", color="0.6")
    for k, t in enumerate(tests, start=1):
        values = [metrics[t].get(f"iou.{n}") for n in CATEGORICAL_NAMES]
        ax.bar(x + k * width, [0.0 if v is None else v for v in values], width, label=t)
        for j, n in enumerate(CATEGORICAL_NAMES):
            if no_positives(metrics[t], f"iou.{n}"):  # nothing to detect: say so instead of a silent 0
                ax.text(x[j] + k * width, 2, "no positives", rotation=90, ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x + width * len(tests) / 2, CATEGORICAL_NAMES)
    ax.set_ylabel("positive-class IoU %")
    ax.set_ylim(0, 100)
    ax.set_title(f"{run}: categorical affordances, paper vs ours")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reports", default="reports")
    parser.add_argument("--run", default="cpu-transfuser")
    parser.add_argument("--tests", nargs="+", default=None,
                        help="test names (default: the layout's: session1 town01 town02 town03-test procedural7-test; "
                             "paper heldout procedural91 procedural92)")
    parser.add_argument("--layout", choices=["session1", "paper"], default="session1",
                        help="paper: the reports of benchmarks/perception_paper_experiment.sh")
    args = parser.parse_args(argv)
    reports = Path(args.reports)
    if args.layout == "paper":
        tests = args.tests or ["heldout", "procedural91", "procedural92"]
        run = args.run if args.run != "cpu-transfuser" else "perception-main"
        print(main_table(reports, run, tests))
        print()
        print(breakdown_excerpt(reports / f"{run}-{tests[0]}"))
        print()
        print(seeded_ablation_table(reports, tests))
        print()
        print(image_ab_table(reports, tests))
        print()
        names = [f"{run}-{t}" for t in tests] + sorted(p.name for p in reports.glob("ablation-*-s*-*")) + \
            sorted(p.name for p in reports.glob("ab-*"))
        print(provenance_table(reports, names))
        print()
        print(f"plot: {summary_plot(reports, run, tests, reports / f'{run}-summary.png')}")
        return 0
    args.tests = args.tests or ["town01", "town02", "town03-test", "procedural7-test"]
    print(main_table(reports, args.run, args.tests))
    print()
    print(ablation_table(reports, args.tests))
    print()
    print(f"plot: {summary_plot(reports, args.run, args.tests, reports / f'{args.run}-summary.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
