"""Type stubs of the compiled extension ``hpopt._hpopt`` (PyO3).

Units: mm, N, degrees; travel positive in bump, camber positive top-out,
toe positive toe-in; every value in the geometry's own frame.
"""

from os import PathLike
from typing import Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from .results import Curves, Sensitivity

_Path = Union[str, PathLike]
_Point = Tuple[float, float, float]

class HpoptError(Exception):
    """Every error hpopt raises; its message is the command line's."""

class InputError(HpoptError):
    """Bad input: the message names the file, key or argument, the value and
    what would be valid (the CLI's exit code 2)."""

class SolveError(HpoptError):
    """The mechanism cannot reach what was asked (a travel, a rack position,
    a roll angle), or a solver failed."""

class Geometry:
    """A suspension corner: a validated geometry with its sweeps."""

    @staticmethod
    def load(path: _Path) -> "Geometry":
        """Reads any file hpopt reads (hpopt TOML geometry or study,
        Adams/Car, Chrono JSON, CSV hard points)."""
    @staticmethod
    def from_points(
        points: Mapping[str, _Point],
        *,
        frame: str = "iso8855",
        radius: Optional[float] = None,
        family: Optional[str] = None,
        side: Optional[str] = None,
        unit: str = "mm",
        camber: Optional[float] = None,
        toe: Optional[float] = None,
    ) -> "Geometry":
        """A geometry from named hard points, as ``hpopt import`` builds one
        from a CSV table (names matched by the importer's aliases; ``family``
        one of double_wishbone, macpherson, multilink, five_link,
        semi_trailing_arm; ``radius`` the loaded radius in mm; ``camber`` and
        ``toe`` the static angles in degrees; ``unit`` mm, cm, m or inch)."""
    @property
    def name(self) -> str: ...
    @property
    def family(self) -> str:
        """five_link, double_wishbone, macpherson, trailing_arm, ..."""
    @property
    def frame(self) -> str:
        """``iso8855`` or ``adams``."""
    @property
    def side(self) -> str:
        """``left`` or ``right``."""
    @property
    def path(self) -> str: ...
    @property
    def points(self) -> Dict[str, _Point]:
        """Every hard point: name -> (x, y, z), mm."""
    @property
    def coordinates(self) -> List[str]:
        """Every joint's coordinates (``NAME.x``, ...): the default of
        ``sensitivity``."""
    @property
    def metrics(self) -> List[str]:
        """The catalogue names this geometry makes meaningful (the columns
        of ``hpopt sweep``'s sweep.csv)."""
    @property
    def travel(self) -> Tuple[float, float, int]:
        """The file's bump sweep: (min, max, steps), mm."""
    def with_points(self, moves: Mapping[str, Union[float, _Point]]) -> "Geometry":
        """A moved copy: ``{"A5": (x, y, z)}`` or ``{"A5.z": 1059.5}`` (mm);
        link lengths follow, static camber and toe are kept."""
    def adjusted(
        self,
        lengths: Optional[Mapping[str, float]] = None,
        shims: Optional[Sequence[Tuple[Sequence[str], _Point, float]]] = None,
    ) -> "Geometry":
        """The corner with adjusters set and its design pose solved again
        (``hpopt relocate --adjust/--shim``): ``lengths`` lengthens parts by
        name (``{"tie rod": 1.0}``, mm), ``shims`` moves body points along a
        direction (``[(["uca_front", "uca_rear"], (0, 1, 0), 1.5)]``, mm);
        every moving point is re-placed, the wheel's axis turned with the
        knuckle."""
    def to_toml(self) -> str:
        """Its geometry file (TOML: points, elements, sweeps), as hpopt
        writes one; ``from_toml`` reads it back to the same bits."""
    @staticmethod
    def from_toml(text: str, path: Optional[_Path] = None) -> "Geometry":
        """A geometry from a geometry file's text (``path`` names it in
        messages). Geometries pickle through this pair."""
    def sweep(
        self,
        travel: Optional[Tuple[float, float]] = None,
        steps: Optional[int] = None,
        rack: Optional[float] = None,
        metrics: Optional[Sequence[str]] = None,
    ) -> Curves:
        """The exact bump sweep (``hpopt sweep``'s sweep.csv): catalogue
        name -> 1-D array. ``rack`` holds the rack at that travel (mm)."""
    def steer(
        self,
        rack: Optional[Tuple[float, float]] = None,
        steps: Optional[int] = None,
        metrics: Optional[Sequence[str]] = None,
    ) -> Curves:
        """The steering sweep at design height (steer.csv)."""
    def grid(
        self,
        travel: Optional[Tuple[float, float]] = None,
        steps: Optional[int] = None,
        rack: Optional[Tuple[float, float]] = None,
        rack_steps: Optional[int] = None,
        metrics: Optional[Sequence[str]] = None,
    ) -> Curves:
        """The bump x rack grid (grid.csv; rack step i, travel step j at
        index i * steps + j)."""
    def roll(
        self, angle: Optional[Tuple[float, float]] = None, steps: Optional[int] = None
    ) -> Curves:
        """The axle (this corner and its mirror) rolled (roll.csv)."""
    def sensitivity(
        self,
        metrics: Optional[Sequence[str]] = None,
        coordinates: Optional[Sequence[str]] = None,
        travel: Optional[Tuple[float, float]] = None,
        steps: Optional[int] = None,
    ) -> Sensitivity:
        """Exact derivatives, shape (steps, metrics, coordinates), in the
        metric's unit per mm."""

class Study:
    """An optimisation study, validated as a study file is."""

    def __init__(
        self,
        geometry: Geometry,
        *,
        name: str,
        objective: Mapping[str, object],
        variables: Optional[Sequence[Mapping[str, object]]] = None,
        constraints: Optional[Sequence[Mapping[str, object]]] = None,
        sweep: Optional[Mapping[str, object]] = None,
        solver: Optional[Mapping[str, object]] = None,
        pareto: Optional[Mapping[str, object]] = None,
        robust: Optional[Mapping[str, object]] = None,
    ) -> None:
        """Every keyword is the study file's table of the same name
        (``[objective]``, ``[[variables]]``, ``[[constraints]]``,
        ``[sweep]``, ``[solver]``, ``[pareto]``, ``robust``)."""
    @staticmethod
    def load(path: _Path) -> "Study":
        """Reads a study file."""
    @property
    def name(self) -> str: ...
    @property
    def geometry(self) -> Geometry:
        """The geometry it moves, with the study's sweep."""
    @property
    def variables(self) -> List[str]:
        """The coordinates it moves (``NAME.axis``), in variable order."""
    @property
    def x0(self) -> npt.NDArray[np.float64]:
        """The variables' baseline values, mm."""

def run(study: Union[_Path, Study]) -> dict: ...
def tolerance(
    geometry: _Path, tolerances: _Path, samples: Optional[int] = None, threads: int = 0
) -> Tuple[str, Dict[str, Dict[str, npt.NDArray[np.float64]]]]:
    """(summary.json text, {curve: {tolerance.csv column: array}})."""
def tolerance_shard(
    geometry: _Path,
    tolerances: _Path,
    shard: int,
    shards: int,
    samples: Optional[int] = None,
    threads: int = 0,
) -> Tuple[int, int, str, int, int, int, npt.NDArray[np.uint64], npt.NDArray[np.float64]]: ...
def merge_tolerance(
    geometry: _Path, tolerances: _Path, shards: Sequence[tuple], samples: Optional[int] = None
) -> Tuple[str, Dict[str, Dict[str, npt.NDArray[np.float64]]]]:
    """(summary.json text, {curve: {tolerance.csv column: array}})."""
def kc(path: _Path) -> Tuple[str, Dict[str, Dict[str, npt.NDArray[np.float64]]]]:
    """(summary.json text, {"test/rig": {kc.csv column: array}})."""
def version() -> str:
    """The version of the library the extension was built from."""
