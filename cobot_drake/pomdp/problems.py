"""Classic benchmark POMDPs built in code: Tiger, RockSample(n, k), a Hallway-class navigation
model and (as factored POMDPX) Tag."""

from __future__ import annotations

import itertools

import numpy as np

from .model import POMDP


def tiger(listen_accuracy: float = 0.85, discount: float = 0.95) -> POMDP:
    """Kaelbling, Littman & Cassandra (1998): listen (-1), open the tiger door (-100) or the other (+10).

    Opening a door resets the problem (tiger placed uniformly again).
    """
    states = ("tiger-left", "tiger-right")
    actions = ("listen", "open-left", "open-right")
    observations = ("hear-left", "hear-right")
    reset = np.full((2, 2), 0.5)
    T = np.stack([np.eye(2), reset, reset])
    p = listen_accuracy
    hear = np.array([[p, 1 - p], [1 - p, p]])
    O = np.stack([hear, np.full((2, 2), 0.5), np.full((2, 2), 0.5)])
    R = np.array([[-1.0, -1.0], [-100.0, 10.0], [10.0, -100.0]])  # R[a, s]
    return POMDP.create(name="tiger", states=states, actions=actions, observations=observations,
                        T=T, O=O, R=R, discount=discount, initial_belief=[0.5, 0.5])


def default_rock_positions(size: int, n_rocks: int, start=(0, 1)) -> list[tuple[int, int]]:
    """RockSample's rocks: a fixed random layout per (n, k), never on the start cell."""
    rng = np.random.default_rng(size * 100 + n_rocks)
    cells = [(x, y) for x in range(size) for y in range(size) if (x, y) != tuple(start)]
    return [cells[i] for i in rng.choice(len(cells), n_rocks, replace=False)]


def rock_sample(size: int = 4, n_rocks: int = 4, rock_positions=None, start=(0, 1),
                half_efficiency_distance: float = 20.0, discount: float = 0.95, sparse: bool = False):
    """Smith & Simmons (2004) RockSample(n, k).

    The rover moves on an n×n grid (x to the east), may ``sample`` the rock under it (+10 if good,
    −10 if bad; a sampled rock turns bad), or ``check-i`` a rock with a sensor whose accuracy
    (1 + η)/2 falls with distance, η = 2^(−d / d0). Moving east off the grid exits (+10) into a
    terminal state. Other moves into the border leave the rover in place.

    ``sparse=True`` gives a :class:`~cobot_drake.pomdp.sparse.SparsePOMDP` (the same model with
    sparse transitions, for the offline solver): RockSample(7,8)'s dense tables would take 16 GiB.
    """
    rock_positions = default_rock_positions(size, n_rocks, start) if rock_positions is None else \
        [tuple(p) for p in rock_positions]
    if len(rock_positions) != n_rocks:
        raise ValueError(f"rock_sample: {n_rocks} rocks but {len(rock_positions)} positions")
    configs = list(itertools.product((0, 1), repeat=n_rocks))  # 1 = good
    cells = [(x, y) for y in range(size) for x in range(size)]
    states = [f"x{x}y{y}-" + "".join("G" if g else "B" for g in c) for (x, y) in cells for c in configs]
    states.append("exit")
    S = len(states)
    exit_s = S - 1
    index = {(cell, c): i for i, (cell, c) in enumerate((cell, c) for cell in cells for c in configs)}
    moves = {"north": (0, 1), "south": (0, -1), "east": (1, 0), "west": (-1, 0)}
    actions = list(moves) + ["sample"] + [f"check-{i}" for i in range(n_rocks)]
    A = len(actions)
    observations = ("none", "good", "bad")
    rows = []  # (a, s, s', 1): every step is deterministic
    O = np.zeros((A, S, 3))
    R = np.zeros((A, S))
    O[:, :, 0] = 1.0
    rock_at = {cell: r for r, cell in enumerate(rock_positions)}
    for (cell, c), s in index.items():
        x, y = cell
        for a, name in enumerate(actions):
            if name in moves:
                dx, dy = moves[name]
                nx, ny = x + dx, y + dy
                if nx >= size:
                    rows.append((a, s, exit_s, 1.0))
                    R[a, s] = 10.0
                elif 0 <= nx and 0 <= ny < size:
                    rows.append((a, s, index[((nx, ny), c)], 1.0))
                else:
                    rows.append((a, s, s, 1.0))
            elif name == "sample":
                if cell in rock_at:
                    r = rock_at[cell]
                    R[a, s] = 10.0 if c[r] else -10.0
                    sampled = tuple(0 if i == r else g for i, g in enumerate(c))
                    rows.append((a, s, index[(cell, sampled)], 1.0))
                else:
                    R[a, s] = -10.0
                    rows.append((a, s, s, 1.0))
            else:
                rows.append((a, s, s, 1.0))
    for a, name in enumerate(actions):
        if name.startswith("check-"):
            r = int(name.split("-")[1])
            rx, ry = rock_positions[r]
            for (cell, c), s in index.items():
                d = float(np.hypot(cell[0] - rx, cell[1] - ry))
                accuracy = 0.5 * (1.0 + 2.0 ** (-d / half_efficiency_distance))
                good = accuracy if c[r] else 1.0 - accuracy
                O[a, s] = [0.0, good, 1.0 - good]
    b0 = np.zeros(S)
    for c in configs:
        b0[index[(tuple(start), c)]] = 1.0 / len(configs)
    name = f"rocksample-{size}-{n_rocks}"
    if sparse:
        from .sparse import SparsePOMDP
        return SparsePOMDP.create(name, states, actions, observations, rows, O, R, discount=discount,
                                  initial_belief=b0, terminal_states=["exit"])
    T = np.zeros((A, S, S))
    for a, s, t, p in rows:
        T[a, s, t] = p
    T[:, exit_s, exit_s] = 1.0
    return POMDP.create(name=name, states=states, actions=actions, observations=observations, T=T, O=O, R=R,
                        discount=discount, initial_belief=b0, terminal_states=["exit"])


def tag_grid() -> list[tuple[int, int]]:
    """Pineau et al. (2003) Tag map: a 10×2 corridor with a 3×3 room above columns 5–7 (29 cells)."""
    return [(x, y) for y in range(2) for x in range(10)] + [(x, y) for y in range(2, 5) for x in range(5, 8)]


def tag_pomdpx(discount: float = 0.95) -> str:
    """Tag as a *factored* POMDPX document: a fully observed robot variable, an opponent variable
    (29 cells + ``tagged``) and a 'seen' observation. Flattened it has 29 × 30 = 870 states;
    terminal states are those with the opponent tagged (:func:`tag_terminal_states`).

    The opponent moves away from the robot with probability 0.8 (split over the moves that do
    not bring it closer) and stays with 0.2; ``tag`` costs −10 unless on the opponent's cell (+10);
    every move costs −1.
    """
    cells = tag_grid()
    cell_set = set(cells)
    n = len(cells)
    names = [f"c{x}_{y}" for x, y in cells]
    moves = {"north": (0, 1), "south": (0, -1), "east": (1, 0), "west": (-1, 0)}
    actions = list(moves) + ["tag"]

    def step(cell, d):
        nxt = (cell[0] + d[0], cell[1] + d[1])
        return nxt if nxt in cell_set else cell

    def dist(a, b):
        return abs(a[0] - b[0]) + abs(a[1] - b[1])

    robot_rows = []
    for a in actions:
        m = np.zeros((n, n))
        for i, c in enumerate(cells):
            m[i, cells.index(step(c, moves[a])) if a in moves else i] = 1.0
        robot_rows.append((a, m))

    opp_table = np.zeros((len(actions), n, n + 1, n + 1))  # (action, robot, opp, opp')
    for ai, a in enumerate(actions):
        for ri, rc in enumerate(cells):
            for oi, oc in enumerate(cells):
                if a == "tag" and ri == oi:
                    opp_table[ai, ri, oi, n] = 1.0
                    continue
                away = [cells.index(step(oc, d)) for d in moves.values()
                        if dist(step(oc, d), rc) >= dist(oc, rc) and step(oc, d) != oc]
                opp_table[ai, ri, oi, oi] += 0.2 if away else 1.0
                for j in away:
                    opp_table[ai, ri, oi, j] += 0.8 / len(away)
            opp_table[ai, ri, n, n] = 1.0

    def rows(m):
        return "\n".join(" ".join(repr(float(x)) if x not in (0.0, 1.0) else str(int(x)) for x in r) for r in m)

    parts = [
        '<?xml version="1.0"?>',
        '<pomdpx version="0.1" id="tag">',
        f"<Discount>{discount}</Discount>",
        "<Variable>",
        '<StateVar vnamePrev="robot_0" vnameCurr="robot_1" fullyObs="true">'
        f"<ValueEnum>{' '.join(names)}</ValueEnum></StateVar>",
        f'<StateVar vnamePrev="opp_0" vnameCurr="opp_1"><ValueEnum>{" ".join(names)} tagged</ValueEnum></StateVar>',
        '<ObsVar vname="seen"><ValueEnum>no yes</ValueEnum></ObsVar>',
        f'<ActionVar vname="move"><ValueEnum>{" ".join(actions)}</ValueEnum></ActionVar>',
        '<RewardVar vname="reward"/>',
        "</Variable>",
        "<InitialStateBelief>",
        "<CondProb><Var>robot_0</Var><Parent>null</Parent><Parameter type=\"TBL\">"
        "<Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>",
        "<CondProb><Var>opp_0</Var><Parent>null</Parent><Parameter type=\"TBL\">"
        f"<Entry><Instance>-</Instance><ProbTable>{' '.join([repr(1.0 / n)] * n)} 0</ProbTable></Entry>"
        "</Parameter></CondProb>",
        "</InitialStateBelief>",
        "<StateTransitionFunction>",
        '<CondProb><Var>robot_1</Var><Parent>move robot_0</Parent><Parameter type="TBL">',
    ]
    for a, m in robot_rows:
        parts.append(f"<Entry><Instance>{a} - -</Instance><ProbTable>{rows(m)}</ProbTable></Entry>")
    parts.append("</Parameter></CondProb>")
    parts.append('<CondProb><Var>opp_1</Var><Parent>move robot_0 opp_0</Parent><Parameter type="TBL">')
    for ai, a in enumerate(actions):
        for ri in range(n):
            parts.append(
                f"<Entry><Instance>{a} {names[ri]} - -</Instance><ProbTable>{rows(opp_table[ai, ri])}</ProbTable></Entry>"
            )
    parts.append("</Parameter></CondProb></StateTransitionFunction>")
    parts.append('<ObsFunction><CondProb><Var>seen</Var><Parent>robot_1 opp_1</Parent><Parameter type="TBL">')
    parts.append("<Entry><Instance>* * -</Instance><ProbTable>1 0</ProbTable></Entry>")
    for i in range(n):
        parts.append(f"<Entry><Instance>{names[i]} {names[i]} -</Instance><ProbTable>0 1</ProbTable></Entry>")
    parts.append("</Parameter></CondProb></ObsFunction>")
    parts.append('<RewardFunction><Func><Var>reward</Var><Parent>move robot_0 opp_0</Parent><Parameter type="TBL">')
    for a in moves:
        parts.append(f"<Entry><Instance>{a} * *</Instance><ValueTable>-1</ValueTable></Entry>")
    parts.append("<Entry><Instance>tag * *</Instance><ValueTable>-10</ValueTable></Entry>")
    for i in range(n):
        parts.append(f"<Entry><Instance>tag {names[i]} {names[i]}</Instance><ValueTable>10</ValueTable></Entry>")
    for a in actions:
        parts.append(f"<Entry><Instance>{a} * tagged</Instance><ValueTable>0</ValueTable></Entry>")
    parts.append("</Parameter></Func></RewardFunction></pomdpx>")
    return "\n".join(parts)


def tag_terminal_states() -> list[str]:
    return [f"c{x}_{y}|tagged" for x, y in tag_grid()]


HALLWAY_MAP = ("#############",
               "#...........#",
               "##.#.##.##.##",
               "#############")
"""The default :func:`hallway` map: an 11-cell corridor with four alcoves below it (15 cells, so
60 states with 4 headings, the size of Littman, Cassandra & Kaelbling's Hallway). '#': wall."""


def hallway(layout=HALLWAY_MAP, goal=(10, 2), discount: float = 0.95, move_success: float = 0.8,
            turn_success: float = 0.9, sensor_accuracy: float = 0.9) -> POMDP:
    """A Hallway-class navigation POMDP (after Littman, Cassandra & Kaelbling 1995), generated
    from a map: the agent is on a free cell with one of four headings and does not know where.

    Actions: ``stay``, ``forward`` (moves with ``move_success`` if the cell ahead is free, else
    stays), ``left``, ``right``, ``about`` (turn; each works with ``turn_success``). Each step it
    senses a wall or an opening to its front, left, back and right, each sensor right with
    ``sensor_accuracy`` (16 observations); in an alcove (a free cell with three walls) it also
    sees that alcove's landmark (one observation per alcove, ``sensor_accuracy``, else the wall
    pattern). Reaching the ``goal`` cell (x, y: column, row from the top) earns 1 and the next
    step starts the agent afresh anywhere but the goal, uniformly, as the initial belief does.
    """
    free = [(x, y) for y, row in enumerate(layout) for x, ch in enumerate(row) if ch == "."]
    if tuple(goal) not in free:
        raise ValueError(f"hallway: the goal {tuple(goal)} is not a free cell of the map")
    cell_set = set(free)
    headings = ((0, -1), (1, 0), (0, 1), (-1, 0))  # north (up the map), east, south, west
    names = "NESW"
    states = [f"x{x}y{y}{names[h]}" for (x, y) in free for h in range(4)]
    index = {(c, h): i for i, (c, h) in enumerate((c, h) for c in free for h in range(4))}
    S = len(states)

    def is_open(c, d):
        return (c[0] + d[0], c[1] + d[1]) in cell_set

    alcoves = [c for c in free if sum(is_open(c, d) for d in headings) == 1]
    walls = [f"{'o' if f else 'w'}{'o' if lf else 'w'}{'o' if b else 'w'}{'o' if r else 'w'}"
             for f, lf, b, r in itertools.product((0, 1), repeat=4)]
    observations = [f"walls-{w}" for w in walls] + [f"landmark-{i}" for i in range(len(alcoves))]
    actions = ("stay", "forward", "left", "right", "about")
    A, Z = len(actions), len(observations)
    goal_states = [index[(tuple(goal), h)] for h in range(4)]
    restart = np.full(S, 1.0 / (S - len(goal_states)))
    restart[goal_states] = 0.0
    T = np.zeros((A, S, S))
    for (c, h), s in index.items():
        if c == tuple(goal):
            T[:, s] = restart
            continue
        for a, name in enumerate(actions):
            if name == "stay":
                T[a, s, s] = 1.0
            elif name == "forward":
                d = headings[h]
                if is_open(c, d):
                    T[a, s, index[((c[0] + d[0], c[1] + d[1]), h)]] += move_success
                    T[a, s, s] += 1.0 - move_success
                else:
                    T[a, s, s] = 1.0
            else:
                turn = {"left": 3, "right": 1, "about": 2}[name]
                T[a, s, index[(c, (h + turn) % 4)]] += turn_success
                T[a, s, s] += 1.0 - turn_success
    O = np.zeros((S, Z))  # the same for every action: what the agent senses where it arrives
    for (c, h), s in index.items():
        truth = [is_open(c, headings[(h + k) % 4]) for k in (0, 3, 2, 1)]  # front, left, back, right
        for k, pattern in enumerate(itertools.product((0, 1), repeat=4)):
            right = sum(int(p == t) for p, t in zip(pattern, truth))
            O[s, k] = sensor_accuracy ** right * (1.0 - sensor_accuracy) ** (4 - right)
        if c in alcoves:
            O[s, :16] *= 1.0 - sensor_accuracy
            O[s, 16 + alcoves.index(c)] = sensor_accuracy
    R = np.zeros((A, S, S))
    R[:, :, goal_states] = 1.0
    R[:, goal_states, :] = 0.0  # leaving the goal (the restart) earns nothing
    return POMDP.create(name="hallway", states=states, actions=actions, observations=observations,
                        T=T, O=np.broadcast_to(O, (A, S, Z)).copy(), R=R, discount=discount, initial_belief=restart)


def rock_sample_pomdpx(size: int = 7, n_rocks: int = 8, start=(0, 1), half_efficiency_distance: float = 20.0,
                       discount: float = 0.95) -> str:
    """:func:`rock_sample` as a *factored* POMDPX document (a fully observed rover variable, one
    good/bad variable per rock), for a solver that reads factored models: RockSample(7,8)
    flattens to 12,545 states, too many for dense tables. The same dynamics, rewards and
    sensor; ``exit`` is absorbing with zero reward (the flat model's terminal state)."""
    rocks = default_rock_positions(size, n_rocks, start)
    cells = [(x, y) for y in range(size) for x in range(size)]
    cell_names = [f"x{x}y{y}" for x, y in cells] + ["exit"]
    moves = {"north": (0, 1), "south": (0, -1), "east": (1, 0), "west": (-1, 0)}
    actions = list(moves) + ["sample"] + [f"check-{i}" for i in range(n_rocks)]
    stars = " ".join(["*"] * n_rocks)
    parts = ['<?xml version="1.0"?>', f'<pomdpx version="0.1" id="rocksample-{size}-{n_rocks}">',
             f"<Discount>{discount}</Discount>", "<Variable>",
             f'<StateVar vnamePrev="rover_0" vnameCurr="rover_1" fullyObs="true"><ValueEnum>{" ".join(cell_names)}'
             "</ValueEnum></StateVar>"]
    parts += [f'<StateVar vnamePrev="rock{i}_0" vnameCurr="rock{i}_1"><ValueEnum>good bad</ValueEnum></StateVar>'
              for i in range(n_rocks)]
    parts += ['<ObsVar vname="sensor"><ValueEnum>none good bad</ValueEnum></ObsVar>',
              f'<ActionVar vname="act"><ValueEnum>{" ".join(actions)}</ValueEnum></ActionVar>',
              '<RewardVar vname="move_reward"/><RewardVar vname="sample_reward"/>', "</Variable>",
              "<InitialStateBelief>",
              '<CondProb><Var>rover_0</Var><Parent>null</Parent><Parameter type="TBL"><Entry><Instance>'
              f"{cell_names[cells.index(tuple(start))]}</Instance><ProbTable>1</ProbTable></Entry></Parameter></CondProb>"]
    parts += [f'<CondProb><Var>rock{i}_0</Var><Parent>null</Parent><Parameter type="TBL"><Entry><Instance>-'
              "</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>" for i in range(n_rocks)]
    parts += ["</InitialStateBelief>", "<StateTransitionFunction>",
              '<CondProb><Var>rover_1</Var><Parent>act rover_0</Parent><Parameter type="TBL">',
              "<Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>"]
    for a, (dx, dy) in moves.items():
        for (x, y), name in zip(cells, cell_names):
            nx, ny = x + dx, y + dy
            to = "exit" if nx >= size else (cell_names[cells.index((nx, ny))] if 0 <= nx and 0 <= ny < size else name)
            if to != name:
                parts.append(f"<Entry><Instance>{a} {name} {to}</Instance><ProbTable>1</ProbTable></Entry>"
                             f"<Entry><Instance>{a} {name} {name}</Instance><ProbTable>0</ProbTable></Entry>")
    parts.append("</Parameter></CondProb>")
    for i, cell in enumerate(rocks):
        parts += [f'<CondProb><Var>rock{i}_1</Var><Parent>act rover_0 rock{i}_0</Parent><Parameter type="TBL">',
                  "<Entry><Instance>* * - -</Instance><ProbTable>identity</ProbTable></Entry>",
                  f"<Entry><Instance>sample {cell_names[cells.index(cell)]} - -</Instance>"
                  "<ProbTable>0 1 0 1</ProbTable></Entry></Parameter></CondProb>"]
    parts += ["</StateTransitionFunction>", "<ObsFunction>",
              f'<CondProb><Var>sensor</Var><Parent>act rover_1 {" ".join(f"rock{i}_1" for i in range(n_rocks))}'
              '</Parent><Parameter type="TBL">',
              f"<Entry><Instance>* * {stars} -</Instance><ProbTable>1 0 0</ProbTable></Entry>"]
    for i, (rx, ry) in enumerate(rocks):
        for (x, y), name in zip(cells, cell_names):
            accuracy = 0.5 * (1.0 + 2.0 ** (-float(np.hypot(x - rx, y - ry)) / half_efficiency_distance))
            for value, good in (("good", accuracy), ("bad", 1.0 - accuracy)):
                rock = " ".join(value if j == i else "*" for j in range(n_rocks))
                parts.append(f"<Entry><Instance>check-{i} {name} {rock} -</Instance>"
                             f"<ProbTable>0 {repr(good)} {repr(1.0 - good)}</ProbTable></Entry>")
    parts += ["</Parameter></CondProb>", "</ObsFunction>", "<RewardFunction>",
              '<Func><Var>move_reward</Var><Parent>act rover_0</Parent><Parameter type="TBL">',
              "<Entry><Instance>* *</Instance><ValueTable>0</ValueTable></Entry>"]
    parts += [f"<Entry><Instance>east x{size - 1}y{y}</Instance><ValueTable>10</ValueTable></Entry>" for y in range(size)]
    parts += ["</Parameter></Func>",
              f'<Func><Var>sample_reward</Var><Parent>act rover_0 {" ".join(f"rock{i}_0" for i in range(n_rocks))}'
              '</Parent><Parameter type="TBL">',
              f"<Entry><Instance>* * {stars}</Instance><ValueTable>0</ValueTable></Entry>"]
    parts += [f"<Entry><Instance>sample {name} {stars}</Instance><ValueTable>-10</ValueTable></Entry>"
              for name in cell_names[:-1]]
    for i, cell in enumerate(rocks):
        for value, r in (("good", 10), ("bad", -10)):
            rock = " ".join(value if j == i else "*" for j in range(n_rocks))
            parts.append(f"<Entry><Instance>sample {cell_names[cells.index(cell)]} {rock}</Instance>"
                         f"<ValueTable>{r}</ValueTable></Entry>")
    parts += ["</Parameter></Func>", "</RewardFunction>", "</pomdpx>"]
    return "\n".join(parts)
