"""validate / dataset_info on a real (tiny) generation and on copies with one corruption each."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from data_engine.affordances import AFFORDANCE_INDEX
from data_engine.dataset.generate import generate, tiny_config
from data_engine.dataset.info import dataset_info, format_info
from data_engine.dataset.validate import validate, validate_report

SHARD0 = "shard-000-0000"
SHARD1 = "shard-000-0001"
DATA = "data/chunk-000/file-000.parquet"
CAM_LEFT_MP4 = "videos/observation.images.cam_left/chunk-000/file-000.mp4"


@pytest.fixture(scope="module")
def generation(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One tiny generation for the module (2 shards of 1 episode x 5 frames); tests corrupt copies of it."""
    out = tmp_path_factory.mktemp("validate") / "gen"
    generate(tiny_config(str(out), towns=("procedural:1",), episodes=2, frames_per_episode=5, vehicles=(3,),
                         episodes_per_shard=1))
    return out


@pytest.fixture
def copy(generation: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "gen"
    shutil.copytree(generation, dst)
    return dst


def _rewrite_column(path: Path, name: str, change: Callable[[np.ndarray], None]) -> None:
    """Rewrite one fixed-size-list column of a data parquet file in place (same arrow type)."""
    table = pq.read_table(path)
    field = table.schema.field(name)
    values = np.array(table.column(name).to_pylist(), dtype=np.float32)
    change(values)
    array = pa.FixedSizeListArray.from_arrays(pa.array(values.ravel(), pa.float32()), values.shape[1])
    pq.write_table(table.set_column(table.schema.get_field_index(name), field, array), path)


def _only(problems: list[str], path: Path) -> str:
    assert len(problems) == 1, problems
    assert problems[0].startswith(str(path)), problems
    return problems[0]


def test_fresh_generation_and_single_shard_are_valid(generation: Path) -> None:
    report = validate_report(generation)
    assert report.problems == [] and report.warnings == [] and not report.truncated
    assert validate(generation / SHARD0) == []
    assert validate(generation / SHARD1) == []


def test_truncated_parquet_is_reported_not_raised(copy: Path) -> None:
    path = copy / SHARD0 / DATA
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    assert "unreadable parquet" in _only(validate(copy), path)


def test_missing_mp4(copy: Path) -> None:
    path = copy / SHARD1 / CAM_LEFT_MP4
    path.unlink()
    message = _only(validate(copy), path)
    assert "missing video" in message and "cam_left" in message


def test_truncated_mp4(copy: Path) -> None:
    path = copy / SHARD1 / CAM_LEFT_MP4
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    problems = validate(copy)
    assert problems and all(p.startswith(str(path)) for p in problems), problems


def test_nan_in_affordances(copy: Path) -> None:
    path = copy / SHARD0 / DATA

    def inject(values: np.ndarray) -> None:
        values[2, AFFORDANCE_INDEX["vehicle_distance"]] = np.nan

    _rewrite_column(path, "observation.affordances", inject)
    message = _only(validate(copy), path)
    assert "NaN" in message and "vehicle_distance" in message and "row 2" in message


@pytest.mark.parametrize(("column", "index", "value", "expected"), [
    ("observation.affordances", AFFORDANCE_INDEX["traffic_light_distance"], 45.0, "[0, 30]"),
    ("observation.affordances", AFFORDANCE_INDEX["red_light"], 0.5, "{0, 1}"),
    ("observation.affordances", AFFORDANCE_INDEX["lateral_distance"], -12.0, "|x| < 10"),
    ("observation.affordances", AFFORDANCE_INDEX["relative_angle"], 3.5, "[-pi, pi]"),
    ("action", 1, 1.5, "[-1, 1]"),
    ("observation.route", 2, 9.0, "RoadOption"),
])
def test_out_of_range_value(copy: Path, column: str, index: int, value: float, expected: str) -> None:
    path = copy / SHARD1 / DATA

    def inject(values: np.ndarray) -> None:
        values[3, index] = value

    _rewrite_column(path, column, inject)
    message = _only(validate(copy), path)
    assert "out of range" in message and expected in message and "row 3" in message


def test_manifest_listing_a_missing_shard(copy: Path) -> None:
    shutil.rmtree(copy / SHARD1)
    message = _only(validate(copy), copy / SHARD1)
    assert "missing" in message and "manifest.json" in message


def test_partial_shards_warn_unless_listed(copy: Path) -> None:
    shutil.copytree(copy / SHARD1, copy / "shard-000-0002.partial")
    report = validate_report(copy)
    assert report.problems == [] and len(report.warnings) == 1 and "unfinished" in report.warnings[0]
    os.rename(copy / SHARD1, copy / (SHARD1 + ".partial"))  # the manifest lists it, only .partial is on disk
    message = _only(validate(copy), copy / (SHARD1 + ".partial"))
    assert "unfinished" in message


def test_manifest_and_sidecar_consistency(copy: Path) -> None:
    manifest = json.loads((copy / "manifest.json").read_text())
    manifest["shards"] = manifest["shards"][1:]
    (copy / "manifest.json").write_text(json.dumps(manifest))
    problems = validate(copy)
    assert any(p.startswith(str(copy / SHARD0)) and "not listed" in p for p in problems), problems
    sidecar = copy / SHARD1 / "meta" / "mtarl.json"
    side = json.loads(sidecar.read_text())
    side["episodes"].append(dict(side["episodes"][0], episode_index=1))
    sidecar.write_text(json.dumps(side))
    assert any(p.startswith(str(sidecar)) and "meta/episodes" in p for p in validate(copy / SHARD1))


def test_schema_and_frame_count(copy: Path) -> None:
    info_path = copy / SHARD0 / "meta" / "info.json"
    info = json.loads(info_path.read_text())
    info["codebase_version"] = "v2.1"
    info["features"]["observation.lidar.range"]["shape"] = [8, 64]
    info_path.write_text(json.dumps(info))
    problems = validate(copy / SHARD0)
    assert len(problems) == 2 and all(p.startswith(str(info_path)) for p in problems), problems
    assert "v3.0" in problems[0] and "[8, 128]" in problems[1]
    data = copy / SHARD1 / DATA
    pq.write_table(pq.read_table(data).slice(0, 4), data)
    problems = validate(copy / SHARD1)
    assert any(p.startswith(str(data)) and "expected its length 5" in p for p in problems), problems


def test_max_problems_stops_early(copy: Path) -> None:
    for shard in (SHARD0, SHARD1):
        (copy / shard / DATA).write_bytes(b"not parquet")
        (copy / shard / CAM_LEFT_MP4).unlink()
    report = validate_report(copy, max_problems=3)
    assert len(report.problems) == 3 and report.truncated
    assert len(validate(copy, max_problems=50)) == 4


def test_dataset_info(generation: Path) -> None:
    info = dataset_info(generation)
    assert (info["frames"], info["episodes"], info["shards"]) == (10, 2, 2)
    assert info["fps"] == 2 and info["towns"] == ["procedural:1"] and info["densities"] == [3]
    assert info["cameras"] == {name: [32, 64, 3] for name in ("cam_left", "cam_front", "cam_right")}
    assert info["lidar_shape"] == [8, 128] and info["size_mb"] > 0
    # Recomputed from the parquet files; equal to what the generator counted in memory (the sidecars).
    sidecars = [json.loads((generation / shard / "meta" / "mtarl.json").read_text()) for shard in (SHARD0, SHARD1)]
    for name, row in info["class_balance"].items():
        positive = sum(side["class_balance"][name]["positive"] for side in sidecars)
        assert (row["positive"], row["negative"]) == (positive, info["frames"] - positive)
        assert row["positive_fraction"] == round(positive / info["frames"], 4)
    single = dataset_info(generation / SHARD0)
    assert (single["frames"], single["episodes"], single["shards"]) == (5, 1, 1)
    assert sum(single["class_balance"]["hazard_stop"][k] for k in ("positive", "negative")) == 5
    lines = format_info(info).splitlines()
    assert "frames     10" in lines and "lidar      8x128" in lines and "towns      procedural:1" in lines
    hazard = info["class_balance"]["hazard_stop"]
    assert any(line.split() == ["hazard_stop", str(hazard["positive"]), str(hazard["negative"]),
                                f"{hazard['positive_fraction']:.4f}"] for line in lines)
