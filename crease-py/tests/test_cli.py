"""Cross-checks against the `crease` command line: same numbers, same reports, same messages."""

import json
import subprocess

import numpy as np
import pytest

import crease
from conftest import torus


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)


def without_timings(report):
    return {k: v for k, v in report.items() if not k.endswith("seconds")}


@pytest.mark.parametrize(
    "method, options, flags",
    [
        ("tagc", {}, []),
        ("tagc", {"max_steps": 30, "step": 0.03}, ["--max-steps", "30", "--step", "0.03"]),
        ("naive", {"time": 0.5, "area": "mixed-voronoi"}, ["--time", "0.5", "--area", "mixed-voronoi"]),
        ("mcf", {}, []),
        ("mcf", {"time": 0.2, "mcf_steps": 2}, ["--time", "0.2", "--mcf-steps", "2"]),
    ],
)
def test_denoise_is_bit_identical_to_the_cli(tmp_path, cli, noisy_box, method, options, flags):
    v, f = noisy_box
    src, dst, rep = tmp_path / "in.ply", tmp_path / "out.ply", tmp_path / "r.json"
    crease.write(src, v, f)
    r = run(cli, "denoise", src, "-o", dst, "--method", method, "--report", rep, "--quiet", *flags)
    assert r.returncode == 0, r.stderr
    out, report = crease.denoise(v, f, method, **options)
    cli_v, cli_f = crease.read(dst)
    assert np.array_equal(cli_f, f)
    assert np.array_equal(bits(out), bits(cli_v))
    cli_report = json.loads(rep.read_text())
    assert set(report) == set(cli_report)
    assert without_timings(report) == without_timings(cli_report)


def test_curvature_totals_agree_with_the_cli_json(tmp_path, cli, noisy_box):
    for v, f in [noisy_box, torus(16, 9)]:
        path = tmp_path / "m.obj"
        crease.write(path, v, f)
        r = run(cli, "curvature", path, "--json")
        assert r.returncode == 0, r.stderr
        expected = json.loads(r.stdout)
        c = crease.curvature(v, f)
        assert c.report == expected
        assert (c.e18, c.e19, c.e20, c.chi) == (
            expected["e18"],
            expected["e19"],
            expected["e20"],
            expected["euler_characteristic"],
        )
        interior = c.kind == "interior"
        assert interior.sum() == expected["interior_vertices"]
        assert np.isclose(np.sum(c.k_abs[interior]), c.e20, rtol=1e-12)
        assert np.all(np.isnan(c.k_abs[~interior]))


def test_curvature_of_closed_shapes():
    v, f = torus(20, 10)
    c = crease.curvature(v, f)
    assert c.chi == 0 and np.all(c.kind == "interior")
    assert abs(c.e18) < 1e-9  # 2πχ
    assert np.isclose(c.e20, 8 * np.pi, rtol=1e-9)  # a torus of revolution is tight


def test_noise_is_bit_identical_to_the_cli(tmp_path, cli):
    v, f = torus(14, 8)
    src, dst = tmp_path / "in.obj", tmp_path / "out.obj"
    crease.write(src, v, f)
    r = run(cli, "noise", src, "-o", dst, "--sigma", "0.2", "--seed", "7", "--direction", "random")
    assert r.returncode == 0, r.stderr
    out, report = crease.noise(v, f, 0.2, seed=7, direction="random")
    assert np.array_equal(bits(out), bits(crease.read(dst)[0]))
    assert report["seed"] == 7 and report["displaced"] == len(v)
    again, _ = crease.noise(v, f, 0.2, seed=7, direction="random")
    assert np.array_equal(bits(out), bits(again))


def test_compare_agrees_with_the_cli_json(tmp_path, cli, noisy_box):
    v, f = noisy_box
    out, _ = crease.denoise(v, f, max_steps=10)
    a, b = tmp_path / "a.obj", tmp_path / "b.obj"
    crease.write(a, out, f)
    crease.write(b, v, f)
    r = run(cli, "compare", a, b, "--json")
    assert r.returncode == 0, r.stderr
    assert crease.compare((out, f), (v, f)) == json.loads(r.stdout)
    same = crease.compare((v, f), (v, f))
    assert same["ev"] == 0 and same["hausdorff"] == 0 and same["same_faces"]


def test_file_error_messages_are_the_clis(tmp_path, cli):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    for path, exc in [(bad, OSError), (tmp_path / "none.obj", FileNotFoundError)]:
        r = run(cli, "curvature", path)
        assert r.returncode == 1
        with pytest.raises(exc) as e:
            crease.read(path)
        assert r.stderr.strip() == f"crease: error: {e.value}"
