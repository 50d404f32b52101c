"""Each reward term on hand-built states, against values worked out by hand from the paper's formulas."""

from __future__ import annotations

import math

import pytest

from policy.reward import (
    TERM_NAMES,
    RewardConfig,
    RewardInputs,
    StopBonusLedger,
    compute_reward,
    desired_speed,
    event_reward,
    full_stop,
    is_free,
    lane_reward,
    progress_reward,
    rule_reward,
    smooth_reward,
    speed_reward,
    waypoint_increment,
)

CFG = RewardConfig()


def test_paper_coefficients_are_the_defaults() -> None:
    assert (CFG.w_l1, CFG.w_l2, CFG.w_s1, CFG.w_s2, CFG.w_sm1, CFG.w_sm2, CFG.w_pr1, CFG.w_r1, CFG.w_r2) == (
        1.0, 0.2, 0.65, -0.7, -0.7, -0.5, 0.4, -1.8, 1.5)
    table = {"red_light_violation": -100, "stop_sign_violation": -100, "collision_vehicle": -100,
             "collision_pedestrian": -100, "collision_other": -50, "off_lane": -50, "off_road": -50,
             "no_progress": -50, "destination_reached": 100}
    for reason, value in table.items():
        assert CFG.event_value(reason) == value
    assert CFG.event_value("time_cap") == 0.0


def test_config_validation_and_round_trip() -> None:
    with pytest.raises(ValueError, match="shaping"):
        RewardConfig(shaping="medium")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="d_stop"):
        RewardConfig(d_stop=0.0)
    with pytest.raises(ValueError, match="unknown"):
        RewardConfig.from_dict({"w_l1": 1.0, "bogus": 2})
    cfg = RewardConfig(shaping="sparse", w_pr1=0.3)
    assert RewardConfig.from_dict(cfg.to_dict()) == cfg


def test_lane_term() -> None:
    assert lane_reward(CFG, 0.0, 0.0) == pytest.approx(1.2)
    assert lane_reward(CFG, 0.4, -0.2) == pytest.approx(math.exp(-1.0) + 0.2 / 1.6)
    # Symmetric in the signs, decreasing in the magnitudes.
    assert lane_reward(CFG, -0.4, 0.2) == pytest.approx(lane_reward(CFG, 0.4, -0.2))
    assert lane_reward(CFG, 1.0, 0.0) < lane_reward(CFG, 0.5, 0.0)


def test_speed_term_tracking_and_overspeed() -> None:
    assert speed_reward(CFG, 10.0, 10.0, 13.89) == pytest.approx(0.65)
    assert speed_reward(CFG, 5.0, 10.0, 10.0) == pytest.approx(0.65 * 0.5)
    assert speed_reward(CFG, 0.0, 12.0, 10.0) == pytest.approx(0.0)  # tracking error saturates at v_max
    # 15 m/s on a 10 m/s lane (v_des 9): tracking 1 - 6/10, overspeed -0.7 * 5/10.
    assert speed_reward(CFG, 15.0, 9.0, 10.0) == pytest.approx(0.65 * 0.4 - 0.35)


def test_desired_speed_follows_the_stopping_profile() -> None:
    assert desired_speed(CFG, 12.0, None) == 12.0
    assert desired_speed(CFG, 12.0, 100.0) == 12.0
    assert desired_speed(CFG, 12.0, 4.0) == pytest.approx(math.sqrt(2 * 2.0 * 4.0))
    assert desired_speed(CFG, 12.0, 0.0) == 0.0
    assert desired_speed(CFG, 12.0, -1.0) == 0.0


def test_smooth_term() -> None:
    assert smooth_reward(CFG, 0.3, 0.3, 0.1, 0.1) == 0.0
    assert smooth_reward(CFG, 0.5, -0.1, 0.05, 0.15) == pytest.approx(-0.7 * 0.6 - 0.5 * 0.1)
    # The heading change is taken across the +-pi wrap.
    assert smooth_reward(CFG, 0.0, 0.0, math.pi - 0.01, -math.pi + 0.01) == pytest.approx(-0.5 * 0.02)


def test_progress_term_free_and_held() -> None:
    assert waypoint_increment(CFG, 0.8) == pytest.approx(0.8)
    assert waypoint_increment(RewardConfig(waypoint_spacing=2.0), 0.8) == pytest.approx(0.4)
    assert progress_reward(CFG, 0.8, free=True) == pytest.approx(0.32)
    assert progress_reward(CFG, 0.0, free=True) == pytest.approx(-0.4)  # standing on a free road
    assert progress_reward(CFG, 0.01, free=True) == pytest.approx(0.4 * (0.01 - 1.0))  # creeping counts as still
    assert progress_reward(CFG, 0.0, free=False) == 0.0  # held by a constraint: no penalty


def test_a_far_constraint_does_not_excuse_standing() -> None:
    """I_free (red team R1): only a constraint within hold_distance (6 m) holds the car; 18 m before a stop
    sign standing is "not moving" (SAC parked there until the time cap at ~1.4 per step)."""
    assert CFG.hold_distance == 6.0
    assert is_free(CFG, None) and is_free(CFG, 6.01) and is_free(CFG, 18.0)
    assert not is_free(CFG, 6.0) and not is_free(CFG, 4.0) and not is_free(CFG, 0.0)
    for kind in ("stop_sign", "red_light", "vehicle", "junction_yield", "pedestrian"):
        parked = compute_reward(CFG, _inputs(constraint_distance=18.0, constraint_kind=kind, speed=0.0,
                                             progress_delta=0.0))
        assert parked.prog == pytest.approx(-0.4), kind  # was 0.0
        waiting = compute_reward(CFG, _inputs(constraint_distance=4.0, constraint_kind=kind, speed=0.0,
                                              progress_delta=0.0))
        assert waiting.prog == 0.0, kind  # where the expert stands (3-4 m): still held
    assert is_free(RewardConfig(hold_distance=20.0), 18.0) is False


def test_the_hold_window_of_the_inputs_overrides_hold_distance() -> None:
    """The env passes the world's window per constraint (e.g. 15 m), so I_free agrees with the no-progress
    counter: standing 10 m before that constraint is waiting, 18 m is still "not moving"."""
    assert is_free(CFG, 10.0, hold_window=15.0) is False and is_free(CFG, 18.0, hold_window=15.0) is True
    assert is_free(CFG, 10.0, hold_window=None) is True  # the 6 m fallback
    for distance, prog in ((10.0, 0.0), (18.0, -0.4)):
        terms = compute_reward(CFG, _inputs(constraint_distance=distance, constraint_kind="red_light", speed=0.0,
                                            progress_delta=0.0, hold_window=15.0))
        assert terms.prog == pytest.approx(prog), distance


def _rule(kind: str | None, d: float | None, v: float, vmax: float = 10.0, cfg: RewardConfig = CFG,
          used: int = 0, stop_sign: float | None = None) -> float:
    stop = full_stop(cfg, kind, d, stop_sign, v)
    return rule_reward(cfg, kind, d, v, vmax, stop, used)


def test_rule_term_penalises_late_braking_and_rewards_the_stop() -> None:
    assert _rule(None, None, 8.0) == 0.0
    assert _rule("red_light", 20.0, 8.0) == 0.0  # beyond D_stop
    assert _rule("red_light", 7.5, 8.0) == pytest.approx(-1.8 * 0.5 * 0.8)
    # Standing 1 m before the line: no speed penalty, full bonus.
    assert _rule("red_light", 1.0, 0.0) == pytest.approx(1.5)
    assert _rule("pedestrian", 1.0, 0.0) == pytest.approx(1.5)
    # Rolling at 0.5 m/s inside the stop zone: penalty + half the bonus.
    expected = -1.8 * (1 - 1.0 / 15.0) * 0.05 + 1.5 * 0.5
    assert _rule("red_light", 1.0, 0.5) == pytest.approx(expected)
    assert _rule("red_light", 3.0, 0.0) == 0.0  # stopped, but outside the 2 m zone
    assert _rule("red_light", 7.5, 8.0, cfg=RewardConfig(shaping="sparse")) == 0.0


def test_rule_term_only_for_the_papers_rules() -> None:
    """A queue (VEHICLE) or a junction yield holds the car but is no rule: no bonus, no penalty (red team)."""
    for kind in ("vehicle", "junction_yield"):
        assert _rule(kind, 1.0, 0.0) == 0.0  # was the full bonus, 1.5 per step
        assert _rule(kind, 5.0, 8.0) == 0.0
    held = compute_reward(CFG, _inputs(constraint_distance=1.0, constraint_kind="vehicle", speed=0.0,
                                       progress_delta=0.0))
    assert held.rule == 0.0 and held.prog == 0.0  # still held: I_free = 0, no "not moving" penalty
    assert held.speed == pytest.approx(0.65 * (1 - 2.0 / 13.89))  # v_des still capped by sqrt(2 a d)
    with pytest.raises(ValueError, match="constraint_kind"):
        _inputs(constraint_distance=1.0)


def test_full_stop_bonus_is_budgeted_per_stop() -> None:
    assert CFG.stop_bonus_steps == 10
    assert _rule("red_light", 1.0, 0.0, used=9) == pytest.approx(1.5)
    assert _rule("red_light", 1.0, 0.0, used=10) == 0.0
    assert _rule("red_light", 7.5, 8.0, used=10) == pytest.approx(-1.8 * 0.5 * 0.8)  # the penalty has no budget
    with pytest.raises(ValueError, match="stop_bonus_steps"):
        RewardConfig(stop_bonus_steps=-1)
    ledger = StopBonusLedger(match_distance=2.0)
    # Standing at a line 1.5 m ahead (stand point = progress + distance = 101.5).
    for _ in range(12):
        ledger.charge("red_light", 101.5, 100.0)
    assert ledger.used("red_light", 101.5, 100.0) == 12
    # Creeping 0.6 m closer, or pulsing: the same line, the same stop.
    assert ledger.used("red_light", 101.5, 100.6) == 12
    assert ledger.used("pedestrian", 101.0, 100.6) == 0  # another kind is another stop
    assert ledger.used("red_light", 140.0, 100.6) == 0  # another place is another stop
    # Driven on more than 2 m since the last paid step: the stop is forgotten.
    assert ledger.used("red_light", 101.5, 102.6) == 0
    ledger.charge("red_light", 101.5, 100.0)
    ledger.clear()
    assert ledger.used("red_light", 101.5, 100.0) == 0


def test_event_term() -> None:
    assert event_reward(CFG, None, 0) == 0.0
    assert event_reward(CFG, "collision_pedestrian", 0) == -100.0
    assert event_reward(CFG, "no_progress", 0) == -50.0
    assert event_reward(CFG, None, 1) == 100.0
    assert event_reward(CFG, "off_road", 1) == 50.0
    assert event_reward(CFG, "time_cap", 0) == 0.0


def _inputs(**overrides: object) -> RewardInputs:
    base = dict(lateral_distance=0.2, relative_angle=0.05, prev_relative_angle=0.0, speed=9.0, free_speed=12.0,
                speed_limit=13.89, steer=0.1, prev_steer=0.0, progress_delta=0.9, constraint_distance=None)
    return RewardInputs(**(base | overrides))  # type: ignore[arg-type]


def test_compute_reward_sums_the_terms() -> None:
    terms = compute_reward(CFG, _inputs())
    assert tuple(terms.as_dict()) == TERM_NAMES
    assert terms.lane == pytest.approx(math.exp(-0.5) + 0.2 / 1.15)
    assert terms.speed == pytest.approx(0.65 * (1 - 3.0 / 13.89))
    assert terms.smooth == pytest.approx(-0.07 - 0.025)
    assert terms.prog == pytest.approx(0.36)
    assert terms.rule == 0.0 and terms.event == 0.0
    assert terms.total == pytest.approx(sum(terms.as_dict().values()))


def test_compute_reward_near_a_red_light() -> None:
    x = _inputs(constraint_distance=4.0, constraint_kind="red_light", speed=6.0, progress_delta=0.6)
    dense = compute_reward(CFG, x)
    v_des = math.sqrt(16.0)
    assert dense.speed == pytest.approx(0.65 * (1 - 2.0 / 13.89))
    assert dense.rule == pytest.approx(-1.8 * (1 - 4.0 / 15.0) * 6.0 / 13.89)
    assert v_des == 4.0
    sparse = compute_reward(RewardConfig(shaping="sparse"), x)
    assert sparse.rule == 0.0
    assert sparse.total == pytest.approx(dense.total - dense.rule)
    # Held at the light, nothing moving: no "not moving" penalty.
    held = compute_reward(CFG, _inputs(constraint_distance=1.0, constraint_kind="red_light", speed=0.0,
                                       progress_delta=0.0))
    assert held.prog == 0.0 and held.rule == pytest.approx(1.5)
    assert held.speed == pytest.approx(0.65 * (1 - math.sqrt(4.0) / 13.89))
