"""Breakdowns: the derived light state, group scores, and the signal view input option."""

import cv2
import numpy as np
import pytest
import torch

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCE_NAMES
from perception.breakdown import compute_breakdown, group_scores, light_states, yellow_time
from perception.config import BEVConfig, ModelConfig
from perception.preprocess import composite_tensor, network_image


def test_light_state_derives_yellow_from_an_onset_seen_within_d():
    # Episode a: a light approached from 27 m, turns at frame 2 (red_light 0 -> 1 while within D).
    dist_a = [27.0, 24.0, 21.0, 18.0, 15.0, 12.0, 9.0, 6.0, 4.0, 3.0]
    red_a = [0, 0, 1, 1, 1, 1, 1, 1, 1, 1]
    # Episode b: starts already red (onset unseen), then nothing within D, then a green light.
    dist_b = [10.0, 8.0, 30.0, 20.0]
    red_b = [1, 1, 0, 0]
    episode = np.array(["a"] * 10 + ["b"] * 4)
    frame = np.array(list(range(10)) + list(range(4)))
    states = light_states(episode, frame, np.array(red_a + red_b), np.array(dist_a + dist_b), np.full(14, 2.0),
                          np.full(14, 3.0))
    assert states.tolist() == ["green", "green"] + ["yellow"] * 6 + ["red"] * 2 + \
        ["red_or_yellow", "red_or_yellow", "none", "green"]
    # Shuffled input order gives the same per-frame answer (it follows frame_index, not row order).
    perm = np.random.default_rng(0).permutation(14)
    again = light_states(episode[perm], frame[perm], np.array(red_a + red_b)[perm], np.array(dist_a + dist_b)[perm],
                         np.full(14, 2.0), np.full(14, 3.0))
    assert again.tolist() == states[perm].tolist()
    # A jump in distance (another light) is not a seen onset.
    jump = light_states(np.array(["c", "c"]), np.array([0, 1]), np.array([0, 1]), np.array([5.0, 25.0]),
                        np.full(2, 2.0), np.full(2, 3.0))
    assert jump.tolist() == ["green", "red_or_yellow"]


def test_the_towns_signal_programmes_have_3_s_yellow():
    assert yellow_time("town01") == 3.0 and yellow_time("procedural:1") == 3.0
    assert yellow_time("no-such-town") == 0.0


def _vectors(rows):
    out = np.zeros((len(rows), len(AFFORDANCE_NAMES)))
    out[:, AFFORDANCE_INDEX["vehicle_distance"]] = 30.0
    out[:, AFFORDANCE_INDEX["pedestrian_distance"]] = 30.0
    out[:, AFFORDANCE_INDEX["stop_sign_distance"]] = 30.0
    for k, (red, dist) in enumerate(rows):
        out[k, AFFORDANCE_INDEX["red_light"]] = red
        out[k, AFFORDANCE_INDEX["traffic_light_distance"]] = dist
    return out


def test_group_scores_and_distance_bins_pool_the_right_samples():
    true = _vectors([(1, 5.0), (1, 15.0), (1, 25.0), (0, 25.0), (0, 30.0)])
    pred = _vectors([(1, 6.0), (0, 15.0), (1, 27.0), (1, 25.0), (0, 30.0)])
    scores = group_scores(np.ones(5, bool), true, pred)
    assert scores["iou.red_light"] == pytest.approx(100 * 2 / 4)  # TP 2, FN 1, FP 1
    assert scores["mae_m_within_d.traffic_light_distance"] == pytest.approx((1 + 0 + 2 + 0) / 4)
    frames = {"town": np.array(["t1", "t1", "t2", "t2", "t2"]), "light_state": np.array(["red"] * 3 + ["green"] * 2),
              "weather.ambient": np.array([0.5, 0.5, 0.6, 0.7, 0.7])}
    breakdown = compute_breakdown(frames, true, pred)
    bins = {row["group"]: row for row in breakdown["by_distance"]["red_light"]}
    assert bins["0–10"]["n"] == 1 and bins["0–10"]["iou.red_light"] == 100.0
    assert bins["10–20"]["iou.red_light"] == 0.0
    assert bins["20–30"]["n"] == 2 and bins["20–30"]["iou.red_light"] == 50.0
    assert bins["= 30 (none within D)"]["n"] == 1
    towns = {row["group"]: row for row in breakdown["by_town"]}
    assert towns["t1"]["iou.red_light"] == 50.0 and towns["t2"]["iou.red_light"] == 50.0
    green = next(row for row in breakdown["by_light_state"] if row["group"] == "green")
    assert green["predicted_positive_pct.red_light"] == 50.0  # the false-positive rate on green
    assert [row["n"] for row in breakdown["by_weather"]["ambient"]] == [2, 1, 2]


def test_signal_view_stacks_the_front_cameras_upper_rows_at_native_resolution():
    rng = np.random.default_rng(0)
    cams = [rng.integers(0, 256, (160, 320, 3), dtype=np.uint8) for _ in range(3)]
    cfg = ModelConfig.from_preset("cpu", signal_view_height=64, signal_view_rows=(0.0, 0.4))
    assert cfg.input_height == 128
    image = network_image(cams, 704, cfg)
    assert image.shape == (3, 128, 352)
    assert np.array_equal(image[:, :64], composite_tensor(cams, 704, (64, 352)))
    strip = cv2.resize(cams[1][:64], (352, 64), interpolation=cv2.INTER_AREA)
    assert np.allclose(image[:, 64:], strip.transpose(2, 0, 1) / 255.0)
    plain = ModelConfig.from_preset("cpu")
    assert plain.input_height == 64 and network_image(cams, 704, plain).shape == (3, 64, 352)  # default unchanged


def test_signal_view_config_is_validated_and_the_model_takes_the_taller_input():
    from perception.models import build_model

    with pytest.raises(ValueError, match="signal_view_height"):
        ModelConfig.from_preset("cpu", signal_view_height=40)
    with pytest.raises(ValueError, match="signal_view_rows"):
        ModelConfig.from_preset("cpu", signal_view_height=32, signal_view_rows=(0.5, 0.2))
    with pytest.raises(ValueError, match="geometric"):
        ModelConfig.from_preset("cpu", "geometric", signal_view_height=32)
    cfg = ModelConfig.from_preset("cpu", image_height=32, image_width=128, bev=BEVConfig(size=64),
                                  img_anchors=(1, 4), lidar_anchors=(2, 2), signal_view_height=32)
    assert ModelConfig.from_dict(cfg.to_dict()) == cfg
    model = build_model(cfg).eval()
    with torch.no_grad():
        out = model(torch.zeros(2, 3, cfg.input_height, 128), torch.zeros(2, 3, 64, 64))
    assert out["logits"]["red_light"].shape == (2, 2)


def test_pose_scores_expose_a_lateral_head_that_predicts_zero():
    """The main perception run's lateral MAE looked fine (most frames centred) while its head ignored the
    offset; the by-size rows show it: slope ~0 and an error as large as the offset where it is large."""
    from data_engine.affordances import AFFORDANCE_INDEX
    from perception.breakdown import breakdown_markdown, pose_scores

    rng = np.random.default_rng(0)
    true = np.zeros((400, 9))
    true[:, AFFORDANCE_INDEX["lateral_distance"]] = np.concatenate([rng.uniform(-0.1, 0.1, 300),
                                                                    rng.uniform(0.5, 0.9, 100)])
    true[:, AFFORDANCE_INDEX["relative_angle"]] = rng.uniform(-0.2, 0.2, 400)
    pred = true.copy()
    pred[:, AFFORDANCE_INDEX["lateral_distance"]] = rng.normal(0.0, 0.02, 400)  # ignores the offset
    rows = {r["group"]: r for r in pose_scores(true, pred)["lateral_distance"]}
    assert rows["all"]["n"] == 400 and rows["0–0.2"]["n"] == 300 and rows["0.5–1"]["n"] == 100
    assert rows["0.5–1"]["mae"] > 0.45 and rows["0.5–1"]["bias_outward"] < -0.45
    assert abs(rows["all"]["slope"]) < 0.1
    angle = {r["group"]: r for r in pose_scores(true, pred)["relative_angle"]}
    assert angle["all"]["mae"] == 0.0 and abs(angle["all"]["slope"] - 1.0) < 1e-9  # a perfect head: slope 1
    text = "\n".join(breakdown_markdown({"by_pose": pose_scores(true, pred)}))
    assert "`lateral_distance` by its true size (m)" in text
    table = [line for line in text.splitlines() if line.startswith("| 0.5–1 |")]
    assert table and table[0].count("|") == 8  # 7 columns: no stray pipes in the cells


def test_signal_branch_feeds_the_red_light_head_from_the_strip_alone():
    """ModelConfig.signal_branch: a small CNN on the signal view strip whose pooled features reach the red-light
    head only; it needs the strip, and configs without the field (older checkpoints) read as off."""
    from perception.models import build_model

    with pytest.raises(ValueError, match="signal_branch needs the signal view"):
        ModelConfig.from_preset("cpu", signal_branch=32)
    with pytest.raises(ValueError, match="multiple of 4"):
        ModelConfig.from_preset("cpu", signal_view_height=32, signal_branch=6)
    cfg = ModelConfig.from_preset("cpu", image_height=32, image_width=128, bev=BEVConfig(size=64),
                                  img_anchors=(1, 4), lidar_anchors=(2, 2), signal_view_height=32, signal_branch=16)
    assert ModelConfig.from_dict(cfg.to_dict()) == cfg
    old = {k: v for k, v in cfg.to_dict().items() if k != "signal_branch"}
    assert ModelConfig.from_dict(old).signal_branch == 0
    torch.manual_seed(0)
    model = build_model(cfg).train()
    image = torch.randn(2, 3, cfg.input_height, 128, requires_grad=True)
    out = model(image, torch.zeros(2, 3, 64, 64))
    assert out["logits"]["red_light"].shape == (2, 2)
    # The branch's gradient comes from the red-light head alone ...
    out["logits"]["stop_sign"].sum().backward(retain_graph=True)
    assert all(p.grad is None or not p.grad.any() for p in model.signal.parameters())
    model.zero_grad()
    out["logits"]["red_light"].sum().backward()
    assert any(p.grad is not None and p.grad.any() for p in model.signal.parameters())
    # ... and what it sees is the strip: the rows under the composite.
    seen = []
    model.signal.register_forward_hook(lambda module, inputs, output: seen.append(inputs[0]))
    model.eval()
    with torch.no_grad():
        model(image, torch.zeros(2, 3, 64, 64))
    assert torch.equal(seen[0], image[:, :, 32:])


def test_lane_change_rows_split_the_blend_frames_from_the_rest():
    """A head that follows the lane markings, not the route: inside the blends it reads the offset to the nearer
    lane centre, elsewhere it is exact; the blend rows show it and the others do not."""
    from data_engine.affordances import AFFORDANCE_INDEX
    from perception.breakdown import LANE_CHANGE_GROUPS, breakdown_markdown, compute_breakdown

    rng = np.random.default_rng(1)
    n = 200
    lane_change = np.zeros(n, dtype=bool)
    lane_change[:40] = True
    true = np.zeros((n, 9))
    true[:, AFFORDANCE_INDEX["lateral_distance"]] = rng.uniform(-0.2, 0.2, n)
    for name in ("vehicle_distance", "traffic_light_distance", "stop_sign_distance", "pedestrian_distance"):
        true[:, AFFORDANCE_INDEX[name]] = 30.0
    pred = true.copy()
    pred[:40, AFFORDANCE_INDEX["lateral_distance"]] += 1.75  # half a lane off inside the blends
    frames = {"town": np.array(["town03"] * n), "lane_change": lane_change}
    out = compute_breakdown(frames, true, pred)
    inside, elsewhere = out["by_lane_change"]["lateral_distance"]
    assert (inside["group"], elsewhere["group"]) == LANE_CHANGE_GROUPS
    assert inside["n"] == 40 and elsewhere["n"] == 160
    assert inside["mae"] == pytest.approx(1.75) and elsewhere["mae"] == 0.0
    assert "by_lane_change" not in compute_breakdown({"town": frames["town"]}, true, pred)  # old data: no rows
    text = "\n".join(breakdown_markdown(out))
    assert "### Lane pose inside the route's lane-change blends" in text
    row = next(line for line in text.splitlines() if line.startswith("| `lateral_distance` | inside"))
    assert row.count("|") == 9 and "| 40 | 1.75 |" in row


def test_distance_detection_separates_a_missed_lead_from_a_ranging_error():
    """A head that ranges leads within 10 m exactly, reads every lead beyond as absent (29 m) and puts 2 of 4
    empty frames at 20 m: the MAE of the 10-15 m bin is the miss, the ranged MAE of the near bins is 0, and the
    "none" group's read-as-absent share is 50 % (50 % phantoms)."""
    from perception.breakdown import breakdown_markdown, compute_breakdown, distance_detection

    k = AFFORDANCE_INDEX["vehicle_distance"]
    true = np.full((10, len(AFFORDANCE_NAMES)), 30.0)
    true[:, [AFFORDANCE_INDEX[n] for n in ("lateral_distance", "relative_angle", "red_light", "stop_sign",
                                           "hazard_stop")]] = 0.0
    pred = true.copy()
    true[:6, k] = [3.0, 4.0, 7.0, 12.0, 13.0, 14.0]
    pred[:6, k] = [3.0, 4.0, 7.0, 29.0, 29.0, 31.0]  # unclipped overshoot beyond D still reads as absent
    pred[6:8, k] = 20.0
    rows = {r["group"]: r for r in distance_detection(true, pred)["vehicle_distance"]}
    assert rows["0–5"]["n"] == 2 and rows["0–5"]["mae"] == 0.0 and rows["0–5"]["read_absent_pct"] == 0.0
    assert rows["10–15"]["n"] == 3 and rows["10–15"]["read_absent_pct"] == 100.0
    assert rows["10–15"]["mae"] == pytest.approx(((29 - 12) + (29 - 13) + (30 - 14)) / 3)  # clipped to D
    assert np.isnan(rows["10–15"]["mae_ranged"])
    none = rows["= 30 (none within D)"]
    assert none["n"] == 4 and none["read_absent_pct"] == 50.0 and none["median_pred"] == 25.0
    frames = {"town": np.array(["town01"] * 10)}
    text = "\n".join(breakdown_markdown(compute_breakdown(frames, true, pred)))
    assert "### Distances: ranged or missed" in text and "| `vehicle_distance` | 10–15 | 3 |" in text
