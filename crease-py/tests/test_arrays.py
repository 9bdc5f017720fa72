"""Arrays in and out: round trips through files, memory orders and dtypes, bad input."""

import numpy as np
import pytest

import crease
from conftest import box, torus


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("ext", ["obj", "off", "ply"])
def test_write_read_round_trip_is_bit_identical(tmp_path, ext):
    v, f = torus(10, 7)
    v = v * np.float64(1.0 / 3.0) + 1e-7  # digits that need the shortest round-trip form
    path = tmp_path / f"m.{ext}"
    crease.write(path, v, f)
    v2, f2 = crease.read(path)
    assert v2.dtype == np.float64 and v2.shape == v.shape and v2.flags.c_contiguous
    assert f2.dtype == np.int64 and f2.shape == f.shape
    assert np.array_equal(bits(v2), bits(v))
    assert np.array_equal(f2, f)
    # Only the output file is left (the write is atomic).
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_denoise_keeps_faces_and_returns_new_array(noisy_box):
    v, f = noisy_box
    before = v.copy()
    out, report = crease.denoise(v, f, max_steps=5)
    assert out.shape == v.shape and out.dtype == np.float64
    assert out is not v and np.array_equal(v, before), "the input is not modified"
    assert report["steps_taken"] == 5 and report["stop_reason"] == "max_steps"
    assert not np.array_equal(out, v)


def test_fortran_order_int32_and_strided_inputs_give_the_same_result(noisy_box):
    v, f = noisy_box
    ref, ref_report = crease.denoise(v, f, max_steps=8)
    wide = np.zeros((len(v), 7))
    wide[:, 2:5] = v
    variants = [
        (np.asfortranarray(v), f),
        (v, f.astype(np.int32)),
        (np.asfortranarray(v), np.asfortranarray(f.astype(np.int32))),
        (v, f.astype(np.uint32)),
        (v, f.astype(np.int16)),
        (wide[:, 2:5], f[:, :]),  # a strided view, not contiguous
        (v.astype(np.float32).astype(np.float64), f),
    ]
    for k, (vv, ff) in enumerate(variants[:-1]):
        out, report = crease.denoise(vv, ff, max_steps=8)
        assert np.array_equal(bits(out), bits(ref)), f"variant {k}"
        assert report["energy_final"] == ref_report["energy_final"]
    # float32 input is converted (rounded to float32 first, so only close).
    out, _ = crease.denoise(v.astype(np.float32), f, max_steps=8)
    assert out.dtype == np.float64


def test_curvature_accepts_fortran_and_int32_too():
    v, f = torus(12, 8)
    a = crease.curvature(v, f)
    b = crease.curvature(np.asfortranarray(v), f.astype(np.int32))
    for name in ["theta", "phi", "k_gauss", "k_plus", "k_minus", "k_abs"]:
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert a.e20 == b.e20


BAD = [
    # (vertices transform, faces transform, substring of the message)
    (lambda v: v[:, :2], None, "shape (n, 3)"),
    (lambda v: v.reshape(-1), None, "shape (n, 3)"),
    (lambda v: v.astype(np.int64), None, "dtype int64"),
    (lambda v: v.astype(np.complex128), None, "dtype complex128"),
    (lambda v: v.astype(str), None, "dtype <U"),
    (None, lambda f: f.astype(np.float64), "integer"),
    (None, lambda f: np.hstack([f, f[:, :1]]), "shape (m, 3)"),
    (None, lambda f: f.reshape(-1), "shape (m, 3)"),
    (None, lambda f: np.vstack([f, [[0, 1, 10**6]]]), "refers to vertex 1000000"),
    (None, lambda f: np.vstack([f, [[0, -1, 2]]]), "refers to vertex -1"),
    (None, lambda f: np.vstack([f, [[0, 1, 2**40]]]), "refers to vertex 1099511627776"),
]


def nan_at(v, value):
    v = v.copy()
    v[5, 1] = value
    return v


BAD += [
    (lambda v: nan_at(v, np.nan), None, "vertex 5 has a non-finite coordinate (NaN)"),
    (lambda v: nan_at(v, np.inf), None, "vertex 5 has a non-finite coordinate (inf)"),
]


@pytest.mark.parametrize("case", range(len(BAD)))
@pytest.mark.parametrize(
    "call",
    [
        lambda v, f: crease.denoise(v, f, max_steps=1),
        lambda v, f: crease.curvature(v, f),
        lambda v, f: crease.energy_and_gradient(v, f),
        lambda v, f: crease.noise(v, f, 0.1),
        lambda v, f: crease.compare((v, f), (v, f)),
        lambda v, f: crease.write("/nonexistent-dir/never.obj", v, f),
    ],
    ids=["denoise", "curvature", "energy_and_gradient", "noise", "compare", "write"],
)
def test_bad_arrays_raise_value_error(case, call):
    v, f = box(2)
    tv, tf, message = BAD[case]
    if tv is not None:
        v = tv(v)
    if tf is not None:
        f = tf(f)
    with pytest.raises(ValueError) as e:
        call(v, f)
    assert message in str(e.value)


def test_index_message_is_the_librarys():
    v, f = box(2)
    f = f.copy()
    f[3, 2] = len(v)
    with pytest.raises(ValueError, match=rf"^face 3 refers to vertex {len(v)}, but the mesh has {len(v)} vertices$"):
        crease.denoise(v, f)


def test_bad_options_raise_value_error(noisy_box):
    v, f = noisy_box
    for kwargs, message in [
        ({"method": "nope"}, "unknown method `nope`"),
        ({"step": 0.9}, "invalid option: max_displacement must be in (0, 0.5]"),
        ({"lambda_": 1.0, "time": 1.0}, "options `time` and `lambda` exclude each other"),
        ({"area": "voronoi"}, "option `area` needs one of barycentric, mixed-voronoi"),
        ({"descent": "fast"}, "option `descent` needs one of hybrid, explicit, sweeps"),
        ({"max_steps": -3}, "option `max_steps` needs a non-negative integer"),
        ({"tolerance": float("nan")}, "option `tolerance` needs a finite number"),
        ({"pins": [len(v)]}, f"pinned vertex {len(v)} does not exist"),
        ({"pins": [-1]}, "pinned vertex -1 does not exist"),
        ({"pins": [2**40]}, f"pinned vertex {2**40} does not exist"),
        ({"pins": [0.5]}, "pins must be integer vertex indices"),
        ({"method": "bnf", "pins": [len(v)]}, f"pinned vertex {len(v)} does not exist"),
        ({"method": "mcf", "lambda_": 1.0}, "option `lambda` does not apply to method `mcf`"),
        ({"no_such_option": 1}, "option `no_such_option` does not apply to method `tagc`"),
        ({"interrupt": "ignore"}, "invalid interrupt"),
    ]:
        with pytest.raises(ValueError, match=None) as e:
            crease.denoise(v, f, **kwargs)
        assert message in str(e.value), kwargs
    with pytest.raises(ValueError, match="invalid energy"):
        crease.energy_and_gradient(v, f, energy="e21")
    with pytest.raises(ValueError, match="sigma must be finite"):
        crease.noise(v, f, -1.0)


def test_missing_and_malformed_files_raise_os_error(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        crease.read(tmp_path / "none.ply")
    assert "none.ply" in str(e.value)
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 x\n")
    with pytest.raises(OSError) as e:
        crease.read(bad)
    assert "bad.obj" in str(e.value) and "line 2" in str(e.value)
    with pytest.raises(OSError, match="unknown mesh format"):
        crease.read(tmp_path / "m.xyz")
    v, f = box(2)
    with pytest.raises(OSError):
        crease.write(tmp_path / "no" / "such" / "dir.obj", v, f)
    assert not (tmp_path / "no").exists()


def test_reader_warnings_are_python_warnings(tmp_path):
    p = tmp_path / "open.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n")
    with pytest.warns(crease.CreaseWarning, match="open.obj"):
        v, f = crease.read(p)
    assert v.shape == (4, 3) and f.tolist() == [[0, 1, 2]]


def test_help_shows_the_options():
    doc = " ".join(crease.denoise.__doc__.split())  # the docstring is wrapped
    for word in ["lambda_", "mcf_steps", "pins", "progress", "KeyboardInterrupt", "crease.methods()"]:
        assert word in doc, word
    for name, method in crease.methods().items():
        assert f'``"{name}"``: {method["description"]}' in doc, name
        for option, spec in method["options"].items():
            keyword = "lambda_" if option == "lambda" else option
            assert f" {keyword} (" in doc and spec["doc"] in doc, (name, option)
    assert "e20" in crease.Curvature.__doc__ or "totals" in crease.Curvature.__doc__


def test_the_registry_lists_every_method_with_its_options():
    registry = crease.methods()
    assert {"tagc", "naive", "mcf", "bnf"} <= set(registry)
    assert set(registry["bnf"]["options"]) >= {"sigma_s", "normal_iterations", "vertex_iterations"}
    for name, method in registry.items():
        assert method["description"]
        for option, spec in method["options"].items():
            assert spec["kind"] in ("number", "count", "flag", "choice"), (name, option)
            assert bool(spec["choices"]) == (spec["kind"] == "choice"), (name, option)


def test_paths_may_be_bytes_or_pathlike_and_other_objects_are_type_errors(tmp_path):
    v, f = box(2)
    path = tmp_path / "U.OBJ"
    # str(b"...") named a format "OBJ'" that does not exist
    crease.write(bytes(path), v, f)
    v2, f2 = crease.read(bytes(path))
    assert np.array_equal(v, v2) and np.array_equal(f, f2)
    v3, _ = crease.read(path)
    assert np.array_equal(v, v3)
    with pytest.raises(TypeError, match="path"):
        crease.read(None)
