"""Type stubs of the crease package (see ``help(crease)`` for the conventions)."""

from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, TypeVar

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_SEED: int

Method = Literal["tagc", "naive", "mcf"]
EnergyName = Literal["tagc", "naive"]
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.integer[Any]]
MeshLike = Any  # an object with .vertices and .faces, or a (vertices, faces) pair
M = TypeVar("M")

class CreaseWarning(UserWarning): ...

def with_vertices(mesh: M, vertices: npt.ArrayLike) -> M:
    """A copy of ``mesh`` (``.vertices``/``.faces`` object or pair) with new vertices."""

def denoise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    method: Method = "tagc",
    *,
    lambda_: Optional[float] = None,
    time: Optional[float] = None,
    discrepancy: Optional[float] = None,
    max_steps: int = 1000,
    step: float = 0.02,
    tolerance: float = 1e-6,
    wall_clock: Optional[float] = None,
    area: Literal["barycentric", "mixed-voronoi"] = "barycentric",
    unprojected: bool = False,
    relax: float = 0.0,
    descent: Literal["hybrid", "explicit", "sweeps"] = "hybrid",
    pins: Optional[Sequence[int]] = None,
    move_boundary: bool = False,
    mcf_steps: int = 4,
    restore_area: bool = False,
    progress: Optional[Callable[[int, float], Any]] = None,
    interrupt: Literal["return", "raise"] = "return",
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Denoise a triangle mesh as ``crease denoise`` does; returns ``(vertices, report)``."""

class Curvature:
    """Per-vertex discrete curvatures (radians) and their totals."""

    theta: FloatArray
    phi: FloatArray
    k_gauss: FloatArray
    k_plus: FloatArray
    k_minus: FloatArray
    k_abs: FloatArray
    kind: npt.NDArray[np.str_]
    e18: float
    e19: float
    e20: float
    chi: int
    report: Dict[str, Any]

def curvature(vertices: npt.ArrayLike | MeshLike, faces: Optional[npt.ArrayLike] = None) -> Curvature:
    """Discrete curvatures of a mesh (``crease curvature``)."""

def energy_and_gradient(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    energy: EnergyName = "tagc",
) -> Tuple[float, FloatArray]:
    """The curvature energy and its gradient with respect to the vertices."""

def noise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    sigma: float = 0.1,
    *,
    seed: int = ...,
    direction: Literal["normal", "random"] = "normal",
    impulsive: Optional[float] = None,
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Seeded noise (``crease noise``); returns ``(vertices, report)``."""

def compare(result: MeshLike, reference: MeshLike) -> Dict[str, Any]:
    """Quality metrics of ``result`` against ``reference`` (``crease compare --json``)."""

def read(path: Any) -> Tuple[FloatArray, npt.NDArray[np.int64]]:
    """Read a mesh file (OBJ, OFF, PLY or STL): ``(vertices, faces)``."""

def write(path: Any, vertices: npt.ArrayLike | MeshLike, faces: Optional[npt.ArrayLike] = None) -> None:
    """Write a mesh file (format by extension), atomically."""

def curve(
    points: npt.ArrayLike | Sequence[npt.ArrayLike],
    model: Literal["polygon", "levelset"] = "polygon",
    *,
    epsilon: Optional[float] = None,
    lambda_: float = 0.0,
    time: Optional[float] = None,
    max_steps: Optional[int] = None,
    spacing: Optional[float] = None,
    cell: Optional[float] = None,
) -> Tuple[List[FloatArray], Dict[str, Any]]:
    """Denoise planar closed curves (``crease curve``); returns ``(polygons, report)``."""
