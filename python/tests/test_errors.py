"""saco's exceptions as Python classes with the CLI's one-line messages; bad arrays refused."""

import json
import os

import numpy as np
import pytest

import saco
from conftest import PAPER20, cli_error


def test_hierarchy():
    for cls in (saco.ConfigError, saco.ParseError, saco.IoError, saco.LimitError,
                saco.FolderInUseError):
        assert issubclass(cls, saco.Error) and cls.__module__ == "saco"
    assert issubclass(saco.ConfigError, ValueError)
    assert issubclass(saco.IoError, OSError)
    assert not issubclass(saco.ParseError, saco.ConfigError)


def test_unknown_planner_is_a_config_error_with_the_cli_message(cli):
    expected = cli_error(cli, "plan", PAPER20, "--planner", "astra")
    m = saco.load_map(PAPER20)
    with pytest.raises(saco.ConfigError) as e:
        m.plan((0, 0), (19, 19), planner="astra")
    assert str(e.value) == expected


def test_bad_parameter_messages_equal_the_cli(cli):
    m = saco.load_map(PAPER20)
    for given, args in [({"ants": 0}, ["--param", "ants=0"]),
                        ({"antz": 3}, ["--param", "antz=3"]),
                        ({"ants": 2.5}, ["--param", "ants=2.5"])]:
        expected = cli_error(cli, "plan", PAPER20, "--planner", "aco", *args)
        with pytest.raises(saco.ConfigError) as e:
            m.plan((0, 0), (19, 19), planner="aco", params=given)
        assert str(e.value) == expected


def test_blocked_and_outside_endpoints_equal_the_cli(cli):
    m = saco.load_map(PAPER20)
    blocked = np.argwhere(m.grid != 0)[0]
    bx, by = int(blocked[1]), int(blocked[0])
    for start, goal in [((bx, by), (19, 19)), ((0, 0), (20, 3)), ((0, 0), (-1, 0))]:
        expected = cli_error(cli, "plan", PAPER20, "--start", f"{start[0]},{start[1]}",
                             "--goal", f"{goal[0]},{goal[1]}")
        with pytest.raises(saco.ConfigError) as e:
            m.plan(start, goal)
        assert str(e.value) == expected


def test_missing_file_is_an_io_error(cli, tmp_path):
    missing = tmp_path / "nope.txt"
    expected = cli_error(cli, "plan", missing)
    with pytest.raises(saco.IoError) as e:
        saco.load_map(missing)
    assert str(e.value) == expected


def test_malformed_file_is_a_parse_error_with_file_and_line(cli, tmp_path):
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 2\nwidth 2\nmap\n..\n.\n")
    expected = cli_error(cli, "plan", bad)
    with pytest.raises(saco.ParseError) as e:
        saco.load_map(bad)
    assert str(e.value) == expected
    assert e.value.file == str(bad) and e.value.line > 0


def test_too_many_cells_is_a_limit_error(cli):
    expected = cli_error(cli, "plan", PAPER20, "--max-cells", "100")
    with pytest.raises(saco.LimitError) as e:
        saco.load_map(PAPER20, max_cells=100)
    assert str(e.value) == expected
    with pytest.raises(saco.LimitError):
        saco.Map(np.zeros((20, 20)), max_cells=100)


def test_memory_limit_is_a_limit_error():
    m = saco.Map(np.zeros((200, 200)))
    with pytest.raises(saco.LimitError):
        m.plan((0, 0), (199, 199), planner="aco", params={"ants": 1000, "iterations": 100000})


@pytest.mark.parametrize("kwargs", [{"seed": -1}, {"seed": 2**64}, {"seed": 1.5},
                                    {"threads": 0}, {"threads": 257}, {"smooth": "spline"},
                                    {"params": {"ants": "many"}}, {"params": [("ants", 3)]},
                                    {"time_budget": -1.0}, {"time_budget": float("nan")}])
def test_bad_plan_arguments_are_config_errors(kwargs):
    m = saco.load_map(PAPER20)
    with pytest.raises(saco.ConfigError):
        m.plan((0, 0), (19, 19), planner="aco", **kwargs)


@pytest.mark.parametrize("point", [(0,), (0, 1, 2), (0.5, 1), "0,0", 7])
def test_bad_points_are_config_errors(point):
    m = saco.load_map(PAPER20)
    with pytest.raises(saco.ConfigError):
        m.plan(point, (19, 19))


def test_endpoints_default_as_the_cli():
    # None: saco plan's default, 0,0 and the bottom-right cell.
    r = saco.load_map(PAPER20).plan(planner="astar")
    assert r.path[0].tolist() == [0, 0] and r.path[-1].tolist() == [19, 19]


@pytest.mark.parametrize("kwargs", [{"inflate": -1}, {"inflate": float("inf")},
                                    {"format": "gif"}, {"unknown": "maybe"},
                                    {"inflation_rule": "square"}, {"resolution": 0},
                                    {"origin": (1,)}, {"max_cells": 0}])
def test_bad_map_options_are_config_errors(kwargs):
    with pytest.raises(saco.ConfigError):
        saco.load_map(PAPER20, **kwargs)


@pytest.mark.parametrize("array, words", [
    (np.zeros(10), "2-D"),
    (np.zeros((3, 3, 3)), "2-D"),
    (np.zeros((0, 4)), "empty"),
    (np.zeros((4, 0)), "empty"),
    (np.array([["a", "b"], ["c", "d"]]), "dtype"),
    (np.array([[None, 1], [0, 1]], dtype=object), "dtype"),
    (np.zeros((2, 2), dtype=complex), "dtype"),
    (np.float64(1.0), "2-D"),
])
def test_bad_arrays_are_clear_errors(array, words):
    with pytest.raises(saco.ConfigError) as e:
        saco.Map(array)
    assert words in str(e.value)


def test_any_numeric_dtype_and_layout_gives_the_same_grid():
    rng = np.random.default_rng(1)
    base = rng.random((17, 23)) < 0.3
    expected = base.astype(np.uint8)
    for dtype in (bool, np.int8, np.uint8, np.int32, np.int64, np.uint64, np.float32, np.float64):
        assert np.array_equal(saco.Map(base.astype(dtype)).grid, expected), dtype
    # Non-contiguous views: a transpose (Fortran order) and a strided slice.
    big = rng.random((40, 50)) < 0.3
    assert np.array_equal(saco.Map(big.T).grid, big.T.astype(np.uint8))
    assert np.array_equal(saco.Map(big[::3, 1::2]).grid, big[::3, 1::2].astype(np.uint8))
    # Lists convert; NaN is non-zero, hence blocked.
    assert saco.Map([[0, 1], [0, 0]]).grid.tolist() == [[0, 1], [0, 0]]
    assert saco.Map(np.array([[0.0, np.nan]])).grid.tolist() == [[0, 1]]


@pytest.mark.parametrize("point", [(2**70, 0), (0, -2**40), (2**31, 0)])
def test_points_beyond_32_bits_are_config_errors_naming_the_argument(point):
    m = saco.load_map(PAPER20)
    with pytest.raises(saco.ConfigError, match="start .* is outside the map"):
        m.plan(point, (19, 19))
    with pytest.raises(saco.ConfigError, match="goal .* is outside the map"):
        m.plan((0, 0), point)
    assert m.is_free(point) is False


@pytest.mark.parametrize("kwargs, name", [({"threads": 2.7}, "threads"),
                                          ({"threads": True}, "threads"),
                                          ({"threads": "2"}, "threads"),
                                          ({"threads": 2**70}, "threads")])
def test_integer_arguments_refuse_non_integers(kwargs, name):
    m = saco.load_map(PAPER20)
    # A wrong type is named by type, an integer out of range by value, as the CLI says it.
    with pytest.raises(saco.ConfigError,
                       match=f"^{name} (must be an integer, not|[0-9]+ must be in 1..256)"):
        m.plan((0, 0), (19, 19), planner="astar", **kwargs)


def test_integral_floats_are_integers():
    m = saco.load_map(PAPER20)
    assert m.plan((0, 0), (19, 19), planner="astar", threads=2.0).threads == 2
    assert saco.load_map(PAPER20, max_cells=400.0).width == 20


@pytest.mark.parametrize("max_cells", [2.7, True, "400", 0.5])
def test_max_cells_refuses_non_integers(max_cells):
    with pytest.raises(saco.ConfigError, match="^max_cells must be an integer"):
        saco.load_map(PAPER20, max_cells=max_cells)
    with pytest.raises(saco.ConfigError, match="^max_cells must be an integer"):
        saco.Map(np.zeros((3, 3)), max_cells=max_cells)


def test_bench_threads_refuse_non_integers(tmp_path):
    with pytest.raises(saco.ConfigError, match="^threads must be an integer in 1..256"):
        saco.bench({"planners": ["astar"], "maps": [{"file": str(PAPER20)}]}, tmp_path / "b",
                   threads=1.5)


def test_a_file_name_that_is_not_utf8_is_a_file_name(tmp_path):
    """Bytes 0xff 0xfe in a file name: Map.file is the name as os.fsdecode gives it (it names the
    file again), the JSON document has U+FFFD for each such byte, errors escape them; nothing
    raises UnicodeDecodeError or RuntimeError."""
    raw = os.path.join(os.fsencode(tmp_path), b"bad\xff\xfe.txt")
    with open(raw, "wb") as f:
        f.write(b"0 0 0\n0 1 0\n0 0 0\n")
    for path in (raw, os.fsdecode(raw)):
        m = saco.load_map(path)
        assert m.file == os.fsdecode(raw)
        assert saco.load_map(m.file).width == 3  # the name reaches the same file
        assert "bad" in repr(m)
        r = m.plan((0, 0), (2, 2), planner="astar")
        doc = json.loads(r.to_json())
        assert doc["map"]["file"].endswith("bad\ufffd\ufffd.txt")
        assert r.to_dict()["map"]["file"] == doc["map"]["file"]
    with pytest.raises(saco.IoError) as e:
        saco.load_map(os.path.join(os.fsencode(tmp_path), b"missing\xff.txt"))
    assert "missing\\xff.txt" in str(e.value)
