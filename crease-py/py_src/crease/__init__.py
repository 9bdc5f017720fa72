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
* ``denoise`` runs any method of the library's registry (``methods()`` lists them and their
  options): the same methods, options, defaults and checks as ``crease denoise``.
* Long calls release the GIL. ``denoise`` calls ``progress(step, energy)`` after every step and
  stops on ``KeyboardInterrupt`` (Ctrl-C): by default it returns the current iterate with a
  report saying cancelled; with ``interrupt="raise"`` it re-raises.
"""

from __future__ import annotations

import json as _json
import keyword as _keyword
import os as _os
import sys as _sys
import textwrap as _textwrap
import time as _time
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
    "methods",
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
        if len(vertices) != len(mesh[0]):
            raise ValueError(
                f"the mesh has {len(mesh[0])} vertices but {len(vertices)} were given"
            )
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


def methods() -> Dict[str, Dict[str, Any]]:
    """The denoising methods of the library's registry, by name, in registry order.

    Each entry is ``{"description": str, "options": {name: {"kind", "choices", "unit",
    "default", "doc"}}}``: ``kind`` is ``"number"``, ``"count"``, ``"flag"`` or ``"choice"``
    (with its words in ``choices``), ``default`` the default as text (``"-"`` or ``"none"``
    when there is none). These are exactly the methods and options ``denoise`` accepts and
    ``crease denoise --method NAME`` runs.
    """
    return {
        m["name"]: {
            "description": m["description"],
            "options": {o["name"]: {k: o[k] for k in o if k != "name"} for o in m["options"]},
        }
        for m in _json.loads(_crease.methods_json())
    }


# Keyword arguments whose option has another name in the registry: a trailing underscore for a
# Python keyword (``lambda_``), and the command line's flag ``--mcf-steps`` for mcf's ``steps``.
_ALIASES = {"mcf_steps": "steps"}


def _option_name(keyword_name: str) -> str:
    if keyword_name.endswith("_") and _keyword.iskeyword(keyword_name[:-1]):
        return keyword_name[:-1]
    return _ALIASES.get(keyword_name, keyword_name)


def _pin_list(pins: Any) -> List[int]:
    if pins is None:
        return []
    p = np.asarray(pins)
    if p.size and p.dtype.kind not in "iu":
        raise ValueError(f"pins must be integer vertex indices, got dtype {p.dtype}")
    p = p.reshape(-1)
    if p.size and int(p.min()) < 0:
        raise ValueError(f"pinned vertex {int(p.min())} does not exist")
    if p.size and int(p.max()) > np.iinfo(np.uint32).max:
        raise ValueError(f"pinned vertex {int(p.max())} does not exist")
    return [int(i) for i in p]


def denoise(
    vertices: Any,
    faces: Any = None,
    method: str = "tagc",
    *,
    pins: Optional[Sequence[int]] = None,
    progress: Any = None,
    interrupt: str = "return",
    **options: Any,
) -> Tuple[np.ndarray, Dict[str, Any]]:
    """Denoise a triangle mesh, as ``crease denoise`` does; returns ``(vertices, report)``.

    ``vertices`` is a new ``float64 (n, 3)`` array (vertex order and faces are kept) and
    ``report`` a dict with the fields of ``crease denoise --report`` for the same method and
    options, less those that describe the command line's invocation (``crease_version``,
    ``command``, ``inputs``, ``outputs``, ``options_given``) and, for the curvature flows, the
    command line's rendering of the report (``stop_reason_text``, ``lengths``); it names the
    ``method`` and its ``strength``. Pass ``vertices, faces`` or one object with ``.vertices``
    and ``.faces``; :func:`with_vertices` makes the result an object of the same type.

    Every method of the library's registry is available (``crease.methods()`` lists them with
    their options), each with its own keyword options, named as the registry names them (the
    command line's flags with ``_`` for ``-``). An option left out, or given as ``None``, takes
    the method's default; an option the method does not have, or a value that does not fit
    it, raises ``ValueError`` naming the option and the method. ``lambda_`` stands for
    ``lambda``, and ``mcf_steps`` (the command line's ``--mcf-steps``) for mcf's ``steps``.
    Every time, step and weight is relative to the mean edge length ``h``.

    Methods and their options (kind, unit, default):

    @METHODS@
    Every method:
      pins: 0-based indices of vertices held fixed (their output positions are their input
        positions, bit for bit); a method that cannot hold them (mcf) raises ``ValueError``
        rather than ignore them. Boundary and non-manifold vertices are held fixed too unless
        the method's ``move_boundary`` is true.
      progress: ``True`` shows the progress on ``sys.stderr``, one line redrawn in place: step,
        energy and elapsed time, with a bar and the time left at the rate so far when the
        method measures how far it is (a noise-level target, a stopping time, iterations);
        a callable ``progress(step, energy)`` is called after every iteration, with the GIL held
        (``energy`` is ``None`` for methods without one: mcf, bnf); returning a false value
        (``False``, ``0``, ``numpy.False_``; ``None`` goes on) stops the run and returns the current iterate, its report saying so (``stop_reason`` /
        ``stop`` ``"cancelled"``, mcf ``cancelled: True``); an exception it raises stops the
        run and propagates.
      interrupt: on ``KeyboardInterrupt`` (Ctrl-C) during the run, ``"return"`` (default)
        returns the current iterate with a report saying cancelled; ``"raise"`` stops the run
        and re-raises ``KeyboardInterrupt``.

    Raises:
      ValueError: bad arrays (shape, dtype, index out of range, NaN), an unknown method, an
        unknown or bad option, or a run that cannot be done (e.g. no noise estimate for the
        discrepancy rule).
    """
    if interrupt not in ("return", "raise"):
        raise ValueError(f"invalid interrupt '{interrupt}' (expected 'return' or 'raise')")
    v, f = _mesh(vertices, faces)
    given: Dict[str, Any] = {}
    given_as: Dict[str, str] = {}
    for key, value in options.items():
        if value is None:
            continue
        name = _option_name(key)
        if name in given:
            raise ValueError(
                f"method `{method}`: option `{name}` is given twice (as `{given_as[name]}` "
                f"and as `{key}`)"
            )
        given[name] = value
        given_as[name] = key
    if progress is not None and not callable(progress) and not progress:
        progress = None  # False, 0: no progress
    bar = _Bar(f"crease {method}") if progress is True else None
    if bar is None and progress is not None and not callable(progress):
        raise TypeError(
            f"progress must be True or callable, got {type(progress).__name__}"
        )
    try:
        out, report_json, interrupted = _crease.denoise(
            v, f, method, given, _pin_list(pins), bar or progress, bar is not None
        )
    except BaseException:
        if bar is not None:
            bar.close("failed")
        raise
    if bar is not None:
        bar.close("cancelled" if interrupted else "done")
    if interrupted and interrupt == "raise":
        raise KeyboardInterrupt
    return out, _json.loads(report_json)


def _duration(seconds: float) -> str:
    """``"42 s"``, ``"3 min 05 s"``."""
    s = int(round(seconds))
    return f"{s} s" if s < 60 else f"{s // 60} min {s % 60:02d} s"


class _Bar:
    """The progress line of ``denoise(..., progress=True)`` on ``sys.stderr``, redrawn in place
    at most five times a second: a bar with the share done and the time left at the rate so
    far when the method measures how far it is towards its stopping rule (a noise-level
    target, a stopping time, a number of iterations), else the step and energy only (a settle
    rule has no share to show); the last line says how the run ended."""

    WIDTH = 30

    def __init__(self, what: str) -> None:
        self.what = what
        self.start = _time.monotonic()
        self.last = -1.0
        self.width = 0
        self.state: Tuple[int, Optional[float]] = (0, None)

    def draw(self, text: str) -> None:
        _sys.stderr.write("\r" + text.ljust(self.width))
        self.width = len(text)
        _sys.stderr.flush()

    def __call__(self, step: int, energy: Optional[float], fraction: Optional[float]) -> bool:
        self.state = (step, energy)
        now = _time.monotonic()
        if now - self.last < 0.2:
            return True
        self.last = now
        elapsed = now - self.start
        e = "" if energy is None else f", E {energy:.6g}"
        if fraction is None:
            at = "started" if step == 0 else f"step {step}"
            self.draw(f"{self.what}: {at}{e}, {_duration(elapsed)}")
            return True
        f = min(max(fraction, 0.0), 1.0)
        filled = int(round(self.WIDTH * f))
        bar = "#" * filled + "-" * (self.WIDTH - filled)
        left = ""
        if 0.0 < f < 1.0 and elapsed >= 0.5:
            left = f", about {_duration(elapsed * (1.0 - f) / f)} left"
        self.draw(
            f"{self.what} [{bar}] {100.0 * f:3.0f}% step {step}{e}, {_duration(elapsed)}{left}"
        )
        return True

    def close(self, how: str) -> None:
        step, energy = self.state
        e = "" if energy is None else f", E {energy:.6g}"
        elapsed = _time.monotonic() - self.start
        self.draw(f"{self.what}: {how} after step {step}{e}, {_duration(elapsed)}")
        _sys.stderr.write("\n")
        _sys.stderr.flush()


def _methods_doc() -> str:
    """The registry's methods and options, for ``denoise``'s docstring."""
    lines = []
    for name, m in methods().items():
        lines += _textwrap.wrap(f'``"{name}"``: {m["description"]}.', 96)
        for opt, spec in m["options"].items():
            kw = opt + "_" if _keyword.iskeyword(opt) else opt
            kind = spec["kind"]
            if spec["choices"]:
                kind = " | ".join(f'``"{c}"``' for c in spec["choices"])
            unit = f", {spec['unit']}" if spec["unit"] else ""
            text = f"{kw} ({kind}{unit}; default {spec['default']}): {spec['doc']}."
            lines += _textwrap.wrap(text, 92, initial_indent="  ", subsequent_indent="    ")
        lines.append("")
    return "\n    ".join(lines)


if denoise.__doc__:  # not under python -OO
    denoise.__doc__ = denoise.__doc__.replace("@METHODS@", _methods_doc())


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
    non-interior vertices. Use it to add the regulariser to your own objective. It is the
    energy of the mesh as given, a function of every vertex: a mesh split along seams is not
    welded here (its seams are boundaries, left out of E), unlike in ``denoise``, ``noise``
    and ``curvature``.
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
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer, got {type(seed).__name__}")
    seed = int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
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


def _path(path: Any) -> str:
    # str, bytes or os.PathLike (pathlib), as open() takes them; str(b"x.obj") is "b'x.obj'"
    if isinstance(path, (str, bytes)) or hasattr(path, "__fspath__"):
        return _os.fsdecode(path)
    raise TypeError(f"path must be a str, bytes or os.PathLike, got {type(path).__name__}")


def read(path: Any, *, attributes: bool = False) -> Tuple[Any, ...]:
    """Read a mesh file (OBJ, OFF, PLY or STL, by extension): ``(vertices, faces)``.

    ``vertices`` is ``float64 (n, 3)``, ``faces`` ``int64 (m, 3)``, in file order (a polygon
    is fan-triangulated: ``k - 2`` triangles for ``k`` vertices). What the reader finds and
    keeps (degenerate faces, boundaries, ...) is issued as :class:`CreaseWarning`. Raises
    ``OSError`` (``FileNotFoundError`` for a missing file) with a message naming the file and
    the line or byte offset.

    With ``attributes=True`` it returns ``(vertices, faces, attributes)``, a dict of what the
    file holds beside positions and faces:

    - ``format``: ``"obj"``, ``"off"``, ``"ply"`` or ``"stl"``;
    - ``colors``: vertex colours, ``float32 (n, 4)`` RGBA in 0-1 (integer PLY colours divided
      by their type's maximum, alpha 1 when the file has none), or ``None``;
    - ``texcoords``: per-vertex texture coordinates ``float64 (n, 2)`` (PLY ``texture_u
      texture_v``, ``u v``, ``s t``; OFF ``ST``; OBJ ``vt`` without seams), or ``None``;
    - ``has_normals``: whether the file stores vertex normals (``write(..., like=)``
      recomputes them from the new vertices);
    - ``vertex_properties``: name -> ``float64 (n,)``, every scalar property of a PLY vertex
      element but ``x y z nx ny nz`` and those read as ``colors`` and ``texcoords``, values as
      stored (scanner ``quality``, ``intensity``, ``confidence`` ...);
    - ``face_properties``: name -> ``float64 (m,)``, one value per triangle: every scalar
      property of a PLY face element (a polygon's value on each of its triangles) and a binary
      STL's 16-bit ``attribute``;
    - ``held``: what the file holds, as ``crease denoise`` names it in its messages.

    Everything listed, and more (list properties, other elements, materials, groups,
    comments), is written back by :func:`write` with ``like=path``; the arrays alone, changed
    or not, by ``write(path, V, F, colors=..., texcoords=..., vertex_properties=...,
    face_properties=...)``.
    """
    v, f, warnings, attrs = _crease.read(_path(path), attributes)
    for w in warnings:
        _warnings.warn(w, CreaseWarning, stacklevel=2)
    if attributes:
        return v, f, attrs
    return v, f


def write(
    path: Any,
    vertices: Any,
    faces: Any = None,
    *,
    like: Any = None,
    colors: Any = None,
    texcoords: Any = None,
    vertex_properties: Optional[Dict[str, Any]] = None,
    face_properties: Optional[Dict[str, Any]] = None,
) -> None:
    """Write a mesh file (format by extension), atomically: nothing half-written on failure.

    Floats are written so that they read back bit-identical. ``like``: the file the mesh was
    read from (its faces, as :func:`read` returned them): everything else it holds (vertex
    colours, normals recomputed from the new vertices, texture coordinates, other properties and
    elements, materials, groups) and its encoding are written with the new vertices, as
    ``crease denoise`` does; what the output's format cannot hold is named in a
    :class:`CreaseWarning`. Raises ``OSError``, and ``ValueError`` when the faces or the vertex
    count are not ``like``'s.

    Without ``like``, data computed elsewhere can be written with the mesh, as :func:`read`
    with ``attributes=True`` gives it: ``colors`` (``(n, 3)`` or ``(n, 4)``, floats in 0-1 or
    integers in 0-255, as trimesh holds them; written as ``uchar red green blue alpha``),
    ``texcoords`` (``(n, 2)``), and ``vertex_properties`` / ``face_properties`` (name -> one
    value per vertex / per face, NaN allowed, e.g. ``{"quality": curvature.k_abs}``, written as
    ``double`` properties). A PLY file holds them all; OBJ and OFF take the colours and texture
    coordinates, and a :class:`CreaseWarning` names what they drop. Raises ``ValueError`` for
    a column of the wrong length, a name that is taken or not a PLY name, or colours or texture
    coordinates that are not finite.
    """
    v, f = _mesh(vertices, faces)
    src = None if like is None else _path(like)
    columns = None
    given = [x is not None for x in (colors, texcoords, vertex_properties, face_properties)]
    if any(given):
        if src is not None:
            raise ValueError(
                "like= writes the data of the file the mesh was read from; colors, texcoords "
                "and properties are for a mesh without one: give one or the other"
            )
        columns = (
            _colors(colors),
            None if texcoords is None else _float_rows(texcoords, 2, "texcoords"),
            _named_columns(vertex_properties, "vertex_properties"),
            _named_columns(face_properties, "face_properties"),
        )
    for w in _crease.write(_path(path), v, f, src, columns):
        _warnings.warn(w, CreaseWarning, stacklevel=2)


def _float_rows(a: Any, k: int, what: str) -> np.ndarray:
    """``a`` as a C-ordered ``float64 (n, k)`` array."""
    arr = np.asarray(a)
    if arr.ndim != 2 or arr.shape[1] != k:
        raise ValueError(f"{what} must have shape (n, {k}), got {arr.shape}")
    return np.ascontiguousarray(arr, dtype=np.float64)


def _colors(colors: Any) -> Optional[np.ndarray]:
    """Colours as RGBA floats in 0-1: integers are read as 0-255, a missing alpha is 1."""
    if colors is None:
        return None
    arr = np.asarray(colors)
    if arr.ndim != 2 or arr.shape[1] not in (3, 4):
        raise ValueError(f"colors must have shape (n, 3) or (n, 4), got {arr.shape}")
    out = arr.astype(np.float64)
    if np.issubdtype(arr.dtype, np.integer):
        out /= 255.0
    if out.shape[1] == 3:
        out = np.hstack([out, np.ones((len(out), 1))])
    return np.ascontiguousarray(out)


def _named_columns(cols: Optional[Dict[str, Any]], what: str) -> List[Tuple[str, np.ndarray]]:
    """``{name: values}`` as ``[(name, float64 (k,))]``, in the dict's order."""
    if cols is None:
        return []
    out = []
    for name, values in cols.items():
        if not isinstance(name, str):
            raise TypeError(f"{what}: names must be str, got {type(name).__name__}")
        arr = np.asarray(values)
        if arr.ndim != 1:
            raise ValueError(f"{what}[{name!r}] must be one-dimensional, got shape {arr.shape}")
        out.append((name, np.ascontiguousarray(arr, dtype=np.float64)))
    return out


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
    progress: Optional[Callable[[int], Any]] = None,
    interrupt: str = "return",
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
    progress: ``progress(step)`` is called before every step (from step 0, the input), with the
      GIL held; returning a false value (``None`` goes on) stops the flow and returns that
      state, the report's ``stop_reason`` ``"cancelled"``; an exception it raises propagates.
    interrupt: on ``KeyboardInterrupt`` (Ctrl-C), ``"return"`` (default) returns the current
      state with ``stop_reason`` ``"cancelled"``; ``"raise"`` re-raises it.
    """
    if interrupt not in ("return", "raise"):
        raise ValueError(f"invalid interrupt '{interrupt}' (expected 'return' or 'raise')")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable, got {type(progress).__name__}")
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
    def number(name: str, v: Any, integer: bool = False) -> Any:
        # the options cross to Rust as JSON: numpy scalars become plain numbers, and a value
        # JSON cannot hold (NaN, inf) or of the wrong type is an error naming the option
        if v is None:
            return None
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise TypeError(f"{name} must be a number, got {type(v).__name__}")
        if integer:
            if isinstance(v, (float, np.floating)) and not float(v).is_integer():
                raise TypeError(f"{name} must be an integer, got {v!r}")
            if v < 0:
                raise ValueError(f"{name} must be a non-negative integer, got {v!r}")
            return int(v)
        f = float(v)
        if not np.isfinite(f):
            raise ValueError(f"{name} must be a finite number, got {f!r}")
        return f

    if lambda_ is None:
        raise TypeError("lambda_ must be a number, got None")
    options = {
        "epsilon": number("epsilon", epsilon),
        "lambda": number("lambda_", lambda_),
        "time": number("time", time),
        "max_steps": number("max_steps", max_steps, integer=True),
        "spacing": number("spacing", spacing),
        "cell": number("cell", cell),
    }
    out, report_json, warning, interrupted = _crease.curve(
        arrays, model, _json.dumps(options), progress
    )
    if interrupted and interrupt == "raise":
        raise KeyboardInterrupt
    if warning:
        _warnings.warn(warning, CreaseWarning, stacklevel=2)
    return out, _json.loads(report_json)
