"""Map: robot_radius for arrays, the metre helpers, read-only grids, pickling."""

import gc
import pickle
import shutil

import numpy as np
import pytest

import saco
from conftest import MAPS, PAPER20, cli_error, connected_pair

DEPOT = MAPS / "ros" / "depot.yaml"


def same_map(a, b):
    """a and b are equal maps: the same cells, frame, margin, file and warnings."""
    for attr in ("width", "height", "shape", "file", "format", "inflate", "frame", "warnings"):
        assert getattr(a, attr) == getattr(b, attr), attr
    assert np.array_equal(a.grid, b.grid) and np.array_equal(a.original, b.original)


def obstacle_block():
    a = np.zeros((12, 16), dtype=np.uint8)
    a[5:7, 7:9] = 1
    return a


# --- robot_radius ------------------------------------------------------------------------------

def test_array_robot_radius_is_radius_over_resolution_cells():
    a = obstacle_block()
    by_radius = saco.Map(a, robot_radius=0.3, resolution=0.1)
    assert by_radius.inflate == pytest.approx(3.0)
    same_grid = saco.Map(a, 0.3 / 0.1, resolution=0.1)
    assert np.array_equal(by_radius.grid, same_grid.grid)
    assert by_radius.grid.sum() > a.sum()
    # Without a frame a radius is in cells (resolution 1).
    assert saco.Map(a, robot_radius=2).inflate == 2.0


def test_array_robot_radius_matches_load_map(tmp_path):
    a = obstacle_block()
    text = tmp_path / "block.txt"
    text.write_text("\n".join(" ".join(str(v) for v in row) for row in a) + "\n")
    from_file = saco.load_map(text, robot_radius=0.25, resolution=0.1)
    from_array = saco.Map(a, robot_radius=0.25, resolution=0.1)
    assert from_array.inflate == from_file.inflate
    assert np.array_equal(from_array.grid, from_file.grid)


def test_array_robot_radius_and_inflate_are_exclusive_as_for_files():
    with pytest.raises(saco.ConfigError) as from_file:
        saco.load_map(PAPER20, 1, robot_radius=1)
    with pytest.raises(saco.ConfigError) as from_array:
        saco.Map(obstacle_block(), 1, robot_radius=1)
    assert str(from_array.value) == str(from_file.value)
    for bad in (-1, float("nan"), float("inf")):
        with pytest.raises(saco.ConfigError, match="robot_radius .* must be a finite distance"):
            saco.Map(obstacle_block(), robot_radius=bad)


# --- world_to_cell, cell_to_world --------------------------------------------------------------

@pytest.mark.parametrize("origin", [(0.0, 0.0, 0.0), (-3.0, 2.5, 0.0), (1.0, -2.0, 0.7)])
def test_cell_centres_round_trip(origin):
    m = saco.Map(obstacle_block(), resolution=0.25, origin=origin)
    for cell in [(0, 0), (15, 0), (0, 11), (15, 11), (7, 4)]:
        wx, wy = m.cell_to_world(cell)
        assert m.world_to_cell((wx, wy)) == cell
        assert isinstance(wx, float) and isinstance(wy, float)


def test_frame_convention_is_the_library_s():
    # Cell (0, 0) is the top-left cell; the origin is the lower-left corner of the bottom-left
    # cell, y up: its centre is half a cell right of the origin and (height - 0.5) cells up.
    m = saco.Map(np.zeros((4, 6)), resolution=0.5, origin=(10.0, 20.0))
    assert m.cell_to_world((0, 0)) == pytest.approx((10.25, 21.75))
    assert m.cell_to_world((5, 3)) == pytest.approx((12.75, 20.25))
    assert m.world_to_cell((10.0, 20.0)) == (0, 3)
    assert m.world_to_cell((12.99, 21.99)) == (5, 0)
    depot = saco.load_map(DEPOT)
    assert depot.world_to_cell(depot.cell_to_world((3, 5))) == (3, 5)


def test_a_cell_found_by_world_to_cell_plans_as_the_cli_frame_map(cli_json):
    m = saco.load_map(DEPOT)
    start, goal = (0.9, 0.9), (5.0, 3.0)
    doc = cli_json("plan", DEPOT, "--planner", "astar", "--frame", "map",
                   "--start", "{},{}".format(*start), "--goal", "{},{}".format(*goal), "--json", "-")
    r = m.plan(m.world_to_cell(start), m.world_to_cell(goal), planner="astar")
    assert r.path.tolist() == doc["path"]
    assert doc["start"] == list(m.world_to_cell(start))


def test_a_point_outside_the_map_has_the_cli_message(cli):
    m = saco.load_map(DEPOT)
    with pytest.raises(saco.ConfigError, match=r"point \(nan, 0\) is outside the map"):
        m.world_to_cell((float("nan"), 0.0))
    for point in [(-1.0, 0.5), (0.5, 1e6), (3.25, -0.01)]:
        expected = cli_error(cli, "plan", DEPOT, "--frame", "map",
                             "--start", "{!r},{!r}".format(*point), "--goal", "1,1")
        with pytest.raises(saco.ConfigError) as e:
            m.world_to_cell(point)
        assert expected.startswith("start ")
        assert str(e.value) == "point " + expected[len("start "):]


def test_a_cell_outside_the_map_has_the_library_s_message(cli):
    m = saco.load_map(PAPER20)
    expected = cli_error(cli, "plan", PAPER20, "--start", "20,3")
    with pytest.raises(saco.ConfigError) as e:
        m.cell_to_world((20, 3))
    assert str(e.value) == "cell " + expected[len("start "):]
    for bad in [(-1, 0), (0, 2**40)]:
        with pytest.raises(saco.ConfigError, match="outside the map"):
            m.cell_to_world(bad)
    for bad in [(1.5, 2), "ab", (1, 2, 3)]:
        with pytest.raises(saco.ConfigError):
            m.cell_to_world(bad)
    for bad in [("a", 2), 3, (1, 2, 3)]:
        with pytest.raises(saco.ConfigError, match="point must be a pair of numbers"):
            m.world_to_cell(bad)


# --- read-only grids ---------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["grid", "original"])
def test_grids_are_read_only(name):
    m = saco.load_map(PAPER20, 1)
    g = getattr(m, name)
    assert g.dtype == np.uint8 and g.shape == m.shape and not g.flags.writeable
    before = g.copy()
    with pytest.raises(ValueError):
        g[0, 0] = 1 - g[0, 0]
    with pytest.raises(ValueError):
        g.setflags(write=True)
    assert np.array_equal(getattr(m, name), before)
    # A copy is the user's to edit.
    c = g.copy()
    c[0, 0] = 1 - c[0, 0]
    assert not np.array_equal(c, getattr(m, name))


def test_a_grid_keeps_its_map_alive():
    m = saco.Map(obstacle_block(), 1)
    g = m.grid
    expected = g.copy()
    del m
    gc.collect()
    assert np.array_equal(g, expected)


def test_grid_is_the_inflated_one_and_original_the_read_one():
    a = obstacle_block()
    m = saco.Map(a, 1)
    assert np.array_equal(m.original, a)
    assert m.grid.sum() > a.sum()


# --- pickling ----------------------------------------------------------------------------------

def plans(m, pairs, planner="astar", **kw):
    return [m.plan(s, g, planner=planner, **kw).to_dict() for s, g in pairs]


def untimed(docs):
    for d in docs:
        d["stats"] = {k: v for k, v in d["stats"].items() if not k.endswith("_ms")}
    return docs


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_a_loaded_map_pickles_to_an_equal_map(protocol):
    m = saco.load_map(DEPOT, 2)
    copy = pickle.loads(pickle.dumps(m, protocol=protocol))
    assert type(copy) is saco.Map
    same_map(m, copy)
    assert m.frame["resolution"] == 0.05


def test_an_array_map_with_a_frame_pickles_to_an_equal_map():
    m = saco.Map(obstacle_block(), robot_radius=0.2, resolution=0.1, origin=(1, 2, 0.3),
                 inflation_rule="centre")
    copy = pickle.loads(pickle.dumps(m))
    same_map(m, copy)
    assert copy.file == "<array>" and copy.format == "array"
    assert copy.cell_to_world((3, 4)) == m.cell_to_world((3, 4))
    pairs = [((0, 0), (15, 11)), ((15, 0), (0, 11))]
    kw = dict(planner="saco", params={"ants": 6, "iterations": 6}, seed=2)
    assert untimed(plans(copy, pairs)) == untimed(plans(m, pairs))
    assert untimed(plans(copy, pairs, **kw)) == untimed(plans(m, pairs, **kw))


def test_an_unpickled_map_plans_as_the_original_without_its_file(tmp_path):
    # The file is gone before the map is unpickled (a worker without the file).
    local = tmp_path / "paper20.txt"
    shutil.copy(PAPER20, local)
    m = saco.load_map(local)
    data = pickle.dumps(m)
    local.unlink()
    copy = pickle.loads(data)
    same_map(m, copy)
    pairs = [((0, 0), (19, 19)), connected_pair(m)]
    assert untimed(plans(copy, pairs)) == untimed(plans(m, pairs))
    # A colony planner too (its clearance term reads the recomputed clearance field).
    kw = dict(planner="saco", params={"ants": 8, "iterations": 10}, seed=3)
    assert untimed(plans(copy, pairs[:1], **kw)) == untimed(plans(m, pairs[:1], **kw))


def test_a_map_with_unknown_cells_keeps_them(tmp_path):
    # A 4 x 3 ROS map whose cell (2, 1) is unknown (between the thresholds in trinary mode).
    pixels = bytes([254, 254, 254, 254,
                    254, 254, 128, 254,
                    254, 0, 254, 254])
    (tmp_path / "u.pgm").write_bytes(b"P5\n4 3\n255\n" + pixels)
    (tmp_path / "u.yaml").write_text("image: u.pgm\nmode: trinary\nresolution: 0.5\n"
                                     "origin: [0.0, 0.0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.25\n")
    m = saco.load_map(tmp_path / "u.yaml")
    copy = pickle.loads(pickle.dumps(m))
    same_map(m, copy)
    for map_ in (m, copy):
        with pytest.raises(saco.ConfigError, match="unknown cell"):
            map_.plan((2, 1), (0, 0))


def test_a_file_name_that_is_not_utf8_survives_pickling(tmp_path):
    name = tmp_path / b"map-\xff.txt".decode("utf-8", "surrogateescape")
    shutil.copy(PAPER20, name)
    m = saco.load_map(name)
    assert pickle.loads(pickle.dumps(m)).file == m.file == str(name)


def test_a_bad_state_is_refused():
    restore, (state,) = saco.Map(obstacle_block())._map.__reduce__()
    assert restore is saco._native_map_from_state
    state = list(state)
    for broken in (state[:5], [99] + state[1:], state[:8] + [b"\x00"] + state[9:],
                   state[:4] + ["frame"] + state[5:]):
        with pytest.raises(saco.ConfigError, match="not the state of a pickled saco.Map"):
            restore(tuple(broken))
