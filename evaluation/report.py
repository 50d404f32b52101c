"""``report.md`` and plots of an evaluation directory, and ``compare`` across directories.

Layout as the paper's Tables IV-VI: one table per density (60, 40, 20 vehicles first when
present), rows per town, our agent's row beside the paper's rows for VLM-RL, Think2Drive, Roach
and MTA-RL (copied from the paper, :mod:`evaluation.paper_tables`, marked "quoted, not run"),
mean +- std over the repeats. The definitions of the metrics sit under the tables, then the
extra columns (zero-diluted CS, leaderboard driving score, infractions per km, how episodes
ended) and the provenance (configuration, git SHA, checkpoint hashes, route files).

Plots (``plots/``): ``metrics.png`` (bars per metric, town x density, error bars = std over
repeats) and ``trajectories_<town>.png`` (each route's driven trajectories over the town map,
coloured by speed, the end of each episode marked by its termination).
"""

from __future__ import annotations

import json
import logging
import math
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evaluation.metrics import DEFINITIONS, INFRACTION_KINDS, TABLE_METRICS
from evaluation.paper_tables import ABLATION_ORDER, PAPER_ABLATION, PAPER_MODELS, PAPER_TABLES, SOURCE, paper_cell
from evaluation.records import read_all_episodes, write_text_atomic
from evaluation.routes import RouteFileError

logger = logging.getLogger(__name__)

DECIMALS = {"AS": 2, "RC": 3, "TD": 1, "CR": 3, "CS": 2, "DPV": 1, "CS0": 2, "DS": 3}
ARROWS = {"AS": "↑", "RC": "↑", "TD": "↑", "CR": "↓", "CS": "↓", "DPV": "↑", "CS0": "↓", "DS": "↑"}
TERMINATION_MARKERS = {"route_completed": ("*", "#2b8a3e"), "time_cap": ("s", "#868e96"),
                       "no_progress": ("D", "#f08c00"), "red_light_violation": ("X", "#e03131"),
                       "stop_sign_violation": ("X", "#a61e4d"), "off_road": ("v", "#5f3dc4"),
                       "off_lane": ("^", "#5f3dc4"), "collision_vehicle": ("o", "#c92a2a"),
                       "collision_pedestrian": ("o", "#e8590c"), "collision_other": ("o", "#495057")}
TOWN_NAMES = {"town01": "Town 1", "town02": "Town 2", "town03": "Town 3"}


def load_eval_dir(path: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """(config.json, eval_info.json) of an evaluation directory."""
    cfg_path, info_path = path / "config.json", path / "eval_info.json"
    for p in (cfg_path, info_path):
        if not p.is_file():
            raise FileNotFoundError(f"{p}: not found (is {path} an evaluation directory of mtarl-eval run?)")
    return json.loads(cfg_path.read_text()), json.loads(info_path.read_text())


def fmt(cell: Mapping[str, Any] | tuple[float, float] | None, metric: str, lower_bound: bool = False) -> str:
    """``mean ± std`` with the paper's decimals; ``N/A`` for a missing cell."""
    if cell is None:
        return "N/A"
    mean, std = (cell["mean"], cell["std"]) if isinstance(cell, Mapping) else cell
    if mean is None or (isinstance(mean, float) and math.isnan(mean)):
        return "N/A"
    d = DECIMALS.get(metric, 3)
    return f"{'≥ ' if lower_bound else ''}{mean:.{d}f} ± {(std or 0.0):.{d}f}"


def _densities(aggregated: Mapping[str, Mapping[str, Any]]) -> list[int]:
    found = {int(d) for by_d in aggregated.values() for d in by_d}
    return sorted(found, reverse=True)  # 60, 40, 20 as the paper's Tables IV, V, VI


def _agent_name(config: Mapping[str, Any]) -> str:
    return f"{config.get('agent', '?')} ({config.get('observation', '?')})"


def density_table(aggregated: Mapping[str, Any], density: int, name: str, paper: bool = True) -> list[str]:
    """Markdown lines of one density's table: rows per town, our row + the paper's quoted rows."""
    head = "| Town | Model | " + " | ".join(f"{m}{ARROWS[m]}" for m in TABLE_METRICS) + " |"
    lines = [head, "|---|---|" + "---:|" * len(TABLE_METRICS)]
    for town, by_density in aggregated.items():
        cell = by_density.get(str(density))
        if cell is None:
            continue
        label = TOWN_NAMES.get(town, town)
        zero = cell.get("zero_violation_repeats", 0) > 0
        values = [fmt(cell[m], m, lower_bound=(m == "DPV" and zero)) for m in TABLE_METRICS]
        lines.append(f"| {label} | **{name}** (ours, run) | " + " | ".join(values) + " |")
        if paper and town in PAPER_TABLES.get(density, {}):
            for model in PAPER_MODELS:
                quoted = [fmt(paper_cell(density, town, model, m), m) for m in TABLE_METRICS]
                lines.append(f"| {label} | {model} (paper, quoted, not run) | " + " | ".join(quoted) + " |")
    return lines


def _extra_table(aggregated: Mapping[str, Any]) -> list[str]:
    cols = ["CS0", "DS", *(f"per_km.{k}" for k in INFRACTION_KINDS)]
    short = {f"per_km.{k}": k.replace("_violation", "").replace("collision_", "coll. ") + " /km"
             for k in INFRACTION_KINDS}
    lines = ["| Town | Vehicles | CS0 (zero-diluted) | DS (leaderboard) | " +
             " | ".join(short[c] for c in cols[2:]) + " |", "|---|---:|" + "---:|" * len(cols)]
    for town, by_density in aggregated.items():
        for density in sorted(by_density, key=int, reverse=True):
            cell = by_density[density]
            vals = [fmt(cell["CS0"], "CS0"), fmt(cell["DS"], "DS")]
            vals += [fmt(cell[c], "per_km") if c in cell else "N/A" for c in cols[2:]]
            lines.append(f"| {TOWN_NAMES.get(town, town)} | {density} | " + " | ".join(vals) + " |")
    return lines


def _termination_table(records: Sequence[Mapping[str, Any]]) -> list[str]:
    kinds = sorted({str(r["termination"]) for r in records})
    counts: dict[tuple[str, int], Counter[str]] = {}
    for r in records:
        counts.setdefault((str(r["town"]), int(r["density"])), Counter())[str(r["termination"])] += 1
    lines = ["| Town | Vehicles | " + " | ".join(kinds) + " |", "|---|---:|" + "---:|" * len(kinds)]
    for (town, density), c in counts.items():
        lines.append(f"| {TOWN_NAMES.get(town, town)} | {density} | " + " | ".join(str(c[k]) for k in kinds) + " |")
    return lines


def _provenance(config: Mapping[str, Any], info: Mapping[str, Any]) -> list[str]:
    prov = info.get("provenance", {})
    records = info.get("per_episode", [])
    lines = [f"- agent: `{config.get('agent')}`, observation: `{config.get('observation')}`"
             + (f", perception: `{config.get('perception')}`" if config.get("perception") else ""),
             f"- git SHA: `{prov.get('git_sha', 'unknown')}`"]
    if prov.get("checkpoint_sha256"):
        lines.append(f"- policy checkpoint sha256: `{prov['checkpoint_sha256']}`")
    if prov.get("perception_sha256"):
        lines.append(f"- perception checkpoint sha256: `{prov['perception_sha256']}`")
    if prov.get("error_model_sha256"):
        lines.append(f"- error model `{config.get('error_model')}` sha256: `{prov['error_model_sha256']}`")
    lines.append(f"- grid: {len(records)} episodes{'' if prov.get('complete', True) else ' (incomplete)'}; "
                 f"densities {config.get('densities')}, repeats {config.get('repeats')}, base seed "
                 f"{config.get('seed')} (episode seed = first 4 bytes of sha256(\"seed|town|route|density|repeat\"))")
    lines.append(f"- episode ends: the env's terminations, no progress for {config.get('no_progress_steps')} control "
                 f"steps, or the time cap {config.get('time_cap_base_s')} s + route length / "
                 f"{config.get('time_cap_min_speed_mps')} m/s (truncation, `time_cap`)")
    lines.append(f"- pedestrians: {config.get('pedestrians')}")
    for path in prov.get("route_files", config.get("route_files", [])):
        try:
            data = json.loads(Path(path).read_text())
            lines.append(f"- routes: `{Path(path).name}` ({data.get('town')}, net sha256 "
                         f"`{str(data.get('net_sha256'))[:16]}…`, {len(data.get('routes', []))} routes, mean "
                         f"{data.get('summary', {}).get('mean_length_m')} m)")
        except (OSError, json.JSONDecodeError):
            lines.append(f"- routes: `{path}` (not readable here)")
    walls = [float(r.get("wall_seconds", 0.0) or 0.0) for r in records]
    steps = sum(int(r.get("steps", 0)) for r in records)
    if walls and sum(walls) > 0:
        lines.append(f"- compute: {steps} control steps, {sum(walls):.0f} s of episode wall time "
                     f"({steps / sum(walls):.0f} control steps/s per worker)")
    return lines


def write_report(path: Path) -> Path:
    """Write ``report.md`` and ``plots/*.png`` of an evaluation directory; returns the report path."""
    path = Path(path)
    config, info = load_eval_dir(path)
    agg = info["aggregated"]
    records = info["per_episode"]
    name = _agent_name(config)
    plots = write_plots(path, info)
    lines = [f"# Driving evaluation: {name}", "",
             "Fixed routes x background-vehicle densities x repeats; mean ± std over the repeats (sample std), "
             "laid out like the MTA-RL paper's Tables IV-VI. Rows marked *paper, quoted, not run* are copied from "
             f"the paper ({SOURCE}); they come from CARLA, not from this simulator, so they are a reference, "
             "not a like-for-like comparison.", ""]
    for density in _densities(agg):
        lines += [f"## {density} background vehicles", "", *density_table(agg, density, name), ""]
    lines += ["DPV marked ≥: at least one repeat had no violation; its DPV is TD / 1 (a lower bound).", "",
              "## Definitions", ""]
    lines += [f"- **{k}**: {v}" for k, v in DEFINITIONS.items()]
    lines += ["", "## Extra columns", "", *_extra_table(agg), "", "## How episodes ended", "",
              *_termination_table(records), "", "## Plots", ""]
    lines += [f"![{p.stem}](plots/{p.name})" for p in plots]
    lines += ["", "## Provenance", "", *_provenance(config, info), ""]
    return write_text_atomic(path / "report.md", "\n".join(lines))


# --------------------------------------------------------------------------- plots
def write_plots(path: Path, info: Mapping[str, Any]) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    out = [_metric_bars(path / "plots" / "metrics.png", info["aggregated"])]
    episodes = read_all_episodes(path)
    by_town: dict[str, list[dict[str, Any]]] = {}
    for e in episodes:
        by_town.setdefault(str(e["record"]["town"]), []).append(e)
    route_files = info.get("provenance", {}).get("route_files", [])
    for town, eps in by_town.items():
        route_file = _route_file_for(route_files, town)
        if route_file is None:
            logger.warning("no route file for %s: trajectory plot skipped", town)
            continue
        safe = "".join(c if c.isalnum() else "_" for c in town)
        try:
            out.append(_trajectory_grid(path / "plots" / f"trajectories_{safe}.png", town, route_file, eps))
        except RouteFileError as exc:  # the routes changed since the run: the tables stay valid
            logger.warning("trajectory plot of %s skipped: %s", town, exc)
    return out


def _route_file_for(route_files: Sequence[str], town: str) -> str | None:
    """The run's route file of ``town``; else the shipped one (a report re-rendered on another machine)."""
    from evaluation.routes import shipped_route_file

    for f in route_files:
        try:
            if json.loads(Path(f).read_text()).get("label") == town:
                return f
        except (OSError, json.JSONDecodeError):
            continue
    shipped = shipped_route_file(town)
    return None if shipped is None else str(shipped)


def _metric_bars(out: Path, aggregated: Mapping[str, Any]) -> Path:
    import matplotlib.pyplot as plt

    towns = list(aggregated)
    densities = sorted({int(d) for by_d in aggregated.values() for d in by_d})
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    width = 0.8 / max(len(densities), 1)
    colours = plt.cm.viridis(np.linspace(0.2, 0.85, len(densities)))
    for ax, metric in zip(axes.ravel(), TABLE_METRICS, strict=True):
        for k, density in enumerate(densities):
            means = [aggregated[t].get(str(density), {}).get(metric, {}).get("mean") for t in towns]
            stds = [aggregated[t].get(str(density), {}).get(metric, {}).get("std") for t in towns]
            means = [np.nan if m is None else m for m in means]
            stds = [0.0 if s is None else s for s in stds]
            ax.bar(np.arange(len(towns)) + (k - (len(densities) - 1) / 2) * width, means, width, yerr=stds,
                   capsize=2, color=colours[k], label=f"{density} vehicles")
        ax.set_xticks(np.arange(len(towns)), [TOWN_NAMES.get(t, t) for t in towns])
        ax.set_title(f"{metric} {ARROWS[metric]}")
        ax.set_ylim(bottom=0.0)  # every metric is >= 0; error bars below 0 mean a skewed spread
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def _trajectory_grid(out: Path, town: str, route_file: str, episodes: list[dict[str, Any]]) -> Path:
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    from evaluation.routes import load_routes

    rs = load_routes(route_file)
    net = _network(rs.town)
    lane_segments = [net.wp_xy[ln.wp_start: ln.wp_start + ln.wp_count + 1] for ln in net.lanes if ln.routable]
    ids = [s.route_id for s in rs.specs if any(e["record"]["route_id"] == s.route_id for e in episodes)]
    n = len(ids)
    cols = min(5, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows + 0.6), squeeze=False)
    vmax = max((max((p[2] for p in e["trajectory"]["xyv"]), default=0.0) for e in episodes), default=1.0) * 3.6
    norm = plt.Normalize(0.0, max(vmax, 1.0))
    used: set[str] = set()
    for ax, route_id in zip(axes.ravel(), ids, strict=False):
        route = rs.routes[[s.route_id for s in rs.specs].index(route_id)]
        lo, hi = route.xy.min(axis=0) - 25.0, route.xy.max(axis=0) + 25.0
        ax.add_collection(LineCollection(lane_segments, colors="#c8c8c8", linewidths=0.6, zorder=1))
        ax.plot(route.xy[:, 0], route.xy[:, 1], color="#4263eb", linewidth=2.5, alpha=0.25, zorder=2)
        ax.scatter(*route.xy[0], marker="o", s=25, color="#4263eb", zorder=3)
        ax.scatter(*route.xy[-1], marker="*", s=60, color="#4263eb", zorder=3)
        mine = [e for e in episodes if e["record"]["route_id"] == route_id]
        ends = Counter()
        for e in mine:
            xyv = np.asarray(e["trajectory"]["xyv"], dtype=float)
            if len(xyv) >= 2:
                segs = np.stack([xyv[:-1, :2], xyv[1:, :2]], axis=1)
                ax.add_collection(LineCollection(segs, cmap="plasma", norm=norm, array=xyv[1:, 2] * 3.6,
                                                 linewidths=1.0, alpha=0.8, zorder=4))
            term = str(e["record"]["termination"])
            marker, colour = TERMINATION_MARKERS.get(term, ("o", "black"))
            ax.scatter(*e["trajectory"]["end"], marker=marker, s=40, color=colour, edgecolors="black",
                       linewidths=0.4, zorder=5)
            ends[term] += 1
            used.add(term)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        done = ends["route_completed"]
        ax.set_title(f"{route_id}: {done}/{len(mine)} done", fontsize=8)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    sm = plt.cm.ScalarMappable(norm=norm, cmap="plasma")
    fig.colorbar(sm, ax=axes.ravel().tolist(), fraction=0.02, pad=0.01, label="speed [km/h]")
    handles = [Line2D([], [], linestyle="", marker=TERMINATION_MARKERS[t][0], color=TERMINATION_MARKERS[t][1],
                      markeredgecolor="black", label=t) for t in sorted(used) if t in TERMINATION_MARKERS]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=8, frameon=False)
    fig.suptitle(f"{town}: driven trajectories per route (all densities and repeats), ends by termination")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=80, bbox_inches="tight")
    plt.close(fig)
    return out


def _network(town: str) -> Any:
    from data_engine.sim.towns import load_town

    return load_town(town)


# --------------------------------------------------------------------------- compare
def compare(dirs: Sequence[Path], out: Path, density: int = 60, names: Sequence[str] | None = None) -> Path:
    """Table VII layout (rows per town, one row per directory: AS RC TD DPV, plus CR CS) -> ``out/compare.md``."""
    if names and len(names) != len(dirs):
        raise ValueError(f"--names: {len(names)} names for {len(dirs)} directories")
    loaded = [load_eval_dir(Path(d)) for d in dirs]
    labels = list(names) if names else [_agent_name(cfg) for cfg, _ in loaded]
    metrics = ("AS", "RC", "TD", "DPV", "CR", "CS")
    towns: list[str] = []
    for _, info in loaded:
        towns += [t for t in info["aggregated"] if t not in towns]
    lines = [f"# Comparison at {density} background vehicles", "",
             "Mean ± std over repeats; rows marked *paper, quoted, not run* are the paper's Table VII "
             "(reward-shaping ablation, 60 vehicles).", "",
             "| Town | Model | " + " | ".join(f"{m}{ARROWS[m]}" for m in metrics) + " |",
             "|---|---|" + "---:|" * len(metrics)]
    for town in towns:
        label = TOWN_NAMES.get(town, town)
        for name, (_, info) in zip(labels, loaded, strict=True):
            cell = info["aggregated"].get(town, {}).get(str(density))
            if cell is None:
                lines.append(f"| {label} | {name} | " + " | ".join("N/A" for _ in metrics) + " |")
                continue
            zero = cell.get("zero_violation_repeats", 0) > 0
            lines.append(f"| {label} | {name} | " + " | ".join(
                fmt(cell[m], m, lower_bound=(m == "DPV" and zero)) for m in metrics) + " |")
        if density == 60 and town in PAPER_ABLATION:
            for model, row in PAPER_ABLATION[town].items():
                vals = [fmt(row[ABLATION_ORDER.index(m)], m) if m in ABLATION_ORDER else "—" for m in metrics]
                lines.append(f"| {label} | {model} (paper, quoted, not run) | " + " | ".join(vals) + " |")
    lines += ["", "## Definitions", "", *[f"- **{k}**: {v}" for k, v in DEFINITIONS.items()], "",
              "## Sources", "", *[f"- {n}: `{d}`" for n, d in zip(labels, dirs, strict=True)], ""]
    out.mkdir(parents=True, exist_ok=True)
    return write_text_atomic(out / "compare.md", "\n".join(lines))
