"""Long calls: progress, cancellation, KeyboardInterrupt, the GIL; trimesh; gradients; curves."""

import os
import re
import signal
import threading
import time

import numpy as np
import pytest

import crease
from conftest import box, torus

# A run that only the wall clock (or the caller) stops.
ENDLESS = dict(time=1e9, tolerance=0.0, max_steps=10**6)


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture
def noisy_torus():
    v, f = torus(48, 24)
    noisy, _ = crease.noise(v, f, 0.2, seed=11)
    return noisy, f


def test_progress_is_called_every_step_with_a_decreasing_energy(noisy_box):
    v, f = noisy_box
    calls = []
    out, report = crease.denoise(v, f, max_steps=12, progress=lambda s, e: calls.append((s, e)))
    # the initialisation (bilateral normal filtering) reports as step 0, before the first step,
    # with the input's energy
    init = [c for c in calls if c[0] == 0]
    assert init and calls[: len(init)] == init
    assert all(e == report["energy_initial"] for _, e in init)
    calls = calls[len(init) :]
    assert 5 <= report["steps_taken"] <= 12
    assert [s for s, _ in calls] == list(range(1, report["steps_taken"] + 1))
    energies = [e for _, e in calls]
    assert all(b <= a for a, b in zip(energies, energies[1:]))
    assert energies[-1] == report["steps"][-1]["energy"]


def test_progress_true_shows_a_line_on_stderr_and_changes_nothing(noisy_box, capsys):
    v, f = noisy_box
    plain, report = crease.denoise(v, f, max_steps=12)
    shown, shown_report = crease.denoise(v, f, max_steps=12, progress=True)
    assert np.array_equal(plain, shown)
    assert shown_report["steps_taken"] == report["steps_taken"]
    err = capsys.readouterr().err
    # one line, redrawn in place; the last drawing says how the run ended
    assert err.startswith("\rcrease tagc") and err.endswith("\n"), repr(err)
    last = err.rstrip("\n").split("\r")[-1]
    steps = report["steps_taken"]
    assert last.startswith(f"crease tagc: done after step {steps}, E "), repr(last)
    # a run towards a target measures how far it is: a bar
    crease.denoise(v, f, max_steps=12, discrepancy=1.0, init="none", progress=True)
    err = capsys.readouterr().err
    assert re.search(r"\[[#-]{30}\] +\d+% step \d+", err), repr(err)
    for method in ("bnf", "mcf"):
        crease.denoise(v, f, method, progress=True)
        err = capsys.readouterr().err
        assert err.startswith(f"\rcrease {method}") and "done after step" in err, repr(err)
    with pytest.raises(TypeError, match="progress must be True or callable"):
        crease.denoise(v, f, progress="yes")
    quiet, _ = crease.denoise(v, f, max_steps=12, progress=False)
    assert np.array_equal(quiet, plain) and capsys.readouterr().err == ""


def test_progress_returning_false_cancels_and_returns_the_iterate(noisy_box):
    v, f = noisy_box
    out, report = crease.denoise(v, f, progress=lambda s, e: s < 3)
    assert report["stop_reason"] == "cancelled" and report["steps_taken"] == 3
    ref, _ = crease.denoise(v, f, max_steps=3)
    assert np.array_equal(bits(out), bits(ref))


def test_bnf_progress_and_cancellation(noisy_box):
    v, f = noisy_box
    calls = []
    out, report = crease.denoise(
        v, f, "bnf", normal_iterations=5, vertex_iterations=4, progress=lambda s, e: calls.append((s, e))
    )
    assert calls == [(s, None) for s in range(1, 10)], "every iteration, no energy"
    assert report["stop"] == "completed"
    # stopped at the third vertex iteration: the iterate of a run with three
    out, report = crease.denoise(v, f, "bnf", normal_iterations=5, vertex_iterations=4, progress=lambda s, e: s < 8)
    assert report["stop"] == "cancelled"
    ref, _ = crease.denoise(v, f, "bnf", normal_iterations=5, vertex_iterations=3)
    assert np.array_equal(bits(out), bits(ref))


def test_mcf_is_cancelled_between_implicit_steps(noisy_box):
    v, f = noisy_box
    out, report = crease.denoise(v, f, "mcf", steps=4, progress=lambda s, e: s < 2)
    assert report["cancelled"] is True and len(report["steps"]) == 2
    full, full_report = crease.denoise(v, f, "mcf", steps=4)
    assert full_report["cancelled"] is False and len(full_report["steps"]) == 4
    assert not np.array_equal(bits(out), bits(full)) and not np.array_equal(bits(out), bits(v))


def test_an_exception_in_progress_propagates(noisy_box):
    v, f = noisy_box

    def progress(step, energy):
        if step == 2:
            raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        crease.denoise(v, f, progress=progress)


@pytest.fixture
def sigint_raises():
    """Python's own SIGINT handler for the test's duration: a shell that starts a job in the
    background without job control makes it ignore SIGINT, and Python then installs none."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _interrupt_after_start():
    """A progress callable and a thread that sends SIGINT once the run has started."""
    started = threading.Event()

    def progress(step, energy):
        started.set()

    def killer():
        if started.wait(60):
            time.sleep(0.2)
            os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=killer, daemon=True).start()
    return progress


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name == "nt", reason="POSIX signals")
def test_keyboard_interrupt_stops_the_run_and_returns_the_iterate(noisy_torus, sigint_raises):
    v, f = noisy_torus
    t0 = time.perf_counter()
    out, report = crease.denoise(v, f, wall_clock=60.0, progress=_interrupt_after_start(), **ENDLESS)
    assert time.perf_counter() - t0 < 30
    assert report["stop_reason"] == "cancelled"
    assert 0 < report["steps_taken"] < 10**6
    assert np.all(np.isfinite(out)) and not np.array_equal(out, v)


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name == "nt", reason="POSIX signals")
def test_keyboard_interrupt_is_re_raised_when_asked(noisy_torus, sigint_raises):
    v, f = noisy_torus
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        crease.denoise(
            v, f, wall_clock=60.0, progress=_interrupt_after_start(), interrupt="raise", **ENDLESS
        )
    assert time.perf_counter() - t0 < 30


def test_the_gil_is_released_during_denoise(noisy_torus):
    v, f = noisy_torus
    done = threading.Event()
    result = {}

    def work():
        result["report"] = crease.denoise(v, f, wall_clock=1.5, **ENDLESS)[1]
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    time.sleep(0.2)  # the worker is now inside the Rust call
    spins = 0
    while not done.is_set():
        spins += 1  # pure Python work: runs only while the worker does not hold the GIL
    worker.join()
    assert result["report"]["stop_reason"] == "wall_clock"
    assert spins > 10_000, f"the main thread ran only {spins} iterations during the run"


def test_trimesh_goes_in_and_comes_out(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    v, f = box(5)
    noisy, _ = crease.noise(v, f, 0.2, seed=5)
    mesh = trimesh.Trimesh(vertices=noisy, faces=f, process=False)
    out, report = crease.denoise(mesh, max_steps=6)
    ref, _ = crease.denoise(noisy, f, max_steps=6)
    assert np.array_equal(bits(out), bits(ref))
    clean = crease.with_vertices(mesh, out)
    assert type(clean) is trimesh.Trimesh and clean is not mesh
    assert np.array_equal(bits(clean.vertices), bits(out))
    assert np.array_equal(clean.faces, f)
    assert np.array_equal(bits(mesh.vertices), bits(noisy)), "the input mesh is unchanged"
    c = crease.curvature(clean)
    assert c.e20 == crease.curvature(out, f).e20
    assert crease.compare(clean, mesh)["same_faces"]
    path = tmp_path / "clean.ply"
    crease.write(path, clean)
    back = trimesh.load(path, process=False)
    assert np.array_equal(back.vertices, out) and np.array_equal(back.faces, f)
    sphere = trimesh.creation.icosphere(subdivisions=2)
    assert np.isclose(crease.curvature(sphere).e20, 4 * np.pi, rtol=1e-9)  # convex: 4π
    pair = crease.with_vertices((noisy, f), out)
    assert pair[0] is not noisy and np.array_equal(pair[1], f)


def test_energy_gradient_matches_finite_differences():
    v, f = torus(16, 10)
    v, _ = crease.noise(v, f, 0.05, seed=2)
    e, g = crease.energy_and_gradient(v, f)
    assert g.shape == v.shape and g.dtype == np.float64
    assert np.isclose(e, crease.curvature(v, f).e20, rtol=1e-12)
    h = 1e-6
    for i in [0, 17, 60, 101]:
        for k in range(3):
            vp, vm = v.copy(), v.copy()
            vp[i, k] += h
            vm[i, k] -= h
            fd = (crease.energy_and_gradient(vp, f)[0] - crease.energy_and_gradient(vm, f)[0]) / (2 * h)
            assert abs(fd - g[i, k]) < 1e-4 * max(1.0, abs(fd)), (i, k, fd, g[i, k])
    e19, g19 = crease.energy_and_gradient(v, f, energy="naive")
    assert np.isclose(e19, crease.curvature(v, f).e19, rtol=1e-12)


def _square(n=40, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 4, 4 * n, endpoint=False)
    pts = []
    for s in t:
        side, u = int(s), s - int(s)
        pts.append([(u, 0), (1, u), (1 - u, 1), (0, 1 - u)][side])
    pts = np.asarray(pts, dtype=np.float64)
    return pts + noise * rng.standard_normal(pts.shape) / n


def test_curve_polygon_model_removes_noise_and_keeps_orientation():
    noisy = _square(noise=0.3, seed=1)
    polys, report = crease.curve(noisy[::-1])  # clockwise input
    assert len(polys) == 1 and polys[0].shape[1] == 2 and polys[0].dtype == np.float64
    x, y = polys[0][:, 0], polys[0][:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area > 0.9, "counter-clockwise, about the unit square"
    assert report["model"] == "polygon" and report["steps"]


def test_curve_with_a_hole_and_the_level_set():
    outer = _square() * 3.0
    hole = _square()[::-1] + 1.0
    polys, _ = crease.curve([outer, hole], time=0.5)
    assert len(polys) == 2
    polys, report = crease.curve(_square(noise=0.2, seed=3), model="levelset", max_steps=30)
    assert report["model"] == "levelset" and len(polys) >= 1
    with pytest.raises(ValueError, match="distinct point"):
        crease.curve(np.array([[0.0, 0.0], [1.0, 0.0]]))
    with pytest.raises(ValueError, match="shape"):
        crease.curve(np.zeros((5, 3)))


def test_any_false_value_from_progress_cancels_and_none_goes_on(noisy_box):
    v, f = noisy_box
    for false in (np.False_, 0):
        _, report = crease.denoise(
            v, f, progress=lambda step, e, false=false: false if step >= 2 else True
        )
        assert report["stop_reason"] == "cancelled" and report["steps_taken"] == 2, false
    # a callback without a return value does not stop the run
    _, report = crease.denoise(v, f, max_steps=4, progress=lambda step, e: None)
    assert report["stop_reason"] != "cancelled"


def test_curve_progress_cancels_and_ctrl_c_returns_or_raises():
    noisy = _square(noise=0.3, seed=1)
    for model in ("polygon", "levelset"):
        seen = []
        polys, report = crease.curve(
            noisy, model, progress=lambda step: seen.append(step) or step < 3
        )
        assert seen == [0, 1, 2, 3], (model, seen)
        assert report["stop_reason"] == "cancelled" and report["steps"] == 3, model
        assert len(polys) >= 1 and np.all(np.isfinite(polys[0]))
        # a callback without a return value goes on
        _, report = crease.curve(noisy, model, max_steps=5, progress=lambda step: None)
        assert report["stop_reason"] == "max_steps", (model, report["stop_reason"])

        def ctrl_c(step):
            if step == 2:
                raise KeyboardInterrupt

        _, report = crease.curve(noisy, model, progress=ctrl_c)
        assert report["stop_reason"] == "cancelled" and report["steps"] == 2, model
        with pytest.raises(KeyboardInterrupt):
            crease.curve(noisy, model, progress=ctrl_c, interrupt="raise")
        with pytest.raises(ZeroDivisionError):
            crease.curve(noisy, model, progress=lambda step: 1 / 0)
    with pytest.raises(TypeError, match="callable"):
        crease.curve(noisy, progress=3)
    with pytest.raises(ValueError, match="interrupt"):
        crease.curve(noisy, interrupt="never")


def test_curve_options_are_checked_before_the_run():
    sq = _square()
    # a spacing or cell far below the shape's size asked for more memory than there is and
    # aborted the process
    with pytest.raises(ValueError, match="spacing"):
        crease.curve(sq, spacing=1e-9)
    with pytest.raises(ValueError, match="cell"):
        crease.curve(sq, "levelset", cell=1e-6)
    # options of the other model are errors, as on the command line
    with pytest.raises(ValueError, match="level-set"):
        crease.curve(sq, cell=0.1)
    with pytest.raises(ValueError, match="polygon model"):
        crease.curve(sq, "levelset", spacing=0.1)
    # values JSON cannot hold, and numpy scalars
    with pytest.raises(ValueError, match="time must be a finite"):
        crease.curve(sq, time=float("nan"))
    with pytest.raises(TypeError, match="lambda_"):
        crease.curve(sq, lambda_=None)
    a, _ = crease.curve(sq, max_steps=np.int64(5), time=np.float32(0.5))
    b, _ = crease.curve(sq, max_steps=5, time=0.5)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))


def test_noise_seed_and_with_vertices_are_checked(noisy_box):
    v, f = noisy_box
    with pytest.raises(ValueError, match="seed"):
        crease.noise(v, f, 0.1, seed=-1)
    with pytest.raises(TypeError, match="seed"):
        crease.noise(v, f, 0.1, seed=1.7)
    a, _ = crease.noise(v, f, 0.1, seed=np.uint64(7))
    b, _ = crease.noise(v, f, 0.1, seed=7)
    assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="vertices"):
        crease.with_vertices((v, f), v[:-1])


def test_write_like_keeps_the_data_of_the_file_read(tmp_path):
    # a coloured ascii PLY with texture coordinates and a comment, read, moved, written back
    # with like=: everything but the positions comes from the file, in its encoding
    src = tmp_path / "in.ply"
    src.write_text(
        "ply\nformat ascii 1.0\ncomment from a scanner\nelement vertex 4\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property float s\nproperty float t\nproperty float quality\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 255 0 0 0.1 0.2 1\n1 0 0 0 255 0 0.9 0.2 2\n0 1 0 0 0 255 0.1 0.8 3\n"
        "0 0 1 9 9 9 0.5 0.5 4\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
    )
    v, f = crease.read(src)
    moved = v * 2.0 + 0.5
    out = tmp_path / "out.ply"
    crease.write(out, moved, f, like=src)
    text = out.read_text()
    assert text.startswith("ply\nformat ascii 1.0\ncomment from a scanner\n"), text
    assert "property float quality" in text and "property float s" in text
    body = text.split("end_header\n")[1].splitlines()
    assert [float(x) for x in body[1].split()] == [2.5, 0.5, 0.5, 0, 255, 0, 0.9, 0.2, 2], body[1]
    v2, f2 = crease.read(out)
    assert np.array_equal(v2, moved.astype(np.float32).astype(np.float64)) and np.array_equal(f2, f)
    # into another format: the colours and texture coordinates carry over, the rest is named
    obj = tmp_path / "out.obj"
    with pytest.warns(crease.CreaseWarning, match="quality"):
        crease.write(obj, moved, f, like=src)
    lines = obj.read_text().splitlines()
    assert sum(l.startswith("vt ") for l in lines) == 4 and "f 1/1 3/3 2/2" in lines
    # without like, only positions and faces
    plain = tmp_path / "plain.ply"
    crease.write(plain, moved, f)
    assert "red" not in plain.read_bytes().split(b"end_header")[0].decode()
    # faces or a vertex count that are not the file's are refused, and nothing is written
    bad = tmp_path / "bad.ply"
    with pytest.raises(ValueError, match="faces"):
        crease.write(bad, moved, f[::-1], like=src)
    with pytest.raises(ValueError, match="vertices"):
        crease.write(bad, np.vstack([moved, [[5.0, 5.0, 5.0]]]), f, like=src)
    assert not bad.exists()
    with pytest.raises(FileNotFoundError):
        crease.write(bad, moved, f, like=tmp_path / "missing.ply")


def test_read_gives_what_the_file_holds_as_arrays(tmp_path):
    # a binary PLY with colours, texture coordinates, a scanner quality, normals, a quad and a
    # per-face label: every column comes back as an array, in file order
    src = tmp_path / "scan.ply"
    header = (
        "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property float texture_u\nproperty float texture_v\nproperty double quality\n"
        "element face 5\nproperty list uchar int vertex_indices\nproperty ushort label\n"
        "end_header\n"
    ).encode()
    pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1)]
    vrec = np.dtype([("p", "<f4", 3), ("n", "<f4", 3), ("c", "u1", 3), ("uv", "<f4", 2), ("q", "<f8")])
    verts = np.zeros(5, dtype=vrec)
    verts["p"] = pts
    verts["n"] = (0, 0, 1)
    verts["c"] = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (51, 102, 153), (0, 0, 0)]
    verts["uv"] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
    verts["q"] = [0.5, 1.5, 2.5, 3.5, 4.5]
    body = verts.tobytes()
    for face, label in [
        ([0, 3, 2, 1], 7), ([0, 1, 4], 8), ([1, 2, 4], 9), ([2, 3, 4], 10), ([3, 0, 4], 11)
    ]:
        body += bytes([len(face)]) + np.asarray(face, "<i4").tobytes() + np.uint16(label).tobytes()
    src.write_bytes(header + body)
    with pytest.warns(crease.CreaseWarning, match="polygon"):
        v, f, a = crease.read(src, attributes=True)
    assert v.shape == (5, 3) and f.shape == (6, 3)
    assert a["format"] == "ply" and a["has_normals"]
    assert a["colors"].dtype == np.float32 and a["colors"].shape == (5, 4)
    assert np.allclose(a["colors"][3], [0.2, 0.4, 0.6, 1.0])
    assert np.array_equal(a["texcoords"], verts["uv"].astype(np.float64))
    # the other vertex properties (those read as colours and texture coordinates are not
    # given twice)
    props = a["vertex_properties"]
    assert list(props) == ["quality"]
    assert np.array_equal(props["quality"], verts["q"])
    # the quad's label on both of its triangles
    assert a["face_properties"]["label"].tolist() == [7, 7, 8, 9, 10, 11]
    assert any("quality" in h for h in a["held"]), a["held"]
    # the arrays as read go back out as they are
    again = tmp_path / "again.ply"
    crease.write(
        again, v, f, colors=a["colors"], texcoords=a["texcoords"],
        vertex_properties=a["vertex_properties"], face_properties=a["face_properties"],
    )
    _, _, b = crease.read(again, attributes=True)
    for key in ("colors", "texcoords"):
        assert np.array_equal(b[key], a[key]), key
    assert list(b["vertex_properties"]) == ["quality"]
    assert np.array_equal(b["vertex_properties"]["quality"], verts["q"])
    assert np.array_equal(b["face_properties"]["label"], a["face_properties"]["label"])
    # read without attributes: the same two arrays
    with pytest.warns(crease.CreaseWarning, match="polygon"):
        v2, f2 = crease.read(src)
    assert np.array_equal(v, v2) and np.array_equal(f, f2)
    # a plain file: nothing beside positions and faces
    plain = tmp_path / "plain.off"
    crease.write(plain, v, f)
    _, _, b = crease.read(plain, attributes=True)
    assert b["format"] == "off" and b["colors"] is None and b["texcoords"] is None
    assert not b["has_normals"] and b["vertex_properties"] == {} and b["face_properties"] == {}
    assert b["held"] == []
    # an OBJ with vertex colours and per-vertex vt
    obj = tmp_path / "c.obj"
    obj.write_text(
        "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 0.5 0.5 0.5\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 3/3 2/2\nf 1/1 2/2 4/4\nf 1/1 4/4 3/3\nf 2/2 3/3 4/4\n"
    )
    _, _, c = crease.read(obj, attributes=True)
    assert c["format"] == "obj" and c["colors"][3].tolist() == [0.5, 0.5, 0.5, 1.0]
    assert c["texcoords"].tolist() == [[0, 0], [1, 0], [0, 1], [1, 1]]
    assert c["vertex_properties"] == {}


def test_a_triangle_soup_is_welded_for_the_run(noisy_box):
    # every face with its own three corners, as some exporters write a mesh: the copies of a
    # vertex are welded for the run and all move to its new position
    v, f = noisy_box
    soup_v = v[f.reshape(-1)]
    soup_f = np.arange(3 * len(f), dtype=np.int64).reshape(-1, 3)
    out, report = crease.denoise(soup_v, soup_f)
    assert report["welded_vertices"] == len(soup_v) - len(v)
    assert out.shape == soup_v.shape
    moved = np.linalg.norm(out - soup_v, axis=1) > 0
    assert moved.mean() > 0.5
    # every copy of a vertex is at one position
    for k in range(len(v)):
        copies = out[f.reshape(-1) == k]
        assert np.all(copies == copies[0]), k
    # the same result as the mesh itself, corner by corner
    ref, _ = crease.denoise(v, f)
    assert np.array_equal(out, ref[f.reshape(-1)])
    # the curvatures are the welded surface's, kinds included
    k, ks = crease.curvature(v, f), crease.curvature(soup_v, soup_f)
    assert np.isclose(ks.e20, k.e20, rtol=1e-12) and np.all(ks.kind == "interior")
    assert np.allclose(ks.k_abs, k.k_abs[f.reshape(-1)], rtol=1e-12, atol=1e-15)


def test_write_takes_colours_texture_coordinates_and_named_columns(tmp_path, noisy_box):
    # data computed in numpy written with the mesh, and read back as it went in
    v, f = noisy_box
    k = crease.curvature(v, f)
    rgb = (np.arange(len(v) * 3).reshape(-1, 3) % 256).astype(np.uint8)  # trimesh-style
    uv = np.stack([np.linspace(0, 1, len(v)), np.full(len(v), 0.25)], axis=1)
    label = (np.arange(len(f)) % 3).astype(np.int32)
    quality = np.nan_to_num(k.k_abs)
    path = tmp_path / "k.ply"
    crease.write(
        path, v, f, colors=rgb, texcoords=uv,
        vertex_properties={"quality": quality}, face_properties={"label": label},
    )
    v2, f2, a = crease.read(path, attributes=True)
    assert np.array_equal(v2, v) and np.array_equal(f2, f)
    assert np.array_equal(np.round(a["colors"][:, :3] * 255).astype(np.uint8), rgb)
    assert np.all(a["colors"][:, 3] == 1.0)
    assert np.array_equal(a["texcoords"], uv)
    assert np.array_equal(a["vertex_properties"]["quality"], quality)
    assert np.array_equal(a["face_properties"]["label"], label.astype(np.float64))
    # OBJ takes the colours and texture coordinates and names what it drops
    obj = tmp_path / "k.obj"
    with pytest.warns(crease.CreaseWarning, match="quality"):
        crease.write(
            obj, v, f, colors=rgb / 255.0, texcoords=uv, vertex_properties={"quality": quality}
        )
    _, _, b = crease.read(obj, attributes=True)
    assert b["texcoords"] is not None and b["colors"] is not None
    # what does not fit is refused, and nothing is written
    bad = tmp_path / "bad.ply"
    holes = uv.copy()
    holes[3, 1] = np.nan
    with pytest.raises(ValueError, match="not finite at vertex 3"):
        crease.write(bad, v, f, texcoords=holes)
    with pytest.raises(ValueError, match="values for"):
        crease.write(bad, v, f, vertex_properties={"q": quality[:-1]})
    with pytest.raises(ValueError, match="`red`"):
        crease.write(bad, v, f, vertex_properties={"red": quality})
    with pytest.raises(ValueError, match="shape"):
        crease.write(bad, v, f, colors=uv)
    with pytest.raises(ValueError, match="one or the other"):
        crease.write(bad, v, f, like=path, colors=rgb)
    assert not bad.exists()
