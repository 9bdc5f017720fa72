#!/usr/bin/env python3
"""Noise whose level varies across the part: pairs for `crease bench`.

A scanner's noise grows with range and with the incidence of the beam, and merged scans carry
different levels in different regions. These sets put Gaussian noise along the vertex normals
(numpy; lengths relative to the mean edge length h of the clean mesh) whose σ follows the
position or the normal, on 12 clean meshes of the shared benchmark data (the ten CNR ground
truths, fandisk, rocker-arm).

What it builds
    development (`--set development`, seeds 41, 43, 47, 53, a generator per case):
      rampy0.4   σ growing linearly from 0 to 0.4 h along y
      twolevel   σ = 0.1 h where x is below its median, 0.4 h elsewhere
      radial     σ growing from 0.05 to 0.45 h with the distance from the centroid
      incid      σ = 0.1 + 0.3 (1 − |n · v|) h, growing with the incidence to a view
                 direction v
    held out (`--set heldout`, seed 61, one generator per mesh, drawn in this order):
      quadz      σ growing from 0.05 to 0.4 h with the square of the height z
      twolevel2  σ = 0.15 h on the 30% of the part of lowest x, 0.35 h elsewhere
      view0.2    σ = 0.2 h along one fixed view direction (depth noise)
      view0.4    the same at 0.4 h
      radialin   σ falling from 0.4 to 0.05 h with the distance from the centroid

    correlated (`--set correlated`; a unit Gaussian per vertex averaged over its one-ring K
    times and scaled to RMS 1, times the level, along the normals; one generator per mesh,
    drawn in this order):
      corramp      seed 71, 9 meshes (not sphere, trim-star, rocker-arm): K = 2, σ growing
                   from 0 to 0.5 h along x
      corrramp_w   the same correlated field times 0.3 + white noise times 0.1, all times
                   (0.3 + 0.7 x'), x' the normalised x
      corr3y       seed 73: K = 3, σ growing from 0 to 0.4 h along y
      corr2half    K = 2, 0.05 h where x is below its median, 0.4 h elsewhere
      corr2rad     K = 2, σ growing from 0 to 0.45 h with the distance from the centroid
    correlated, held out (`--set correlated-heldout`, seed 79):
      corr2z       K = 2, σ growing from 0.05 to 0.45 h along z
      corr4two     K = 4, 0.1 h on the 40% of the part of lowest y, 0.35 h elsewhere
      corr3radw    K = 3, σ growing from 0 to 0.4 h with the distance from the centroid, plus
                   white noise of 0.05 h
    other directions and an open part, held out (`--set other-heldout`, seed 89, 10 meshes: not
    sphere, sharp_sphere; each pair against its own clean mesh, written beside it as
    NAME_clean.obj):
      rnd2lev      0.1 h where x is below its median, 0.4 h elsewhere, in random directions
                   (a unit Gaussian vector over sqrt(3) per vertex)
      rndramp      σ growing from 0 to 0.5 h along x, in random directions
      open2lev     the faces whose centroid lies above the 60th percentile of y cut away, then
                   0.1 h / 0.4 h along the normals as in rnd2lev
      (and, made with `crease noise GT -o N --sigma 0.45 --impulsive F --seed 83` for F = 0.15
      and 0.25 on cube, block, joint, part_Lp, trim-star, smooth-feature, Pyramid and sphere,
      impulsive pairs that must not read as correlated)

    and `pairs.csv` (noisy files in OUT/noisy, clean files read from the data folder; the
    sigma column is the RMS of σ over the vertices) for
    `crease bench OUT/pairs.csv --methods tagc,bnf --sweep`. The development set is where the
    reading of such noise in `crease/src/flow/noise_kind.rs` was measured, the held-out set was
    made after its rule was fixed; the figures are in that file's docs and in the README.

How to run (from the repository root; numpy and trimesh in a separate environment, for
measurement only, never a dependency of crease):

    python3 -m venv /work/devvenv && /work/devvenv/bin/pip install trimesh numpy scipy
    /work/devvenv/bin/python bench/varying.py /work/varying --set development
    ./target/release/crease bench /work/varying/pairs.csv --methods tagc,bnf --sweep
"""
import argparse
import csv
import os
import sys

try:
    import numpy as np
    import trimesh
except ImportError:
    sys.exit("bench/varying.py needs numpy and trimesh (see its docstring)")

MESHES = {k: f"cnr/{k}_gt.obj" for k in [
    "Pyramid", "block", "cube", "fertility", "joint", "part_Lp", "sharp_sphere",
    "smooth-feature", "sphere", "trim-star"]}
MESHES.update({"fandisk": "clean/fandisk.obj", "rocker-arm": "clean/rocker-arm.obj"})


def development(v, n, h, save):
    def along_normals(name, s, seed):
        rng = np.random.default_rng(seed)
        save(name, v + n * (rng.normal(0, 1, len(v)) * s * h)[:, None], np.sqrt((s**2).mean()))

    y = (v[:, 1] - v[:, 1].min()) / np.ptp(v[:, 1])
    along_normals("rampy0.4", 0.4 * y, 41)
    x = v[:, 0]
    along_normals("twolevel", np.where(x < np.median(x), 0.1, 0.4), 43)
    r = np.linalg.norm(v - v.mean(0), axis=1)
    r = r / r.max()
    along_normals("radial", 0.05 + 0.4 * r, 47)
    view = np.array([0.2, -0.3, 1.0])
    view /= np.linalg.norm(view)
    along_normals("incid", 0.1 + 0.3 * (1 - np.abs(n @ view)), 53)


def heldout(v, n, h, save):
    rng = np.random.default_rng(61)

    def along_normals(name, s):
        save(name, v + n * (rng.normal(0, 1, len(v)) * s * h)[:, None], np.sqrt((s**2).mean()))

    z = (v[:, 2] - v[:, 2].min()) / np.ptp(v[:, 2])
    along_normals("quadz", 0.05 + 0.35 * z**2)
    x = v[:, 0]
    along_normals("twolevel2", np.where(x < np.quantile(x, 0.3), 0.15, 0.35))
    view = np.array([-0.5, 0.4, 1.0])
    view /= np.linalg.norm(view)
    save("view0.2", v + rng.normal(0, 0.2 * h, (len(v), 1)) * view, 0.2)
    save("view0.4", v + rng.normal(0, 0.4 * h, (len(v), 1)) * view, 0.4)
    r = np.linalg.norm(v - v.mean(0), axis=1)
    r = r / r.max()
    along_normals("radialin", 0.4 - 0.35 * r)


def smoothed(z, ring, k):
    for _ in range(k):
        z = np.array([(z[i] + z[ring[i]].sum()) / (1 + len(ring[i])) for i in range(len(z))])
    return z / np.sqrt((z**2).mean())


def correlated(v, n, h, save, ring, mesh):
    if mesh not in ("sphere", "trim-star", "rocker-arm"):
        rng = np.random.default_rng(71)
        x = (v[:, 0] - v[:, 0].min()) / np.ptp(v[:, 0])
        z = smoothed(rng.normal(0, 1, len(v)), ring, 2)
        save("corramp", v + n * (z * 0.5 * x * h)[:, None], 0.29)
        w = rng.normal(0, 1, len(v))
        save("corrramp_w", v + n * ((0.3 * z + 0.1 * w) * (0.3 + 0.7 * x) * h)[:, None], 0.25)
    rng = np.random.default_rng(73)

    def corr(k):
        return smoothed(rng.normal(0, 1, len(v)), ring, k)

    y = (v[:, 1] - v[:, 1].min()) / np.ptp(v[:, 1])
    save("corr3y", v + n * (corr(3) * 0.4 * y * h)[:, None], 0.23)
    x = v[:, 0]
    save("corr2half", v + n * (corr(2) * np.where(x < np.median(x), 0.05, 0.4) * h)[:, None], 0.28)
    r = np.linalg.norm(v - v.mean(0), axis=1)
    r = r / r.max()
    save("corr2rad", v + n * (corr(2) * 0.45 * r * h)[:, None], 0.26)


def correlated_heldout(v, n, h, save, ring, mesh):
    rng = np.random.default_rng(79)

    def corr(k):
        return smoothed(rng.normal(0, 1, len(v)), ring, k)

    z = (v[:, 2] - v[:, 2].min()) / np.ptp(v[:, 2])
    save("corr2z", v + n * (corr(2) * (0.05 + 0.4 * z) * h)[:, None], 0.25)
    y = v[:, 1]
    save("corr4two", v + n * (corr(4) * np.where(y < np.quantile(y, 0.4), 0.1, 0.35) * h)[:, None], 0.28)
    r = np.linalg.norm(v - v.mean(0), axis=1)
    r = r / r.max()
    save("corr3radw", v + n * ((corr(3) * 0.4 * r + rng.normal(0, 0.05, len(v))) * h)[:, None], 0.25)


def other_heldout(v, f, n, h, save):
    rng = np.random.default_rng(89)
    x = v[:, 0]
    level = np.where(x < np.median(x), 0.1, 0.4)
    d = rng.normal(0, 1, (len(v), 3)) / np.sqrt(3)
    save("rnd2lev", v + d * (level * h)[:, None], f, v, f, 0.29)
    xr = (x - x.min()) / np.ptp(x)
    d = rng.normal(0, 1, (len(v), 3)) / np.sqrt(3)
    save("rndramp", v + d * (0.5 * xr * h)[:, None], f, v, f, 0.29)
    c = v[f].mean(1)
    ff = f[c[:, 1] < np.quantile(c[:, 1], 0.6)]
    used = np.unique(ff)
    remap = -np.ones(len(v), int)
    remap[used] = np.arange(len(used))
    vo, fo, no = v[used], remap[ff], n[used]
    xo = vo[:, 0]
    level = np.where(xo < np.median(xo), 0.1, 0.4)
    save("open2lev", vo + no * (rng.normal(0, 1, len(vo)) * level * h)[:, None], fo, vo, fo, 0.29)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="folder for noisy/ and pairs.csv")
    ap.add_argument("--set", choices=["development", "heldout", "correlated", "correlated-heldout",
                                      "other-heldout"],
                    default="development")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))
    a = ap.parse_args()
    d = os.path.abspath(os.path.join(a.data, "meshes"))
    missing = [p for p in MESHES.values() if not os.path.exists(os.path.join(d, p))]
    if missing:
        sys.exit(f"bench/varying.py: the shared data is not at {d} (missing {missing[0]})")
    out = os.path.abspath(a.out)
    os.makedirs(os.path.join(out, "noisy"), exist_ok=True)
    rows = []
    for mn, p in MESHES.items():
        if a.set == "other-heldout" and mn in ("sphere", "sharp_sphere"):
            continue
        clean = os.path.join(d, p)
        m = trimesh.load(clean, process=False)
        v = np.asarray(m.vertices, float)
        f = np.asarray(m.faces)
        h = m.edges_unique_length.mean()
        n = np.asarray(m.vertex_normals)

        def save(name, x, sigma):
            path = os.path.join(out, "noisy", f"{mn}_{name}.obj")
            trimesh.Trimesh(x, f, process=False).export(path)
            rows.append(dict(name=f"{mn}_{name}", noisy=path, clean=clean, sigma=round(float(sigma), 3)))

        def save_own(name, x, ff, cv, cf, sigma):
            path = os.path.join(out, "noisy", f"{mn}_{name}.obj")
            own = os.path.join(out, "noisy", f"{mn}_{name}_clean.obj")
            trimesh.Trimesh(x, ff, process=False).export(path)
            trimesh.Trimesh(cv, cf, process=False).export(own)
            rows.append(dict(name=f"{mn}_{name}", noisy=path, clean=own, sigma=sigma))

        if a.set == "other-heldout":
            other_heldout(v, f, n, h, save_own)
        elif a.set == "development":
            development(v, n, h, save)
        elif a.set == "heldout":
            heldout(v, n, h, save)
        else:
            (correlated if a.set == "correlated" else correlated_heldout)(
                v, n, h, save, m.vertex_neighbors, mn)
    with open(os.path.join(out, "pairs.csv"), "w", newline="") as fh:
        wr = csv.DictWriter(fh, fieldnames=["name", "noisy", "clean", "sigma"])
        wr.writeheader()
        wr.writerows(rows)
    print(f"{len(rows)} pairs in {os.path.join(out, 'pairs.csv')}")


if __name__ == "__main__":
    main()
