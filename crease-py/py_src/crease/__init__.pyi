"""Type stubs of the crease package (see ``help(crease)`` for the conventions)."""

from typing import (
    Any,
    Callable,
    Dict,
    List,
    Literal,
    Optional,
    Sequence,
    Tuple,
    TypedDict,
    TypeVar,
    overload,
)

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_SEED: int

EnergyName = Literal["tagc", "naive"]
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.integer[Any]]
MeshLike = Any  # an object with .vertices and .faces, or a (vertices, faces) pair
M = TypeVar("M")

class CreaseWarning(UserWarning): ...

def with_vertices(mesh: M, vertices: npt.ArrayLike) -> M:
    """A copy of ``mesh`` (``.vertices``/``.faces`` object or pair) with new vertices."""

@overload
def denoise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    method: Literal["tagc", "naive"] = "tagc",
    *,
    discrepancy: Optional[float] = None,
    time: Optional[float] = None,
    lambda_: Optional[float] = None,
    max_steps: Optional[int] = None,
    step: Optional[float] = None,
    tolerance: Optional[float] = None,
    wall_clock: Optional[float] = None,
    area: Optional[Literal["barycentric", "mixed-voronoi"]] = None,
    unprojected: Optional[bool] = None,
    relax: Optional[float] = None,
    descent: Optional[Literal["hybrid", "explicit", "sweeps"]] = None,
    move_boundary: Optional[bool] = None,
    pins: Optional[Sequence[int]] = None,
    progress: Optional[Callable[[int, Optional[float]], Any] | Literal[True]] = None,
    interrupt: Literal["return", "raise"] = "return",
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Curvature flow (tagc: E20, naive: E19); strength: discrepancy (× σ̂, default 1), time (t / h⁴) or lambda_ (λ h⁴)."""

@overload
def denoise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    method: Literal["mcf"] = ...,
    *,
    time: Optional[float] = None,
    steps: Optional[int] = None,
    mcf_steps: Optional[int] = None,
    restore_area: Optional[bool] = None,
    mass: Optional[Literal["voronoi", "barycentric"]] = None,
    pins: Optional[Sequence[int]] = None,
    progress: Optional[Callable[[int, Optional[float]], Any] | Literal[True]] = None,
    interrupt: Literal["return", "raise"] = "return",
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Mean curvature motion; time t / h² (default 0.5), steps (mcf_steps) implicit steps (4)."""

@overload
def denoise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    method: Literal["bnf"] = ...,
    *,
    sigma_s: Optional[float] = None,
    normal_iterations: Optional[int] = None,
    vertex_iterations: Optional[int] = None,
    move_boundary: Optional[bool] = None,
    pins: Optional[Sequence[int]] = None,
    progress: Optional[Callable[[int, Optional[float]], Any] | Literal[True]] = None,
    interrupt: Literal["return", "raise"] = "return",
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Bilateral normal filtering; sigma_s (0.35), normal_iterations (20), vertex_iterations (10)."""

@overload
def denoise(
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    method: str = ...,
    *,
    pins: Optional[Sequence[int]] = None,
    progress: Optional[Callable[[int, Optional[float]], Any] | Literal[True]] = None,
    interrupt: Literal["return", "raise"] = "return",
    **options: Any,
) -> Tuple[FloatArray, Dict[str, Any]]:
    """Any method of the registry (``crease.methods()``) with its options as keywords."""

class MethodOption(TypedDict):
    kind: Literal["number", "count", "flag", "choice"]
    choices: List[str]
    unit: str
    default: str
    doc: str

class MethodInfo(TypedDict):
    description: str
    options: Dict[str, MethodOption]

def methods() -> Dict[str, MethodInfo]:
    """The denoising methods of the library's registry and their options."""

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

class MeshAttributes(TypedDict):
    """What ``read(..., attributes=True)`` finds beside positions and faces."""

    format: Literal["obj", "off", "ply", "stl"]
    colors: Optional[npt.NDArray[np.float32]]
    texcoords: Optional[FloatArray]
    has_normals: bool
    vertex_properties: Dict[str, FloatArray]
    face_properties: Dict[str, FloatArray]
    held: List[str]

@overload
def read(
    path: Any, *, attributes: Literal[False] = False
) -> Tuple[FloatArray, npt.NDArray[np.int64]]:
    """Read a mesh file (OBJ, OFF, PLY or STL): ``(vertices, faces)``."""

@overload
def read(
    path: Any, *, attributes: Literal[True]
) -> Tuple[FloatArray, npt.NDArray[np.int64], MeshAttributes]:
    """Read a mesh file with what it holds beside them: ``(vertices, faces, attributes)``."""

def write(
    path: Any,
    vertices: npt.ArrayLike | MeshLike,
    faces: Optional[npt.ArrayLike] = None,
    *,
    like: Any = None,
    colors: Optional[npt.ArrayLike] = None,
    texcoords: Optional[npt.ArrayLike] = None,
    vertex_properties: Optional[Dict[str, npt.ArrayLike]] = None,
    face_properties: Optional[Dict[str, npt.ArrayLike]] = None,
) -> None:
    """Write a mesh file (format by extension), atomically; ``like`` keeps a file's data, or
    colours, texture coordinates and named per-vertex / per-face values are written with it."""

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
    progress: Optional[Callable[[int], Any]] = None,
    interrupt: Literal["return", "raise"] = "return",
) -> Tuple[List[FloatArray], Dict[str, Any]]:
    """Denoise planar closed curves (``crease curve``); returns ``(polygons, report)``."""
