"""benchmarks/tables.py: BENCHMARKS.md sections rebuilt from (small, fake) result JSON files."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))  # the scripts import each other as top-level modules

import _common  # noqa: E402
import tables  # noqa: E402

SHA = "abc1234def5678abc1234def5678abc1234def56"


def header(sha: str = SHA, dirty: bool = False) -> dict:
    return {"date": "2026-12-15T11:00:00", "git_sha": sha,
            "code_version": f"0.1.0+g{sha[:12]}{'-dirty' if dirty else ''}",
            "load_average_at_start_1_5_15min": [0.5, 0.6, 0.7], "load_average_at_end_1_5_15min": [0.8, 0.9, 1.0],
            "command": f"{ROOT}/.venv/bin/python benchmarks/x.py --steps 10 --out {ROOT}/benchmarks/results/x.json",
            "machine": {"processor": "Test CPU", "cpu_count": 2, "python": "3.12.1"},
            "reference": "the reference measured beside it"}


FAKES: dict[str, dict] = {
    "world_speed.json": {"town": "town03", "steps": 10, "repeats": 1,
                         "ours": [{"vehicles": 0, "steps_per_s": 9000.0}, {"vehicles": 60, "steps_per_s": 3500.0}],
                         "highway_env": {"env": "intersection-v0", "sim_steps_per_s": 500.0,
                                         "sim_steps_per_s_with_resets": 420.0, "vehicles_mean": 8.1,
                                         "sim_steps_per_s_before_and_after_ours": [480.0, 500.0]}},
    "sensor_speed.json": {"town": "town03", "vehicles": 60, "camera_culling_speedup": 1.5,
                          "modes": {k: {"frames_per_s": fps, "sensor_ms_per_frame": ms} for k, fps, ms in
                                    (("cameras", 18.0, 50.0), ("cameras_no_culling", 12.0, 80.0),
                                     ("lidar", 120.0, 7.0), ("all", 9.5, 60.0))},
                          "lidar": {"ours": {"rays": 32768, "rays_per_s": 4.0e6, "ms_per_scan": 8.2, "hits": 27000},
                                    "pybullet_rayTestBatch": {"rays": 32768, "rays_per_s": 4.0e5, "ms_per_scan": 82.0,
                                                              "hits": 27000}, "ratio": 10.0}},
    "lidar_speed.json": {"results": [{"channels": 32, "azimuth_steps": 1024, "rays_per_scan": 32768, "threads": 1,
                                      "static_boxes": 306, "dynamic_boxes": 60, "ours_rays_per_s": 3_900_000,
                                      "open3d_cast_only_rays_per_s": 5_000_000, "pybullet_rays_per_s": 400_000,
                                      "ratio": 9.75, "agreement": 0.9995}]},
    "datagen_speed.json": {"vehicles": 40, "frames_per_episode": 60, "episodes_per_worker": 1,
                           "reference_sensors_only": {"frames_per_s": 17.0},
                           "results": [{"workers": 1, "frames": 60, "frames_per_s": 8.5, "ratio_to_sensor_floor": 0.5,
                                        "bytes_per_frame": 34_000, "hours_for_220k_frames": 7.2},
                                       {"workers": 2, "frames": 120, "frames_per_s": 16.0,
                                        "ratio_to_sensor_floor": 0.94, "bytes_per_frame": 33_000,
                                        "hours_for_220k_frames": 3.8}]},
    "perception_speed.json": {"torch": "2.11", "threads": 2, "batch": 16, "results": {
        "cpu": {"plain_backbones_samples_per_s": 20.0, "ours_synthetic_samples_per_s": 17.0, "ratio_synthetic": 0.85,
                "latency_batch1_ms": 34.0, "ours_gflops": 3.1, "plain_backbones_gflops": 2.8,
                "flop_ceiling_ratio": 0.9}}},
    "profile_breakdown.json": {
        "world": {"town": "town03", "vehicles": 60, "steps": 100, "profiled_ms_per_step": 1.0,
                  "own_time_share_by_module": {"sim/traffic.py": 0.5},
                  "top_cumulative_share": {"world.py:step": 1.0, "traffic.py:step": 0.6}},
        "camera": {"town": "town03", "vehicles": 60, "frames": 5, "cameras": 3, "ms_per_frame": 60.0,
                   "getCameraImage_ms_per_camera": 15.0, "getCameraImage_share": 0.75,
                   "post_process_ms_per_camera": 3.0, "pose_sync_and_culling_ms_per_frame": 1.5},
        "datagen": {"town": "town03", "vehicles": 40, "frames": 5, "wall_ms_per_frame": 300.0, "note": "a note",
                    "per_recorded_frame": {"cameras_ms": 150.0, "other_ms": 150.0}}},
    "policy_speed.json": {"figures": {"world_control_steps_per_s": 1200.0, "ground_truth_env_steps_per_s": 900.0,
                                      "ground_truth_vs_world": 0.75}},
    "eval_speed.json": {"setting": {"agent": "expert", "routes": 3, "town": "town03", "vehicles": 60,
                                    "max_steps": 600},
                        "figures": {"evaluation_control_steps_per_s": 930.0,
                                    "world_step_alone_control_steps_per_s": 1130.0, "ratio_eval_to_world": 0.823,
                                    "all_replays_reproduce_the_state": True}, "predicted": None},
    "route_geometry.json": {"seed": 0, "routes_per_town": 2, "min_length_m": 200.0, "smoothing_sigma_m": 1.5,
                            "towns": {"town03": {
                                "raw_polygon": {"routes": 2, "km": 0.5, "reversed_joint_lanes_passed": 1,
                                                "routes_through_reversed_joints": 1, "steps_over_0.1_rad_per_km": 40.0,
                                                "steps_over_0.2_rad_per_km": 14.0, "max_step_rad": 0.586,
                                                "reversals_left": 0},
                                "default": {"routes": 2, "km": 0.5, "reversed_joint_lanes_passed": 1,
                                            "routes_through_reversed_joints": 1, "steps_over_0.1_rad_per_km": 22.0,
                                            "steps_over_0.2_rad_per_km": 0.0, "max_step_rad": 0.153,
                                            "reversals_left": 0, "max_off_raw_polygon_m": 0.26,
                                            "p99_off_raw_polygon_m": 0.18, "lane_changes": 3,
                                            "routes_with_lane_change": 1, "lane_changes_per_km": 6.0}}},
                            "label_steps_in_loop": {"seeds": 1, "steps": 10, "towns": {"town03": {
                                "raw_polygon": {"connector": {"steps": 5, "p50_rad": 0.01, "p99_rad": 0.24,
                                                              "max_rad": 0.351}},
                                "default": {"connector": {"steps": 5, "p50_rad": 0.01, "p99_rad": 0.1,
                                                          "max_rad": 0.126}}}}}},
}

SPEED_SECTIONS = ["world_speed", "profile_world", "sensor_speed", "profile_camera", "lidar_speed", "datagen_speed",
                  "profile_datagen", "perception_speed", "policy_speed", "eval_speed"]


def block(name: str, body: str = "stale 123.4 steps/s\n") -> str:
    return f"<!-- tables.py:begin {name} -->\n{body}<!-- tables.py:end {name} -->"


@pytest.fixture
def results(tmp_path: Path) -> Path:
    out = tmp_path / "results"
    out.mkdir()
    for name, payload in FAKES.items():
        (out / name).write_text(json.dumps(header() | payload))
    return out


def test_world_speed_rows_name_file_and_sha_and_ratios(results: Path) -> None:
    text = tables.render_section("world_speed", results)
    assert "| mta-rl town03, 60 vehicles | 3,500.0 | 7.0x | `world_speed.json` @ abc1234 |" in text
    assert "| mta-rl town03, 0 vehicles | 9,000.0 | 18.0x |" in text
    assert "500.0 (420.0 counting resets; runs before / after ours: 480.0 / 500.0)" in text
    assert "Target >= 3,000 sim steps/s with 60 vehicles: **met** (3,500.0)" in text
    assert "Target >= 10x highway-env with 60 vehicles: **missed** (7.0x)" in text
    # Header: relative command, load before / after, the reference.
    assert "`.venv/bin/python benchmarks/x.py --steps 10 --out benchmarks/results/x.json`" in text
    assert "0.50/0.60/0.70 at the start, 0.80/0.90/1.00 at the end" in text
    assert "Reference (same run): the reference measured beside it." in text


@pytest.mark.parametrize("name", SPEED_SECTIONS)
def test_every_speed_section_renders_its_figures_with_sources(results: Path, name: str) -> None:
    text = tables.render_section(name, results)
    last_cells = [line.split("|")[-2].strip() for line in text.splitlines() if line.startswith("| ")]
    data = [cell for cell in last_cells if cell != "source"]  # "source": a table's header row
    assert "No result file" not in text
    assert len(data) >= 1 and len(last_cells) > len(data), text
    assert all(cell.endswith("` @ abc1234") and cell.startswith("`") for cell in data), text


def test_route_geometry_rows_come_from_the_file(results: Path) -> None:
    text = tables.render_section("route_geometry", results)
    # a result file from before the lane-change count shows a dash there, not a made-up 0
    raw_row = ("| town03 | raw lane polygon | 2 | 0.5 | 1 | — | 14.0 | 40.0 | 0.59 | 0 | — | "
               "`route_geometry.json` @ abc1234")
    assert raw_row in text
    assert "| town03 | rounded, sigma 1.5 m | 2 | 0.5 | 1 | 1 (6.00 / km) | 0.0 | 22.0 | 0.15 | 0 | 0.26 |" in text
    assert "| town03 | raw lane polygon | connector | 5 | 0.0100 | 0.240 | 0.351 |" in text
    assert "| town03 | rounded | connector | 5 | 0.0100 | 0.100 | 0.126 |" in text


def test_section_figures_are_computed_from_the_files(results: Path) -> None:
    sensors = tables.render_section("sensor_speed", results)
    assert "| **full frame (cameras + LiDAR)** | 9.5 | 60.0 |" in sensors
    assert "Target >= 10 full frames/s: **missed** (9.5)" in sensors
    assert "| ratio | **10.0x** |  | identical |" in sensors
    lidar = tables.render_section("lidar_speed", results)
    assert "| 32 x 1024 | 32,768 | 3.90 | 5.00 | 0.40 | **9.8x** | 99.95 % |" in lidar
    datagen = tables.render_section("datagen_speed", results)
    assert "| 2 | 16.0 | 0.94x | 32 KiB | 3.8 h | 120 |" in datagen
    assert "Target >= 15 recorded frames/s with 2 workers: **met** (16.0)" in datagen
    perception = tables.render_section("perception_speed", results)
    assert "17.0 (**0.85x**)" in perception and "not measured (no --data)" in perception
    profile = tables.render_section("profile_world", results)
    assert "| own time in `sim/traffic.py` | 50.0 % |" in profile
    assert "world.py:step" not in profile  # the 100 % total is the reference, not a row


def test_missing_file_replaces_stale_figures(tmp_path: Path) -> None:
    text = f"# Title\n\nprose 1\n\n{block('world_speed')}\n\nprose 2\n"
    new = tables.rewrite(text, tmp_path)
    assert "stale 123.4" not in new
    assert "No result file for this section (world_speed.json is missing)" in new
    assert new.startswith("# Title\n\nprose 1\n\n<!-- tables.py:begin world_speed -->\n")
    assert new.endswith("<!-- tables.py:end world_speed -->\n\nprose 2\n")


def test_dirty_tree_is_marked(results: Path) -> None:
    (results / "eval_speed.json").write_text(json.dumps(header(dirty=True) | FAKES["eval_speed.json"]))
    assert "`eval_speed.json` @ abc1234-dirty" in tables.render_section("eval_speed", results)
    old_style = {k: v for k, v in header().items() if k not in ("git_sha", "reference")}
    (results / "eval_speed.json").write_text(json.dumps(old_style | FAKES["eval_speed.json"]))
    text = tables.render_section("eval_speed", results)
    assert "`eval_speed.json` @ abc1234 |" in text  # SHA taken from code_version
    assert "Reference: not recorded in this file" in text


def test_rewrite_is_idempotent_and_check_mode(results: Path, tmp_path: Path) -> None:
    doc = tmp_path / "BENCH.md"
    doc.write_text(f"intro\n{block('world_speed')}\nmiddle\n{block('lidar_speed')}\n")
    args = ["--file", str(doc), "--results", str(results)]
    assert tables.main([*args, "--check"]) == 1
    assert "stale" in doc.read_text()  # --check writes nothing
    assert tables.main(args) == 0
    first = doc.read_text()
    assert "stale" not in first and "`lidar_speed.json` @ abc1234" in first
    assert tables.main([*args, "--check"]) == 0
    assert tables.rewrite(first, results) == first


def test_bad_markers_and_bad_files_fail_with_exit_2(results: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    doc = tmp_path / "BENCH.md"
    doc.write_text("<!-- tables.py:begin world_speed -->\nno end\n")
    assert tables.main(["--file", str(doc), "--results", str(results)]) == 2
    assert "no matching '<!-- tables.py:end NAME -->' for world_speed" in capsys.readouterr().err
    assert doc.read_text() == "<!-- tables.py:begin world_speed -->\nno end\n"
    doc.write_text(block("nonsense"))
    assert tables.main(["--file", str(doc), "--results", str(results)]) == 2
    assert "unknown generated section 'nonsense'" in capsys.readouterr().err
    (results / "lidar_speed.json").write_text(json.dumps(header() | {"results": [{"channels": 32}]}))
    doc.write_text(block("lidar_speed"))
    assert tables.main(["--file", str(doc), "--results", str(results)]) == 2
    assert "section lidar_speed: a result file lacks the field" in capsys.readouterr().err


def test_write_result_records_header_reference_and_load(tmp_path: Path) -> None:
    out = _common.write_result(tmp_path / "r" / "x.json", {"figures": {"a": 1.5}}, benchmark="x",
                               reference="plain thing, same run")
    payload = json.loads(out.read_text())
    assert payload["benchmark"] == "x" and payload["reference"] == "plain thing, same run"
    assert payload["figures"] == {"a": 1.5}
    assert len(payload["load_average_at_start_1_5_15min"]) == 3 and len(payload["load_average_at_end_1_5_15min"]) == 3
    assert payload["git_sha"] == _common.GIT_SHA_AT_START and payload["machine"]["cpu_count"] >= 1
    assert "git_sha_at_end" not in payload or payload["git_sha_at_end"] != payload["git_sha"]
    assert not list((tmp_path / "r").glob("*.partial"))
    with pytest.raises(ValueError, match="reference must name"):
        _common.write_result(tmp_path / "y.json", {}, benchmark="y", reference=" ")
    assert not (tmp_path / "y.json").exists()


def test_benchmarks_md_is_generated_from_the_committed_results() -> None:
    """BENCHMARKS.md's generated sections match the committed JSON files (regenerate with benchmarks/tables.py)."""
    text = (ROOT / "BENCHMARKS.md").read_text()
    names = [m.group("name") for m in tables.MARKER.finditer(text)]
    assert sorted(names) == sorted(tables.SECTIONS)
    assert tables.rewrite(text, tables.RESULTS) == text


def test_termination_table_counts_episode_ends(tmp_path: Path) -> None:
    """Rows are named by directory (<agent>-<observation>), so the rule agent on noisy and on predicted differ."""
    run = tmp_path / "rule-ground_truth"
    run.mkdir()
    episodes = [{"agent": "rule", "termination": t, "wall_seconds": 2.0, "steps": 500}
                for t in ("route_completed", "route_completed", "red_light_violation")]
    (run / "eval_info.json").write_text(json.dumps({"per_episode": episodes, "provenance": {"git_sha": SHA}}))
    lines = tables.termination_table([run])
    assert lines[0] == ("| agent | episodes | route_completed | red_light_violation | episode wall time | "
                        "control steps/s per worker | source |")
    assert lines[2] == "| rule-ground_truth | 3 | 2 | 1 | 6 s | 250 | `rule-ground_truth/eval_info.json` @ abc1234 |"


def test_write_result_keeps_the_sha_measured_when_head_moves(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_common, "GIT_SHA_AT_START", "a" * 40)
    monkeypatch.setattr(_common, "git_sha", lambda: "b" * 40)  # someone committed during the run
    payload = json.loads(_common.write_result(tmp_path / "x.json", {}, benchmark="x", reference="r").read_text())
    assert payload["git_sha"] == "a" * 40 and payload["git_sha_at_end"] == "b" * 40
    assert tables.sha_of(payload).startswith("aaaaaaa")


def test_commands_are_relative_to_the_checkout_they_were_recorded_in() -> None:
    """A result written in /work/main renders the same in a CI clone elsewhere (the generated-file test failed)."""
    payload = {"command": "/elsewhere/clone/.venv/bin/python benchmarks/policy_speed.py --out "
                          "/elsewhere/clone/benchmarks/results/x.json --log=/elsewhere/clone/benchmarks/results/y.log "
                          "--tmp /tmp/scratch/z.json"}
    assert tables.command_of(payload) == (".venv/bin/python benchmarks/policy_speed.py --out benchmarks/results/x.json "
                                          "--log=benchmarks/results/y.log --tmp /tmp/scratch/z.json")


def test_pose_table_reads_the_slope_of_prediction_on_truth(tmp_path: Path) -> None:
    """A head that follows the offset has slope ~1, one that ignores it ~0, from each report's predictions."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq
    from perception_tables import pose_table

    from data_engine.affordances import AFFORDANCE_NAMES

    rng = np.random.default_rng(0)
    true_lateral = rng.uniform(-0.9, 0.9, 200)
    for name, pred_lateral in (("follows-heldout", true_lateral), ("ignores-heldout", 0.02 * true_lateral)):
        columns = {}
        for a in AFFORDANCE_NAMES:
            truth = true_lateral if a == "lateral_distance" else rng.uniform(0, 1, 200)
            columns[f"true.{a}"] = truth
            columns[f"pred.{a}"] = pred_lateral if a == "lateral_distance" else truth
        (tmp_path / name).mkdir()
        pq.write_table(pa.table(columns), tmp_path / name / "predictions.parquet")
    rows = {line.split("|")[1].strip(): line.split("|") for line in
            pose_table(tmp_path, ["follows-heldout", "ignores-heldout"]).splitlines()[2:]}
    assert float(rows["`follows-heldout`"][6]) == pytest.approx(1.0)
    assert float(rows["`ignores-heldout`"][6]) == pytest.approx(0.02)
    assert float(rows["`follows-heldout`"][3]) == pytest.approx(0.0)  # lateral MAE
    with pytest.raises(FileNotFoundError, match=r"predictions\.parquet"):
        pose_table(tmp_path, ["missing-heldout"])
