"""Feature-preserving denoising of triangle meshes and planar curves by total absolute curvature.

crease implements the total absolute Gaussian curvature flow of Elsey & Esedoglu (2009), the
geometry analogue of total-variation (ROF) image denoising: it removes noise and keeps creases
and corners, without shrinking the shape. This package is the Python face of the Rust library
and of the ``crease`` command line, numpy in and out.

Conventions:

* Meshes are ``float64 (n, 3)`` vertex arrays and integer ``(m, 3)`` face arrays (0-based, in
  any memory order; ``int32``, ``int64`` or ``uint32`` are read in place, other integer types and
  float32 vertices are converted). Anywhere a ``vertices, faces`` pair is taken, an object with
  ``.vertices`` and ``.faces`` (a ``trimesh.Trimesh``, say) may stand for both;
  :func:`with_vertices` puts new vertices back into such an object.
* Every time, step and weight is relative to the mean edge length ``h``, as on the command
  line; the keyword arguments and their defaults are the command line's.
* Bad arrays raise ``ValueError``; files ``OSError``; messages are the command line's.
* Long calls release the GIL. ``denoise`` calls ``progress(step, energy)`` after every step and
  stops on ``KeyboardInterrupt`` (Ctrl-C): by default it returns the current iterate with
  ``report["stop_reason"] == "cancelled"``; with ``interrupt="raise"`` it re-raises.
"""

from __future__ import annotations

import json as _json
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _crease

__all__ = [
    "Curvature",
    "CreaseWarning",
    "DEFAULT_SEED",
    "compare",
    "curvature",
    "curve",
    "denoise",
    "energy_and_gradient",
    "noise",
    "read",
    "with_vertices",
    "write",
]

__version__: str = _crease.__version__

#: Seed of ``noise`` when none is given (the command line's default).
DEFAULT_SEED: int = _crease.DEFAULT_SEED

_KINDS = np.array(["interior", "boundary", "non_manifold", "isolated"])


class CreaseWarning(UserWarning):
    """A warning of crease: what a reader found and kept (degenerate faces, boundaries, ...)."""


def _vertices_array(vertices: Any) -> np.ndarray:
    a = np.asarray(vertices)
    if a.dtype.kind == "f" and a.dtype != np.float64:
        a = a.astype(np.float64)
    elif a.dtype.kind in "iu" and a.size == 0:
        a = a.astype(np.float64)
    if a.dtype != np.float64:
        raise ValueError(
            f"vertices must be a float64 numpy array of shape (n, 3), got dtype {a.dtype}"
        )
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"vertices must be an array of shape (n, 3), got shape {a.shape}")
    return a


def _faces_array(faces: Any) -> np.ndarray:
    a = np.asarray(faces)
    if a.size == 0 and a.dtype.kind == "f":
        a = a.astype(np.int64)
    if a.dtype.kind not in "iu":
        raise ValueError(
            f"faces must be an integer numpy array of shape (m, 3), got dtype {a.dtype}"
        )
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"faces must be an array of shape (m, 3), got shape {a.shape}")
    if a.dtype not in (np.int32, np.int64, np.uint32):
        if a.dtype.kind == "u" and a.size and int(a.max()) > np.iinfo(np.int64).max:
            raise ValueError(f"face index {int(a.max())} is not a valid vertex index")
        a = a.astype(np.int64)
    return a


def _mesh(vertices: Any, faces: Any = None) -> Tuple[np.ndarray, np.ndarray]:
    """The (vertices, faces) arrays of a pair or of an object with .vertices and .faces."""
    if faces is None:
        if hasattr(vertices, "vertices") and hasattr(vertices, "faces"):
            vertices, faces = vertices.vertices, vertices.faces
        elif isinstance(vertices, tuple) and len(vertices) == 2:
            vertices, faces = vertices
        else:
            raise TypeError(
                "expected vertices and faces arrays, a (vertices, faces) pair, or an object "
                "with .vertices and .faces"
            )
    return _vertices_array(vertices), _faces_array(faces)


def with_vertices(mesh: Any, vertices: np.ndarray) -> Any:
    """A copy of ``mesh`` (an object with ``.vertices`` and ``.faces``) with new vertices.

    A ``trimesh.Trimesh`` comes back as a ``trimesh.Trimesh`` (its ``copy()`` with the vertices
    replaced, so visuals and metadata are kept); a ``(vertices, faces)`` pair comes back as a
    pair. Any other object is copied with its ``copy()`` method (or ``copy.copy``) and its
    ``.vertices`` attribute set.
    """
    vertices = _vertices_array(vertices)
    if isinstance(mesh, tuple) and len(mesh) == 2:
        return vertices, mesh[1]
    if not (hasattr(mesh, "vertices") and hasattr(mesh, "faces")):
        raise TypeError("with_vertices needs an object with .vertices and .faces")
    if len(vertices) != len(mesh.vertices):
        raise ValueError(
            f"the mesh has {len(mesh.vertices)} vertices but {len(vertices)} were given"
        )
    if hasattr(mesh, "copy"):
        out = mesh.copy()
    else:
        import copy

        out = copy.copy(mesh)
    out.vertices = vertices
    return out


def denoise(
    vertices: Any,
    faces: Any = None,
    method: str = "tagc",
    *,
    lambda_: Optional[float] = None,
    time: Optional[float] = None,
    discrepancy: Optional[float] = None,
    max_steps: int = 1000,
    step: float = 0.02,
    tolerance: float = 1e-6,
    wall_clock: Optional[float] = None,
    area: str = "barycentric",
    unprojected: bool = False,
    relax: float = 0.0,
    descent: str = "hybrid",
    pins: Optional[Sequence[int]] = None,
    move_boundary: bool = False,
    mcf_steps: int = 4,
    restore_area: bool = False,
    progress: Optional[Callable[[int, float], Any]] = None,
    interrupt: str = "return",
) -> Tuple[np.ndarray, Dict[str, Any]]:
    """Denoise a triangle mesh, as ``crease denoise`` does; returns ``(vertices, report)``.

    ``vertices`` is a new ``float64 (n, 3)`` array (vertex order and faces are kept) and
    ``report`` a dict with the fields of ``crease denoise --report``. Pass ``vertices, faces``
    or one object with ``.vertices`` and ``.faces``; :func:`with_vertices` makes the result an
    object of the same type.

    Methods: ``"tagc"`` (default) the total absolute Gaussian curvature flow (E20), which keeps
    creases and corners; ``"naive"`` the flow of the naive energy (E19); ``"mcf"`` mean
    curvature motion (implicit, cotangent Laplacian), the baseline that rounds creases.

    Strength (at most one of the three; default: the discrepancy rule with factor 1, which
    stops when the RMS displacement reaches the noise level estimated from the mesh):
      lambda_: fidelity weight, relative (λ / h⁴); descent to a stationary state.
      time: stopping time, relative (t / h⁴ for the curvature flows; t / h² for mcf, default 0.5).
      discrepancy: factor of the discrepancy rule.

    Curvature flows:
      max_steps: maximum number of steps (1000).
      step: largest vertex displacement per step, fraction of the local edge length (0.02).
      tolerance: stop when the energy falls by less than this fraction over 50 steps (1e-6).
      wall_clock: wall-clock limit in seconds (none).
      area: vertex areas, ``"barycentric"`` or ``"mixed-voronoi"``.
      unprojected: move along the full gradient instead of its normal component.
      relax: tangential relaxation per step, fraction of the way to the ring centroid (0).
      descent: ``"hybrid"`` (explicit steps, sweeps where they stall), ``"explicit"``,
        ``"sweeps"``.
      pins: 0-based indices of vertices held fixed.
      move_boundary: let boundary and non-manifold vertices move (held fixed by default).

    mcf:
      mcf_steps: number of implicit steps the time is divided into (4).
      restore_area: rescale to the input's area after each step.

    Control:
      progress: ``progress(step, energy)`` is called after every step of the curvature flows,
        with the GIL held; returning ``False`` stops the run (the current iterate is returned,
        stop reason ``"cancelled"``); an exception it raises stops the run and propagates.
      interrupt: on ``KeyboardInterrupt`` during the run, ``"return"`` (default) returns the
        current iterate with ``report["stop_reason"] == "cancelled"``; ``"raise"`` stops the
        run and re-raises ``KeyboardInterrupt``. (mcf runs a few implicit steps and is not
        interrupted midway.)

    Raises:
      ValueError: bad arrays (shape, dtype, index out of range, NaN) or options.
    """
    if interrupt not in ("return", "raise"):
        raise ValueError(f"invalid interrupt '{interrupt}' (expected 'return' or 'raise')")
    v, f = _mesh(vertices, faces)
    pin_list: List[int] = []
    if pins is not None:
        p = np.asarray(pins)
        if p.size and p.dtype.kind not in "iu":
            raise ValueError(f"pins must be integer vertex indices, got dtype {p.dtype}")
        p = p.reshape(-1)
        if p.size and int(p.min()) < 0:
            raise ValueError(f"pinned vertex {int(p.min())} does not exist")
        pin_list = [int(i) for i in p]
    options = {
        "lambda": lambda_,
        "time": time,
        "discrepancy": discrepancy,
        "max_steps": int(max_steps),
        "step": float(step),
        "tolerance": float(tolerance),
        "wall_clock": wall_clock,
        "area": area,
        "unprojected": bool(unprojected),
        "relax": float(relax),
        "descent": descent,
        "pins": pin_list,
        "move_boundary": bool(move_boundary),
        "mcf_steps": int(mcf_steps),
        "restore_area": bool(restore_area),
    }
    out, report_json, interrupted = _crease.denoise(
        v, f, method, _json.dumps(options), progress
    )
    if interrupted and interrupt == "raise":
        raise KeyboardInterrupt
    return out, _json.loads(report_json)


@dataclass(frozen=True)
class Curvature:
    """Per-vertex discrete curvatures (radians, integrated over the vertex star) and totals.

    ``phi``, ``k_plus``, ``k_minus`` and ``k_abs`` are NaN where ``kind != "interior"``; the
    totals run over interior vertices only. ``report`` holds every field of
    ``crease curvature --json``.
    """

    theta: np.ndarray
    """Total angle Θ at each vertex."""
    phi: np.ndarray
    """Hull angle Φ (NaN unless interior)."""
    k_gauss: np.ndarray
    """Angle defect 2π − Θ (eq. 18)."""
    k_plus: np.ndarray
    """Positive curvature 2π − Φ."""
    k_minus: np.ndarray
    """Negative curvature Θ − Φ."""
    k_abs: np.ndarray
    """Absolute curvature |κ| = k⁺ + k⁻ (eq. 20)."""
    kind: np.ndarray
    """``"interior"``, ``"boundary"``, ``"non_manifold"`` or ``"isolated"`` per vertex."""
    e18: float
    """E18 = Σ k_G (2πχ on a closed surface)."""
    e19: float
    """E19 = Σ |k_G|, the naive energy."""
    e20: float
    """E20 = Σ |κ|, the Banchoff–Kühnel energy (≥ 2π(4 − χ) on a closed surface)."""
    chi: int
    """Euler characteristic V − E + F."""
    report: Dict[str, Any]
    """The fields of ``crease curvature --json``."""


def curvature(vertices: Any, faces: Any = None) -> Curvature:
    """Discrete curvatures of a mesh (``crease curvature``): per-vertex arrays and totals."""
    v, f = _mesh(vertices, faces)
    arrays, kinds, report_json = _crease.curvature(v, f)
    report = _json.loads(report_json)
    return Curvature(
        theta=arrays[0],
        phi=arrays[1],
        k_gauss=arrays[2],
        k_plus=arrays[3],
        k_minus=arrays[4],
        k_abs=arrays[5],
        kind=_KINDS[kinds],
        e18=report["e18"],
        e19=report["e19"],
        e20=report["e20"],
        chi=report["euler_characteristic"],
        report=report,
    )


def energy_and_gradient(
    vertices: Any, faces: Any = None, energy: str = "tagc"
) -> Tuple[float, np.ndarray]:
    """The curvature energy and its gradient with respect to the vertices, ``(E, dE/dv)``.

    ``energy`` is ``"tagc"`` (E20, total absolute curvature, the paper's regulariser) or
    ``"naive"`` (E19). The gradient is a ``float64 (n, 3)`` array in the mesh's units (E is in
    radians and scale invariant, so the gradient scales like 1/length); it is zero at
    non-interior vertices. Use it to add the regulariser to your own objective.
    """
    v, f = _mesh(vertices, faces)
    return _crease.energy_and_gradient(v, f, energy)


def noise(
    vertices: Any,
    faces: Any = None,
    sigma: float = 0.1,
    *,
    seed: int = DEFAULT_SEED,
    direction: str = "normal",
    impulsive: Optional[float] = None,
) -> Tuple[np.ndarray, Dict[str, Any]]:
    """Seeded noise (``crease noise``): returns ``(vertices, report)``.

    sigma: standard deviation, relative to the mean edge length.
    seed: seed of the random stream (the same seed gives the same result on every platform).
    direction: ``"normal"`` (along the vertex normals) or ``"random"``.
    impulsive: displace only this fraction in (0, 1] of the vertices, chosen by the seed.
    """
    v, f = _mesh(vertices, faces)
    out, report_json = _crease.noise(
        v, f, float(sigma), int(seed), direction, None if impulsive is None else float(impulsive)
    )
    return out, _json.loads(report_json)


def compare(result: Any, reference: Any) -> Dict[str, Any]:
    """Quality metrics of ``result`` against ``reference`` (``crease compare --json``).

    Each argument is a ``(vertices, faces)`` pair or an object with ``.vertices`` and
    ``.faces``. Keys: ``mean_angle_deg``, ``ev``, ``rms``, ``hausdorff``, ``volume_change``,
    ``same_faces``, ... (distances relative to the reference's bounding-box diagonal).
    """
    rv, rf = _mesh(result)
    cv, cf = _mesh(reference)
    return _json.loads(_crease.compare(rv, rf, cv, cf))


def read(path: Any) -> Tuple[np.ndarray, np.ndarray]:
    """Read a mesh file (OBJ, OFF, PLY or STL, by extension): ``(vertices, faces)``.

    ``vertices`` is ``float64 (n, 3)``, ``faces`` ``int64 (m, 3)``, in file order. What the
    reader finds and keeps (degenerate faces, boundaries, ...) is issued as
    :class:`CreaseWarning`. Raises ``OSError`` (``FileNotFoundError`` for a missing file) with
    a message naming the file and the line or byte offset.
    """
    v, f, warnings = _crease.read(str(path))
    for w in warnings:
        _warnings.warn(w, CreaseWarning, stacklevel=2)
    return v, f


def write(path: Any, vertices: Any, faces: Any = None) -> None:
    """Write a mesh file (format by extension), atomically: nothing half-written on failure.

    Floats are written so that they read back bit-identical. Raises ``OSError``.
    """
    v, f = _mesh(vertices, faces)
    _crease.write(str(path), v, f)


def curve(
    points: Any,
    model: str = "polygon",
    *,
    epsilon: Optional[float] = None,
    lambda_: float = 0.0,
    time: Optional[float] = None,
    max_steps: Optional[int] = None,
    spacing: Optional[float] = None,
    cell: Optional[float] = None,
) -> Tuple[List[np.ndarray], Dict[str, Any]]:
    """Denoise planar closed curves (``crease curve``): returns ``(polygons, report)``.

    ``points`` is one ``(k, 2)`` array (a closed polygon, the last point joined to the first)
    or a list of them (outer boundaries and holes, in any orientation). ``polygons`` is always
    a list of ``float64 (k, 2)`` arrays, outer boundaries counter-clockwise and holes clockwise.

    model: ``"polygon"`` (explicit polygon flow of Σ√(θ² + ε)) or ``"levelset"``.
    epsilon: regularisation ε (polygon: radians², default 1e-6; level set: 1/cell², 1e-4).
    lambda_: fidelity weight, relative to the length unit (0: the time sets the strength).
    time: stopping time in units of h³ (default 2 for the polygon, 10 for the level set, when
      lambda_ is 0; else until stationary).
    max_steps: step limit.
    spacing: polygon model: first split edges longer than this (input units).
    cell: level set: grid cell size in input units (default half the mean edge length).
    """
    if isinstance(points, np.ndarray) and points.ndim == 2:
        polys = [points]
    elif isinstance(points, (list, tuple)) and points and np.ndim(points[0]) == 1:
        polys = [np.asarray(points)]
    else:
        polys = list(points)
    arrays = []
    for i, p in enumerate(polys):
        a = np.asarray(p)
        if a.dtype.kind in "iuf" and a.dtype != np.float64:
            a = a.astype(np.float64)
        if a.dtype != np.float64:
            raise ValueError(f"polygon {i} must be a float64 array of shape (k, 2), got dtype {a.dtype}")
        if a.ndim != 2 or a.shape[1] != 2:
            raise ValueError(f"polygon {i} must be an array of shape (k, 2), got shape {a.shape}")
        arrays.append(a)
    options = {
        "epsilon": epsilon,
        "lambda": float(lambda_),
        "time": time,
        "max_steps": max_steps,
        "spacing": spacing,
        "cell": cell,
    }
    out, report_json, warning = _crease.curve(arrays, model, _json.dumps(options))
    if warning:
        _warnings.warn(warning, CreaseWarning, stacklevel=2)
    return out, _json.loads(report_json)
