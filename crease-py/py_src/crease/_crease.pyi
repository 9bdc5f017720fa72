"""Stubs of the native module; use the wrappers in ``crease`` instead."""

from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_SEED: int

def denoise(
    vertices: npt.NDArray[np.float64],
    faces: npt.NDArray[Any],
    method: str,
    options: Dict[str, Any],
    pins: List[int],
    progress: Optional[Callable[..., Any]] = None,
    with_fraction: bool = False,
) -> Tuple[npt.NDArray[np.float64], str, bool]: ...
def methods_json() -> str: ...
def curvature(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[Any]
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.uint8], str]: ...
def energy_and_gradient(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[Any], energy: str
) -> Tuple[float, npt.NDArray[np.float64]]: ...
def noise(
    vertices: npt.NDArray[np.float64],
    faces: npt.NDArray[Any],
    sigma: float,
    seed: int,
    direction: str,
    impulsive: Optional[float] = None,
) -> Tuple[npt.NDArray[np.float64], str]: ...
def compare(
    result_vertices: npt.NDArray[np.float64],
    result_faces: npt.NDArray[Any],
    reference_vertices: npt.NDArray[np.float64],
    reference_faces: npt.NDArray[Any],
) -> str: ...
def read(
    path: str, attributes: bool = False
) -> Tuple[
    npt.NDArray[np.float64], npt.NDArray[np.int64], List[str], Optional[Dict[str, Any]]
]: ...
def write(
    path: str,
    vertices: npt.NDArray[np.float64],
    faces: npt.NDArray[Any],
    like: Optional[str] = None,
    columns: Optional[
        Tuple[
            Optional[npt.NDArray[np.float64]],
            Optional[npt.NDArray[np.float64]],
            List[Tuple[str, npt.NDArray[np.float64]]],
            List[Tuple[str, npt.NDArray[np.float64]]],
        ]
    ] = None,
) -> List[str]: ...
def curve(
    polygons: List[npt.NDArray[np.float64]],
    model: str,
    options_json: str,
    progress: Optional[Callable[[int], Any]] = None,
) -> Tuple[List[npt.NDArray[np.float64]], str, Optional[str], bool]: ...
