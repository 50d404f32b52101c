"""Traffic-light controller following the net's ``tlLogic`` phases, with seeded phase offsets."""

from __future__ import annotations

import numpy as np

from data_engine.sim.road_network import SIGNAL_CODES, RoadNetwork, Signal


class SignalController:
    """Keeps one signal code per lane (only connectors with a light are ever not NONE).

    Phases only change every few seconds, so the per-step cost is one comparison; the
    per-connector state array is rewritten only when some light switches phase.
    """

    def __init__(self, network: RoadNetwork) -> None:
        self.network = network
        self.tl_ids = sorted(network.traffic_lights)
        self.programs = [network.traffic_lights[t] for t in self.tl_ids]
        self.state = np.zeros(len(network.lanes), dtype=np.int8)
        # Connectors grouped per light: (lane indices, link indices).
        self._links: list[tuple[np.ndarray, np.ndarray]] = []
        for tl_id in self.tl_ids:
            conns = [lane for lane in network.lanes if lane.is_connector and lane.tl_id == tl_id]
            self._links.append((np.array([c.index for c in conns], dtype=np.int64),
                                np.array([c.link_index for c in conns], dtype=np.int64)))
        # Phase state strings as code arrays, per light.
        self._codes = [[np.array([int(SIGNAL_CODES.get(ch, Signal.RED)) for ch in state], dtype=np.int8)
                        for _, state in prog.phases] for prog in self.programs]
        self._durations = [np.array([d for d, _ in prog.phases], dtype=np.float64) for prog in self.programs]
        self._lane_light = {int(lane): (i, int(link)) for i, (lanes, links) in enumerate(self._links)
                            for lane, link in zip(lanes, links, strict=True)}
        self.offsets = np.zeros(len(self.programs))
        self.phase = np.zeros(len(self.programs), dtype=np.int64)
        self.next_switch = np.zeros(len(self.programs))
        self.time = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        self.offsets = np.array([rng.uniform(0.0, prog.cycle) for prog in self.programs])
        self.time = 0.0
        for i in range(len(self.programs)):
            self._set_from_time(i, 0.0)

    def _set_from_time(self, i: int, t: float) -> None:
        durations = self._durations[i]
        cycle = durations.sum()
        local = (t + self.offsets[i]) % cycle
        ends = np.cumsum(durations)
        phase = int(np.searchsorted(ends, local, side="right"))
        phase = min(phase, len(durations) - 1)
        self.phase[i] = phase
        self.next_switch[i] = t + (ends[phase] - local)
        lanes, links = self._links[i]
        if len(lanes):
            self.state[lanes] = self._codes[i][phase][links]

    def time_to_red(self, lane: int) -> float:
        """Seconds from now until connector ``lane`` shows red (0 if it does; inf without a light or
        if its program never shows it red)."""
        found = self._lane_light.get(lane)
        if found is None:
            return np.inf
        i, link = found
        codes, durations = self._codes[i], self._durations[i]
        phase = int(self.phase[i])
        if codes[phase][link] == Signal.RED:
            return 0.0
        wait = float(self.next_switch[i] - self.time)
        for k in range(1, len(durations)):
            p = (phase + k) % len(durations)
            if codes[p][link] == Signal.RED:
                return max(wait, 0.0)
            wait += float(durations[p])
        return np.inf

    def step(self, t: float) -> bool:
        """Advance to sim time ``t``; returns True when some light changed."""
        self.time = t
        if t + 1e-9 < self.next_switch.min(initial=np.inf):
            return False
        for i in np.nonzero(t + 1e-9 >= self.next_switch)[0]:
            self._set_from_time(int(i), t)
        return True

    def set_phase(self, tl_id: str, phase: int, t: float | None = None) -> None:
        """Force a light into a phase now (constructed test scenes)."""
        i = self.tl_ids.index(tl_id)
        t = self.time if t is None else t
        durations = self._durations[i]
        start = float(np.cumsum(durations)[phase] - durations[phase])
        self.offsets[i] = (start - t) % durations.sum()
        self._set_from_time(i, t)

    def light_states(self) -> dict[str, str]:
        """Current state string per light (for rendering signal heads)."""
        return {tl_id: self.programs[i].phases[int(self.phase[i])][1] for i, tl_id in enumerate(self.tl_ids)}
