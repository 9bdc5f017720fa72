#!/usr/bin/env python3
"""Noise and meshes the development set does not hold: pairs for `crease bench`.

What it builds
    From five clean meshes of the shared benchmark data (fandisk, block, smooth-feature, joint,
    rocker-arm) it writes noisy/clean pairs of seven cases (numpy, seed 23, lengths relative to
    the mean edge length h of the clean mesh):

      view0.3    Gaussian σ = 0.3 along one fixed direction (a scanner's depth noise)
      open0.3    σ = 0.3 along the normals on an open part: the faces whose centroid lies above
                 the 60th percentile of x are cut away (a boundary); the clean mesh is cut alike
      aniso0.3   σ = 0.3 (of the stretched mesh's h) along the normals on the mesh stretched
                 2.5x along x (long thin triangles); the clean mesh is stretched alike
      mixed      correlated noise (a unit Gaussian per vertex, two one-ring means, scaled to RMS
                 0.25) plus white noise σ = 0.15, both along the normals
      outl       σ = 0.1 along the normals, and 2% of the vertices pushed ±3 h along theirs
      quant0.5   the coordinates rounded to a grid of spacing 0.5 h in a frame rotated at random
                 (a scanner's or a file format's resolution; seed 29, its own stream, so that
                 the other cases are as before): close vertices land on one grid point and
                 leave zero-area triangles
      ramp0.5    Gaussian noise along the normals whose σ grows linearly from 0 to 0.5 h along x
                 (a scanner's noise, growing with range or incidence; seed 31, its own stream)

    and `pairs.csv` for `crease bench`. The README's table "Noise and meshes the development set
    does not hold" is `crease bench OUT/pairs.csv --methods tagc,bnf,mcf --sweep`.

How to run (from the repository root; the data folder defaults to ../shared/data; numpy and
trimesh in a separate environment, for measurement only, never a dependency of crease):

    python3 -m venv /work/devvenv && /work/devvenv/bin/pip install trimesh numpy scipy
    /work/devvenv/bin/python bench/stress.py /work/stress [--data ../shared/data]
    ./target/release/crease bench /work/stress/pairs.csv --methods tagc,bnf,mcf --sweep
"""
import argparse
import csv
import os
import sys

try:
    import numpy as np
    import trimesh
except ImportError:
    sys.exit("bench/stress.py needs numpy and trimesh (see its docstring)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="folder for noisy/, clean/ and pairs.csv")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))
    a = ap.parse_args()
    d = os.path.join(a.data, "meshes")
    meshes = {
        "fandisk": "clean/fandisk.obj",
        "block": "cnr/block_gt.obj",
        "smooth-feature": "cnr/smooth-feature_gt.obj",
        "joint": "cnr/joint_gt.obj",
        "rocker-arm": "clean/rocker-arm.obj",
    }
    missing = [p for p in meshes.values() if not os.path.exists(os.path.join(d, p))]
    if missing:
        sys.exit(f"bench/stress.py: the shared data is not at {d} (missing {missing[0]})")
    os.makedirs(os.path.join(a.out, "noisy"), exist_ok=True)
    os.makedirs(os.path.join(a.out, "clean"), exist_ok=True)
    rows = []

    def save(name, v, f, clean_v, clean_f, sigma):
        trimesh.Trimesh(v, f, process=False).export(os.path.join(a.out, "noisy", name + ".obj"))
        trimesh.Trimesh(clean_v, clean_f, process=False).export(os.path.join(a.out, "clean", name + ".obj"))
        rows.append(dict(name=name, noisy="noisy/" + name + ".obj", clean="clean/" + name + ".obj", sigma=sigma))

    rng = np.random.default_rng(23)
    rng_q = np.random.default_rng(29)
    rng_r = np.random.default_rng(31)
    for mn, p in meshes.items():
        m = trimesh.load(os.path.join(d, p), process=False)
        v = np.asarray(m.vertices, float)
        f = np.asarray(m.faces)
        h = m.edges_unique_length.mean()
        n = np.asarray(m.vertex_normals)
        view = np.array([0.3, 0.2, 1.0])
        view /= np.linalg.norm(view)
        save(mn + "_view0.3", v + rng.normal(0, 0.3 * h, (len(v), 1)) * view, f, v, f, 0.3)
        c = v[f].mean(1)
        ff = f[c[:, 0] < np.quantile(c[:, 0], 0.6)]
        used = np.unique(ff)
        remap = -np.ones(len(v), int)
        remap[used] = np.arange(len(used))
        vo, fo, no = v[used], remap[ff], n[used]
        save(mn + "_open0.3", vo + no * rng.normal(0, 0.3 * h, (len(vo), 1)), fo, vo, fo, 0.3)
        vs = v * np.array([2.5, 1, 1])
        ms = trimesh.Trimesh(vs, f, process=False)
        hs = ms.edges_unique_length.mean()
        ns = np.asarray(ms.vertex_normals)
        save(mn + "_aniso0.3", vs + ns * rng.normal(0, 0.3 * hs, (len(v), 1)), f, vs, f, 0.3)
        ring = m.vertex_neighbors
        z = rng.normal(0, 1, len(v))
        for _ in range(2):
            z = np.array([(z[i] + z[ring[i]].sum()) / (1 + len(ring[i])) for i in range(len(v))])
        z /= np.sqrt((z**2).mean())
        save(mn + "_mixed", v + n * (0.25 * h * z)[:, None] + n * rng.normal(0, 0.15 * h, (len(v), 1)), f, v, f, 0.3)
        w = n * rng.normal(0, 0.1 * h, (len(v), 1))
        out = rng.random(len(v)) < 0.02
        w[out] += n[out] * rng.choice([-3, 3], (out.sum(), 1)) * h
        save(mn + "_outl", v + w, f, v, f, 0.1)
        rot, _ = np.linalg.qr(rng_q.normal(size=(3, 3)))
        q = 0.5 * h
        save(mn + "_quant0.5", (np.round((v @ rot) / q) * q) @ rot.T, f, v, f, 0.5 / np.sqrt(12))
        ramp = 0.5 * h * (v[:, 0] - v[:, 0].min()) / np.ptp(v[:, 0])
        save(mn + "_ramp0.5", v + n * (rng_r.normal(0, 1, len(v)) * ramp)[:, None], f, v, f, 0.29)
    with open(os.path.join(a.out, "pairs.csv"), "w", newline="") as fh:
        wr = csv.DictWriter(fh, fieldnames=["name", "noisy", "clean", "sigma"])
        wr.writeheader()
        wr.writerows(rows)
    print(f"{len(rows)} pairs in {os.path.join(a.out, 'pairs.csv')}")


if __name__ == "__main__":
    main()
