"""saco in-process: grid path planning (ACO, IACO, SACO, A*, JPS, turn-aware A*) from Python.

Thin bindings over saco's C++ library; the results equal those of the ``saco`` command line
tool for the same map, planner, parameters and seed. See docs/python.md.

    >>> import saco
    >>> m = saco.load_map("data/maps/paper/paper20_recon.txt")
    >>> r = m.plan((0, 0), (19, 19), planner="astar")
    >>> r.status, r.path.shape
"""

import operator
import os

from . import _saco
from ._saco import (  # noqa: F401  (the exception classes are part of the API)
    ConfigError,
    Error,
    FolderInUseError,
    IoError,
    LimitError,
    ParseError,
    Result,
)

__version__ = _saco.__version__

__all__ = [
    "Map",
    "Result",
    "load_map",
    "planners",
    "bench",
    "Error",
    "ConfigError",
    "ParseError",
    "IoError",
    "LimitError",
    "FolderInUseError",
]


_INT32 = range(-2**31, 2**31)


def _cell(point, what):
    """(x, y) of integers (x = column, y = row, as the CLI) -> two ints; a coordinate beyond 32
    bits is outside every map (ConfigError, as the CLI says it)."""
    try:
        x, y = point
        x, y = operator.index(x), operator.index(y)
    except (TypeError, ValueError):
        raise ConfigError(
            f"{what} must be a pair of integers (x = column, y = row), not {point!r}"
        ) from None
    if x not in _INT32 or y not in _INT32:
        raise ConfigError(f"{what} ({x}, {y}) is outside the map")
    return x, y


def _integer(value, what, low, high=None):
    """An integer argument: an int or an integral float (2.0), in low..high (high None: no
    bound); ConfigError naming the argument for anything else (2.7, True, "2", out of range)
    instead of truncating it."""
    bounds = f"in {low}..{high}" if high is not None else f">= {low}"
    problem = ConfigError(f"{what} must be an integer {bounds}, not {value!r}")
    if isinstance(value, bool):
        raise problem
    if isinstance(value, float):
        if not value.is_integer():
            raise problem
        value = int(value)
    try:
        value = operator.index(value)
    except TypeError:
        raise problem from None
    if value < low or (high is not None and value > high):
        raise problem
    return value


def _whole(value):
    """An integral float (2.0) as the int it is; anything else as given (the library says what
    is wrong with it)."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def _max_cells(max_cells):
    """max_cells as the native module takes it (a float: any size, clamped there), checked to
    be a whole number >= 1."""
    return None if max_cells is None else float(_integer(max_cells, "max_cells", 1))


class Map:
    """A map prepared for planning: its inflated grid and planner objects are
    kept, so repeated queries pay no set-up.

    ``Map(array, inflate=None, *, robot_radius=None, ...)`` takes a 2-D array (rows = y,
    columns = x; non-zero = blocked) of any bool, integer or real dtype; ``load_map(path)`` reads
    any map ``saco plan`` reads. A Map never changes once made: ``grid`` and ``original`` are
    read-only views, several threads may plan on one Map, and it pickles (to Dask workers) with
    its prepared grids and frame, not its file.
    """

    __slots__ = ("_map",)

    def __init__(self, array, inflate=None, *, inflation_rule="overlap", resolution=None,
                 origin=None, max_cells=None, robot_radius=None):
        """Prepares ``array`` with a margin of ``inflate`` cells (None: none) or of
        ``robot_radius`` map units (radius / resolution cells; not both), the inflation rule
        (overlap/centre), and the frame ``resolution`` (map units per cell) and ``origin``
        (x, y[, yaw]) of the lower-left corner; ``max_cells`` caps the map's size."""
        self._map = _saco.map_from_array(
            array, None if inflate is None else float(inflate), inflation_rule, resolution,
            None if origin is None else [float(v) for v in origin], _max_cells(max_cells),
            None if robot_radius is None else float(robot_radius))

    @classmethod
    def _wrap(cls, native):
        self = cls.__new__(cls)
        self._map = native
        return self

    def __reduce__(self):
        # The native map pickles its own state (grids, mask, frame); the pool of planners is not
        # state: the copy starts with none.
        return (_restore_map, (self._map,))

    width = property(lambda self: self._map.width, doc="columns (x)")
    height = property(lambda self: self._map.height, doc="rows (y)")
    shape = property(lambda self: (self._map.height, self._map.width), doc="(height, width)")
    file = property(lambda self: self._map.file, doc="the path read ('<array>' for an array)")
    format = property(lambda self: self._map.format, doc="matrix, movingai, ros, pgm, png, "
                      "scene or array")
    inflate = property(lambda self: self._map.inflate, doc="the inflation margin in cells")
    frame = property(lambda self: self._map.frame,
                     doc="{name, resolution, origin (x, y, yaw)}: where the grid lies in the world")
    warnings = property(lambda self: self._map.warnings,
                        doc="problems that did not stop the read (the CLI prints them)")
    grid = property(lambda self: self._map.grid,
                    doc="read-only uint8 array (height, width), 1 = blocked: what planners see "
                        "(inflated); a view of the map's own cells (copy it to edit)")
    original = property(lambda self: self._map.original,
                        doc="read-only uint8 array (height, width): the obstacles as read, not "
                            "inflated")

    def world_to_cell(self, point):
        """The cell (x, y) holding map-frame point (x, y) (map units, e.g. metres), as
        ``saco plan --frame map`` reads ``--start`` (Costmap2D's worldToMap, the origin's yaw
        honoured). ConfigError for a point outside the map, naming the map's extent."""
        try:
            x, y = point
            x, y = float(x), float(y)
        except (TypeError, ValueError):
            raise ConfigError(
                f"point must be a pair of numbers (x, y) in the map frame, not {point!r}"
            ) from None
        return self._map.world_to_cell(x, y)

    def cell_to_world(self, cell):
        """The map-frame position (x, y) (map units) of the centre of cell (x, y) (x = column,
        y = row): the inverse of ``world_to_cell`` for cell centres. ConfigError for a cell
        outside the map."""
        x, y = _cell(cell, "cell")
        return self._map.cell_to_world(x, y)

    def is_free(self, cell):
        """True when cell (x, y) is inside the map and free after inflation."""
        try:
            x, y = _cell(cell, "cell")
        except ConfigError:
            if isinstance(cell, (tuple, list)) and len(cell) == 2:
                return False  # integers beyond 32 bits: outside the map
            raise
        return self._map.is_free(x, y)

    def plan(self, start=None, goal=None, planner="saco", params=None, seed=1, threads=1,
             smooth="prune", time_budget=None, *, frame="grid", start_index=None,
             goal_index=None, in_margin="escape", connectivity=8, corner="no-corner-cutting", max_turn=180.0,
             max_length=0.0, max_memory=None, max_work=None, waypoint_spacing=0.0, trace=None,
             inflation_radius=None, cost_scaling_factor=None, cost_travel_multiplier=0.0,
             costmap=None, costs=None):
        """Plans from start to goal and returns a Result: ``saco plan`` on this map, each keyword
        its option with ``-`` as ``_`` (``max_turn`` is ``--max-turn``), checked by the same
        code with the same messages.

        ``start``, ``goal``: (x, y) cells (x = column, y = row; defaults 0,0 and the bottom-right
        cell), or points in map units with ``frame="map"``; ``start_index``/``goal_index``: the
        paper's 1-based cell index instead; ``in_margin``: a start or goal inside the
        inflation margin (free in the map as read) leaves it by its shortest way out ("escape",
        named in ``Result.warnings``) or is refused ("refuse": ConfigError). ``params`` is a dict {name: value} checked against
        the planner's table (``saco.planners()``); ``smooth`` is none, prune or curve;
        ``connectivity`` 4 or 8; ``corner`` no-corner-cutting, allow-if-one-side-free or allow;
        ``max_turn`` degrees (Eq. 5); ``max_length`` cells, map units with ``frame="map"``
        (Eq. 4; 0 = none); ``time_budget`` seconds (None or 0: none), covering the planner (the
        map is ready) and a cost layer made for the plan; ``max_memory`` MiB and ``max_work``: saco's resource limits;
        ``waypoint_spacing`` map units; ``trace`` {"every": K, "pheromone_size": P} records a
        colony's iterations (``Result.iterations``). The cost layer (docs/environment.md, "Cost
        layers"): ``inflation_radius`` (map units; with ``cost_scaling_factor``, Nav2's default
        10, and the map's ``robot_radius`` as the inscribed radius), or ``costmap`` (a file: a
        PGM/PNG of Nav2 costs or a ROS yaml naming one, of the map's size), or ``costs`` (a
        numpy uint8 array of the map's shape (height, width) holding Nav2 costs, used as it is);
        ``cost_travel_multiplier`` W weighs it (Smac 2D's length x (1 + W cost / 252); 0: binary
        planning). A layer from a file or the inflation is kept on the Map for the next plan
        with the same settings. The GIL is released while the planner runs.
        Raises ConfigError for an unknown planner or parameter, a bad value, or a start or goal
        outside the map or on an obstacle (as ``saco plan``); LimitError when the plan would exceed
        saco's resource limits.
        """
        options = {"start": start, "goal": goal, "start_index": start_index,
                   "goal_index": goal_index, "frame": frame, "in_margin": in_margin,
                   "planner": planner,
                   "params": params, "seed": seed, "threads": _whole(threads),
                   "smooth": smooth, "time_budget": time_budget,
                   "connectivity": _whole(connectivity), "corner": corner,
                   "max_turn": max_turn, "max_length": max_length, "max_memory": max_memory,
                   "max_work": max_work, "waypoint_spacing": waypoint_spacing, "trace": trace,
                   "inflation_radius": inflation_radius,
                   "cost_scaling_factor": cost_scaling_factor,
                   "cost_travel_multiplier": cost_travel_multiplier,
                   # As bytes (os.fsencode): a file name that is not UTF-8 reaches its file.
                   "costmap": None if costmap is None else os.fsencode(costmap),
                   "costs": costs}
        return self._map.plan(options)

    def __repr__(self):
        return (f"saco.Map({self.file!r}, {self.width}x{self.height}, {self.format}, "
                f"inflate={self.inflate:g})")


def _native_map_from_state(state):
    """Unpickles a native map from its state (the native map's __reduce__ names this)."""
    return _saco._map_from_state(state)


def _restore_map(native):
    """Unpickles a Map (its native part already restored)."""
    return Map._wrap(native)


def load_map(path, inflate=None, *, format="auto", unknown="blocked", strict=False,
             max_cells=None, inflation_rule=None, resolution=None, origin=None,
             robot_radius=None):
    """Reads a map (0/1 matrix text, MovingAI .map, ROS .yaml, .pgm, .png, or a .json scene) and
    prepares it, with the options of ``saco plan``: ``inflate`` (cells; None: a scene's own
    margin, else 0), ``format``, ``unknown`` (blocked/free), ``strict``, ``max_cells``,
    ``inflation_rule`` (overlap/centre), ``resolution`` and ``origin`` (x, y[, yaw]) for maps
    without a frame, ``robot_radius`` (map units, instead of inflate).
    """
    # As bytes (os.fsencode): a file name that is not UTF-8 reaches the file it names.
    native = _saco.load_map(os.fsencode(path), None if inflate is None else float(inflate),
                            format, unknown, bool(strict),
                            _max_cells(max_cells), inflation_rule,
                            resolution, None if origin is None else [float(v) for v in origin],
                            robot_radius)
    return Map._wrap(native)


def planners(name=None):
    """The planners (or one of them) with their parameters, defaults and ranges: the list of
    ``saco planners --json``."""
    return _saco.planners(name)["planners"]


def bench(request, out_dir, threads=None, *, pictures=True, resume=False):
    """Runs a bench request (a path, or a dict in the request format of docs/bench.md whose
    relative paths are relative to the working folder) into out_dir, as ``saco bench REQUEST
    --out DIR`` (``resume=True``: ``saco bench --resume DIR``, request may be None). Returns
    {out_dir, runs, planned_runs, resumed_runs, complete, wall_seconds, threads, files, warning,
    summary_markdown}."""
    if request is not None and not isinstance(request, dict):
        request = os.fsencode(request)
    threads = None if threads is None else _integer(threads, "threads", 1, 256)
    return _saco.bench(request, os.fsencode(out_dir), threads, bool(pictures), bool(resume))
