"""Types of the extension module ``trimule._trimule``; import them from ``trimule``."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, TypedDict, Union

from typing_extensions import Unpack

import numpy as np
import numpy.typing as npt

__version__: str

Path = Union[str, "PathLike[str]"]
Progress = Callable[[int, int], object]
Arrays = Dict[str, npt.NDArray[np.float64]]

class CamSettings(TypedDict, total=False):
    """The CAM functions' settings: the command line's options, underscored (``None`` for the
    default)."""

    eps_threshold: Optional[float]
    samples_per_span: Optional[int]
    samples_per_mm: Optional[float]
    default_feed: Optional[float]
    accel: Optional[float]
    period: Optional[float]
    limit_fraction: Optional[float]
    chord_tolerance: Optional[float]
    axis_tolerance: Optional[float]
    corner_angle: Optional[float]
    axis_turn: Optional[float]
    rotation: Optional[str]
    max_rotation: Optional[float]
    max_samples: Optional[int]
    workpiece_offset: Optional[Sequence[float]]
    workpiece_rotation: Optional[Sequence[float]]

class Machine:
    """A machine trimule knows: the paper's TriMule or a tilting-table mill."""

    @staticmethod
    def default() -> "Machine":
        """The paper's TriMule, as ``trimule`` uses it without ``--robot``."""
    @staticmethod
    def from_toml(path_or_text: Path) -> "Machine":
        """The machine a TOML configuration (its path or its text) names by its ``kind``."""
    @property
    def config(self) -> Dict[str, Any]:
        """The configuration as a ``dict``, keyed as its TOML file is."""
    @property
    def kind(self) -> str:
        """``"trimule"``, ``"table-ac"`` or ``"table-bc"``."""
    @property
    def name(self) -> str:
        """The machine's name for people."""
    @property
    def joints(self) -> List[str]:
        """The five joints' names, in the order ``fk`` takes them."""
    def to_toml(self) -> str:
        """The configuration as TOML text, as ``trimule config show`` prints it."""
    def ik(self, poses: npt.NDArray[np.float64]) -> Arrays:
        """Inverse kinematics of an ``(n, 6)`` array of poses (x, y, z, wx, wy, wz): ``(n,)``
        arrays named as ``trimule ik``'s columns, the rows of one block (a column kept alone
        keeps the block alive)."""
    def fk(self, joints: npt.NDArray[np.float64]) -> Arrays:
        """Forward kinematics of an ``(n, 5)`` array of joints: ``x, y, z, wx, wy, wz``, the
        passive joints and ``iterations``, as ``trimule fk``'s columns."""

def check(
    path: Path,
    *,
    robot: Union[Machine, Path, None] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CamSettings],
) -> Dict[str, Any]:
    """What ``trimule check --format json`` prints, as a ``dict``."""

def fix(
    path: Path,
    out: Path,
    *,
    robot: Union[Machine, Path, None] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CamSettings],
) -> Dict[str, Any]:
    """Writes the corrected file to ``out``; what ``trimule fix --format json`` prints."""

def plan(
    path: Path,
    *,
    robot: Union[Machine, Path, None] = None,
    program: Optional[Path] = None,
    trajectory: Optional[Path] = None,
    simulate: bool = False,
    program_tolerance: Optional[float] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CamSettings],
) -> Dict[str, Any]:
    """The joint motion: ``summary`` (``trimule plan --program P --format json``), ``t``,
    ``joints`` (arrays), ``program`` (the joint NC program's text), ``shortfalls``."""

def paper(
    *,
    robot: Union[Machine, Path, None] = None,
    eps_threshold: Optional[float] = None,
    samples: Optional[int] = None,
    tool_radius: Optional[float] = None,
    feed: Optional[float] = None,
    accel: Optional[float] = None,
    period: Optional[float] = None,
    sim_period: Optional[float] = None,
    limit_fraction: Optional[float] = None,
    rotation: Optional[str] = None,
    progress: Optional[Progress] = None,
) -> Dict[str, Any]:
    """The paper's Section 4 case: what ``trimule paper --format json`` prints."""
