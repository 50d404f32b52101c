"""Seeded procedural towns: a grid of blocks with signalized, stop-controlled and bend junctions.

CARLA towns (via SUMO) give a handful of fixed layouts; training and evaluation also need
many unseen ones. :func:`generate_town` builds the same :class:`RoadNetwork` model the SUMO
loader builds (driving lanes, one connector lane per movement through a junction, SUMO
style traffic-light programs and stop-sign flags), so everything downstream (routing,
signals, reservations, stop signs) works on generated towns unchanged.

Conventions follow SUMO: x east, y north, traffic drives on the right, ``lane_offset`` 0 is
the rightmost (outermost) lane of an edge, and connector directions are ``s`` / ``l`` /
``r`` with left meaning counter-clockwise. Everything random comes from one
``np.random.default_rng(config.seed)`` stream, so a config fully determines its town.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from data_engine.config_io import DictConfig
from data_engine.sim.road_network import (
    Junction,
    Lane,
    LaneKind,
    RoadNetwork,
    TrafficLightProgram,
    link_neighbours,
)

Node = tuple[int, int]  # grid indices (column i along x, row j along y)
Road = tuple[Node, Node]  # undirected segment, endpoints sorted

# Approach compass, clockwise from north: the order in which a junction's connectors (and so
# its link indices) are listed, like SUMO lists incoming edges clockwise.
_COMPASS: tuple[tuple[int, int], ...] = ((0, 1), (1, 0), (0, -1), (-1, 0))  # N, E, S, W
_MOVEMENT_ORDER = ("r", "s", "l")  # per incoming lane: rightmost movement first, like SUMO
TURN_SPEED = 6.0  # m/s through turning connectors
YELLOW_TIME = 3.0
ALL_RED_TIME = 1.0
GREEN_RANGE = (20.0, 30.0)
LANE_SAMPLE_SPACING = 10.0  # straight lanes need few vertices; build() resamples to 1 m
CONNECTOR_SAMPLE_SPACING = 1.0


@dataclass(frozen=True)
class ProceduralTownConfig(DictConfig):
    """Parameters of a generated grid town; validated eagerly so bad configs fail at construction.

    ``blocks_x`` x ``blocks_y`` blocks give ``(blocks_x + 1) x (blocks_y + 1)`` grid nodes.
    Column and row spacings are drawn per column/row from ``block_size_range``.
    ``remove_edges`` interior road segments are removed (when possible without dropping a
    junction below three roads or disconnecting the town) to turn crossroads into T-junctions.
    """

    seed: int = 0
    blocks_x: int = 3
    blocks_y: int = 3
    block_size_range: tuple[float, float] = (60.0, 90.0)
    lanes_per_direction: int = 1
    lane_width: float = 3.5
    speed_limit: float = 13.89
    signalized_fraction: float = 0.5
    junction_radius: float = 10.0
    name: str = "procedural"
    remove_edges: int = 0

    def __post_init__(self) -> None:
        for field_name in ("seed", "blocks_x", "blocks_y", "lanes_per_direction", "remove_edges"):
            value = getattr(self, field_name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer):
                raise ValueError(f"{field_name} must be an integer, got {value!r}")
        if self.seed < 0:
            raise ValueError(f"seed must be >= 0 (numpy seeds are non-negative), got {self.seed}")
        if self.blocks_x < 1:
            raise ValueError(f"blocks_x must be >= 1, got {self.blocks_x}")
        if self.blocks_y < 1:
            raise ValueError(f"blocks_y must be >= 1, got {self.blocks_y}")
        if self.lanes_per_direction not in (1, 2):
            raise ValueError(f"lanes_per_direction must be 1 or 2, got {self.lanes_per_direction}")
        if self.remove_edges < 0:
            raise ValueError(f"remove_edges must be >= 0, got {self.remove_edges}")
        for field_name in ("lane_width", "speed_limit", "junction_radius"):
            value = getattr(self, field_name)
            if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"{field_name} must be a positive finite number, got {value!r}")
        fraction = self.signalized_fraction
        if not isinstance(fraction, int | float) or not 0.0 <= fraction <= 1.0:
            raise ValueError(f"signalized_fraction must be in [0, 1], got {fraction!r}")
        rng_range = self.block_size_range
        if (not isinstance(rng_range, tuple | list) or len(rng_range) != 2
                or not all(isinstance(v, int | float) and math.isfinite(v) for v in rng_range)):
            raise ValueError(f"block_size_range must be a (low, high) pair of finite numbers, got {rng_range!r}")
        low, high = rng_range
        if low <= 0 or high < low:
            raise ValueError(f"block_size_range must satisfy 0 < low <= high, got {rng_range!r}")
        road_half_width = self.lanes_per_direction * self.lane_width
        if self.junction_radius <= road_half_width:
            # Lanes must stop outside the crossing road, or turning paths would start inside it.
            raise ValueError(f"junction_radius ({self.junction_radius}) must exceed lanes_per_direction * "
                             f"lane_width ({road_half_width}) so lanes end outside the crossing road")
        if low <= 2.0 * self.junction_radius:
            raise ValueError(f"block_size_range low ({low}) must exceed 2 * junction_radius "
                             f"({2.0 * self.junction_radius}) so every road keeps a positive lane length")
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")


def generate_town(config: ProceduralTownConfig) -> RoadNetwork:
    """Build (and :meth:`RoadNetwork.build`) a seeded grid town.

    Draw order from the single rng stream: column spacings, row spacings, the removal
    permutation (always drawn, so ``remove_edges`` does not reshuffle the junction controls),
    then per node in row-major order: signal draw, minor-axis draw, two green durations.
    """
    rng = np.random.default_rng(config.seed)
    low, high = (float(v) for v in config.block_size_range)
    xs = np.concatenate([[0.0], np.cumsum(rng.uniform(low, high, size=config.blocks_x))])
    ys = np.concatenate([[0.0], np.cumsum(rng.uniform(low, high, size=config.blocks_y))])
    nodes = [(i, j) for j in range(config.blocks_y + 1) for i in range(config.blocks_x + 1)]
    roads = _choose_roads(config, rng)

    def pos(node: Node) -> np.ndarray:
        return np.array([xs[node[0]], ys[node[1]]], dtype=np.float64)

    lanes: list[Lane] = []
    edge_lanes: dict[tuple[Node, Node], list[int]] = {}  # directed (from, to) -> lane indices by offset
    for a, b in sorted(roads):
        for src, dst in ((a, b), (b, a)):
            edge_lanes[(src, dst)] = _add_edge_lanes(lanes, config, src, dst, pos(src), pos(dst))

    junctions: dict[str, Junction] = {}
    programs: dict[str, TrafficLightProgram] = {}
    for node in nodes:
        controls = (float(rng.random()), int(rng.integers(2)),
                    *(round(float(g), 1) for g in rng.uniform(*GREEN_RANGE, size=2)))
        junction, program = _build_node(lanes, config, node, pos(node), roads, edge_lanes, controls)
        junctions[junction.junction_id] = junction
        if program is not None:
            programs[program.tl_id] = program

    link_neighbours(lanes)
    source = f"procedural:seed={config.seed}"
    return RoadNetwork(config.name, lanes, junctions, programs, source=source).build()


# ---------------------------------------------------------------------- topology
def node_id(node: Node) -> str:
    return f"n{node[0]}_{node[1]}"


def edge_id(src: Node, dst: Node) -> str:
    return f"e_{node_id(src)}_{node_id(dst)}"


def _road(a: Node, b: Node) -> Road:
    return (a, b) if a <= b else (b, a)


def _choose_roads(config: ProceduralTownConfig, rng: np.random.Generator) -> set[Road]:
    """Full grid minus up to ``remove_edges`` seeded interior segments.

    Only segments between two interior nodes are candidates, and one is removed only while
    both its ends keep at least three roads: removals then always create T-junctions (never
    dead ends, which would need U-turns), and the outer ring stays intact. Connectivity is
    still checked explicitly so the guarantee does not hinge on that argument.
    """
    bx, by = config.blocks_x, config.blocks_y
    roads: set[Road] = set()
    for j in range(by + 1):
        for i in range(bx + 1):
            if i < bx:
                roads.add(_road((i, j), (i + 1, j)))
            if j < by:
                roads.add(_road((i, j), (i, j + 1)))

    def interior(node: Node) -> bool:
        return 0 < node[0] < bx and 0 < node[1] < by

    candidates = sorted(r for r in roads if interior(r[0]) and interior(r[1]))
    order = rng.permutation(len(candidates))
    degree: dict[Node, int] = {}
    for a, b in roads:
        degree[a] = degree.get(a, 0) + 1
        degree[b] = degree.get(b, 0) + 1
    removed = 0
    for k in order:
        if removed >= config.remove_edges:
            break
        a, b = candidates[int(k)]
        if degree[a] < 4 or degree[b] < 4:
            continue
        trial = roads - {(a, b)}
        if not _connected(trial, degree.keys()):
            continue
        roads = trial
        degree[a] -= 1
        degree[b] -= 1
        removed += 1
    return roads


def _connected(roads: set[Road], nodes: Iterable[Node]) -> bool:
    """Undirected connectivity; every road is two-way, so this is strong connectivity of the roads."""
    all_nodes = list(nodes)
    adj: dict[Node, list[Node]] = {n: [] for n in all_nodes}
    for a, b in roads:
        adj[a].append(b)
        adj[b].append(a)
    seen = {all_nodes[0]}
    queue = deque([all_nodes[0]])
    while queue:
        for nxt in adj[queue.popleft()]:
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return len(seen) == len(all_nodes)


# ---------------------------------------------------------------------- geometry
def _add_edge_lanes(lanes: list[Lane], config: ProceduralTownConfig, src: Node, dst: Node,
                    p_src: np.ndarray, p_dst: np.ndarray) -> list[int]:
    """Lanes of one directed edge, between the two junction boundaries, right of the centreline.

    SUMO order: offset 0 is the rightmost (outermost) lane, the highest offset runs next to
    the centre line, so offset ``o`` sits ``(L - 1 - o + 0.5) * lane_width`` right of centre.
    """
    n_lanes = config.lanes_per_direction
    axis = p_dst - p_src
    u = axis / np.linalg.norm(axis)
    right = np.array([u[1], -u[0]])
    start_c = p_src + u * config.junction_radius
    end_c = p_dst - u * config.junction_radius
    length = float(np.linalg.norm(end_c - start_c))
    n_pts = max(2, math.ceil(length / LANE_SAMPLE_SPACING) + 1)
    t = np.linspace(0.0, 1.0, n_pts)[:, None]
    eid = edge_id(src, dst)
    indices = []
    for offset in range(n_lanes):
        lateral = (n_lanes - 1 - offset + 0.5) * config.lane_width
        shape = (start_c + right * lateral) + t * (end_c - start_c)
        lane = Lane(index=len(lanes), lane_id=f"{eid}_{offset}", edge_id=eid, kind=LaneKind.DRIVING,
                    shape=shape, width=config.lane_width, speed_limit=config.speed_limit, lane_offset=offset)
        lanes.append(lane)
        indices.append(lane.index)
    return indices


def _bezier(p0: np.ndarray, d0: np.ndarray, p3: np.ndarray, d3: np.ndarray) -> np.ndarray:
    """Cubic Bezier leaving p0 along d0 and reaching p3 along d3 (controls at 1/3 chord).

    Tangent-continuous joins keep heading smooth across lane/connector boundaries; for a
    straight movement the controls are collinear and the curve is the straight segment.
    The end points are exact (B(0) = p0, B(1) = p3), so connectors meet their lanes.
    """
    chord = float(np.linalg.norm(p3 - p0))
    p1 = p0 + d0 * chord / 3.0
    p2 = p3 - d3 * chord / 3.0
    control_len = float(np.linalg.norm(p1 - p0) + np.linalg.norm(p2 - p1) + np.linalg.norm(p3 - p2))
    n = max(2, math.ceil(control_len / CONNECTOR_SAMPLE_SPACING))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    mt = 1.0 - t
    shape = mt**3 * p0 + 3.0 * mt**2 * t * p1 + 3.0 * mt * t**2 * p2 + t**3 * p3
    shape[0], shape[-1] = p0, p3
    return shape


def _movement(d_in: tuple[int, int], d_out: tuple[int, int]) -> str | None:
    """SUMO direction of a movement from unit grid directions; None for a U-turn."""
    dot = d_in[0] * d_out[0] + d_in[1] * d_out[1]
    if dot > 0:
        return "s"
    if dot < 0:
        return None
    cross = d_in[0] * d_out[1] - d_in[1] * d_out[0]
    return "l" if cross > 0 else "r"


# ---------------------------------------------------------------------- junctions
def _build_node(lanes: list[Lane], config: ProceduralTownConfig, node: Node, center: np.ndarray,
                roads: set[Road], edge_lanes: dict[tuple[Node, Node], list[int]],
                controls: tuple[float, int, float, float]) -> tuple[Junction, TrafficLightProgram | None]:
    """Connectors, control (light / stop signs / none) and the Junction record of one grid node.

    Lane mapping per movement: straight keeps the lane offset, right turns go rightmost to
    rightmost, left turns leftmost to leftmost. At a node with only two roads (a bend) every
    lane continues on the same offset, so no lane is left without a successor.
    """
    signal_draw, minor_draw, green_a, green_b = controls
    jid = node_id(node)
    n_lanes = config.lanes_per_direction
    approaches = [c for c, (di, dj) in enumerate(_COMPASS)
                  if _road(node, (node[0] + di, node[1] + dj)) in roads]
    n_roads = len(approaches)
    signalized = n_roads >= 3 and signal_draw < config.signalized_fraction
    if n_roads == 3:
        # The stem of a T is the approach whose opposite road is missing; its axis is minor.
        stem = next(c for c in approaches if (c + 2) % 4 not in approaches)
        minor_axis = stem % 2
    else:
        minor_axis = minor_draw  # 0: north-south approaches stop, 1: east-west approaches stop
    tl_id = jid if signalized else None

    connectors: list[int] = []
    conn_approach: list[int] = []  # compass index of each connector's approach
    incoming: list[int] = []
    for c in approaches:
        from_node = (node[0] + _COMPASS[c][0], node[1] + _COMPASS[c][1])
        d_in = (-_COMPASS[c][0], -_COMPASS[c][1])
        in_lanes = edge_lanes[(from_node, node)]
        for offset, src in enumerate(in_lanes):
            for direction in _MOVEMENT_ORDER:
                for c_out in approaches:
                    if c_out == c:
                        continue  # no U-turns: every grid node has at least two roads
                    d_out = _COMPASS[c_out]
                    if _movement(d_in, d_out) != direction:
                        continue
                    to_node = (node[0] + d_out[0], node[1] + d_out[1])
                    out_lanes = edge_lanes[(node, to_node)]
                    if n_roads == 2 or direction == "s":
                        targets = [offset]
                    elif direction == "r":
                        targets = [0] if offset == 0 else []
                    else:
                        targets = [n_lanes - 1] if offset == n_lanes - 1 else []
                    for target in targets:
                        dst = out_lanes[target]
                        k = len(connectors)
                        shape = _bezier(lanes[src].shape[-1], np.asarray(d_in, float),
                                        lanes[dst].shape[0], np.asarray(d_out, float))
                        speed = config.speed_limit if direction == "s" else min(TURN_SPEED, config.speed_limit)
                        conn = Lane(index=len(lanes), lane_id=f":{jid}_{k}_0", edge_id=f":{jid}_{k}",
                                    kind=LaneKind.CONNECTOR, shape=shape, width=config.lane_width,
                                    speed_limit=speed, junction_id=jid, from_lane=src, to_lane=dst,
                                    tl_id=tl_id, link_index=k if signalized else -1, direction=direction,
                                    stop_sign=(n_roads >= 3 and not signalized and c % 2 == minor_axis))
                        conn.successors.append(dst)
                        lanes.append(conn)
                        lanes[src].successors.append(conn.index)
                        connectors.append(conn.index)
                        conn_approach.append(c)
            if lanes[src].successors:
                incoming.append(src)

    r = config.junction_radius
    cx, cy = float(center[0]), float(center[1])
    square = np.array([[cx - r, cy - r], [cx + r, cy - r], [cx + r, cy + r], [cx - r, cy + r]])
    kind = "traffic_light" if signalized else "priority"
    junction = Junction(jid, kind, center.copy(), square, tl_id=tl_id, connectors=connectors,
                        incoming_lanes=incoming, num_approaches=n_roads)
    program = None
    if signalized:
        directions = [lanes[i].direction for i in connectors]
        program = TrafficLightProgram(jid, jid, _phases(directions, conn_approach, set(approaches),
                                                        (green_a, green_b)))
    return junction, program


def _phases(directions: list[str], conn_approach: list[int], approaches: set[int],
            greens: tuple[float, float]) -> list[tuple[float, str]]:
    """Two-phase program: north-south green, yellow, all red, then east-west likewise.

    Straight and right movements get priority green 'G'; a left turn gets permissive 'g'
    when an opposing approach exists (it must yield to oncoming traffic), else 'G'.
    """
    phases: list[tuple[float, str]] = []
    for axis, green in zip((0, 1), greens, strict=True):
        if not any(c % 2 == axis for c in approaches):
            continue
        state = []
        for direction, c in zip(directions, conn_approach, strict=True):
            if c % 2 != axis:
                state.append("r")
            elif direction == "l" and (c + 2) % 4 in approaches:
                state.append("g")
            else:
                state.append("G")
        green_state = "".join(state)
        yellow_state = "".join("y" if ch in "Gg" else "r" for ch in green_state)
        phases += [(green, green_state), (YELLOW_TIME, yellow_state), (ALL_RED_TIME, "r" * len(state))]
    return phases
