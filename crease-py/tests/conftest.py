"""Shared fixtures: meshes generated in code, and the path of the `crease` command line."""

import os
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def torus(nu=24, nv=12, major=2.0, minor=0.7):
    """A closed torus of revolution: (nu * nv) vertices on a welded grid, 2 nu nv triangles."""
    u = np.arange(nu) * (2 * np.pi / nu)
    v = np.arange(nv) * (2 * np.pi / nv)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    r = major + minor * np.cos(vv)
    vertices = np.stack([r * np.cos(uu), r * np.sin(uu), minor * np.sin(vv)], axis=-1)
    vertices = vertices.reshape(-1, 3)
    faces = []
    for i in range(nu):
        for j in range(nv):
            a = i * nv + j
            b = ((i + 1) % nu) * nv + j
            c = ((i + 1) % nu) * nv + (j + 1) % nv
            d = i * nv + (j + 1) % nv
            faces.append((a, b, c))
            faces.append((a, c, d))
    return np.ascontiguousarray(vertices), np.asarray(faces, dtype=np.int64)


def box(n=6):
    """A closed cube [-1, 1]^3 with an n x n grid on each face (welded, outward oriented)."""
    index = {}
    vertices = []
    faces = []

    def vid(p):
        key = tuple(int(round(x * n)) for x in p)
        if key not in index:
            index[key] = len(vertices)
            vertices.append(p)
        return index[key]

    t = np.linspace(-1.0, 1.0, n + 1)
    for axis in range(3):
        for sign in (-1.0, 1.0):
            a1, a2 = (axis + 1) % 3, (axis + 2) % 3
            for i in range(n):
                for j in range(n):
                    quad = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = [0.0, 0.0, 0.0]
                        p[axis] = sign
                        p[a1] = t[i + di]
                        p[a2] = t[j + dj]
                        quad.append(vid(tuple(p)))
                    a, b, c, d = quad
                    if sign > 0:
                        faces += [(a, b, c), (a, c, d)]
                    else:
                        faces += [(a, c, b), (a, d, c)]
    return np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64)


@pytest.fixture
def noisy_box():
    import crease

    v, f = box(6)
    noisy, _ = crease.noise(v, f, 0.2, seed=3)
    return noisy, f


@pytest.fixture(scope="session")
def cli():
    """Path of the `crease` binary built by `cargo build` (target/debug/crease)."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    exe = target / "debug" / ("crease.exe" if os.name == "nt" else "crease")
    if not exe.exists():
        message = f"the crease command line is not built ({exe} is absent; run cargo build)"
        if os.environ.get("CREASE_REQUIRE_CLI"):  # set by test.sh: the cross-checks must run
            pytest.fail(message)
        pytest.skip(message)
    return str(exe)
