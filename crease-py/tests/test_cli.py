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
    """The report without its wall times (keys ending in `seconds`, at any depth: the flow's
    report carries its initialisation's report)."""
    if isinstance(report, dict):
        return {k: without_timings(v) for k, v in report.items() if not k.endswith("seconds")}
    if isinstance(report, list):
        return [without_timings(v) for v in report]
    return report


# The head of every JSON report of the command line (crease-cli/src/report.rs, `Head`): how it was
# invoked (version, subcommand, file names, options as typed), which an in-memory call has not.
HEAD = {"crease_version", "command", "inputs", "outputs", "options_given"}

# The command line's rendering of a curvature flow report (crease-cli/src/cmd/denoise.rs,
# `FlowFileReport`): the stop reason in words and the report's lengths in both units. The CLI
# writes that report from the flow's own report, without the `method` and `strength` that the
# registry's `Output::report_json` (the other methods' CLI report, and every Python report) adds.
FLOW_METHODS = {"tagc", "naive"}
FLOW_RENDERING = {"stop_reason_text", "lengths"}
REGISTRY_ONLY = {"method", "strength"}


def check_head(cli_report, command, inputs, outputs):
    assert cli_report["crease_version"] == crease.__version__
    assert cli_report["command"] == command
    assert cli_report["inputs"] == [str(p) for p in inputs]
    assert cli_report["outputs"] == [str(p) for p in outputs]
    assert isinstance(cli_report["options_given"], dict)


def check_flow_rendering(cli_report, report):
    """The CLI's rendering fields say what the Python report says."""
    assert isinstance(cli_report["stop_reason_text"], str) and cli_report["stop_reason_text"]
    lengths, h = cli_report["lengths"], report["mean_edge_length"]
    assert lengths["h"] == h
    rms = report["steps"][-1]["rms_displacement"] if report["steps"] else 0.0
    for key, rel in [
        ("noise_estimate", report["noise_estimate"]),
        ("rms_displacement", rms),
        ("discrepancy_target", report["discrepancy_target"]),
    ]:
        expected = None if rel is None else {"h": rel, "absolute": rel * h}
        assert lengths[key] == expected, key


# Every method of the registry with its defaults, then given options; CLI flags and `-O NAME=VALUE`.
DENOISE_CASES = [(m, {}, []) for m in crease.methods()] + [
    ("tagc", {"max_steps": 30, "step": 0.03}, ["--max-steps", "30", "--step", "0.03"]),
    ("naive", {"time": 0.5, "area": "mixed-voronoi"}, ["--time", "0.5", "--area", "mixed-voronoi"]),
    ("mcf", {"time": 0.2, "mcf_steps": 2}, ["--time", "0.2", "--mcf-steps", "2"]),
    ("mcf", {"steps": 3, "mass": "barycentric", "restore_area": True},
     ["-O", "steps=3", "-O", "mass=barycentric", "--restore-area"]),
    ("bnf", {"sigma_s": 0.5, "normal_iterations": 8, "vertex_iterations": 5},
     ["--sigma-s", "0.5", "--normal-iterations", "8", "--vertex-iterations", "5"]),
    ("bnf", {"sigma_s": 0.2, "normal_iterations": 3}, ["-O", "sigma_s=0.2", "-O", "normal_iterations=3"]),
]


@pytest.mark.parametrize(
    "method, options, flags", DENOISE_CASES, ids=[f"{c[0]}-{k}" for k, c in enumerate(DENOISE_CASES)]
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
    assert not np.array_equal(bits(out), bits(v)), "the method moved the vertices"
    cli_report = json.loads(rep.read_text())
    check_head(cli_report, "denoise", [src], [dst, rep])
    assert cli_report["options_given"]["--method"] == method
    flow = method in FLOW_METHODS
    assert set(cli_report) - set(report) == HEAD | (FLOW_RENDERING if flow else set())
    assert set(report) - set(cli_report) == (REGISTRY_ONLY if flow else set())
    assert report["method"] == method and isinstance(report["strength"], str)
    if flow:
        check_flow_rendering(cli_report, report)
    common = set(report) & set(cli_report)
    assert without_timings({k: report[k] for k in common}) == without_timings(
        {k: cli_report[k] for k in common}
    )


@pytest.mark.parametrize("method", ["bnf", "tagc"])
def test_pins_are_honoured_as_on_the_cli(tmp_path, cli, noisy_box, method):
    v, f = noisy_box
    pins = [0, 5, 17, 40, len(v) - 1]
    src, dst, pin_file = tmp_path / "in.ply", tmp_path / "out.ply", tmp_path / "pins.txt"
    crease.write(src, v, f)
    pin_file.write_text("# held fixed\n" + "\n".join(map(str, pins)) + "\n")
    options = {"max_steps": 40} if method == "tagc" else {}
    flags = ["--max-steps", "40"] if method == "tagc" else []
    r = run(cli, "denoise", src, "-o", dst, "--method", method, "--pin", pin_file, "--quiet", *flags)
    assert r.returncode == 0, r.stderr
    out, _ = crease.denoise(v, f, method, pins=np.array(pins, dtype=np.int32), **options)
    assert np.array_equal(bits(out), bits(crease.read(dst)[0]))
    assert np.array_equal(bits(out[pins]), bits(v[pins])), "pinned vertices keep their positions"
    free = np.setdiff1d(np.arange(len(v)), pins)
    moved = np.any(out[free] != v[free], axis=1)
    assert moved.mean() > 0.9, "the free vertices move"
    unpinned, _ = crease.denoise(v, f, method, **options)
    assert np.all(np.any(unpinned[pins] != v[pins], axis=1)), "the pins are what holds them"


@pytest.mark.parametrize(
    "method, python_options, cli_flags",
    [
        ("bnf", {"sigma_s": "wide"}, ["-O", "sigma_s=wide"]),
        ("bnf", {"normal_iterations": 2.5}, ["-O", "normal_iterations=2.5"]),
        ("bnf", {"vertex_iterations": -1}, ["-O", "vertex_iterations=-1"]),
        ("bnf", {"move_boundary": "yes"}, ["-O", "move_boundary=yes"]),
        ("tagc", {"time": 1.0, "lambda_": 1.0}, ["-O", "time=1", "-O", "lambda=1"]),
        ("mcf", {"mass": "lumped"}, ["-O", "mass=lumped"]),
    ],
)
def test_bad_option_values_give_the_clis_message(tmp_path, cli, noisy_box, method, python_options, cli_flags):
    v, f = noisy_box
    src = tmp_path / "in.ply"
    crease.write(src, v, f)
    r = run(cli, "denoise", src, "-o", tmp_path / "out.ply", "--method", method, "--quiet", *cli_flags)
    assert r.returncode != 0
    with pytest.raises(ValueError) as e:
        crease.denoise(v, f, method, **python_options)
    assert f"method `{method}`" in str(e.value)
    # the CLI may put the input's name before the registry's message
    assert r.stderr.startswith("crease: error: ") and r.stderr.strip().endswith(str(e.value))


def test_an_option_of_another_method_names_option_and_method(noisy_box):
    v, f = noisy_box
    registry = crease.methods()
    for method, option in [("bnf", "max_steps"), ("mcf", "sigma_s"), ("tagc", "normal_iterations"), ("bnf", "no_such_option")]:
        with pytest.raises(ValueError) as e:
            crease.denoise(v, f, method, **{option: 1})
        message = str(e.value)
        assert f"option `{option}` does not apply to method `{method}`" in message
        assert all(o in message for o in registry[method]["options"]), message
    with pytest.raises(ValueError) as e:
        crease.denoise(v, f, "nope")
    assert "`nope`" in str(e.value) and all(m in str(e.value) for m in registry)
    with pytest.raises(ValueError, match="option `sigma_s` needs a number, a flag or a word"):
        crease.denoise(v, f, "bnf", sigma_s=[0.1, 0.2])
    with pytest.raises(ValueError, match="option `steps` is given twice"):
        crease.denoise(v, f, "mcf", steps=2, mcf_steps=3)


def test_mcf_refuses_pins_as_the_cli_does(tmp_path, cli, noisy_box):
    v, f = noisy_box
    src, pin_file = tmp_path / "in.ply", tmp_path / "pins.txt"
    crease.write(src, v, f)
    pin_file.write_text("3\n")
    r = run(cli, "denoise", src, "-o", tmp_path / "o.ply", "--method", "mcf", "--pin", pin_file, "--quiet")
    assert r.returncode != 0
    with pytest.raises(ValueError) as e:
        crease.denoise(v, f, "mcf", pins=[3])
    assert "does not support pinned vertices" in str(e.value)
    assert str(e.value) in r.stderr


def test_options_given_as_none_or_numpy_scalars(noisy_box):
    v, f = noisy_box
    ref, ref_report = crease.denoise(v, f, "bnf", sigma_s=0.5, normal_iterations=6)
    out, report = crease.denoise(
        v, f, "bnf", sigma_s=np.float64(0.5), normal_iterations=np.int64(6), vertex_iterations=None
    )
    assert np.array_equal(bits(out), bits(ref))
    assert without_timings(report) == without_timings(ref_report)
    assert report["options"]["sigma_s"] == 0.5 and report["normal_iterations"] == 6
    other, _ = crease.denoise(v, f, "bnf", sigma_s=0.5, normal_iterations=6, move_boundary=np.bool_(True))
    assert np.array_equal(bits(other), bits(ref)), "a closed mesh has no boundary to move"


def test_curvature_totals_agree_with_the_cli_json(tmp_path, cli, noisy_box):
    for v, f in [noisy_box, torus(16, 9)]:
        path = tmp_path / "m.obj"
        crease.write(path, v, f)
        r = run(cli, "curvature", path, "--json")
        assert r.returncode == 0, r.stderr
        expected = json.loads(r.stdout)
        check_head(expected, "curvature", [path], [])
        c = crease.curvature(v, f)
        # the CLI adds the unit of its numbers in words; the rest is the library's report
        assert set(expected) - set(c.report) == HEAD | {"unit"}
        assert isinstance(expected["unit"], str)
        assert c.report == {k: x for k, x in expected.items() if k not in HEAD | {"unit"}}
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
    expected = json.loads(r.stdout)
    check_head(expected, "compare", [a, b], [])
    c = crease.compare((out, f), (v, f))
    # the CLI adds the distances in mesh units and a sentence on the unit
    rendering = {"absolute", "length_unit"}
    assert set(expected) - set(c) == HEAD | rendering
    assert c == {k: x for k, x in expected.items() if k not in HEAD | rendering}
    for k in ["ev", "rms", "hausdorff"]:
        assert expected["absolute"][k] == c[k] * c["diagonal"], k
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
