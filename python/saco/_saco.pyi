"""Type stubs of saco._saco, the extension module (the package saco wraps it)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class Error(Exception):
    """Base of every error saco raises."""

class ConfigError(Error, ValueError):
    """An unknown planner or parameter, an out-of-range value, a bad array or option."""

class IoError(Error, OSError):
    """A file that cannot be opened, read or written."""

class ParseError(Error):
    """A malformed input file; .file and .line say where (line 0: the whole file)."""

    file: str
    line: int

class LimitError(Error):
    """A request above a resource limit (map cells, memory, work)."""

class FolderInUseError(Error):
    """A bench folder another process is using; .holder is its pid (0 when unknown)."""

    holder: int

class Result:
    """The outcome of one plan: the document of ``saco plan --json`` and the paths."""

    @property
    def status(self) -> str:
        """solved, no_path or not_found: the CLI's strings"""
    @property
    def stop_reason(self) -> str:
        """why the planner stopped"""
    @property
    def diagnosis(self) -> Any:
        """what was found wrong when no path was found (None when solved)"""
    @property
    def warnings(self) -> List[str]:
        """what the run tells the user (a start or goal that left the inflation margin), as
        saco plan prints them"""
    @property
    def solved(self) -> bool:
        """status == "solved\""""
    @property
    def planner(self) -> str:
        """the planner's name"""
    @property
    def params(self) -> Dict[str, Any]:
        """the planner's parameters, every one resolved"""
    @property
    def seed(self) -> int:
        """the seed"""
    @property
    def threads(self) -> int:
        """the threads the planner ran on"""
    @property
    def cost(self) -> Any:
        """the path's cost (None without a path)"""
    @property
    def metrics(self) -> Optional[Dict[str, Any]]:
        """the grid path's metrics (length, turns, min_clearance, mean_clearance, path_cost with
        a cost layer...), None without a path"""
    @property
    def costs(self) -> Optional[Dict[str, Any]]:
        """the cost layer's source and settings (saco plan --json's "costs"), None without one"""
    @property
    def smoothed_metrics(self) -> Optional[Dict[str, Any]]:
        """the smoothed path's metrics, None without smoothing or path"""
    @property
    def stats(self) -> Dict[str, Any]:
        """the planner's counters and times (runtime_ms...)"""
    @property
    def trace(self) -> Any:
        """a colony's per-iteration convergence"""
    @property
    def iterations(self) -> Optional[List[Dict[str, Any]]]:
        """with trace=: the best path and pheromone every K iterations, else None"""
    @property
    def path(self) -> npt.NDArray[np.int32]:
        """N x 2 [x, y] cells"""
    @property
    def waypoints(self) -> npt.NDArray[np.float64]:
        """N x 2, the smoothed path (empty without smoothing or path)"""
    def to_dict(self) -> Dict[str, Any]:
        """The document of ``saco plan --json`` as a dict."""
    def to_json(self) -> str:
        """The bytes ``saco plan --json FILE`` writes."""
    def __getstate__(self) -> str: ...
    def __setstate__(self, state: str) -> None: ...

class Map:
    """The native prepared map (saco.Map wraps it)."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def file(self) -> str: ...
    @property
    def format(self) -> str: ...
    @property
    def inflate(self) -> float: ...
    @property
    def frame(self) -> Dict[str, Any]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def grid(self) -> npt.NDArray[np.uint8]: ...
    @property
    def original(self) -> npt.NDArray[np.uint8]: ...
    def is_free(self, x: int, y: int) -> bool: ...
    def world_to_cell(self, x: float, y: float) -> Tuple[int, int]: ...
    def cell_to_world(self, x: int, y: int) -> Tuple[float, float]: ...
    def cached_planners(self) -> int: ...
    def plan(self, options: Dict[str, Any]) -> Result:
        """saco plan on this map: options are PlanRequest's fields (the CLI's long names)."""
    def __reduce__(self) -> Tuple[Any, ...]: ...

class _BenchSession:
    out_dir: str
    text: str
    request_file: str
    working_dir: str
    pending: List[int]
    planned: int
    resumed: int
    @property
    def closed(self) -> bool: ...
    def finish(self, pictures: bool) -> Dict[str, Any]: ...
    def close(self) -> None: ...

def load_map(
    path: bytes,
    inflate: Optional[float],
    format: str,
    unknown: str,
    strict: bool,
    max_cells: Optional[float],
    inflation_rule: Optional[str],
    resolution: Optional[float],
    origin: Optional[Sequence[float]],
    robot_radius: Optional[float],
) -> Map: ...
def map_from_array(
    array: Any,
    inflate: Optional[float],
    inflation_rule: str,
    resolution: Optional[float],
    origin: Optional[Sequence[float]],
    max_cells: Optional[float],
    robot_radius: Optional[float],
) -> Map: ...
def _map_from_state(state: Tuple[Any, ...]) -> Map: ...
def planners(name: Optional[str] = ...) -> Dict[str, Any]: ...
def bench(
    request: Any, out_dir: bytes, threads: Optional[int], pictures: bool, resume: bool
) -> Dict[str, Any]: ...
def _open_bench_session(request: Any, out_dir: str, resume: bool) -> _BenchSession: ...
def _run_runs(
    text: str, request_file: str, working_dir: str, indices: List[int]
) -> List[Tuple[int, str]]: ...
