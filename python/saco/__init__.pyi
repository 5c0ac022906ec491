"""Type stubs of the package saco (the runtime docstrings are in __init__.py)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._saco import (
    ConfigError as ConfigError,
    Error as Error,
    FolderInUseError as FolderInUseError,
    IoError as IoError,
    LimitError as LimitError,
    ParseError as ParseError,
    Result as Result,
)

__version__: str
__all__: List[str]

_Path = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]
_Cell = Tuple[int, int]
_ParamValue = Union[bool, int, float, str]

class Map:
    """A map prepared for planning (inflated grid, clearance field, pooled planner objects)."""

    def __init__(
        self,
        array: npt.ArrayLike,
        inflate: Optional[float] = ...,
        *,
        inflation_rule: str = ...,
        resolution: Optional[float] = ...,
        origin: Optional[Sequence[float]] = ...,
        max_cells: Optional[float] = ...,
        robot_radius: Optional[float] = ...,
    ) -> None: ...
    @property
    def width(self) -> int:
        """columns (x)"""
    @property
    def height(self) -> int:
        """rows (y)"""
    @property
    def shape(self) -> Tuple[int, int]:
        """(height, width)"""
    @property
    def file(self) -> str:
        """the path read ('<array>' for an array)"""
    @property
    def format(self) -> str:
        """matrix, movingai, ros, pgm, png, scene or array"""
    @property
    def inflate(self) -> float:
        """the inflation margin in cells"""
    @property
    def frame(self) -> Dict[str, Any]:
        """{name, resolution, origin (x, y, yaw)}: where the grid lies in the world"""
    @property
    def warnings(self) -> List[str]:
        """problems that did not stop the read"""
    @property
    def grid(self) -> npt.NDArray[np.uint8]:
        """read-only (height, width), 1 = blocked: what planners see (inflated)"""
    @property
    def original(self) -> npt.NDArray[np.uint8]:
        """read-only (height, width): the obstacles as read, not inflated"""
    def is_free(self, cell: Sequence[int]) -> bool:
        """True when cell (x, y) is inside the map and free after inflation."""
    def world_to_cell(self, point: Sequence[float]) -> _Cell:
        """The cell (x, y) holding map-frame point (x, y); ConfigError outside the map."""
    def cell_to_world(self, cell: Sequence[int]) -> Tuple[float, float]:
        """The map-frame position of the centre of cell (x, y); ConfigError outside the map."""
    def plan(
        self,
        start: Optional[Sequence[float]] = ...,
        goal: Optional[Sequence[float]] = ...,
        planner: str = ...,
        params: Optional[Mapping[str, _ParamValue]] = ...,
        seed: int = ...,
        threads: int = ...,
        smooth: str = ...,
        time_budget: Optional[float] = ...,
        *,
        frame: str = ...,
        start_index: Optional[int] = ...,
        goal_index: Optional[int] = ...,
        in_margin: str = ...,
        connectivity: int = ...,
        corner: str = ...,
        max_turn: float = ...,
        max_length: float = ...,
        max_memory: Optional[float] = ...,
        max_work: Optional[float] = ...,
        waypoint_spacing: float = ...,
        trace: Optional[Mapping[str, int]] = ...,
        inflation_radius: Optional[float] = ...,
        cost_scaling_factor: Optional[float] = ...,
        cost_travel_multiplier: float = ...,
        costmap: Optional[_Path] = ...,
        costs: Optional["npt.NDArray[np.uint8]"] = ...,
    ) -> Result:
        """Plans from start to goal with saco plan's options and returns a Result."""
    def __reduce__(self) -> Tuple[Any, ...]: ...

def load_map(
    path: _Path,
    inflate: Optional[float] = ...,
    *,
    format: str = ...,
    unknown: str = ...,
    strict: bool = ...,
    max_cells: Optional[float] = ...,
    inflation_rule: Optional[str] = ...,
    resolution: Optional[float] = ...,
    origin: Optional[Sequence[float]] = ...,
    robot_radius: Optional[float] = ...,
) -> Map:
    """Reads a map or a scene and prepares it, with the map options of ``saco plan``."""

def planners(name: Optional[str] = ...) -> List[Dict[str, Any]]:
    """The planners (or one of them) with their parameters: ``saco planners --json``'s list."""

def bench(
    request: Union[_Path, Dict[str, Any], None],
    out_dir: _Path,
    threads: Optional[int] = ...,
    *,
    pictures: bool = ...,
    resume: bool = ...,
) -> Dict[str, Any]:
    """Runs a bench request into out_dir, as ``saco bench REQUEST --out DIR``."""
