import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import av
import numpy as np
import pyarrow.parquet as pq
import pytest

from data_engine.affordances import AFFORDANCE_NAMES
from data_engine.dataset.generate import EpisodeRunner, GenerateConfig, generate, plan_shards, tiny_config
from data_engine.dataset.merge import merge_shards
from data_engine.dataset.schema import CAMERA_KEYS, LIDAR_KEY, PARTIAL_SUFFIX, SIDECAR

TOWN = ("procedural:1",)


def _columns(root: Path, name: str) -> np.ndarray:
    tables = [pq.read_table(p, columns=[name]) for p in sorted((root / "data").rglob("*.parquet"))]
    return np.concatenate([np.asarray(t.column(0).to_pylist(), dtype=np.float64) for t in tables])


@pytest.fixture(scope="module")
def generation(tmp_path_factory):
    out = tmp_path_factory.mktemp("gen") / "run"
    config = tiny_config(str(out), towns=TOWN, episodes=2, frames_per_episode=10, vehicles=(4,),
                         episodes_per_shard=2, seed=5)
    manifest = generate(config)
    return config, out, manifest


def test_round_trip_through_lerobot(generation):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    config, out, manifest = generation
    assert manifest["episodes"] == 2 and manifest["frames"] == 20 and len(manifest["shards"]) == 1
    root = out / manifest["shards"][0]["name"]
    ds = LeRobotDataset(f"mtarl/{root.name}", root=root, video_backend="pyav")
    assert len(ds) == 20 and ds.meta.total_episodes == 2 and ds.fps == 2
    item = ds[7]
    for key in CAMERA_KEYS:
        assert tuple(item[key].shape) == (3, config.camera.height, config.camera.width)
    assert tuple(item[LIDAR_KEY].shape) == (config.lidar.channels, config.lidar.azimuth_steps)
    assert ds.meta.features["observation.affordances"]["names"] == list(AFFORDANCE_NAMES)
    assert str(item["observation.affordances"].dtype) == "torch.float32"
    assert "procedural:1" in item["task"]
    # Affordances and actions equal the world's when the episodes are re-driven (deterministic).
    runner = EpisodeRunner(config)
    affs, actions = [], []
    for spec in plan_shards(config)[0].episodes:
        runner.run(spec, lambda frame, sensors, world, events: (affs.append(frame["observation.affordances"]),
                                                                  actions.append(frame["action"])))
    runner.close()
    np.testing.assert_array_equal(np.array(affs, np.float32), _columns(root, "observation.affordances"))
    np.testing.assert_array_equal(np.array(actions, np.float32), _columns(root, "action"))
    # Videos decode with PyAV and hold one frame per recorded frame.
    for key in CAMERA_KEYS:
        files = sorted((root / "videos" / key).rglob("*.mp4"))
        with av.open(str(files[0])) as container:
            frames = sum(1 for _ in container.decode(video=0))
        assert frames == 20
    side = json.loads((root / SIDECAR).read_text())
    assert [e["episode"] for e in side["episodes"]] == [0, 1]
    # Each episode records the scenario its first route was planned for (the documented mix).
    for episode in side["episodes"]:
        assert episode["scenario"][0]["scenario"] in ("stop_sign", "traffic_light", "random")
        assert episode["scenario_fallbacks"] >= 0
        assert all(0 <= f < 10 for f in episode["lane_change_frames"])  # recorded frames inside a blend
    # The run reloads from what it saved: the manifest's and the sidecar's config are this config.
    assert GenerateConfig.from_dict(json.loads((out / "manifest.json").read_text())["config"]) == config
    assert GenerateConfig.from_dict(side["generate_config"]) == config
    assert len(side["sensors"]["lidar"]["elevations_rad"]) == config.lidar.channels
    card = (root / "README.md").read_text()
    for name, row in side["class_balance"].items():  # the card shows the sidecar's balance of these 20 frames
        assert row["positive"] + row["negative"] == 20
        assert f"| {name} | {row['positive']} | {row['negative']} | {row['positive_fraction']:.3f} |" in card
    assert "| episodes | 2 |" in card and "| frames | 20 at 2 fps" in card
    import matplotlib.image

    histograms = matplotlib.image.imread(root / "meta" / "affordance_histograms.png")
    assert histograms.shape[:2] == (640, 880) and histograms.std() > 0.05  # 11 x 8 in at 80 dpi, not blank


def test_shard_opens_in_lerobot_dataset_viz(generation, tmp_path):
    import shutil

    _, out, manifest = generation
    tool = shutil.which("lerobot-dataset-viz") or str(Path(sys.executable).parent / "lerobot-dataset-viz")
    name = manifest["shards"][0]["name"]
    result = subprocess.run([tool, "--repo-id", f"mtarl/{name}", "--root", str(out / name), "--episode-index", "0",
                             "--save", "1", "--output-dir", str(tmp_path)], capture_output=True, text=True,
                            timeout=300, env=dict(os.environ, HF_HUB_OFFLINE="1"))
    assert result.returncode == 0, result.stderr[-2000:]
    rrd = list(tmp_path.glob("*.rrd"))
    assert rrd and rrd[0].stat().st_size > 10_000


def test_same_seed_same_columns(generation, tmp_path):
    _, out, manifest = generation
    again = generate(tiny_config(str(tmp_path / "again"), towns=TOWN, episodes=2, frames_per_episode=10,
                                 vehicles=(4,), episodes_per_shard=2, seed=5))
    a, b = out / manifest["shards"][0]["name"], tmp_path / "again" / again["shards"][0]["name"]
    for column in ("observation.affordances", "action", "observation.pose"):
        np.testing.assert_array_equal(_columns(a, column), _columns(b, column))
    other = generate(tiny_config(str(tmp_path / "other"), towns=TOWN, episodes=2, frames_per_episode=10,
                                 vehicles=(4,), episodes_per_shard=2, seed=6))
    c = tmp_path / "other" / other["shards"][0]["name"]
    assert not np.array_equal(_columns(a, "observation.pose"), _columns(c, "observation.pose"))


def test_merge_combines_shards(tmp_path):
    out = tmp_path / "gen"
    manifest = generate(tiny_config(str(out), towns=TOWN, episodes=2, frames_per_episode=4, vehicles=(3,),
                                    episodes_per_shard=1))
    assert len(manifest["shards"]) == 2
    merged = merge_shards([out], tmp_path / "merged")
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    ds = LeRobotDataset("mtarl/merged", root=merged, video_backend="pyav")
    assert len(ds) == 8 and ds.meta.total_episodes == 2
    assert len(json.loads((merged / SIDECAR).read_text())["episodes"]) == 2
    with pytest.raises(FileExistsError):
        merge_shards([out], merged)


def test_bad_config_and_existing_output(tmp_path):
    with pytest.raises(ValueError, match="record-every"):
        tiny_config(str(tmp_path), record_every=3)
    with pytest.raises(ValueError, match="workers"):
        tiny_config(str(tmp_path), workers=0)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "file").write_text("x")
    with pytest.raises(FileExistsError, match="resume"):
        generate(tiny_config(str(tmp_path / "busy"), towns=TOWN, episodes=1, frames_per_episode=2))


def test_two_cluster_slices_share_one_directory(tmp_path):
    from data_engine.dataset.validate import validate

    out = tmp_path / "gen"
    for index in (0, 1):
        generate(tiny_config(str(out), towns=TOWN, episodes=3, frames_per_episode=3, vehicles=(2,),
                             episodes_per_shard=2, num_shards=2, shard_index=index))
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(e for s in manifest["shards"] for e in s["episodes"]) == [0, 1, 2]
    assert validate(out) == []
    with pytest.raises(ValueError, match="different plan"):
        generate(tiny_config(str(out), towns=TOWN, episodes=4, frames_per_episode=3, vehicles=(2,),
                             episodes_per_shard=2, num_shards=2, shard_index=0))


def test_plan_slices_partition_the_episodes():
    seen = []
    for i in range(3):
        for shard in plan_shards(tiny_config("/unused", episodes=11, workers=2, episodes_per_shard=2, num_shards=3,
                                             shard_index=i)):
            seen += [e.episode for e in shard.episodes]
    assert sorted(seen) == list(range(11))


@pytest.mark.slow
def test_sigkill_mid_shard_then_resume(tmp_path):
    out = tmp_path / "gen"
    cmd = [sys.executable, "-m", "data_engine.cli", "generate", "--town", TOWN[0], "--episodes", "4",
           "--frames-per-episode", "12", "--vehicles", "3", "--episodes-per-shard", "1", "--tiny", "--out", str(out)]
    env = dict(os.environ, HF_HUB_OFFLINE="1")
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 240
    # Kill while the second shard is being written (the first one finished).
    while time.time() < deadline:
        if (out / "shard-000-0000" / SIDECAR).exists() and (out / f"shard-000-0001{PARTIAL_SUFFIX}").exists():
            break
        time.sleep(0.05)
    else:
        proc.kill()
        pytest.fail("generation did not reach the second shard in time")
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    from data_engine.dataset.validate import validate

    assert validate(out / "shard-000-0000") == []  # the finished shard survives the kill intact
    assert not (out / "shard-000-0001").exists()  # the unfinished shard is only ever a .partial
    resumed = subprocess.run([*cmd, "--resume"], env=env, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    manifest = json.loads((out / "manifest.json").read_text())
    episodes = sorted(e for s in manifest["shards"] for e in s["episodes"])
    assert episodes == [0, 1, 2, 3]
    assert not list(out.glob(f"*{PARTIAL_SUFFIX}"))
    assert validate(out) == []


def _episode_columns(out: Path, name: str) -> dict[int, np.ndarray]:
    """Episode id of the generation -> that episode's rows of one column, over all shards."""
    by_episode = {}
    for shard in sorted(p for p in out.iterdir() if p.name.startswith("shard-")):
        side = json.loads((shard / SIDECAR).read_text())
        values = _columns(shard, name)
        index = _columns(shard, "episode_index").ravel().astype(int)
        for e in side["episodes"]:
            by_episode[e["episode"]] = values[index == e["episode_index"]]
    return by_episode


@pytest.mark.slow
def test_two_workers_generate_a_valid_dataset_with_the_same_episodes(tmp_path, monkeypatch):
    from data_engine.dataset.validate import validate

    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    config = dict(towns=TOWN, episodes=2, frames_per_episode=3, vehicles=(3,), episodes_per_shard=1, seed=2)
    two = generate(tiny_config(str(tmp_path / "two"), workers=2, **config))
    assert [(s["name"], s["episodes"]) for s in two["shards"]] == [("shard-000-0000", [0]), ("shard-001-0000", [1])]
    assert two["episodes"] == 2 and two["frames"] == 6
    assert validate(tmp_path / "two") == []
    assert "OMP_NUM_THREADS" not in os.environ  # set for the workers only
    # The same episodes (seeded per episode, not per worker) as one worker writes them.
    generate(tiny_config(str(tmp_path / "one"), workers=1, **config))
    for column in ("observation.affordances", "action", "observation.pose"):
        one, both = _episode_columns(tmp_path / "one", column), _episode_columns(tmp_path / "two", column)
        assert sorted(one) == sorted(both) == [0, 1]
        for episode in one:
            np.testing.assert_array_equal(one[episode], both[episode])


@pytest.mark.slow
def test_workers_exit_when_the_parent_is_killed(tmp_path):
    import psutil

    out = tmp_path / "gen"
    cmd = [sys.executable, "-m", "data_engine.cli", "generate", "--town", TOWN[0], "--episodes", "4",
           "--frames-per-episode", "2000", "--vehicles", "3", "--episodes-per-shard", "2", "--workers", "2", "--tiny",
           "--out", str(out)]
    proc = subprocess.Popen(cmd, env=dict(os.environ, HF_HUB_OFFLINE="1"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    parent = psutil.Process(proc.pid)
    deadline = time.time() + 240
    while time.time() < deadline and not list(out.glob(f"*{PARTIAL_SUFFIX}")):
        time.sleep(0.05)
    workers = [p for p in parent.children() if "spawn_main" in " ".join(p.cmdline())]
    try:
        assert len(workers) == 2, "expected two generation workers"
        proc.kill()  # only the parent: the workers must notice and stop writing
        proc.wait()
        _, alive = psutil.wait_procs(workers, timeout=8)  # the watch polls every second
        assert not alive, f"workers outlived their parent: {[p.pid for p in alive]}"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        for p in workers:
            if p.is_running():
                p.kill()


def test_expert_overrides_reach_the_manifest_and_a_resume_keeps_them(tmp_path, capsys):
    """``--expert KEY=VALUE`` sets ExpertConfig fields (lane-offset excursions for lateral-label
    diversity); the manifest records them, and resuming with another expert is refused, not mixed."""
    from data_engine import cli

    out = tmp_path / "gen"
    base = ["generate", "--tiny", "--town", TOWN[0], "--episodes", "1", "--frames-per-episode", "2", "--vehicles",
            "2", "--out", str(out)]
    assert cli.main([*base, "--expert", "offset_rate=0.5", "--expert", "offset_range=[0.2, 0.6]"]) == 0
    expert = json.loads((out / "manifest.json").read_text())["config"]["expert"]
    assert expert["offset_rate"] == 0.5 and expert["offset_range"] == [0.2, 0.6]
    capsys.readouterr()
    assert cli.main([*base, "--resume", "--expert", "offset_rate=0.1"]) == 2
    assert "another expert config" in capsys.readouterr().err
    assert cli.main([*base, "--resume", "--expert", "offset_rate=0.5", "--expert", "offset_range=[0.2,0.6]"]) == 0
    assert cli.main([*base, "--resume", "--expert", "offset_rat=0.5"]) == 2
    err = capsys.readouterr().err
    assert "--expert" in err and "offset_rat" in err
    assert cli.main([*base, "--resume", "--expert", "offset_rate"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err


def test_a_replay_without_sensors_reproduces_the_recorded_states(generation):
    """EpisodeRunner.run(render=False) (benchmarks/lead_classes.py replays benchmarked episodes with it): the rig
    only observes the world, so the replayed affordances and poses are the recorded ones, bit for bit."""
    config, out, manifest = generation
    shard = plan_shards(config)[0]
    recorded_aff = _columns(out / manifest["shards"][0]["name"], "observation.affordances")
    recorded_pose = _columns(out / manifest["shards"][0]["name"], "observation.pose")
    replayed_aff, replayed_pose = [], []

    def on_frame(frame, sensors, world, events) -> None:
        assert sensors is None and not any(k.startswith("observation.images") for k in frame)
        replayed_aff.append(np.asarray(frame["observation.affordances"], dtype=np.float64))
        replayed_pose.append(np.asarray(frame["observation.pose"], dtype=np.float64))

    runner = EpisodeRunner(config)
    try:
        for spec in shard.episodes:
            runner.run(spec, on_frame, render=False)
    finally:
        runner.close()
    np.testing.assert_array_equal(np.stack(replayed_aff), recorded_aff)
    np.testing.assert_array_equal(np.stack(replayed_pose), recorded_pose)
