"""The privileged expert is safe and completes its routes: every label and the driving upper bound rest on it.

Seeded episodes per town and traffic density, noise off, ``replan=False`` (the expert keeps its
route and stops at its end, as on an evaluation route): no collision, no red-light or stop-sign
violation, no off-road / off-lane, the destination reached (route completion ~1), and the
no-progress counter never near the env's 50-step termination (waits at lights, signs, queues and
junctions are stopping constraints, so they do not count). Background traffic's own rule keeping
(``red_light_crossings``, ``bg_collision_count``) is tested in ``sim/test_world_traffic.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from data_engine.expert import ExpertConfig, ExpertDriver
from data_engine.sim.planner import Route
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.world import EventKind, World, WorldConfig

EPISODES = 2
MAX_CONTROL_STEPS = 1500  # 150 s: a 250 m route with two red lights (~45 s each) and a queue fits
ROUTE_LENGTH = (120.0, 260.0)
NO_PROGRESS_LIMIT = 50  # the env's termination threshold (control steps)


def _short_route(expert: ExpertDriver) -> Route:
    """The expert's own scenario mix (stop signs / lights forced with its probabilities), short routes."""
    for _ in range(200):
        route = expert.plan_route()
        if ROUTE_LENGTH[0] <= route.length <= ROUTE_LENGTH[1]:
            return route
    raise AssertionError("no route of the requested length")


def _drive(town: str, vehicles: int, episode: int) -> dict:
    world = World.from_config(WorldConfig(town=town, traffic=TrafficConfig(num_vehicles=vehicles),
                                          pedestrian_crossings_per_minute=2.0))
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, replan=False, replan_min_length=ROUTE_LENGTH[0]))
    seed = 7919 * vehicles + episode
    expert.reset(np.random.default_rng(seed))
    world.reset(seed, route=_short_route(expert))
    assert world.no_progress_steps == 0  # switches the counter on
    events: list = []
    max_no_progress = 0
    steps = 0
    while steps < MAX_CONTROL_STEPS and not world.destination_reached:
        control = expert.act(1.0 / world.config.control_hz)[1]
        for _ in range(world.config.control_interval):
            events.extend(world.step(control).events)
        max_no_progress = max(max_no_progress, world.no_progress_steps)
        steps += 1
    return {"world": world, "events": events, "max_no_progress": max_no_progress, "steps": steps}


def _check(town: str, vehicles: int) -> None:
    for episode in range(EPISODES):
        run = _drive(town, vehicles, episode)
        world = run["world"]
        where = f"{town} {vehicles} vehicles episode {episode} (route {world.route.length:.0f} m, {run['steps']} steps)"
        bad = [e.as_dict() for e in run["events"] if e.kind != EventKind.DESTINATION]
        assert bad == [], f"{where}: {bad}"
        assert world.destination_reached, f"{where}: completion {world.route_completion:.3f}"
        assert world.route_completion > 0.97, where
        assert [e.kind for e in run["events"]].count(EventKind.DESTINATION) == 1
        assert run["max_no_progress"] < NO_PROGRESS_LIMIT, f"{where}: {run['max_no_progress']} steps without progress"
        # Progress is what was driven: the odometer covers at least the route completed.
        assert world.odometer >= 0.95 * world.route_progress, where


def test_expert_is_safe_and_completes_routes_procedural():
    _check("procedural", 20)


@pytest.mark.slow
@pytest.mark.parametrize(("town", "vehicles"), [("procedural", 60), ("town01", 20), ("town01", 40), ("town01", 60),
                                                 ("town02", 20), ("town02", 40), ("town02", 60), ("town03", 20),
                                                 ("town03", 40), ("town03", 60)])
def test_expert_is_safe_and_completes_routes(town: str, vehicles: int):
    _check(town, vehicles)


def test_expert_does_not_turn_into_a_junction_it_can_no_longer_yield_at():
    """town03, 60 vehicles, the env's seed 3: at 11.8 m/s 7 m before a permissive left turn the expert
    saw the oncoming car's fresh grant too late (12 m yield range, 6 m claim range), braked into the
    junction and was hit at 7.8 m/s (control step 794). Now it yields from its braking distance + 4 m
    and claims its movement once it cannot stop (tests in sim/test_world_redteam.py)."""
    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=60)))
    world.reset(3)
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, replan=False))
    expert.reset(np.random.default_rng([3, 0xE4]))  # as policy.agents.ExpertAgent seeds it
    collisions = []
    for _ in range(900):
        control = expert.act(1.0 / world.config.control_hz)[1]
        for _ in range(world.config.control_interval):
            collisions += [e.as_dict() for e in world.step(control).events if e.kind.startswith("collision")]
    assert collisions == []
    assert world.route_progress > 300.0
    assert world.bg_collision_count == 0


def _lateral_run(offset_rate: float, seed: int = 1, steps: int = 1500) -> tuple[np.ndarray, list, ExpertDriver]:
    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=20)))
    expert = ExpertDriver(world, ExpertConfig(offset_rate=offset_rate))
    expert.reset(np.random.default_rng(seed))
    world.reset(seed, route=expert.plan_route())
    lateral, events, fits = [], [], []
    for _ in range(steps):
        executed = expert.act(1.0 / world.config.control_hz)[1]
        for _ in range(world.config.control_interval):
            events += [e.as_dict() for e in world.step(executed).events if e.kind != EventKind.DESTINATION]
        lane = world.network.lanes[int(world.extended_route.lane[world.track_index])]
        fits.append(abs(expert.lane_offset) <= (lane.width - world.ego.cfg.width) / 2.0)
        lateral.append(world.affordances().lateral_distance)
    assert all(fits), "the tracked offset left the room the lane has beside the car"
    return np.abs(np.array(lateral)), events, expert


def test_lane_offset_excursions_widen_the_lateral_label_without_events():
    """The main perception run's lateral head learned "about 0" because the expert drives centred; the
    excursions drive held offsets of up to ~0.7 m inside the lane, so the label spreads, and still no
    off-lane / off-road / collision / rule event fires."""
    centred, events_centred, _ = _lateral_run(0.0)
    wide, events, expert = _lateral_run(0.4)
    assert events_centred == [] and events == [], events or events_centred
    assert expert.offset_events >= 5
    assert np.median(wide) > 2 * np.median(centred)
    assert (wide > 0.3).mean() > max(0.2, 2 * (centred > 0.3).mean())  # seed 1: 35 % vs 13 % of the steps


def test_lane_offset_config_is_validated_and_off_by_default():
    assert ExpertConfig().offset_rate == 0.0
    with pytest.raises(ValueError, match="offset_range"):
        ExpertConfig(offset_range=(1.0, 0.5))
    with pytest.raises(ValueError, match="offset_slew"):
        ExpertConfig(offset_slew=0.0)


def _green_still_steps(delay: tuple[float, float], seed: int = 3, steps: int = 1200) -> tuple[int, int, ExpertDriver]:
    """(control steps standing at a green light, steps standing at a red one) of an expert on light routes."""
    world = World.from_config(WorldConfig(town="town01", traffic=TrafficConfig(num_vehicles=0)))
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, via_stop_sign_probability=0.0,
                                              via_traffic_light_probability=1.0, green_start_delay=delay))
    expert.reset(np.random.default_rng(seed))
    world.reset(seed, route=expert.plan_route())
    green_still = red_still = 0
    max_no_progress = 0
    for _ in range(steps):
        control = expert.act(1.0 / world.config.control_hz)[1]
        for _ in range(world.config.control_interval):
            world.step(control)
        aff = world.affordances()
        if world.ego.speed < 0.1 and aff.traffic_light_distance < 10.0:
            green_still += int(not aff.red_light)
            red_still += int(aff.red_light)
        max_no_progress = max(max_no_progress, world.no_progress_steps)
    assert max_no_progress < NO_PROGRESS_LIMIT, f"{max_no_progress} steps without progress"
    return green_still, red_still, expert


def test_green_start_delay_puts_frames_of_a_car_standing_at_a_green_light_into_the_data():
    """Without a reaction time, a car standing at a light is (almost) always at a red one; the perception learned
    that shortcut. With it, every wait that ends at a green light adds ~delay x 10 standing green frames."""
    green_off, red_off, expert_off = _green_still_steps((0.0, 0.0))
    green_on, red_on, expert_on = _green_still_steps((2.0, 2.0))
    assert red_off > 50 and red_on > 50, "no red-light wait in the run: pick another seed"
    assert expert_off.green_waits == 0
    assert expert_on.green_waits >= 1
    assert green_off <= 3 * max(expert_on.green_waits, 1)  # the start-up steps only
    assert green_on >= green_off + 15 * expert_on.green_waits
    with pytest.raises(ValueError, match="green_start_delay"):
        ExpertConfig(green_start_delay=(2.0, 1.0))
    with pytest.raises(ValueError, match="green_start_delay"):
        ExpertConfig(green_start_delay=(0.0, 6.0))


def _lateral_in_junctions(rate: float, seed: int = 5, steps: int = 1500) -> tuple[np.ndarray, list, ExpertDriver]:
    world = World.from_config(WorldConfig(town="town01", traffic=TrafficConfig(num_vehicles=0)))
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, junction_noise_rate=rate))
    expert.reset(np.random.default_rng(seed))
    world.reset(seed, route=expert.plan_route())
    lateral, events = [], []
    for _ in range(steps):
        control = expert.act(1.0 / world.config.control_hz)[1]
        for _ in range(world.config.control_interval):
            events.extend(e for e in world.step(control).events if e.kind != EventKind.DESTINATION)
        aff = world.affordances()
        if aff.in_junction:
            lateral.append(abs(aff.lateral_distance))
    return np.array(lateral), events, expert


def test_junction_noise_perturbs_the_steering_inside_junctions_without_events():
    """Ordinary perturbations never start near a junction; the rule agent on predicted observations left its lane
    in turns, so ``junction_noise_rate`` adds steering-only perturbations on connectors (offsets there)."""
    clean, events_clean, expert_clean = _lateral_in_junctions(0.0)
    noisy, events, expert = _lateral_in_junctions(1.0)
    assert expert_clean.junction_noise_events == 0 and expert.junction_noise_events >= 5
    assert events_clean == [] and events == [], events or events_clean
    assert len(clean) > 50 and len(noisy) > 50
    assert np.quantile(noisy, 0.99) > np.quantile(clean, 0.99) + 0.1  # seed 5: 0.69 m vs 0.50 m
    with pytest.raises(ValueError, match="junction_noise_rate"):
        ExpertConfig(junction_noise_rate=-1.0)


def _junction_states(probability: float, seed: int = 5, steps: int = 1500):
    world = World.from_config(WorldConfig(town="town01", traffic=TrafficConfig(num_vehicles=0)))
    expert = ExpertDriver(world, ExpertConfig(noise_rate=0.0, late_turn_probability=probability))
    expert.reset(np.random.default_rng(seed))
    world.reset(seed, route=expert.plan_route())
    states, events, labels_vs_executed = [], [], []
    for _ in range(steps):
        clean, executed = expert.act(1.0 / world.config.control_hz)
        labels_vs_executed.append((clean.steer, executed.steer))
        for _ in range(world.config.control_interval):
            events.extend(e for e in world.step(executed).events if e.kind != EventKind.DESTINATION)
        aff = world.affordances()
        if aff.in_junction:
            states.append((abs(aff.lateral_distance), abs(aff.relative_angle)))
    return np.array(states), events, expert, labels_vs_executed


def test_late_turn_in_drives_turns_wide_and_recovers_without_events():
    """``late_turn_probability``: after entering a turning connector the executed steering is held at 0 for
    ``late_turn_hold`` s, so the data shows a car that turns in late (wide, with a heading error), as the rule
    agent on predicted observations did; the expert recovers and the action label stays the expert's own."""
    clean, events_clean, expert_clean, _ = _junction_states(0.0)
    late, events, expert, actions = _junction_states(1.0)
    assert expert_clean.late_turns == 0 and expert.late_turns >= 3
    assert events_clean == [] and events == [], events or events_clean
    assert np.quantile(late[:, 0], 0.99) > np.quantile(clean[:, 0], 0.99) + 0.3  # wide (seed 5: 0.86 vs 0.49 m)
    assert late[:, 1].max() > clean[:, 1].max() + 0.03  # with a heading error (0.38 vs 0.32 rad)
    held = [(label, executed) for label, executed in actions if executed == 0.0 and abs(label) > 0.05]
    assert held  # the label is the expert's steering while the executed one is held
    with pytest.raises(ValueError, match="late_turn_probability"):
        ExpertConfig(late_turn_probability=1.5)
    with pytest.raises(ValueError, match="late_turn_hold"):
        ExpertConfig(late_turn_hold=(0.0, 1.0))
