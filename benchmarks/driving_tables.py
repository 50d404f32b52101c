"""The BENCHMARKS.md driving table, generated from evaluation directories (no hand-copied numbers).

    python benchmarks/driving_tables.py reports/driving/expert-ground_truth reports/driving/rule-ground_truth \
        reports/driving/random-ground_truth --density 60

prints one Markdown table (rows per town x agent, the paper's MTA-RL row quoted beside) built from each
directory's ``eval_info.json`` (``aggregated[town][density]``) and ``config.json`` (agent, git SHA).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from evaluation.paper_tables import paper_cell

TOWN_NAMES = {"town01": "Town 1", "town02": "Town 2", "town03": "Town 3"}


def _cell(metric: dict, decimals: int) -> str:
    return f"{metric['mean']:.{decimals}f} ± {metric['std']:.{decimals}f}"


def _count(value: object) -> float:
    if isinstance(value, dict):
        return float(value.get("mean", 0.0))
    return float(value or 0.0)


def grid_label(d: Path) -> str:
    """A grid's directory below ``reports/driving/`` (``rule-noisy``, ``hold-6m/rule-noisy``): variants stay apart."""
    parts = d.parts
    return "/".join(parts[len(parts) - parts[::-1].index("driving"):]) if "driving" in parts else d.name


def driving_table(dirs: list[Path], density: int, source_column: bool = False) -> str:
    """One Markdown table; ``source_column`` adds a column naming each row's ``eval_info.json`` and git SHA."""
    runs = []
    for d in dirs:
        info = json.loads((d / "eval_info.json").read_text())
        config = json.loads((d / "config.json").read_text())
        sha = str(config.get("provenance", {}).get("git_sha", ""))[:7]
        src = f" | `{grid_label(d)}/eval_info.json` @ {sha or 'unknown'}" if source_column else ""
        # A SAC row is named by its directory (sac-ground_truth, sac_sparse-noisy ...): the agent field is a path;
        # so is a baseline's grid whose directory is not <agent>-<observation> (v4-rule-predicted: which perception).
        agent = str(config["agent"])
        own = agent.startswith("sac:") or d.name != f"{agent}-{config['observation']}"
        name = d.name if own else agent
        variant = grid_label(d).rpartition("/")[0]  # hold-6m, light-hold-15 ...: the same agent's grids stay apart
        name = f"{variant}/{name}" if variant else name
        runs.append((f"{name} ({config['observation']}, {sha})", info["aggregated"], src))
    towns = sorted({t for _, agg, _ in runs for t in agg})
    extra = (" | source", "|---") if source_column else ("", "")
    lines = [f"| Town | agent | AS km/h | RC | TD m | CR | DPV m{extra[0]} |",
             f"|---|---|---:|---:|---:|---:|---:{extra[1]}|"]
    for town in towns:
        name = TOWN_NAMES.get(town, town)
        for label, agg, src in runs:
            cell = agg.get(town, {}).get(str(density))
            if cell is None:
                continue
            # DPV of a repeat without violations is TD / 1: a lower bound, marked as the reports do.
            bound = "≥ " if _count(cell.get("zero_violation_repeats")) > 0 else ""
            lines.append(f"| {name} | {label} | {_cell(cell['AS'], 2)} | {_cell(cell['RC'], 3)} | "
                         f"{_cell(cell['TD'], 1)} | {cell['CR']['mean']:.3f} | {bound}{_cell(cell['DPV'], 1)}{src} |")
        quoted = {m: paper_cell(density, town, "MTA-RL", m) for m in ("AS", "RC", "TD", "CR", "DPV")}
        if any(v is not None for v in quoted.values()):
            text = {m: "N/A" if v is None else f"{v[0]:.{dec}f} ± {v[1]:.{dec}f}"
                    for (m, dec), v in zip((("AS", 2), ("RC", 3), ("TD", 1), ("CR", 3), ("DPV", 1)),
                                           quoted.values(), strict=True)}
            cr = "N/A" if quoted["CR"] is None else f"{quoted['CR'][0]:.3f}"
            quote = " | paper Tables IV-VI (`evaluation/paper_tables.py`)" if source_column else ""
            lines.append(f"| {name} | MTA-RL (paper, quoted, CARLA) | {text['AS']} | {text['RC']} | {text['TD']} | "
                         f"{cr} | {text['DPV']}{quote} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--density", type=int, default=60)
    args = parser.parse_args()
    print(driving_table(args.dirs, args.density))


if __name__ == "__main__":
    main()
