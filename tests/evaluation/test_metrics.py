import math

import pytest

from evaluation import metrics as M


def ep(town="t", density=20, repeat=0, termination="route_completed", distance=100.0, rc=1.0, speed=20.0,
       cs=0.0, **counts):
    rec = {"town": town, "density": density, "repeat": repeat, "termination": termination, "distance_m": distance,
           "route_completion": rc, "avg_speed_kmh": speed, "collision_speed_kmh": cs}
    for k in M.INFRACTION_KINDS:
        rec[f"n_{k}"] = counts.get(k, 0)
    return rec


# One repeat of four routes, computed by hand below.
REPEAT = [
    ep(distance=200.0, rc=1.0, speed=30.0),
    ep(termination="collision_vehicle", distance=50.0, rc=0.25, speed=18.0, cs=21.6, collision_vehicle=1),
    ep(termination="red_light_violation", distance=150.0, rc=0.5, speed=24.0, red_light_violation=1),
    ep(termination="collision_pedestrian", distance=100.0, rc=0.4, speed=12.0, cs=10.8, collision_pedestrian=1),
]


def test_table_metrics_of_one_repeat_match_hand_computation():
    m = M.repeat_metrics(REPEAT)
    assert m["AS"] == pytest.approx((30 + 18 + 24 + 12) / 4)
    assert m["RC"] == pytest.approx((1.0 + 0.25 + 0.5 + 0.4) / 4)
    assert m["TD"] == pytest.approx(500.0)  # summed, not averaged
    assert m["CR"] == pytest.approx(0.5)
    assert m["CS"] == pytest.approx((21.6 + 10.8) / 2)  # over collision episodes only
    assert m["CS0"] == pytest.approx((21.6 + 10.8) / 4)  # VLM-RL: zeros for collision-free episodes
    assert m["violations"] == 3
    assert m["DPV"] == pytest.approx(500.0 / 3)
    assert m["per_km.collision_vehicle"] == pytest.approx(1 / 0.5)
    assert m["per_km.red_light_violation"] == pytest.approx(2.0)
    assert m["per_km.stop_sign_violation"] == 0.0
    # Leaderboard: 1.0, 0.25 x 0.6, 0.5 x 0.7, 0.4 x 0.5
    assert m["DS"] == pytest.approx((1.0 + 0.15 + 0.35 + 0.2) / 4)


def test_zero_violations_and_no_collisions():
    clean = [ep(distance=300.0), ep(distance=100.0, rc=0.5, termination="time_cap")]
    m = M.repeat_metrics(clean)
    assert m["DPV"] == 400.0  # TD / 1: the stated rule for zero violations
    assert m["CS"] == 0.0 and m["CS0"] == 0.0 and m["CR"] == 0.0
    assert m["DS"] == pytest.approx(0.75)


def test_off_road_and_stop_count_as_violations_and_rc_is_clipped():
    rec = ep(termination="off_road", distance=80.0, rc=1.3, off_road=1, stop_sign_violation=2)
    assert M.violation_count(rec) == 3
    assert M.route_completion([rec]) == 1.0
    assert M.driving_score(rec) == pytest.approx(0.8 ** 2)


def test_aggregate_uses_sample_std_over_repeats_like_the_paper():
    # Roach, Town01, 60 vehicles: CS 8.10 +- 14.03 = one repeat with a 24.3 km/h collision, two without.
    recs = []
    for rep in range(3):
        for k in range(10):
            hit = rep == 0 and k == 0
            recs.append(ep(town="town01", density=60, repeat=rep, distance=100.0 + rep,
                           termination="collision_vehicle" if hit else "route_completed", cs=24.3 if hit else 0.0,
                           collision_vehicle=int(hit)))
    cell = M.aggregate(recs)["town01"]["60"]
    assert cell["CS"]["mean"] == pytest.approx(8.10)
    assert cell["CS"]["std"] == pytest.approx(14.03, abs=0.01)
    assert cell["CR"]["mean"] == pytest.approx(0.1 / 3)
    assert cell["CR"]["std"] == pytest.approx(0.0577, abs=1e-4)
    assert cell["TD"]["mean"] == pytest.approx(1010.0)  # 10 routes x 101 m
    assert cell["TD"]["std"] == pytest.approx(10.0)  # 1000, 1010, 1020
    assert cell["repeats"] == 3 and cell["zero_violation_repeats"] == 2
    assert cell["DPV"]["mean"] == pytest.approx((1000.0 + 1010.0 + 1020.0) / 3)


def test_aggregate_groups_towns_and_densities_and_single_repeat_std_is_zero():
    recs = [ep(town="a", density=20), ep(town="a", density=40, speed=10.0), ep(town="b", density=20)]
    agg = M.aggregate(recs)
    assert set(agg) == {"a", "b"} and set(agg["a"]) == {"20", "40"}
    assert agg["a"]["40"]["AS"] == {"mean": 10.0, "std": 0.0}
    for name in M.TABLE_METRICS:
        assert set(agg["b"]["20"][name]) == {"mean", "std"}


def test_per_km_is_nan_without_distance_and_empty_repeat_is_refused():
    assert math.isnan(M.infractions_per_km([ep(distance=0.0)])["off_road"])
    with pytest.raises(ValueError):
        M.repeat_metrics([])
