#!/usr/bin/env python3
"""Development set for crease: other kinds of noise, quality tables, a Taubin peer.

What it measures
    From clean meshes of the shared benchmark data (the Cascaded Normal Regression ground truths
    `meshes/cnr/*_gt.obj` and `meshes/clean/*.obj`) it builds noisy/clean pairs with
    `crease noise` (seed 11 everywhere, so the set is the same on every run and platform):

      normal      Gaussian along the vertex normals, sigma 0.1, 0.3, 0.5, 0.7
      random      Gaussian in uniformly random directions (--direction random), sigma 0.3, 0.5
      impulsive   a fraction of the vertices displaced (--impulsive F --sigma A):
                  (F, A) = (0.05, 1.0), (0.2, 0.6), (0.3, 0.3)
      correlated  scanner-like, the displacement field smoothed over R rings at RMS sigma
                  (--correlation R): (sigma, R) = (0.3, 2), (0.3, 4), (0.5, 2)

    sigma is relative to the mean edge length of the clean mesh. On every pair it measures the
    mean face-normal angle to the ground truth (degrees, as `crease compare` and `crease bench`
    compute it) of
      - tagc at its default (`crease bench --methods tagc`, i.e. `crease denoise` with no options),
      - bnf at its default and tuned per pair (best of `crease bench --methods bnf --sweep`),
      - mcf tuned per pair (best of its sweep),
      - Taubin smoothing, best of a sweep per pair (the peer; trimesh's filter_taubin, umbrella
        Laplacian, with (lambda, nu) in {(0.5, 0.53), (0.33, 0.34)} x passes
        {2, 5, 10, 20, 50, 100, 200, 500, 1000}; a pass is one lambda or one nu step), each
        result scored with `crease compare RESULT CLEAN --json`.
    and writes markdown tables per kind and level, per kind, per pair, with the issue's targets:
      every pair: tagc <= 0.75 x Taubin best;  per kind: mean tagc <= mean bnf tuned;
      correlated sigma 0.3, 2 rings: tagc <= 0.5 x the noisy input, on every mesh.

    The peer runs in a separate Python environment (numpy, scipy, trimesh) outside the repository;
    it is for measurement only and never a dependency of crease. This script itself uses the
    standard library only.

How to run (from the repository root; the data folder defaults to ../shared/data):

    cargo build --release -p crease-cli
    python3 -m venv /work/devvenv && /work/devvenv/bin/pip install trimesh numpy scipy
    python3 bench/devset.py /work/devout                  # everything: build, bench, peer, tables
    python3 bench/devset.py /work/devout --steps table    # tables again from the stored results

    python3 bench/devset.py /work/devout --steps pictures --pictures docs   # README pictures

    Options: --data DIR (../shared/data), --crease BIN (target/release/crease), --venv DIR
    (/work/devvenv), --steps build,bench,taubin,table[,pictures], --meshes a,b,c (a subset),
    --pictures DIR (where the pictures step writes; SCRATCH/pictures by default).
    The pictures step (fandisk, sigma 0.7 along the normals, and sigma 0.3 correlated over 2
    rings: noisy | bnf default | tagc default | clean, by `crease render`) needs the build step.
    The scratch folder must be outside the repository; nothing is copied into the repository.
    Outputs in SCRATCH: pairs.csv, noisy/*.obj, bench_tagc.{json,txt}, bench_sweep.{json,txt},
    taubin.tsv (every sweep point), devset.md (the tables; deterministic: the same results give
    the same file, no timings in it), timing.txt.

How long it takes
    72 pairs (6 meshes of 4k-14k vertices x 12 noise cases). Measured on a 2-core machine shared
    with other jobs: 26 min at load 10-11 (bench: tagc 3 min, bnf/mcf sweeps 23 min, the
    Taubin sweep alongside; 14 min of CPU); 24 min at load 7-10 with the steps one after the
    other (--sequential) and a shorter Taubin sweep. Everything runs under `nice -n 5` by
    default (--nice 0 to change). The bench step is not resumable; the taubin step skips pairs
    already in taubin.tsv. Two runs give the same devset.md (checked).
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

SEED = 11

# (name, path relative to DATA/meshes)
MESHES = [
    ("fandisk", "clean/fandisk.obj"),
    ("block", "cnr/block_gt.obj"),
    ("sharp_sphere", "cnr/sharp_sphere_gt.obj"),
    ("part_Lp", "cnr/part_Lp_gt.obj"),
    ("fertility", "cnr/fertility_gt.obj"),
    ("rocker-arm", "clean/rocker-arm.obj"),
]

# (kind, case tag, label, sigma, extra crease-noise arguments)
CASES = [
    ("normal", "n0.1", "σ = 0.1", 0.1, []),
    ("normal", "n0.3", "σ = 0.3", 0.3, []),
    ("normal", "n0.5", "σ = 0.5", 0.5, []),
    ("normal", "n0.7", "σ = 0.7", 0.7, []),
    ("random", "r0.3", "σ = 0.3", 0.3, ["--direction", "random"]),
    ("random", "r0.5", "σ = 0.5", 0.5, ["--direction", "random"]),
    ("impulsive", "i0.05a1.0", "5% at σ = 1.0", 1.0, ["--impulsive", "0.05"]),
    ("impulsive", "i0.2a0.6", "20% at σ = 0.6", 0.6, ["--impulsive", "0.2"]),
    ("impulsive", "i0.3a0.3", "30% at σ = 0.3", 0.3, ["--impulsive", "0.3"]),
    ("correlated", "c0.3r2", "σ = 0.3, 2 rings", 0.3, ["--correlation", "2"]),
    ("correlated", "c0.3r4", "σ = 0.3, 4 rings", 0.3, ["--correlation", "4"]),
    ("correlated", "c0.5r2", "σ = 0.5, 2 rings", 0.5, ["--correlation", "2"]),
]
KINDS = ["normal", "random", "impulsive", "correlated"]
KIND_LABEL = {
    "normal": "Gaussian along the normals",
    "random": "Gaussian in random directions",
    "impulsive": "impulsive",
    "correlated": "correlated (scanner-like)",
}

TAUBIN_FILTERS = [(0.5, 0.53), (0.33, 0.34)]
TAUBIN_PASSES = [2, 5, 10, 20, 50, 100, 200, 500, 1000]


def pair_name(mesh, case_tag):
    return f"{mesh}_{case_tag}"


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, **kw)


# ---------------------------------------------------------------- build


def step_build(args):
    meshes_dir = os.path.join(args.data, "meshes")
    noisy_dir = os.path.join(args.scratch, "noisy")
    os.makedirs(noisy_dir, exist_ok=True)
    rows = []
    for mesh, rel in selected_meshes(args):
        clean = os.path.abspath(os.path.join(meshes_dir, rel))
        if not os.path.exists(clean):
            sys.exit(f"missing clean mesh {clean} (give --data)")
        for kind, tag, _label, sigma, extra in CASES:
            name = pair_name(mesh, tag)
            out = os.path.join(noisy_dir, name + ".obj")
            cmd = [args.crease, "noise", clean, "-o", out, "--sigma", str(sigma),
                   "--seed", str(SEED), "-q", "--overwrite"] + extra
            run(cmd)
            rows.append((name, os.path.abspath(out), clean, sigma))
    with open(os.path.join(args.scratch, "pairs.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["name", "noisy", "clean", "sigma"])
        for r in rows:
            w.writerow(r)
    log(f"build: {len(rows)} pairs in {args.scratch}/pairs.csv")


# ---------------------------------------------------------------- bench


def nice_prefix(args):
    return ["nice", "-n", str(args.nice)] if args.nice else []


def step_bench(args):
    pairs = os.path.join(args.scratch, "pairs.csv")
    for tag, methods, sweep in (("tagc", "tagc", False), ("sweep", "bnf,mcf", True)):
        js = os.path.join(args.scratch, f"bench_{tag}.json")
        cmd = nice_prefix(args) + [args.crease, "bench", pairs, "--methods", methods,
                                   "--json", js, "-q"] + (["--sweep"] if sweep else [])
        log("bench: " + " ".join(cmd))
        with open(os.path.join(args.scratch, f"bench_{tag}.txt"), "w") as out:
            run(cmd, stdout=out)


# ---------------------------------------------------------------- taubin (the peer)


def read_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                p = line.split()
                verts.append((float(p[1]), float(p[2]), float(p[3])))
            elif line.startswith("f "):
                idx = [int(t.split("/")[0]) for t in line.split()[1:]]
                idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    faces.append((idx[0], idx[k], idx[k + 1]))
    return verts, faces


def write_obj(path, verts, faces):
    with open(path, "w") as f:
        for v in verts:
            f.write("v %.9g %.9g %.9g\n" % (v[0], v[1], v[2]))
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def taubin_worker(pairs_csv, out_tsv, crease):
    """Runs in the peer's environment (numpy, trimesh)."""
    import numpy as np
    import trimesh
    from trimesh.smoothing import laplacian_calculation

    done = set()
    if os.path.exists(out_tsv):
        with open(out_tsv) as f:
            for r in csv.DictReader(f, delimiter="\t"):
                done.add(r["pair"])
    new = not os.path.exists(out_tsv)
    out = open(out_tsv, "a")
    if new:
        out.write("pair\tlambda\tnu\tpasses\tmean_angle_deg\n")
        out.flush()
    with open(pairs_csv) as f:
        pairs = list(csv.DictReader(f))
    tmpdir = tempfile.mkdtemp(prefix="taubin_")
    for k, p in enumerate(pairs):
        if p["name"] in done:
            continue
        verts, faces = read_obj(p["noisy"])
        base = trimesh.Trimesh(np.array(verts), np.array(faces), process=False)
        lap = laplacian_calculation(base)
        lines = []
        for lamb, nu in TAUBIN_FILTERS:
            # trimesh.smoothing.filter_taubin's loop (pass k: += lamb * L v if k is even, else
            # -= nu * L v), run once to the largest count and scored at every count of the
            # sweep on the way; the same arithmetic as one filter_taubin call per count.
            vertices = np.array(base.vertices, dtype=np.float64)
            for index in range(max(TAUBIN_PASSES)):
                dot = lap.dot(vertices) - vertices
                if index % 2 == 0:
                    vertices += lamb * dot
                else:
                    vertices -= nu * dot
                passes = index + 1
                if passes not in TAUBIN_PASSES:
                    continue
                res = os.path.join(tmpdir, "r.obj")
                write_obj(res, vertices, faces)
                cmp = subprocess.run([crease, "compare", res, p["clean"], "--json"],
                                     check=True, capture_output=True, text=True)
                ang = json.loads(cmp.stdout)["mean_angle_deg"]
                lines.append(f"{p['name']}\t{lamb}\t{nu}\t{passes}\t{ang:.6f}\n")
        out.write("".join(lines))
        out.flush()
        log(f"taubin [{k + 1}/{len(pairs)}] {p['name']}")
    out.close()


def taubin_command(args):
    py = os.path.join(args.venv, "bin", "python")
    if not os.path.exists(py):
        sys.exit(f"no peer environment at {args.venv}: python3 -m venv {args.venv} && "
                 f"{args.venv}/bin/pip install trimesh numpy scipy")
    return nice_prefix(args) + [py, os.path.abspath(__file__), "_taubin",
                                os.path.join(args.scratch, "pairs.csv"),
                                os.path.join(args.scratch, "taubin.tsv"), args.crease]


def step_taubin(args):
    cmd = taubin_command(args)
    log("taubin: " + " ".join(cmd))
    run(cmd)


def step_bench_and_taubin(args):
    """The two steps at once (two processes; the machine has two cores)."""
    cmd = taubin_command(args)
    log("taubin (alongside the bench): " + " ".join(cmd))
    peer = subprocess.Popen(cmd)
    try:
        step_bench(args)
    finally:
        if peer.wait() != 0:
            sys.exit("the taubin step failed")


# ---------------------------------------------------------------- tables


def load_results(args):
    R = {}  # pair -> dict

    def get(p):
        return R.setdefault(p, {})

    with open(os.path.join(args.scratch, "bench_tagc.json")) as f:
        d = json.load(f)
    for i in d["inputs"]:
        get(i["pair"])["noisy"] = i["comparison"]["mean_angle_deg"]
    for r in d["rows"]:
        if r["method"] == "tagc":
            get(r["pair"])["tagc"] = r["score"]["mean_angle_deg"]
            get(r["pair"])["tagc_note"] = r["score"].get("note", "")
    with open(os.path.join(args.scratch, "bench_sweep.json")) as f:
        d = json.load(f)
    for r in d["rows"]:
        e = get(r["pair"])
        m = r["method"]
        e[m] = r["score"]["mean_angle_deg"]
        if r.get("sweep"):
            e[m + "_best"] = r["sweep"]["best"]["mean_angle_deg"]
            e[m + "_best_at"] = r["sweep"]["best_strength"]
    with open(os.path.join(args.scratch, "taubin.tsv")) as f:
        for r in csv.DictReader(f, delimiter="\t"):
            e = get(r["pair"])
            a = float(r["mean_angle_deg"])
            if "taubin" not in e or a < e["taubin"]:
                e["taubin"] = a
                end = ", the sweep's end" if int(r["passes"]) == max(TAUBIN_PASSES) else ""
                e["taubin_at"] = f"λ {r['lambda']}, {r['passes']} passes{end}"
    return R


def fmt(x):
    return "–" if x is None else f"{x:.2f}"


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def noise_estimate(note):
    # "... noise estimate 0.449 h, ..." -> "0.449";
    # "... noise estimate 0.071 h (read as correlated, start target 0.203 h), ..." -> "0.071 (correlated)"
    key = "noise estimate "
    i = note.find(key)
    if i < 0:
        return "–"
    rest = note[i + len(key):]
    value = rest.split(" ")[0]
    read = "(read as "
    if rest.startswith(value + " h " + read):
        return f"{value} ({rest[len(value + ' h ' + read):].split(',')[0]})"
    return value


def step_table(args):
    R = load_results(args)
    meshes = [m for m, _ in selected_meshes(args)]
    cols = ["noisy", "mcf_best", "bnf", "bnf_best", "taubin", "tagc"]
    out = []
    w = out.append
    w("Mean face-normal angle to the ground truth (degrees; lower is better), mean over the "
      f"{len(meshes)} meshes ({', '.join(meshes)}); seed {SEED}. \"tuned\" and \"best\" are the "
      "best point of a sweep chosen per pair with the ground truth; tagc is the default, "
      "untuned.\n")
    w("| kind | noise | pairs | noisy | mcf tuned | bnf default | bnf tuned | Taubin best "
      "| **tagc default** | tagc ≤ 0.75× Taubin? | tagc ≤ bnf tuned? |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    kind_rows = {k: [] for k in KINDS}
    all_pairs = 0
    all_met = 0
    for kind, tag, label, _s, _e in CASES:
        es = [R.get(pair_name(m, tag), {}) for m in meshes]
        es = [e for e in es if all(c in e for c in cols)]
        if not es:
            continue
        kind_rows[kind].extend(es)
        met = sum(1 for e in es if e["tagc"] <= 0.75 * e["taubin"])
        better = sum(1 for e in es if e["tagc"] <= e["bnf_best"])
        all_pairs += len(es)
        all_met += met
        avg = [mean([e[c] for e in es]) for c in cols]
        w(f"| {kind} | {label} | {len(es)} | " + " | ".join(fmt(a) for a in avg[:5])
          + f" | **{fmt(avg[5])}** | {met}/{len(es)} | {better}/{len(es)} |")
    w("")
    w("Per kind (mean over all its pairs):\n")
    w("| kind | pairs | noisy | mcf tuned | bnf default | bnf tuned | Taubin best "
      "| **tagc default** | tagc / Taubin best | tagc ≤ 0.75× Taubin? "
      "| target: mean tagc ≤ mean bnf tuned |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    kind_ok = {}
    for kind in KINDS:
        es = kind_rows[kind]
        if not es:
            continue
        avg = [mean([e[c] for e in es]) for c in cols]
        met = sum(1 for e in es if e["tagc"] <= 0.75 * e["taubin"])
        ok = avg[5] <= avg[3]
        kind_ok[kind] = ok
        w(f"| {KIND_LABEL[kind]} | {len(es)} | " + " | ".join(fmt(a) for a in avg[:5])
          + f" | **{fmt(avg[5])}** | {avg[5] / avg[4]:.2f} | {met}/{len(es)} | "
          + ("met" if ok else f"missed ({fmt(avg[5])} > {fmt(avg[3])})") + " |")
    w("")
    # targets
    w("Targets:\n")
    w(f"- every pair at or below 0.75× the best-of-sweep Taubin result: "
      f"{'met' if all_met == all_pairs else 'missed'} ({all_met} of {all_pairs} pairs are).")
    okk = [k for k in KINDS if kind_ok.get(k)]
    nok = [k for k in KINDS if k in kind_ok and not kind_ok[k]]
    w(f"- per-kind average at or below tuned bnf's: met for {', '.join(okk) or 'none'}"
      + (f"; missed for {', '.join(nok)}." if nok else "."))
    cr = [(m, R.get(pair_name(m, "c0.3r2"), {})) for m in meshes]
    cr = [(m, e) for m, e in cr if "tagc" in e and "noisy" in e]
    half = [(m, e) for m, e in cr if e["tagc"] <= 0.5 * e["noisy"]]
    detail = ", ".join(f"{m} {e['tagc']:.2f}/{e['noisy']:.2f}" for m, e in cr)
    w(f"- correlated σ = 0.3, 2 rings, result at most half the input's angle: "
      f"{'met' if len(half) == len(cr) else 'missed'} ({len(half)} of {len(cr)} meshes are; "
      f"tagc/noisy: {detail}).")
    w("")
    # per pair
    w("Per pair (angle, degrees; tagc's noise estimate in mean edge lengths, with the noise "
      "kind its start read when not white; where the sweeps' best points lie):\n")
    w("| pair | noisy | mcf tuned | bnf default | bnf tuned (at) | Taubin best (at) "
      "| **tagc default** | tagc σ̂ (noise read) | tagc / Taubin |")
    w("|---|---|---|---|---|---|---|---|---|")
    for _kind, tag, _label, _s, _e in CASES:
        for m in meshes:
            e = R.get(pair_name(m, tag))
            if not e or not all(c in e for c in cols):
                continue
            w(f"| {pair_name(m, tag)} | {fmt(e['noisy'])} | {fmt(e['mcf_best'])} | "
              f"{fmt(e['bnf'])} | {fmt(e['bnf_best'])} ({e['bnf_best_at']}) | "
              f"{fmt(e['taubin'])} ({e['taubin_at']}) | **{fmt(e['tagc'])}** | "
              f"{noise_estimate(e.get('tagc_note', ''))} | {e['tagc'] / e['taubin']:.2f} |")
    text = "\n".join(out) + "\n"
    path = os.path.join(args.scratch, "devset.md")
    with open(path, "w") as f:
        f.write(text)
    log(f"table: {path}")
    if args.print:
        print(text)


# ---------------------------------------------------------------- pictures

PICTURES = [
    # (pair, file name, caption of the noisy panel)
    ("fandisk_n0.7", "devset_fandisk_normal_0.7.png", "noisy, σ = 0.7"),
    ("fandisk_c0.3r2", "devset_fandisk_correlated_0.3_2rings.png", "noisy, σ = 0.3, 2 rings"),
]


def step_pictures(args):
    """noisy | bnf default | tagc default | clean, side by side (crease render)."""
    with open(os.path.join(args.scratch, "pairs.csv")) as f:
        pairs = {r["name"]: r for r in csv.DictReader(f)}
    outdir = os.path.abspath(args.pictures or os.path.join(args.scratch, "pictures"))
    os.makedirs(outdir, exist_ok=True)
    for pair, png, noisy_caption in PICTURES:
        if pair not in pairs:
            log(f"pictures: no pair {pair}, skipped")
            continue
        p = pairs[pair]
        work = tempfile.mkdtemp(prefix="devset_pic_")

        def angle(mesh):
            r = subprocess.run([args.crease, "compare", mesh, p["clean"], "--json"],
                               check=True, capture_output=True, text=True)
            return json.loads(r.stdout)["mean_angle_deg"]

        panels = []
        for label, method in (("bnf default", "bnf"), ("tagc default", "tagc")):
            out = os.path.join(work, method + ".obj")
            run(nice_prefix(args) + [args.crease, "denoise", p["noisy"], "-o", out,
                                     "--method", method, "-q"])
            panels.append((f"{label}: {angle(out):.2f}°", out))
        panels.insert(0, (f"{noisy_caption}: {angle(p['noisy']):.2f}°", p["noisy"]))
        panels.append(("clean", p["clean"]))
        target = os.path.join(outdir, png)
        labels = [a for cap, _ in panels for a in ("--label", cap)]
        run([args.crease, "render", *[src for _, src in panels], *labels, "-o", target,
             "--view", "150,25", "--size", "1600x450", "--overwrite", "-q"])
        log(f"pictures: {target}")


# ---------------------------------------------------------------- main


def selected_meshes(args):
    if not args.meshes:
        return MESHES
    want = args.meshes.split(",")
    sel = [m for m in MESHES if m[0] in want]
    if len(sel) != len(want):
        sys.exit(f"unknown mesh in {args.meshes}; known: {', '.join(m for m, _ in MESHES)}")
    return sel


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "_taubin":
        taubin_worker(sys.argv[2], sys.argv[3], sys.argv[4])
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scratch", help="output folder, outside the repository")
    ap.add_argument("--data", default="../shared/data")
    ap.add_argument("--crease", default="target/release/crease")
    ap.add_argument("--venv", default="/work/devvenv")
    ap.add_argument("--steps", default="build,bench,taubin,table")
    ap.add_argument("--meshes", default="")
    ap.add_argument("--nice", type=int, default=5)
    ap.add_argument("--pictures", default="",
                    help="folder of the pictures step [SCRATCH/pictures]")
    ap.add_argument("--sequential", action="store_true",
                    help="run the taubin step after the bench, not alongside it")
    ap.add_argument("--print", action="store_true", help="print the tables to stdout")
    args = ap.parse_args()
    args.scratch = os.path.abspath(args.scratch)
    args.data = os.path.abspath(args.data)
    args.crease = os.path.abspath(args.crease)
    args.venv = os.path.abspath(args.venv)
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if os.path.commonpath([args.scratch, repo]) == repo:
        sys.exit("the scratch folder must be outside the repository")
    if not os.path.exists(args.crease):
        sys.exit(f"no {args.crease}: cargo build --release -p crease-cli")
    os.makedirs(args.scratch, exist_ok=True)
    steps = args.steps.split(",")
    timing = []
    if "bench" in steps and "taubin" in steps and not args.sequential:
        steps = [s for s in steps if s != "taubin"]
        steps[steps.index("bench")] = "bench+taubin"
    for name, fn in (("build", step_build), ("bench", step_bench), ("taubin", step_taubin),
                     ("bench+taubin", step_bench_and_taubin), ("table", step_table),
                     ("pictures", step_pictures)):
        if name in steps:
            t = time.time()
            fn(args)
            timing.append(f"{name}\t{time.time() - t:.0f} s")
            log(f"{name}: {time.time() - t:.0f} s")
    with open(os.path.join(args.scratch, "timing.txt"), "a") as f:
        f.write(time.strftime("%Y-%m-%d %H:%M:%S ") + " ".join(steps) + "\n")
        for t in timing:
            f.write(t + "\n")


if __name__ == "__main__":
    main()
