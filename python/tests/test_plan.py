"""Map.plan gives what `saco plan --json -` gives, for every planner; maps from arrays."""

import json

import numpy as np
import pytest

import saco
from conftest import MAPS, PAPER20, connected_pair, without_timings

PLANNERS = [p["name"] for p in saco.planners()]


@pytest.fixture(scope="module")
def paper20():
    return saco.load_map(str(PAPER20))


@pytest.mark.parametrize("planner", PLANNERS)
def test_plan_equals_cli_for_every_planner(paper20, cli_json, planner):
    cli = cli_json("plan", PAPER20, "--start", "0,0", "--goal", "19,19", "--planner", planner,
                   "--seed", "7", "--json", "-")
    r = paper20.plan((0, 0), (19, 19), planner=planner, seed=7)
    assert r.status == cli["status"]
    assert r.path.dtype == np.int32 and r.path.shape == (len(cli["path"]), 2)
    assert r.path.tolist() == cli["path"]
    assert np.allclose(r.waypoints, np.array(cli["waypoints"], dtype=float).reshape(-1, 2))
    assert r.metrics == cli["metrics"]
    assert r.seed == 7
    # The whole document, text included, but for the times.
    assert without_timings(json.loads(r.to_json())) == without_timings(cli)
    assert without_timings(r.to_dict()) == without_timings(cli)
    assert r.to_json().endswith("}\n")


def test_params_inflation_and_smoothing_equal_cli(cli_json):
    m = saco.load_map(str(PAPER20), inflate=0.5, inflation_rule="centre")
    (sx, sy), (gx, gy) = connected_pair(m)
    cli = cli_json("plan", PAPER20, "--inflate", "0.5", "--inflation-rule", "centre",
                   "--start", f"{sx},{sy}", "--goal", f"{gx},{gy}", "--planner", "saco",
                   "--seed", "3", "--param", "ants=12", "--param", "iterations=25", "--param",
                   "alpha=1.5", "--param", "pocket=false", "--smooth", "curve", "--json", "-")
    r = m.plan((sx, sy), (gx, gy), planner="saco", params={"ants": 12, "iterations": 25,
                                                          "alpha": 1.5, "pocket": False},
               seed=3, smooth="curve")
    assert r.status == "solved" and r.smoothed_metrics is not None
    assert without_timings(r.to_dict()) == without_timings(cli)
    assert r.params["ants"] == 12 and len(r.trace) == len(cli["trace"]) > 0


def test_ros_map_with_frame_equals_cli(cli_json):
    yaml = MAPS / "ros" / "tb3_sandbox.yaml"
    m = saco.load_map(str(yaml))
    free = np.argwhere(m.grid == 0)
    (sy, sx), (gy, gx) = free[0], free[-1]
    cli = cli_json("plan", yaml, "--start", f"{sx},{sy}", "--goal", f"{gx},{gy}", "--planner",
                   "jps", "--json", "-")
    r = m.plan((sx, sy), (gx, gy), planner="jps")
    assert without_timings(r.to_dict()) == without_timings(cli)
    assert m.frame["resolution"] == cli["frame"]["resolution"]


def test_array_map_equals_the_same_matrix_file(tmp_path, cli_json):
    rng = np.random.default_rng(5)
    grid = (rng.random((30, 45)) < 0.2).astype(np.uint8)
    grid[0, 0] = grid[29, 44] = 0
    path = tmp_path / "random.txt"
    path.write_text("\n".join(" ".join(str(v) for v in row) for row in grid) + "\n")
    m = saco.Map(grid)
    assert m.shape == (30, 45) and m.width == 45 and m.format == "array"
    assert np.array_equal(m.grid, grid) and np.array_equal(m.original, grid)
    cli = cli_json("plan", path, "--start", "0,0", "--goal", "44,29", "--planner", "astar",
                   "--json", "-")
    r = m.plan((0, 0), (44, 29), planner="astar")
    assert r.status == cli["status"]
    assert r.path.tolist() == cli["path"]
    assert r.metrics == cli["metrics"]


def test_array_inflation_equals_file_inflation(tmp_path):
    grid = np.zeros((12, 12), dtype=bool)
    grid[5:7, 5:7] = True
    path = tmp_path / "block.txt"
    path.write_text("\n".join(" ".join("1" if v else "0" for v in row) for row in grid) + "\n")
    a = saco.Map(grid, inflate=1.5)
    f = saco.load_map(path, inflate=1.5)
    assert np.array_equal(a.grid, f.grid)
    assert a.grid.sum() > grid.sum()
    assert np.array_equal(a.original, grid)


def test_repeated_queries_reuse_one_planner_per_configuration(paper20):
    m = saco.load_map(str(PAPER20))
    first = m.plan((0, 0), (19, 19), planner="aco", params={"iterations": 10}, seed=4)
    again = m.plan((0, 0), (19, 19), planner="aco", params={"iterations": 10}, seed=4)
    assert again.path.tolist() == first.path.tolist()
    assert m._map.cached_planners() == 1
    m.plan((0, 0), (19, 19), planner="aco", params={"iterations": 11}, seed=4)
    m.plan((0, 0), (19, 19), planner="astar")
    assert m._map.cached_planners() == 3


def test_no_path_is_a_status_not_an_error():
    grid = np.zeros((5, 5), dtype=np.int64)
    grid[:, 2] = 1
    r = saco.Map(grid).plan((0, 0), (4, 4), planner="astar")
    assert r.status == "no_path" and not r.solved
    assert r.path.shape == (0, 2) and r.waypoints.shape == (0, 2)
    assert r.metrics is None


def test_a_start_inside_the_margin_leaves_it_with_a_warning():
    grid = np.zeros((6, 8), dtype=np.uint8)
    grid[2, 2:6] = 1  # a wall; (3, 3) is under it, inside a 1-cell margin
    m = saco.Map(grid, 1)
    assert not m.is_free((3, 3)) and m.original[3, 3] == 0
    r = m.plan((3, 3), (7, 5), planner="astar")
    assert r.solved
    assert r.path[:2].tolist() == [[3, 3], [3, 4]]
    assert r.warnings == ["start (3,3) is inside the inflation margin of an obstacle: planned "
                          "from (3,4), the end of its shortest way out through cells free in the "
                          "map as read (1 cell)"]
    assert r.to_dict()["warnings"] == r.warnings
    assert m.plan((3, 4), (7, 5), planner="astar").warnings == []
    with pytest.raises(saco.ConfigError, match=r"start \(3,3\) is inside the inflation margin .*"
                                               r"refused by in_margin refuse"):
        m.plan((3, 3), (7, 5), planner="astar", in_margin="refuse")
    with pytest.raises(saco.ConfigError, match="on an obstacle"):
        m.plan((3, 2), (7, 5))


def test_time_budget_stops_the_planner(paper20):
    r = paper20.plan((0, 0), (19, 19), planner="saco", params={"iterations": 1000000,
                                                               "stagnation": 0},
                     time_budget=0.05)
    assert r.stop_reason == "time_budget"


def test_planners_lists_the_cli_registry(cli_json):
    cli = cli_json("planners", "--json")
    assert cli["schema_version"] == 1
    assert saco.planners() == cli["planners"]
    assert saco.planners("astar") == cli_json("planners", "astar", "--json")["planners"]
    saco_params = {p["key"]: p for p in saco.planners("saco")[0]["params"]}
    assert saco_params["ants"]["default_value"] == 40


def test_a_typed_result_says_what_its_document_says_and_pickles():
    import pickle
    m = saco.load_map(PAPER20)
    for planner, kwargs in (("astar", {}), ("saco", {"seed": 5, "trace": {"every": 10}}),
                            ("astar", {"max_length": 20})):
        r = m.plan((0, 0), (19, 19), planner=planner, **kwargs)
        doc = r.to_dict()
        for key in ("status", "stop_reason", "diagnosis", "warnings", "planner", "params",
                    "seed", "threads", "cost", "metrics", "smoothed_metrics", "stats", "trace"):
            assert getattr(r, key) == doc[key], key
        assert r.path.tolist() == doc["path"]
        assert r.solved == (doc["status"] == "solved")
        assert (r.iterations is None) == ("trace" not in kwargs)
        back = pickle.loads(pickle.dumps(r))
        assert back.to_json() == r.to_json()
        assert back.path.tolist() == r.path.tolist()
        assert back.waypoints.tolist() == r.waypoints.tolist()
        assert back.metrics == r.metrics and back.status == r.status


def test_a_map_builds_the_jps_jump_table_once():
    # A Map is warm: its first jps plan builds the table of jump distances, reported apart from
    # runtime_ms; later plans reuse it (the same path as a cold plan).
    m = saco.load_map(str(PAPER20))
    first = m.plan((0, 0), (19, 19), planner="jps").to_dict()["stats"]
    assert first["precompute_bytes"] == 22 * 22 * 8 * 2
    assert first["precompute_ms"] >= 0
    again = m.plan((0, 0), (19, 19), planner="jps").to_dict()["stats"]
    assert "precompute_bytes" not in again and "precompute_ms" not in again
    other = m.plan((1, 1), (19, 19), planner="jps").to_dict()["stats"]
    assert "precompute_bytes" not in other
