"""Data plans: the paper plan is valid and big enough; a tiny plan runs, resumes and writes the split."""

import json
import logging
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from perception.cli import main
from perception.plan import DataPlan, load_plan, run_plan
from perception.split import load_split

PLANS = Path(__file__).resolve().parents[2] / "perception" / "plans"
PAPER = PLANS / "paper.json"


def test_the_paper_plan_covers_the_issue():
    plan = load_plan(PAPER)
    assert plan.pool_frames >= 60_000
    assert {"town01", "town02", "town03"} <= set(plan.pool_towns)
    assert sum(t.startswith("procedural:") for t in plan.pool_towns) >= 4
    assert plan.zero_shot_towns and not set(plan.zero_shot_towns) & set(plan.pool_towns)
    assert "netgen07" in plan.zero_shot_towns  # "any SUMO net": one that is not a CARLA town
    for g in plan.generations:
        assert g.vehicles == (20, 40, 60) and g.weather == "random" and g.pedestrian_rate > 0
    assert plan.split_config().zero_shot_towns == tuple(plan.zero_shot_towns)


def test_the_session_plan_is_the_paper_plan_with_fewer_episodes():
    # Same generations, seeds and settings, so its episodes are the first ones of the paper plan's.
    paper, session = load_plan(PAPER), load_plan(PLANS / "paper-session.json")
    assert [g.name for g in session.generations] == [g.name for g in paper.generations]
    for small, full in zip(session.generations, paper.generations, strict=True):
        assert small.episodes < full.episodes
        assert replace(small, episodes=full.episodes) == full
    assert session.split == paper.split and session.zero_shot_towns == paper.zero_shot_towns
    assert session.pool_frames >= 15_000


def _tiny_plan() -> dict:
    return {"format": "mtarl-perception-plan/1", "name": "tiny", "split": {"val_fraction": 0.25,
                                                                              "test_fraction": 0.25},
            "generations": [
                {"name": "pool", "towns": ["procedural:1"], "episodes": 4, "seed": 1, "frames_per_episode": 2,
                 "vehicles": [2], "episodes_per_shard": 4, "workers": 1},
                {"name": "held-out", "towns": ["procedural:2"], "episodes": 1, "seed": 2, "frames_per_episode": 2,
                 "vehicles": [2], "workers": 1, "role": "zero_shot"}]}


def test_plan_validation_names_the_problem():
    bad = _tiny_plan()
    bad["generations"][1]["seed"] = 1
    with pytest.raises(ValueError, match="seeds must be unique"):
        DataPlan.from_dict(bad)
    bad = _tiny_plan()
    bad["generations"][1]["towns"] = ["procedural:1"]
    with pytest.raises(ValueError, match="also in the pool"):
        DataPlan.from_dict(bad)
    with pytest.raises(ValueError, match="min_frames"):
        DataPlan.from_dict(_tiny_plan() | {"min_frames": 100})


def test_a_tiny_plan_runs_resumes_and_writes_its_split(tmp_path, capsys):
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(_tiny_plan()))
    assert main(["plan", str(path), "--data", str(tmp_path / "data")]) == 0  # dry run: commands only
    printed = capsys.readouterr().out
    assert printed.count("generate --town") == 2 and not (tmp_path / "data").exists()
    binary = f"{sys.executable} -m data_engine.cli"
    plan = load_plan(path)
    assert len(run_plan(plan, tmp_path / "data", binary=binary, extra=("--tiny",))) == 2
    split = load_split(tmp_path / "data" / "split.json")
    assert sorted(split.subsets.values()) == ["test", "train", "train", "val", "zero_shot"]
    assert split.towns("zero_shot") == ["procedural:2"]
    before = (tmp_path / "data" / "split.json").read_bytes()
    assert run_plan(plan, tmp_path / "data", binary=binary, extra=("--tiny",)) == []  # complete: nothing to redo
    assert (tmp_path / "data" / "split.json").read_bytes() == before  # same file, same sha256 for the runs
    # The dataset names its split: each generation's manifest carries the file, its sha256 and every episode.
    for name, subsets in (("pool", ["test", "train", "train", "val"]), ("held-out", ["zero_shot"])):
        entry = json.loads((tmp_path / "data" / name / "manifest.json").read_text())["split"]
        assert entry["file"] == "../split.json" and entry["sha256"] == split.sha256
        assert sorted(entry["episodes"].values()) == subsets
        assert all(split.subsets[e] == s for e, s in entry["episodes"].items())
    from perception.split import split_named_by

    assert set(split_named_by([tmp_path / "data"]).values()) == {split.sha256}
    # Training on the data without --split says the data names one.
    from perception.train import build_datasets

    caplog_records = []

    class _Catch(logging.Handler):
        def emit(self, record):
            caplog_records.append(record.getMessage())

    handler = _Catch()
    logging.getLogger("perception.train").addHandler(handler)
    try:
        from perception.train import TrainConfig

        cfg = TrainConfig(data=(str(tmp_path / "data"),), out=str(tmp_path / "run"), preset="cpu", val_fraction=0.0,
                          train_towns=None)
        build_datasets(cfg, cfg.model_config())
    finally:
        logging.getLogger("perception.train").removeHandler(handler)
    assert any("names split sha256" in m and "--split" in m for m in caplog_records)



def test_a_data_root_of_generations_expands_to_their_shards(tmp_path):
    from perception.data import find_shards

    for name in ("a", "b"):
        shard = tmp_path / "root" / name / "shard-000-0000"
        (shard / "meta").mkdir(parents=True)
        (shard / "meta" / "mtarl.json").write_text("{}")
        (shard / "meta" / "info.json").write_text("{}")  # a finished shard has both
        (tmp_path / "root" / name / "manifest.json").write_text("{}")
    (tmp_path / "root" / "cache").mkdir()  # neither a generation nor a shard: ignored
    (tmp_path / "root" / "split.json").write_text("{}")
    found = find_shards([tmp_path / "root"])
    assert [p.parent.name for p in found] == ["a", "b"]
    assert find_shards([tmp_path / "root" / "a"]) == found[:1]
    with pytest.raises(FileNotFoundError):
        find_shards([tmp_path / "root" / "cache"])


def test_the_offsets_plan_is_the_session_plan_with_lane_offset_excursions(tmp_path):
    session, offsets = load_plan(PLANS / "paper-session.json"), load_plan(PLANS / "paper-session-offsets.json")
    assert len(offsets.generations) == len(session.generations)
    for g, base in zip(offsets.generations, session.generations, strict=True):
        assert g.expert == {"offset_rate": 0.3}
        assert replace(g, expert={}) == base
        command = g.command(tmp_path)
        assert command[command.index("--expert") + 1] == "offset_rate=0.3"
    assert offsets.split == session.split


def test_a_generation_with_an_unknown_expert_field_is_refused():
    bad = _tiny_plan()
    bad["generations"][0]["expert"] = {"ofset_rate": 0.3}
    with pytest.raises(ValueError, match="ofset_rate"):
        DataPlan.from_dict(bad)


def test_an_on_policy_generation_passes_its_driver_to_the_data_engine(tmp_path):
    plan = _tiny_plan()
    plan["generations"][0]["driver"] = {"factory": "policy.onpolicy:perception_driver",
                                        "options": {"checkpoint": "runs/p/best.pt"}}
    generation = DataPlan.from_dict(plan).generations[0]
    command = generation.command(tmp_path)
    pairs = [command[i + 1] for i, arg in enumerate(command) if arg == "--driver"]
    assert pairs == ['factory="policy.onpolicy:perception_driver"', 'options={"checkpoint": "runs/p/best.pt"}']
    plan["generations"][0]["driver"] = {"max_lateral": -1.0}
    with pytest.raises(ValueError, match="max_lateral"):
        DataPlan.from_dict(plan)


def test_an_extending_plan_keeps_the_base_split_and_ranks_only_its_new_episodes(tmp_path):
    (tmp_path / "tiny.json").write_text(json.dumps(_tiny_plan()))
    more = {"format": "mtarl-perception-plan/1", "name": "more", "extends": "tiny.json",
            "generations": [{"name": "more-pool", "towns": ["procedural:1"], "episodes": 4, "seed": 3,
                             "frames_per_episode": 2, "vehicles": [2], "episodes_per_shard": 4, "workers": 1}]}
    (tmp_path / "more.json").write_text(json.dumps(more))
    plan = load_plan(tmp_path / "more.json")
    assert [g.name for g in plan.generations] == ["pool", "held-out", "more-pool"]
    assert [g.name for g in plan.own_generations] == ["more-pool"] and plan.split_file == "split-more.json"
    assert plan.split == plan.base.split and plan.to_dict()["extends"] == "tiny"
    binary = f"{sys.executable} -m data_engine.cli"
    with pytest.raises(FileNotFoundError, match="split of the base plan 'tiny' is missing"):
        run_plan(plan, tmp_path / "data", binary=binary, extra=("--tiny",))  # before generating anything
    assert not (tmp_path / "data").exists()
    run_plan(load_plan(tmp_path / "tiny.json"), tmp_path / "data", binary=binary, extra=("--tiny",))
    base = load_split(tmp_path / "data" / "split.json")
    before = (tmp_path / "data" / "split.json").read_bytes()
    ran = run_plan(plan, tmp_path / "data", binary=binary, extra=("--tiny",))
    assert len(ran) == 1 and ran[0][ran[0].index("--out") + 1].endswith("more-pool")  # the base's are complete
    extended = load_split(tmp_path / "data" / "split-more.json")
    assert (tmp_path / "data" / "split.json").read_bytes() == before  # the base's file is not touched
    assert all(extended.subsets[e] == s for e, s in base.subsets.items())  # every base episode where it was
    new = {e: s for e, s in extended.subsets.items() if e not in base.subsets}
    assert sorted(new.values()) == ["test", "train", "train", "val"]  # the 4 new ones ranked among themselves
    saved = json.loads((tmp_path / "data" / "split-more.json").read_text())
    assert saved["base_split"] == {"file": "split.json", "sha256": base.sha256}
    # Only the extension's own generation is stamped with the extended split.
    assert json.loads((tmp_path / "data" / "more-pool" / "manifest.json").read_text())["split"]["sha256"] == \
        extended.sha256
    assert json.loads((tmp_path / "data" / "pool" / "manifest.json").read_text())["split"]["sha256"] == base.sha256
