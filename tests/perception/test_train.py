import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import torch

from data_engine.dataset.generate import generate, tiny_config
from perception.config import BEVConfig, ModelConfig
from perception.data import AffordanceDataset, find_shards
from perception.predictor import Predictor
from perception.train import TrainConfig, load_checkpoint, train

TINY_MODEL = {"image_height": 32, "image_width": 128, "bev": {"size": 64, "extent": 32.0, "hist_max_per_pixel": 5,
                                                              "ground_height": 0.2, "target_radius_px": 2},
              "img_anchors": (1, 4), "lidar_anchors": (2, 2)}


def _overrides() -> dict:
    out = dict(TINY_MODEL)
    out["bev"] = BEVConfig(**TINY_MODEL["bev"])
    return out


@pytest.fixture(scope="module")
def tiny_data(tmp_path_factory):
    out = tmp_path_factory.mktemp("pdata") / "gen"
    generate(tiny_config(str(out), towns=("procedural:1",), episodes=2, frames_per_episode=12, vehicles=(3,),
                         episodes_per_shard=2))
    return out


def _config(data, out, **kw) -> TrainConfig:
    base = dict(data=(str(data),), out=str(out), preset="cpu", train_towns=("procedural:1",), val_fraction=0.0,
                epochs=50, batch_size=4, lr=1e-3, warmup_steps=1, model_overrides=_overrides())
    base.update(kw)
    return TrainConfig(**base)


def test_dataset_reader_shapes_and_cache(tiny_data, tmp_path):
    cfg = ModelConfig.from_preset("cpu", **_overrides())
    roots = find_shards([tiny_data])
    ds = AffordanceDataset(roots, cfg, cache_dir=tmp_path / "cache")
    assert len(ds) == 24
    item = ds[3]
    assert tuple(item["image"].shape) == (3, 32, 128)
    assert tuple(item["bev"].shape) == (3, 64, 64)
    assert float(item["bev"][:2].max()) <= 1.0 and float(item["bev"][:2].sum()) > 0  # LiDAR returns in the grid
    assert tuple(item["target"].shape) == (9,)
    again = AffordanceDataset(roots, cfg, cache_dir=tmp_path / "cache")  # from the memory-mapped cache
    assert torch.equal(again[3]["image"], item["image"]) and torch.equal(again[3]["bev"], item["bev"])
    assert len(AffordanceDataset(roots, cfg, towns=("town01",))) == 0
    # Another generation whose shards have the same names must not hit this cache.
    import shutil

    other = tmp_path / "other"
    shutil.copytree(tiny_data, other)
    import pyarrow.parquet as pq

    files = sorted((other / "shard-000-0000" / "data").rglob("*.parquet"))
    table = pq.read_table(files[0])
    pq.write_table(table.slice(0, len(table)), files[0])  # same content, different path
    cached = AffordanceDataset(find_shards([other]), cfg, cache_dir=tmp_path / "cache")
    assert len(list((tmp_path / "cache").iterdir())) == 2 and len(cached) == 24


def test_cache_is_reused_when_given_relative_paths(tiny_data, tmp_path, monkeypatch):
    import os

    import perception.data as data_module

    cfg = ModelConfig.from_preset("cpu", **_overrides())
    monkeypatch.chdir(tiny_data.parent)
    roots = find_shards([os.path.relpath(tiny_data)])
    assert not roots[0].is_absolute()
    first = AffordanceDataset(roots, cfg, cache_dir=Path(os.path.relpath(tmp_path / "cache")))

    def no_preprocessing(*args, **kwargs):
        raise AssertionError("cache miss: the shard was preprocessed again")

    monkeypatch.setattr(data_module, "preprocess_shard", no_preprocessing)
    again = AffordanceDataset(roots, cfg, cache_dir=tmp_path / "cache")  # relative or absolute: same entry
    assert len(again) == len(first) and torch.equal(again[0]["bev"], first[0]["bev"])


def test_parallel_cache_build_equals_serial_preprocessing(tiny_data, tmp_path):
    import shutil

    from perception.data import build_cache, preprocess_shard

    cfg = ModelConfig.from_preset("cpu", **_overrides())
    source = find_shards([tiny_data])[0]
    for name in ("shard-000-0000", "shard-000-0001"):
        shutil.copytree(source, tmp_path / "two" / name)
    roots = find_shards([tmp_path / "two"])
    assert len(roots) == 2
    assert build_cache(roots, cfg, tmp_path / "cache", workers=2) == 48
    assert build_cache(roots, cfg, tmp_path / "cache", workers=2) == 0  # everything cached already
    expected = preprocess_shard(roots[1], cfg)
    cached = AffordanceDataset([roots[1]], cfg, cache_dir=tmp_path / "cache").parts[0]
    for key in ("images", "bev", "targets"):
        assert np.array_equal(np.asarray(cached[key]), expected[key]), key


def test_augmented_training_is_deterministic(tiny_data, tmp_path):
    first = train(_config(tiny_data, tmp_path / "a", max_steps=4, augment=True))
    second = train(_config(tiny_data, tmp_path / "b", max_steps=4, augment=True))
    plain = train(_config(tiny_data, tmp_path / "c", max_steps=4))
    assert first["losses"] == second["losses"]
    assert first["losses"][1:] != plain["losses"][1:]


def test_loss_decreases_and_checkpoint_round_trip(tiny_data, tmp_path):
    result = train(_config(tiny_data, tmp_path / "run", max_steps=30))
    losses = result["losses"]
    assert len(losses) == 30 and np.mean(losses[-5:]) < np.mean(losses[:5])
    run = tmp_path / "run"
    import csv

    saved = json.loads((run / "config.json").read_text())
    assert saved["train"]["out"] == str(run) and saved["train"]["max_steps"] == 30
    with open(run / "metrics.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["split"] == "train"]
    assert [int(r["step"]) for r in rows][-1] == 30
    assert float(rows[-1]["loss"]) == pytest.approx(losses[-1], rel=1e-5, abs=1e-6)
    assert 1 <= load_checkpoint(run / "best.pt")["step"] <= 30
    state = load_checkpoint(run / "last.pt")
    assert state["step"] == 30 and state["affordance_spec"]["lookahead_distance"] == 30.0
    predictor = Predictor.from_checkpoint(run / "last.pt")
    ds = AffordanceDataset(find_shards([tiny_data]), predictor.config)
    batch = torch.utils.data.default_collate([ds[0], ds[1]])
    pred = predictor.predict_tensors(batch["image"], batch["bev"])
    assert pred.shape == (2, 9) and np.isfinite(pred).all()
    with pytest.raises(ValueError, match="does not match"):
        load_checkpoint(run / "last.pt", expected=ModelConfig.from_preset("cpu", "latent", **_overrides()))
    json.loads((run / "config.json").read_text())


def test_resume_continues_the_step_count(tiny_data, tmp_path):
    run = tmp_path / "run"
    train(_config(tiny_data, run, max_steps=4))
    result = train(_config(tiny_data, run, max_steps=8, resume=True))
    assert result["steps"] == 8 and len(result["losses"]) == 4
    rows = [line.split(",") for line in (run / "metrics.csv").read_text().splitlines()[1:]]
    train_steps = [int(r[0]) for r in rows if r[2] == "train"]
    assert train_steps == list(range(1, 9))


class _Interrupted(Exception):
    pass


def test_resume_inside_an_epoch_continues_exactly(tiny_data, tmp_path, monkeypatch):
    """A run stopped right after a mid-epoch checkpoint (--checkpoint-every) and resumed trains what the
    uninterrupted run trains: the same losses from there on (dropout on: the RNG state is restored) and the same
    weights at the end; the resumed epoch skips the batches it had done."""
    import perception.train as train_module

    kw = dict(batch_size=4, max_steps=9, epochs=3, checkpoint_every=2, model_overrides=_overrides())
    whole = train(_config(tiny_data, tmp_path / "whole", **kw))
    assert whole["steps"] == 9  # 24 frames / 4 = 6 batches per epoch: the run crosses an epoch end

    real_save = train_module.save_checkpoint
    saved = []

    def save_then_stop(path, *args, **kwargs):
        real_save(path, *args, **kwargs)
        if kwargs.get("batch_in_epoch"):
            saved.append((args[3], kwargs["batch_in_epoch"]))  # (step, batches done in the epoch)
            if args[3] == 4:
                raise _Interrupted  # the session ends right after the checkpoint at step 4

    monkeypatch.setattr(train_module, "save_checkpoint", save_then_stop)
    with pytest.raises(_Interrupted):
        train(_config(tiny_data, tmp_path / "cut", **kw))
    assert saved == [(2, 2), (4, 4)]
    monkeypatch.setattr(train_module, "save_checkpoint", real_save)
    state = torch.load(tmp_path / "cut" / "last.pt", weights_only=True)
    assert (state["step"], state["epoch"], state["batch_in_epoch"]) == (4, 0, 4)
    resumed = train(_config(tiny_data, tmp_path / "cut", resume=True, **kw))
    assert resumed["steps"] == 9
    assert resumed["losses"] == pytest.approx(whole["losses"][4:], rel=1e-6)
    a = torch.load(tmp_path / "whole" / "last.pt", weights_only=True)["model"]
    b = torch.load(tmp_path / "cut" / "last.pt", weights_only=True)["model"]
    assert all(torch.allclose(a[k].float(), b[k].float(), rtol=1e-5, atol=1e-7) for k in a)
    with pytest.raises(ValueError, match="checkpoint_every"):
        _config(tiny_data, tmp_path / "x", checkpoint_every=0)


_DDP_WORKER = """
import faulthandler, json, os, sys
from pathlib import Path

# A hang is killed by the test at 300 s: dump every thread's stack first so the log says where it hung.
faulthandler.dump_traceback_later(240, exit=False)

import torch

from perception.config import BEVConfig
from perception.train import TrainConfig, train

rank, data, out, result_dir, tiny = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4], json.loads(sys.argv[5])
tiny["bev"] = BEVConfig(**tiny["bev"])
torch.set_num_threads(1)
cfg = TrainConfig(data=(data,), out=out, preset="cpu", train_towns=("procedural:1",), val_fraction=0.0, epochs=50,
                  batch_size=2, lr=1e-3, warmup_steps=1, max_steps=3, freeze_batchnorm=True,
                  model_overrides=tiny | {"dropout": 0.0})
# The worker owns the process group and never destroys it: gloo's teardown has hung here under load
# (pytorch/pytorch#75097; a CI run lost 300 s to it), and teardown is not what this test checks.
torch.distributed.init_process_group("gloo")
result = train(cfg)
(Path(result_dir) / f"rank{rank}.json").write_text(json.dumps(result["losses"]))
torch.distributed.barrier()  # both ranks wrote their losses
sys.stdout.flush(); sys.stderr.flush()
os._exit(0)  # skip interpreter teardown as well (a rank once wrote its losses and never exited)
"""


@pytest.mark.slow
def test_ddp_two_cpu_processes_match_one_process(tiny_data, tmp_path):
    import os
    import socket
    import subprocess
    import sys

    single = train(_config(tiny_data, tmp_path / "single", max_steps=3, batch_size=4, freeze_batchnorm=True,
                           model_overrides=_overrides() | {"dropout": 0.0}))
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    # Two plain subprocesses (not torch.multiprocessing.spawn): a rank that hangs is killed at the deadline
    # instead of being joined forever by multiprocessing's exit handler, which once held a CI run to its limit.
    script = tmp_path / "ddp_worker.py"
    script.write_text(_DDP_WORKER)
    logs = [open(tmp_path / f"rank{rank}.log", "w") for rank in range(2)]
    procs = [subprocess.Popen([sys.executable, str(script), str(rank), str(tiny_data), str(tmp_path / "ddp"),
                               str(tmp_path), json.dumps(TINY_MODEL)],
                              env=os.environ | {"MASTER_ADDR": "127.0.0.1", "MASTER_PORT": str(port),
                                                "RANK": str(rank), "WORLD_SIZE": "2", "LOCAL_RANK": str(rank),
                                                "PYTHONPATH": str(Path(__file__).resolve().parents[2])},
                              stdout=log, stderr=subprocess.STDOUT) for rank, log in enumerate(logs)]
    try:
        codes = [proc.wait(timeout=300) for proc in procs]
    except subprocess.TimeoutExpired:
        codes = None
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        for log in logs:
            log.close()
    tails = "\n".join(f"rank {r} (losses written: {(tmp_path / f'rank{r}.json').exists()}): "
                      + (tmp_path / f"rank{r}.log").read_text()[-4000:] for r in range(2))
    assert codes == [0, 0], f"DDP ranks exited {codes} (None: killed after 300 s)\n{tails}"
    ddp = json.loads((tmp_path / "rank0.json").read_text())
    assert json.loads((tmp_path / "rank1.json").read_text()) == pytest.approx(ddp, rel=1e-6)
    assert ddp == pytest.approx(single["losses"], rel=1e-4)


def test_patience_stops_a_run_that_no_longer_improves_and_resume_keeps_it_stopped(tiny_data, tmp_path, monkeypatch):
    import perception.train as train_module
    from perception.split import SplitConfig, make_split, write_split

    split = write_split(make_split([tiny_data], SplitConfig(val_fraction=0.5, test_fraction=0.0)),
                        tmp_path / "split.json")
    losses = iter([1.0, 2.0, 3.0, 4.0])
    monkeypatch.setattr(train_module, "evaluate_loss", lambda *args, **kwargs: next(losses))
    cfg = _config(tiny_data, tmp_path / "run", split=str(split), train_towns=None, epochs=10, patience=1)
    result = train(cfg)
    steps_per_epoch = 12 // 4  # one train episode of 12 frames, batch 4
    assert result["stopped_early"] and result["steps"] == 2 * steps_per_epoch  # epoch 2 did not beat epoch 1
    assert load_checkpoint(tmp_path / "run" / "best.pt")["step"] == steps_per_epoch
    again = train(dataclasses.replace(cfg, resume=True))
    assert again["stopped_early"] and again["steps"] == 2 * steps_per_epoch and again["losses"] == []


def test_lane_weight_scales_only_the_two_lane_heads():
    from data_engine.affordances import CATEGORICAL_NAMES, REGRESSION_NAMES
    from perception.train import LANE_HEADS, affordance_loss

    generator = torch.Generator().manual_seed(0)
    batch = 8
    outputs = {"logits": {n: torch.randn(batch, 2, generator=generator) for n in CATEGORICAL_NAMES},
               "regression": {n: torch.randn(batch, generator=generator) for n in REGRESSION_NAMES}}
    target = torch.rand(batch, len(CATEGORICAL_NAMES) + len(REGRESSION_NAMES), generator=generator)
    base_total, base = affordance_loss(outputs, target, {}, lane_weight=1.0)
    total, weighted = affordance_loss(outputs, target, {}, lane_weight=10.0)
    assert set(LANE_HEADS) == {"lateral_distance", "relative_angle"}
    for name, value in weighted.items():
        factor = 10.0 if name in LANE_HEADS else 1.0
        assert value == pytest.approx(factor * base[name], rel=1e-6), name
    assert float(total) == pytest.approx(float(base_total) + 9.0 * sum(base[n] for n in LANE_HEADS), rel=1e-5)
    with pytest.raises(ValueError, match="lane_weight"):
        TrainConfig(data=("x",), out="y", lane_weight=0.0)


def test_signal_branch_trains_saves_and_predicts(tiny_data, tmp_path):
    """--signal-branch end to end at tiny size: train a few steps, reload through the Predictor, predict."""
    overrides = _overrides() | {"signal_view_height": 32, "signal_branch": 8}
    run = tmp_path / "run"
    train(_config(tiny_data, run, max_steps=3, model_overrides=overrides))
    predictor = Predictor.from_checkpoint(run / "last.pt")
    assert predictor.config.signal_branch == 8 and predictor.model.signal is not None
    ds = AffordanceDataset(find_shards([tiny_data]), predictor.config)
    batch = torch.utils.data.default_collate([ds[0], ds[1]])
    assert batch["image"].shape[2] == 64  # composite + strip
    pred = predictor.predict_tensors(batch["image"], batch["bev"])
    assert pred.shape == (2, 9) and np.isfinite(pred).all()


def test_init_from_fine_tunes_from_a_checkpoint_and_rejects_another_model(tiny_data, tmp_path):
    train(_config(tiny_data, tmp_path / "base", max_steps=6))
    base = load_checkpoint(tmp_path / "base" / "last.pt")
    # lr ~0: the fine-tuned weights stay the base's (a run from scratch would have its own initialisation).
    tuned = tmp_path / "tuned"
    result = train(_config(tiny_data, tuned, max_steps=2, lr=1e-12, init_from=str(tmp_path / "base" / "last.pt")))
    assert result["steps"] == 2  # a new step count, not the base's 6
    state = load_checkpoint(tuned / "last.pt")
    for name, tensor in base["model"].items():
        if tensor.dtype.is_floating_point and "running" not in name:
            torch.testing.assert_close(state["model"][name], tensor, msg=name)
    with pytest.raises(ValueError, match="does not match"):
        train(_config(tiny_data, tmp_path / "other", max_steps=1, init_from=str(tmp_path / "base" / "last.pt"),
                      model_overrides=_overrides() | {"signal_view_height": 32}))


def test_distance_presence_gates_the_output_and_masks_the_distance_loss():
    """The presence head decides "within D"; the distance head is trained only where the object is within D (an
    absent frame's ungated output gets no gradient), and the output is D (1.0 normalised) where presence says
    absent."""
    from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES, REGRESSION_NAMES
    from perception.metrics import DISTANCE_NAMES
    from perception.models.heads import AffordanceHeads
    from perception.train import affordance_loss

    with pytest.raises(ValueError, match="not distances"):
        AffordanceHeads(16, 8, presence=("lateral_distance",))
    torch.manual_seed(0)
    heads = AffordanceHeads(16, 8, presence=DISTANCE_NAMES)
    z = torch.randn(6, 16)
    last = heads.presence["vehicle_distance"][2]
    with torch.no_grad():  # vehicle_distance's presence logits (0, 0): a tie is "absent"
        last.weight.zero_()
        last.bias.zero_()
    out = heads(z)
    assert set(out) == {"logits", "regression", "regression_raw", "presence"}
    assert torch.equal(out["regression"]["vehicle_distance"], torch.ones(6))
    assert not torch.equal(out["regression_raw"]["vehicle_distance"], torch.ones(6))
    assert torch.equal(out["regression"]["lateral_distance"], out["regression_raw"]["lateral_distance"])
    with torch.no_grad():  # logits (0, 1): "within D", the distance head's own output
        last.bias[1] = 1.0
    out = heads(z)
    assert torch.equal(out["regression"]["vehicle_distance"], out["regression_raw"]["vehicle_distance"])

    n_fields = len(CATEGORICAL_NAMES) + len(REGRESSION_NAMES)
    target = torch.rand(6, n_fields) * 0.9
    k = AFFORDANCE_INDEX["vehicle_distance"]
    target[3:, k] = 1.0  # nothing within D in the last three
    raw = {n: torch.full((6,), 0.5, requires_grad=True) for n in REGRESSION_NAMES}
    outputs = {"logits": {n: torch.zeros(6, 2) for n in CATEGORICAL_NAMES},
               "regression": {n: r.detach() for n, r in raw.items()}, "regression_raw": raw,
               "presence": {n: torch.zeros(6, 2) for n in DISTANCE_NAMES}}
    _, parts = affordance_loss(outputs, target, {})
    mse = float(((0.5 - target[:3, k]) ** 2).mean())
    assert parts["vehicle_distance"] == pytest.approx(mse + float(np.log(2.0)), rel=1e-5)  # MSE within D + CE
    total, _ = affordance_loss(outputs, target, {})
    total.backward()
    grad = raw["vehicle_distance"].grad
    assert bool((grad[:3] != 0).all()) and bool((grad[3:] == 0).all())
    target[:, k] = 1.0  # a batch without any lead: CE only, still differentiable
    _, parts = affordance_loss(outputs, target, {})
    assert parts["vehicle_distance"] == pytest.approx(float(np.log(2.0)), rel=1e-5)


def test_distance_presence_trains_saves_and_predicts(tiny_data, tmp_path):
    run = tmp_path / "run"
    train(_config(tiny_data, run, max_steps=3, model_overrides=_overrides() | {"distance_presence": True}))
    predictor = Predictor.from_checkpoint(run / "last.pt")
    assert predictor.config.distance_presence and len(predictor.model.heads.presence) == 4
    ds = AffordanceDataset(find_shards([tiny_data]), predictor.config)
    batch = torch.utils.data.default_collate([ds[0], ds[1]])
    pred = predictor.predict_tensors(batch["image"], batch["bev"])
    assert pred.shape == (2, 9) and np.isfinite(pred).all()
