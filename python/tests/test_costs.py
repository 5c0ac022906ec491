"""Cost layers in Map.plan: Nav2's inflation layer, a cost image or ROS yaml costmap, a numpy
array of costs, and what each is checked against."""

import pickle

import numpy as np
import pytest

import saco

# 5 x 3: a lethal column with a gap in the middle row, whose cell costs 200.
COSTS = np.array([[0, 0, 254, 0, 0],
                  [0, 0, 200, 0, 0],
                  [0, 0, 254, 0, 0]], dtype=np.uint8)
GAP = 4.0 + 2.0 * 200.0 / 252.0  # four moves, one into the 200 cell, W = 2


@pytest.fixture()
def free5x3():
    return saco.Map(np.zeros((3, 5), dtype=np.uint8))


def pgm(values):
    h, w = values.shape
    rows = "\n".join(" ".join(str(int(v)) for v in row) for row in values)
    return f"P2\n{w} {h}\n255\n{rows}\n"


def test_a_costs_array_is_the_cost_layer(free5x3):
    r = free5x3.plan((0, 1), (4, 1), planner="astar", costs=COSTS, cost_travel_multiplier=2)
    assert r.solved
    assert r.metrics["path_cost"] == pytest.approx(GAP, rel=1e-12)
    assert "mean_clearance" in r.metrics
    assert r.costs["source"] == "array" and r.costs["costmap"] is None
    assert r.costs["cost_travel_multiplier"] == 2.0
    assert r.to_dict()["costs"] == r.costs
    # Lethal cells are obstacles for the plan only: the Map itself is unchanged.
    assert free5x3.is_free((2, 0))
    plain = free5x3.plan((0, 1), (4, 1), planner="astar")
    assert plain.costs is None and plain.metrics["path_cost"] is None


def test_a_costs_array_in_any_layout(free5x3):
    transposed = np.ascontiguousarray(COSTS.T).T  # Fortran order, same values
    assert not transposed.flags["C_CONTIGUOUS"]
    r = free5x3.plan((0, 1), (4, 1), planner="dijkstra", costs=transposed,
                     cost_travel_multiplier=2)
    assert r.metrics["path_cost"] == pytest.approx(GAP, rel=1e-12)


@pytest.mark.parametrize("costs, what", [
    (COSTS.astype(np.int32), "int32 of shape (3, 5)"),
    (COSTS.astype(float), "float64 of shape (3, 5)"),
    (COSTS.T.copy(), "uint8 of shape (5, 3)"),
    (COSTS[None], "uint8 of shape (1, 3, 5)"),
    (COSTS.tolist(), "list"),
])
def test_a_costs_array_of_another_shape_or_dtype_is_one_value_error(free5x3, costs, what):
    with pytest.raises(ValueError) as e:
        free5x3.plan((0, 1), (4, 1), planner="astar", costs=costs)
    assert isinstance(e.value, saco.ConfigError)
    assert str(e.value) == ("costs must be a numpy uint8 array of the map's shape (3, 5), not "
                            + what)


def test_costs_come_from_one_source(free5x3, tmp_path):
    (tmp_path / "c.pgm").write_text(pgm(COSTS))
    for extra in ({"inflation_radius": 1.0}, {"costmap": tmp_path / "c.pgm"}):
        with pytest.raises(saco.ConfigError, match="not more than one"):
            free5x3.plan((0, 1), (4, 1), planner="astar", costs=COSTS, **extra)
    with pytest.raises(saco.ConfigError, match="cost_travel_multiplier needs a cost layer"):
        free5x3.plan((0, 1), (4, 1), planner="astar", cost_travel_multiplier=1)
    with pytest.raises(saco.ConfigError, match="planners that do: "):
        free5x3.plan((0, 1), (4, 1), planner="jps", costs=COSTS, cost_travel_multiplier=1)


def test_a_costmap_file_and_a_ros_yaml_costmap(tmp_path):
    (tmp_path / "map.pgm").write_text(pgm(np.full((3, 5), 254, dtype=np.uint8)))
    (tmp_path / "map.yaml").write_text("image: map.pgm\nresolution: 0.5\norigin: [1, 2, 0]\n")
    (tmp_path / "costs").mkdir()
    (tmp_path / "costs" / "c.pgm").write_text(pgm(COSTS))
    (tmp_path / "costs" / "c.yaml").write_text("image: c.pgm\nresolution: 0.5\n"
                                               "origin: [1, 2, 0]\n")
    m = saco.load_map(tmp_path / "map.yaml")
    for costmap in (tmp_path / "costs" / "c.pgm", str(tmp_path / "costs" / "c.yaml")):
        r = m.plan((0, 1), (4, 1), planner="astar", costmap=costmap, cost_travel_multiplier=2)
        assert r.metrics["path_cost"] == pytest.approx(GAP, rel=1e-12)
        assert r.costs["source"] == "costmap" and r.costs["costmap"] == str(costmap)
    # Kept for the next plan with the same settings.
    again = m.plan((0, 1), (4, 1), planner="astar", costmap=costmap, cost_travel_multiplier=2)
    assert again.path.tolist() == r.path.tolist()
    (tmp_path / "costs" / "far.yaml").write_text("image: c.pgm\nresolution: 0.5\n"
                                                 "origin: [1, 3, 0]\n")
    with pytest.raises(saco.ParseError) as e:
        m.plan((0, 1), (4, 1), planner="astar", costmap=tmp_path / "costs" / "far.yaml")
    assert str(e.value) == (f"{tmp_path}/costs/far.yaml:3: the costmap's origin [1, 3, 0] is not "
                            f"the map '{tmp_path}/map.yaml''s [1, 2, 0] (a costmap must have "
                            "its map's resolution and origin)")
    with pytest.raises(saco.IoError, match="cannot open"):
        m.plan((0, 1), (4, 1), planner="astar", costmap=tmp_path / "missing.pgm")


def test_the_inflation_layer_uses_the_maps_robot_radius(tmp_path):
    grid = np.zeros((9, 9), dtype=np.uint8)
    grid[4, 4] = 1
    m = saco.Map(grid, robot_radius=1.0)
    r = m.plan((0, 0), (8, 8), planner="astar", inflation_radius=3.0, cost_scaling_factor=1.0,
               cost_travel_multiplier=1.0)
    assert r.costs == {"source": "inflation", "inflation_radius": 3.0,
                       "cost_scaling_factor": 1.0, "inscribed_radius": 1.0, "costmap": None,
                       "cost_travel_multiplier": 1.0}
    # The radius travels with a pickled Map: the same layer, the same plan.
    copy = pickle.loads(pickle.dumps(m))
    c = copy.plan((0, 0), (8, 8), planner="astar", inflation_radius=3.0, cost_scaling_factor=1.0,
                  cost_travel_multiplier=1.0)
    assert c.costs == r.costs and c.path.tolist() == r.path.tolist()
    assert c.metrics == r.metrics
