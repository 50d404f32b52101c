import json

import pytest

from evaluation.metrics import aggregate
from evaluation.paper_tables import PAPER_MODELS, PAPER_TABLES, paper_cell
from evaluation.report import compare, density_table, fmt, write_report


def ep(town, density, repeat, distance, termination="route_completed", **extra):
    rec = {"town": town, "route_id": f"{town}_00", "density": density, "repeat": repeat,
           "termination": termination, "distance_m": distance, "route_completion": 1.0 if
           termination == "route_completed" else 0.5, "avg_speed_kmh": 20.0, "collision_speed_kmh": 0.0,
           "steps": 100, "wall_seconds": 0.1}
    for k in ("collision_vehicle", "collision_pedestrian", "collision_other", "red_light_violation",
              "stop_sign_violation", "off_road", "off_lane"):
        rec[f"n_{k}"] = extra.get(k, 0)
    return rec


def eval_dir(path, records, agent="expert"):
    path.mkdir(parents=True)
    (path / "config.json").write_text(json.dumps({"agent": agent, "observation": "ground_truth",
                                                  "densities": [60], "repeats": 2}))
    (path / "eval_info.json").write_text(json.dumps({"per_episode": records, "aggregated": aggregate(records),
                                                     "provenance": {"git_sha": "abc1234", "route_files": []}}))
    return path


def test_paper_values_are_the_printed_ones():
    # Spot checks against the .tex (Tables IV and VI).
    assert paper_cell(60, "town01", "MTA-RL", "RC") == (0.764, 0.116)
    assert paper_cell(60, "town02", "Roach", "CS") == (16.13, 13.97)
    assert paper_cell(20, "town03", "Think2Drive", "DPV") == (105.7, 6.9)
    assert paper_cell(40, "town01", "VLM-RL", "AS") is None  # N/A in the paper
    assert all(set(PAPER_TABLES[d][t]) == set(PAPER_MODELS) for d in (20, 40, 60) for t in PAPER_TABLES[d])


def test_density_table_puts_our_row_beside_the_quoted_rows():
    recs = [ep("town01", 60, 0, 500.0), ep("town01", 60, 1, 300.0, "collision_vehicle", collision_vehicle=1)]
    lines = density_table(aggregate(recs), 60, "expert (ground_truth)")
    assert lines[0].startswith("| Town | Model | AS↑ | RC↑ | TD↑ | CR↓ | CS↓ | DPV↑ |")
    ours = lines[2]
    assert "**expert (ground_truth)** (ours, run)" in ours
    assert "400.0 ± 141.4" in ours  # TD over 2 repeats: 500, 300
    assert "≥ 400.0 ± 141.4" in ours  # repeat 0 had no violation: DPV = TD / 1, a lower bound
    quoted = [line for line in lines if "quoted, not run" in line]
    assert len(quoted) == 4
    assert "0.764 ± 0.116" in next(line for line in quoted if "| MTA-RL (paper" in line)
    assert "| N/A |" in next(line for line in quoted if "VLM-RL" in line)
    assert not [line for line in density_table(aggregate(recs), 20, "x") if "quoted" in line]


def test_fmt_uses_the_paper_decimals():
    assert fmt({"mean": 13.533, "std": 0.849}, "AS") == "13.53 ± 0.85"
    assert fmt((0.7641, 0.1162), "RC") == "0.764 ± 0.116"
    assert fmt(None, "AS") == "N/A"


def test_report_and_compare_of_evaluation_dirs(tmp_path):
    a = eval_dir(tmp_path / "a", [ep("town01", 60, 0, 500.0), ep("town01", 60, 1, 480.0)])
    b = eval_dir(tmp_path / "b", [ep("town01", 60, 0, 100.0, "red_light_violation", red_light_violation=1),
                                  ep("town01", 60, 1, 120.0, "off_road", off_road=1)], agent="random")
    report = write_report(a).read_text()
    assert "## 60 background vehicles" in report and "## Definitions" in report
    assert "`abc1234`" in report and "(paper, quoted, not run)" in report
    png = (a / "plots" / "metrics.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000  # a drawn figure, not an empty file
    text = compare([a, b], tmp_path / "cmp").read_text()
    rows = [line for line in text.splitlines() if line.startswith("| Town 1 |")]
    assert len(rows) == 4  # two agents + the paper's two Table VII rows
    assert "random (ground_truth)" in rows[1] and "110.0 ± 14.1" in rows[1]
    assert "Sparse Reward (paper, quoted, not run)" in text
    with pytest.raises(ValueError, match="names"):
        compare([a, b], tmp_path / "cmp2", names=["one"])
    with pytest.raises(FileNotFoundError, match=r"config\.json: not found"):
        write_report(tmp_path)
