"""One request, three front-ends: every `saco plan` option given to the CLI, to POST /api/plan
and to Python's Map.plan (map options to load_map) gives the same result, and a bad value the
same message. The names are the CLI's long options with '-' as '_'."""

import json
import os
import re
import subprocess
import urllib.error
import urllib.request

import pytest

import saco
from conftest import MAPS

PAPER20 = "paper/paper20_recon.txt"
TB3 = "ros/tb3_sandbox.yaml"
# Options of load_map (the map's preparation); every other one is Map.plan's.
MAP_OPTIONS = {"format", "unknown", "strict", "max_cells", "inflate", "inflation_rule",
               "resolution", "origin", "robot_radius"}
# What a result is: everything but the map's name (a path to the CLI, a name to the server) and
# times.
COMPARED = ("status", "stop_reason", "warnings", "planner", "params", "seed", "threads",
            "motion", "constraints", "start", "goal", "path", "path_map", "metrics", "cost",
            "smoothing", "waypoints", "waypoints_map", "smoothed_metrics", "frame", "costs")
# Cost images served beside the bundled maps (the fixture writes them): named as the server
# names them, by their path in that folder; the CLI and Python are given the file's path.
COSTS = {"dir": None}
PAPER20_COSTS = "paper20_costs.pgm"
SMALL_COSTS = "small_costs.pgm"


def tb3_points():
    """Two free points of the TurtleBot3 sandbox in metres, after a 0.1 m robot radius."""
    m = saco.load_map(MAPS / TB3, robot_radius=0.1)
    start = m.cell_to_world((188, 171))
    goal = m.cell_to_world((221, 196))
    assert m.is_free((188, 171)) and m.is_free((221, 196))
    return list(start), list(goal)


TB3_START, TB3_GOAL = tb3_points()


def tb3_margin_point():
    """A point of the TurtleBot3 sandbox in metres, free as read, inside a 0.1 m radius's
    margin."""
    m = saco.load_map(MAPS / TB3, robot_radius=0.1)
    assert not m.is_free((183, 165)) and m.original[165, 183] == 0
    x, y = m.cell_to_world((183, 165))
    return [x + 0.01, y - 0.02]


TB3_NEAR_WALL = tb3_margin_point()

# (map, options): each option in its HTTP/Python spelling.
CASES = [
    (PAPER20, {"planner": "astar"}),
    (PAPER20, {"planner": "astar", "connectivity": 4}),
    (PAPER20, {"planner": "astar", "corner": "allow"}),
    (PAPER20, {"planner": "astar", "corner": "allow-if-one-side-free", "smooth": "none"}),
    (PAPER20, {"planner": "turn-astar", "max_turn": 90}),
    (PAPER20, {"planner": "saco", "max_turn": 45, "seed": 7}),
    (PAPER20, {"planner": "astar", "max_length": 30}),
    (PAPER20, {"planner": "astar", "max_length": 20}),  # no path within it
    (PAPER20, {"planner": "dijkstra", "start": [0, 0], "goal": [12, 0]}),
    (PAPER20, {"planner": "astar", "start_index": 1, "goal_index": 400}),
    (PAPER20, {"planner": "jps", "smooth": "curve"}),
    (PAPER20, {"planner": "astar", "inflate": 0.5, "inflation_rule": "centre",
               "goal": [2, 4]}),
    (PAPER20, {"planner": "astar", "inflate": 0.4, "goal": [2, 3]}),
    (PAPER20, {"planner": "astar", "inflate": 0.5}),  # the goal leaves the margin
    (TB3, {"planner": "saco", "frame": "map", "start": TB3_NEAR_WALL, "goal": TB3_GOAL,
           "robot_radius": 0.1, "in_margin": "escape", "seed": 2}),
    (PAPER20, {"planner": "astar", "resolution": 0.5, "origin": [1.0, 2.0, 0.0],
               "frame": "map", "start": [1.25, 11.75], "goal": [10.75, 2.25],
               "max_length": 20.0, "waypoint_spacing": 0.5}),
    (PAPER20, {"planner": "saco", "seed": 3, "threads": 2,
               "params": {"ants": 12, "iterations": 15}}),
    (PAPER20, {"planner": "aco", "seed": 11, "params": {"ants": 10, "iterations": 10},
               "time_budget": 60, "max_memory": 512, "max_work": 1e9}),
    (PAPER20, {"planner": "astar", "format": "matrix", "max_cells": 400, "strict": True}),
    (TB3, {"planner": "astar", "frame": "map", "start": TB3_START, "goal": TB3_GOAL,
           "robot_radius": 0.1}),
    (TB3, {"planner": "astar", "frame": "map", "start": TB3_START, "goal": TB3_GOAL,
           "robot_radius": 0.1, "unknown": "free", "max_length": 4.0}),
    # Cost layers: Nav2's inflation layer and a cost image, weighed by Smac 2D's multiplier.
    (PAPER20, {"planner": "astar", "inflation_radius": 3.0, "cost_scaling_factor": 0.5,
               "cost_travel_multiplier": 2.0}),
    (PAPER20, {"planner": "dijkstra", "costmap": PAPER20_COSTS, "cost_travel_multiplier": 1.5}),
    (PAPER20, {"planner": "astar", "costmap": PAPER20_COSTS}),  # W = 0: binary, costs echoed
    (TB3, {"planner": "astar", "frame": "map", "start": TB3_START, "goal": TB3_GOAL,
           "robot_radius": 0.1, "inflation_radius": 0.5, "cost_scaling_factor": 3.0,
           "cost_travel_multiplier": 2.0}),
]

ERRORS = [
    (PAPER20, {"connectivity": 6}),
    (PAPER20, {"corner": "sometimes"}),
    (PAPER20, {"max_turn": 200}),
    (PAPER20, {"max_length": -1}),
    (PAPER20, {"threads": 0}),
    (PAPER20, {"frame": "world"}),
    (PAPER20, {"planner": "astra"}),
    (PAPER20, {"planner": "saco", "params": {"alpah": 1}}),
    (PAPER20, {"planner": "saco", "params": {"ants": 0}}),
    (PAPER20, {"smooth": "spline"}),
    (PAPER20, {"time_budget": -2}),
    (PAPER20, {"max_memory": 0}),
    (PAPER20, {"max_work": -1}),
    (PAPER20, {"waypoint_spacing": -0.5}),
    (PAPER20, {"inflate": -1}),
    (PAPER20, {"inflation_rule": "square"}),
    (PAPER20, {"robot_radius": -1}),
    (PAPER20, {"resolution": 0}),
    (PAPER20, {"unknown": "maybe"}),
    (PAPER20, {"format": "gif"}),
    (PAPER20, {"max_cells": 100}),
    (PAPER20, {"start": [25, 3]}),
    (PAPER20, {"goal": [19, -1]}),
    (PAPER20, {"start": [5, 0]}),  # on an obstacle
    (PAPER20, {"inflate": 0.5, "in_margin": "refuse"}),  # the goal inside the margin
    (PAPER20, {"in_margin": "sometimes"}),
    (TB3, {"frame": "map", "start": TB3_NEAR_WALL, "robot_radius": 0.1, "in_margin": "refuse"}),
    (PAPER20, {"start_index": 401}),
    (PAPER20, {"frame": "map", "start_index": 3}),
    (PAPER20, {"frame": "map", "start": [30.5, 1.0]}),
    (PAPER20, {"inflate": 1, "robot_radius": 1}),
    (PAPER20, {"cost_travel_multiplier": 1}),  # no cost layer
    (PAPER20, {"cost_travel_multiplier": -1, "inflation_radius": 1}),
    (PAPER20, {"cost_scaling_factor": 3}),
    (PAPER20, {"inflation_radius": 1, "costmap": PAPER20_COSTS}),
    (PAPER20, {"planner": "jps", "inflation_radius": 1, "cost_travel_multiplier": 1}),
    (PAPER20, {"costmap": SMALL_COSTS}),  # not the map's size
]


def cli_args(map_name, options):
    args = ["plan", str(MAPS / map_name), "--json", "-"]
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if key == "costmap":
            args += [flag, str(COSTS["dir"] / value)]
        elif key in ("start", "goal", "origin"):
            args += [flag, ",".join(f"{v:.17g}" if isinstance(v, float) else str(v)
                                    for v in value)]
        elif key == "params":
            for k, v in value.items():
                args += ["--param", f"{k}={v}"]
        elif key == "strict":
            if value:
                args.append(flag)
        else:
            args += [flag, f"{value:.17g}" if isinstance(value, float) else str(value)]
    return args


def normalise(message):
    """A message with option names spelt as keys (--max-turn as max_turn) and the map named as
    the server names it (by its path under the maps folder)."""
    message = message.replace(str(MAPS) + "/", "")
    if COSTS["dir"] is not None:
        message = message.replace(str(COSTS["dir"]) + "/", "")
    return re.sub(r"--([a-z][a-z-]*)", lambda m: m.group(1).replace("-", "_"), message)


@pytest.fixture(scope="module")
def front_ends(tmp_path_factory):
    exe = os.environ.get("SACO_CLI")
    if not exe:
        pytest.skip("SACO_CLI is not set (ctest sets it when the saco CLI is built)")
    costs = tmp_path_factory.mktemp("costs")
    COSTS["dir"] = costs
    # Nav2 costs over the paper map: its obstacles lethal, a gradient elsewhere, one inscribed
    # cell.
    grid = saco.load_map(MAPS / PAPER20).original
    values = [[254 if grid[y, x] else (x * 13 + y * 7) % 180 for x in range(grid.shape[1])]
              for y in range(grid.shape[0])]
    if not grid[10, 18]:
        values[10][18] = 253
    rows = [" ".join(str(v) for v in row) for row in values]
    (costs / PAPER20_COSTS).write_text(f"P2\n{grid.shape[1]} {grid.shape[0]}\n255\n" +
                                       "\n".join(rows) + "\n")
    (costs / SMALL_COSTS).write_text("P2\n5 3\n255\n0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n")
    server = subprocess.Popen([exe, "serve", "--port", "0", "--maps", str(MAPS),
                               "--maps", str(costs)],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = server.stdout.readline()
        match = re.search(r"listening on (http://\S+)", line)
        assert match, line
        url = match.group(1).rstrip("/")

        def cli(map_name, options):
            p = subprocess.run([exe, *cli_args(map_name, options)], capture_output=True,
                               text=True, timeout=120)
            if p.returncode == 1:
                lines = p.stderr.strip().splitlines()
                assert len(lines) == 1 and lines[0].startswith("error: "), p.stderr
                return None, lines[0][len("error: "):]
            assert p.returncode in (0, 2), p.stderr
            return json.loads(p.stdout), None

        def http(map_name, options):
            body = json.dumps({"map": map_name, **options}).encode()
            req = urllib.request.Request(url + "/api/plan", data=body,
                                         headers={"Content-Type": "application/json"})
            try:
                with urllib.request.urlopen(req, timeout=120) as r:
                    return json.loads(r.read()), None
            except urllib.error.HTTPError as e:
                assert e.code in (400, 413), e.code
                return None, json.loads(e.read())["error"]

        def python(map_name, options):
            load = {k: v for k, v in options.items() if k in MAP_OPTIONS}
            plan = {k: v for k, v in options.items() if k not in MAP_OPTIONS}
            if "costmap" in plan:
                plan["costmap"] = COSTS["dir"] / plan["costmap"]
            try:
                m = saco.load_map(MAPS / map_name, **load)
                return m.plan(**plan).to_dict(), None
            except (saco.ConfigError, saco.LimitError) as e:
                return None, str(e)

        yield {"cli": cli, "http": http, "python": python}
    finally:
        server.terminate()
        server.wait(timeout=30)
        COSTS["dir"] = None


@pytest.mark.parametrize("map_name, options", CASES, ids=lambda v: json.dumps(v)[:60])
def test_every_option_gives_one_result_through_every_front_end(front_ends, map_name, options):
    docs = {}
    for name, run in front_ends.items():
        doc, error = run(map_name, options)
        assert error is None, f"{name}: {error}"
        docs[name] = {k: doc[k] for k in COMPARED}
        costs = docs[name]["costs"]
        if costs and costs["costmap"]:
            costs["costmap"] = normalise(costs["costmap"])
    assert docs["http"] == docs["cli"]
    assert docs["python"] == docs["cli"]


@pytest.mark.parametrize("map_name, options", ERRORS, ids=lambda v: json.dumps(v)[:60])
def test_a_bad_value_gets_one_message_through_every_front_end(front_ends, map_name, options):
    errors = {}
    for name, run in front_ends.items():
        doc, error = run(map_name, options)
        assert doc is None, f"{name} accepted {options}"
        errors[name] = normalise(error)
    assert errors["http"] == errors["cli"]
    assert errors["python"] == errors["cli"]
