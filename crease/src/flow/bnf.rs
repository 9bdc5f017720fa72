//! Bilateral normal filtering (Zheng, Fu, Au & Tai 2011, the local iterative scheme): filter the
//! face normals with a bilateral kernel, then move the vertices to fit the filtered normals
//! (Sun, Rosin, Martin & Langbein 2007).
//!
//! # Formula
//! With face areas `A_j`, centroids `c_j` and unit normals `n_j` of the input, each normal
//! iteration replaces every face normal by
//!
//! ```text
//! n_i ← normalize( Σ_{j ∈ N(i)} A_j · W_c(‖c_i − c_j‖) · W_s(‖n_i − n_j‖) · n_j )
//! W_c(d) = exp(−d² / 2σ_c²),   W_s(d) = exp(−d² / 2σ_s²)
//! ```
//!
//! where `N(i)` is the set of the other faces sharing at least one vertex with face `i` (face
//! `i` itself is not in it: its own normal enters only through the range weights), through the
//! vertices with at most [`MAX_FAN`] faces: the centre of a large fan (a cylinder's cap in a CAD
//! tessellation, a polygon fan-triangulated) adds only the faces that share an edge with `i`,
//! which come through `i`'s other vertices, because with the whole fan in each of its faces'
//! neighbourhoods the kernel grows with the square of the fan (6.4 GB for a 20000-face fan),
//! `σ_c` the mean distance between the centroids of edge-adjacent faces of the input
//! and `σ_s` the range parameter ([`BnfOptions::sigma_s`], a distance between unit normals, so
//! dimensionless). All normals of one iteration are computed from the previous iteration's
//! (Jacobi); areas and centroids stay those of the input. Then each vertex iteration moves every
//! free vertex by
//!
//! ```text
//! x_v ← x_v + (1 / |F_v|) Σ_{f ∈ F_v} n_f (n_f · (c_f − x_v))
//! ```
//!
//! (`F_v` the faces around `v`, `c_f` the current centroid of face `f`, `n_f` its filtered
//! normal), the least-squares update of Sun et al. 2007 that makes each face orthogonal to its
//! filtered normal. Vertices are updated from the previous iteration's positions (Jacobi).
//!
//! # Conventions
//! - Scale invariant: `σ_c` follows the mesh, `σ_s` is dimensionless.
//! - Boundary and non-manifold vertices are held fixed by default ([`BnfOptions::fix_boundary`]);
//!   so are the vertices in [`BnfOptions::pins`]. Isolated vertices never move.
//! - Zero-area faces have no weight in their neighbours' sums; a face whose sum vanishes keeps
//!   its previous normal.
//! - Deterministic: every iteration is a parallel map over faces or vertices with per-element
//!   sums in a fixed order, so results are bit-identical for any thread count.

use super::noise_kind::{keeps_narrow, read_noise, NoiseReading};
use super::normal_spread::normal_spread;
use crate::mesh::spatial_order::{centroid, morton_order};
use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// Options of [`bilateral_normal_filter`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BnfOptions {
    /// Range parameter `σ_s` of the normal-difference Gaussian (dimensionless: a distance between
    /// unit normals). Default `0.35`: with 20 normal iterations, the best single setting of the
    /// grid σ_s ∈ {0.2, 0.35, 0.5} × {10, 20, 40} iterations over the 31 shared benchmark pairs
    /// (mean normal angle 2.21° / 2.89° / 3.94° at noise 0.1 / 0.2 / 0.3, against 1.82° / 2.58°
    /// / 3.51° with the best setting chosen per pair).
    pub sigma_s: f64,
    /// Normal filtering iterations. Default `20` (see `sigma_s`).
    pub normal_iterations: usize,
    /// Vertex update iterations. Default `10`.
    pub vertex_iterations: usize,
    /// Hold boundary and non-manifold vertices fixed. Default `true`.
    pub fix_boundary: bool,
    /// Further vertices held fixed (0-based). Default none.
    pub pins: Vec<u32>,
}

impl Default for BnfOptions {
    fn default() -> Self {
        BnfOptions {
            sigma_s: 0.35,
            normal_iterations: 20,
            vertex_iterations: 10,
            fix_boundary: true,
            pins: Vec::new(),
        }
    }
}

/// Why [`bilateral_normal_filter`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BnfStop {
    /// All iterations were done.
    Completed,
    /// Nothing can move (every vertex fixed).
    NothingToMove,
    /// Stopped by the caller's progress callback (the result is the current iterate).
    Cancelled,
}

/// What [`bilateral_normal_filter`] did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BnfReport {
    /// The options used.
    pub options: BnfOptions,
    /// Mean edge length of the input.
    pub mean_edge_length: f64,
    /// `σ_c`: mean distance between centroids of edge-adjacent faces, absolute.
    pub sigma_c: f64,
    /// Mean size of the neighbourhoods `N(i)` (faces).
    pub mean_neighbourhood: f64,
    /// Normal iterations done.
    pub normal_iterations: usize,
    /// Vertex iterations done.
    pub vertex_iterations: usize,
    /// Mean angle (degrees) by which the face normals turned over each normal iteration.
    pub normal_change_deg: Vec<f64>,
    /// RMS displacement of the free vertices from the input, relative to the mean edge length.
    pub rms_displacement: f64,
    /// Vertices held fixed.
    pub fixed_vertices: usize,
    /// Why it stopped.
    pub stop: BnfStop,
    /// The target displacement of [`bilateral_normal_filter_to_noise_level`], relative to the
    /// mean edge length (`None` for plain filtering).
    pub target: Option<f64>,
    /// Its checks: (normal iterations, RMS displacement relative to the mean edge length).
    pub checks: Vec<(usize, f64)>,
    /// Whether a check reached the target.
    pub reached_target: bool,
    /// What [`bilateral_normal_filter_to_estimated_noise`] read at its first check (`None`
    /// otherwise); `target` is then the target that followed from it.
    #[serde(default)]
    pub noise: Option<NoiseReading>,
    /// The range parameter the filter started with when it started again with a wider one
    /// ([`NoiseReading::widened_range`], [`NoiseReading::widened_range_at_stop`];
    /// `options.sigma_s` is then the wider one), `None` otherwise.
    #[serde(default)]
    pub widened_from: Option<f64>,
    /// The range parameter asked for when the narrow run of correlated or strong white noise
    /// was kept instead of the run to the target ([`NoiseReading::narrowed_range`],
    /// [`NoiseReading::narrow_run`]; `options` are then the narrow run's, and
    /// `normal_iterations`, `vertex_iterations` and `normal_change_deg` count every iteration
    /// that made the result: on strong white noise those of the run to the target and of the
    /// narrow run that continued from it (whose spatial kernel comes from that run's surface),
    /// on correlated noise the narrow run's with its added vertex iterations), `None` otherwise.
    #[serde(default)]
    pub narrowed_from: Option<f64>,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// Progress passed to the callback after every iteration (normal iterations first, then vertex
/// iterations).
#[derive(Debug, Clone, Copy)]
pub struct BnfProgress<'a> {
    /// Iterations done (normal and vertex together).
    pub step: usize,
    /// Total iterations (`normal_iterations + vertex_iterations`).
    pub total: usize,
    /// The current positions (those of the input during the normal stage).
    pub positions: &'a [DVec3],
}

/// Errors of [`bilateral_normal_filter`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BnfError {
    /// An option is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The mesh has no edges, so there is no length scale.
    #[error("the mesh has no edge of positive length (no length scale)")]
    NoEdges,
    /// A pinned vertex index is out of range.
    #[error("pinned vertex {0} does not exist (the mesh has {1} vertices)")]
    PinOutOfRange(u32, usize),
}

/// Most faces a vertex may have for all of them to join the neighbourhood `N(i)` of each of its
/// faces (see the module docs).
pub const MAX_FAN: usize = 64;

/// The faces sharing a vertex with face `fi` (itself excluded), sorted and distinct, into `l`;
/// a vertex with more than [`MAX_FAN`] faces adds none (its faces that share an edge with `fi`
/// come through `fi`'s other vertices).
fn neighbours_of(mesh: &Mesh, fi: usize, l: &mut Vec<u32>) {
    let topo = mesh.topology();
    l.clear();
    for &v in &mesh.faces()[fi] {
        let fan = topo.faces_of(v as usize);
        if fan.len() <= MAX_FAN {
            l.extend_from_slice(fan);
        }
    }
    l.sort_unstable();
    l.dedup();
    l.retain(|&x| x as usize != fi);
}

/// Faces per block when the kernel is filled in parallel.
const KERNEL_BLOCK: usize = 1024;

/// The bilateral kernel's neighbourhoods in Morton order (`order[new] = old`, `inv` its
/// inverse), as CSR built in place: face `i` (new index) lists the faces sharing a vertex with
/// face `order[i]` in increasing *original* index (so every sum runs in the original order),
/// renumbered by `inv`, with their fixed weights `A_j W_c(‖c_i − c_j‖)`. Built in two parallel
/// passes (sizes, then fill) straight into the final arrays: no per-face lists and no second copy.
fn morton_kernel(
    mesh: &Mesh,
    order: &[u32],
    inv: &[u32],
    areas: &[f64],
    centroids: &[DVec3],
    inv_2c2: f64,
) -> (Vec<usize>, Vec<u32>, Vec<f64>) {
    let counts: Vec<u32> = order
        .par_iter()
        .map_init(Vec::new, |l, &old| {
            neighbours_of(mesh, old as usize, l);
            l.len() as u32
        })
        .collect();
    let mut offsets = Vec::with_capacity(order.len() + 1);
    offsets.push(0usize);
    let mut total = 0usize;
    for &c in &counts {
        total += c as usize;
        offsets.push(total);
    }
    drop(counts);
    let mut neigh = vec![0u32; total];
    let mut spatial = vec![0.0f64; total];
    let nf = order.len();
    let mut blocks: Vec<(usize, &mut [u32], &mut [f64])> = Vec::new();
    let (mut rn, mut rs): (&mut [u32], &mut [f64]) = (&mut neigh, &mut spatial);
    for b in 0..nf.div_ceil(KERNEL_BLOCK) {
        let (f0, f1) = (b * KERNEL_BLOCK, ((b + 1) * KERNEL_BLOCK).min(nf));
        let len = offsets[f1] - offsets[f0];
        let (hn, tn) = rn.split_at_mut(len);
        let (hs, ts) = rs.split_at_mut(len);
        blocks.push((f0, hn, hs));
        rn = tn;
        rs = ts;
    }
    let offsets_r = &offsets;
    blocks
        .into_par_iter()
        .for_each_init(Vec::new, |l, (f0, bn, bs)| {
            let base = offsets_r[f0];
            let f1 = (f0 + KERNEL_BLOCK).min(nf);
            for i in f0..f1 {
                let old = order[i] as usize;
                neighbours_of(mesh, old, l);
                let ci = centroids[old];
                let lo = offsets_r[i] - base;
                for (k, &j) in l.iter().enumerate() {
                    let j = j as usize;
                    bn[lo + k] = inv[j];
                    bs[lo + k] = areas[j] * (-(ci - centroids[j]).length_squared() * inv_2c2).exp();
                }
            }
        });
    (offsets, neigh, spatial)
}

/// `e^x` for `x ≤ 0`, to a relative error below 1e-15: Cody–Waite reduction `x = k ln 2 + r`,
/// `|r| ≤ ln 2 / 2`, and the Taylor polynomial of `e^r` to degree 13, evaluated by Estrin's
/// scheme (remainder below `0.35¹⁴ / 14! ≈ 5e-18`). The range weights are most of the filter's work, and this is some
/// four times cheaper than the library call; it is plain IEEE arithmetic, so the same on every
/// platform. Arguments below −708 give 0.
#[inline]
fn exp_neg(x: f64) -> f64 {
    if x < -708.0 {
        return 0.0;
    }
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // round to nearest by adding and subtracting 1.5·2⁵² (|x log₂e| < 2⁵¹): plain IEEE
    // arithmetic, unlike `round()`, which is a library call
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let k = (x * std::f64::consts::LOG2_E + SHIFT) - SHIFT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Estrin's scheme (pairs, then powers r², r⁴, r⁸): the same polynomial as Horner's rule in
    // a dependency chain of depth 5 instead of 13, so that the evaluations of consecutive
    // neighbours overlap in the pipeline.
    const C: [f64; 14] = [
        1.0,
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let q0 = C[0] + C[1] * r;
    let q1 = C[2] + C[3] * r;
    let q2 = C[4] + C[5] * r;
    let q3 = C[6] + C[7] * r;
    let q4 = C[8] + C[9] * r;
    let q5 = C[10] + C[11] * r;
    let q6 = C[12] + C[13] * r;
    let s0 = q0 + q1 * r2;
    let s1 = q2 + q3 * r2;
    let s2 = q4 + q5 * r2;
    let t0 = s0 + s1 * r4;
    let t1 = s2 + q6 * r4;
    let p = t0 + t1 * r8;
    // 2^k for k in [−1022, 0]
    p * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// The bilateral kernel of one normal iteration: neighbourhoods (CSR), their fixed weights
/// `A_j W_c(‖c_i − c_j‖)`, each entry's [`twins`] and `1 / 2σ_s²`.
struct Kernel<'a> {
    offsets: &'a [usize],
    neigh: &'a [u32],
    spatial: &'a [f64],
    twin: &'a [u8],
    inv_2s2: f64,
}

/// An entry of [`twins`] with no twin to read.
const NO_TWIN: u8 = u8::MAX;

/// For each kernel entry `(i, j)`: the position of `i` in the row of `j` when `j` comes before
/// `i` in the same block of [`KERNEL_BLOCK`] faces, [`NO_TWIN`] otherwise. The range weight
/// `W_s(‖n_i − n_j‖)` is symmetric bit for bit (`n_i − n_j` is `−(n_j − n_i)` exactly), and
/// the neighbourhoods are symmetric, so within a block, whose rows one thread filters in order,
/// entry `(i, j)` reads the weight its twin `(j, i)` computed instead of a second exponential:
/// half the exponentials, the same normals. Rows are at most `3 · MAX_FAN` long, so a position
/// fits a byte.
fn twins(offsets: &[usize], neigh: &[u32]) -> Vec<u8> {
    let nf = offsets.len() - 1;
    let mut twin = vec![NO_TWIN; neigh.len()];
    let mut blocks: Vec<(usize, &mut [u8])> = Vec::new();
    let mut rest: &mut [u8] = &mut twin;
    for b in 0..nf.div_ceil(KERNEL_BLOCK) {
        let (f0, f1) = (b * KERNEL_BLOCK, ((b + 1) * KERNEL_BLOCK).min(nf));
        let (head, tail) = rest.split_at_mut(offsets[f1] - offsets[f0]);
        blocks.push((f0, head));
        rest = tail;
    }
    blocks.into_par_iter().for_each(|(f0, t)| {
        let base = offsets[f0];
        let f1 = (f0 + KERNEL_BLOCK).min(nf);
        for i in f0..f1 {
            for k in offsets[i]..offsets[i + 1] {
                let j = neigh[k] as usize;
                if j >= f0 && j < i {
                    let row = &neigh[offsets[j]..offsets[j + 1]];
                    if let Some(p) = row.iter().position(|&x| x as usize == i) {
                        if p < NO_TWIN as usize {
                            t[k - base] = p as u8;
                        }
                    }
                }
            }
        }
    });
    twin
}

impl Kernel<'_> {
    /// One normal iteration (Jacobi, see the module docs), by blocks of [`KERNEL_BLOCK`] faces,
    /// each block's rows in order so that an entry can read its twin's range weight.
    fn filter(&self, normals: &[DVec3]) -> Vec<DVec3> {
        let mut out = vec![DVec3::ZERO; normals.len()];
        out.par_chunks_mut(KERNEL_BLOCK).enumerate().for_each_init(
            Vec::new,
            |ws: &mut Vec<f64>, (b, chunk)| {
                let f0 = b * KERNEL_BLOCK;
                let base = self.offsets[f0];
                // every weight a row reads was written earlier in this block: stale values
                // from the previous block are never read, so the buffer is not cleared
                let len = self.offsets[f0 + chunk.len()] - base;
                if ws.len() < len {
                    ws.resize(len, 0.0);
                }
                for (r, o) in chunk.iter_mut().enumerate() {
                    let i = f0 + r;
                    let ni = normals[i];
                    let mut acc = DVec3::ZERO;
                    let (lo, hi) = (self.offsets[i], self.offsets[i + 1]);
                    let row = self.neigh[lo..hi]
                        .iter()
                        .zip(&self.twin[lo..hi])
                        .zip(&self.spatial[lo..hi]);
                    for (k, ((&j, &t), &sp)) in (lo - base..).zip(row) {
                        let j = j as usize;
                        let nj = normals[j];
                        let w = if t == NO_TWIN {
                            exp_neg(-(ni - nj).length_squared() * self.inv_2s2)
                        } else {
                            ws[self.offsets[j] - base + t as usize]
                        };
                        ws[k] = w;
                        acc += nj * (sp * w);
                    }
                    let l = acc.length();
                    *o = if l > 0.0 && l.is_finite() {
                        acc / l
                    } else {
                        ni
                    };
                }
            },
        );
        out
    }
}

/// One vertex iteration of Sun et al. 2007 towards the face normals `normals` (Jacobi), from `x`
/// into `out` (same length); `c` is scratch for the face centroids (no allocation per
/// iteration).
fn vertex_update(
    mesh: &Mesh,
    fixed: &[bool],
    normals: &[DVec3],
    x: &[DVec3],
    c: &mut Vec<DVec3>,
    out: &mut [DVec3],
) {
    let topo = mesh.topology();
    mesh.faces()
        .par_iter()
        .map(|f| centroid(x, f))
        .collect_into_vec(c);
    let c: &[DVec3] = c;
    out.par_iter_mut().enumerate().for_each(|(v, o)| {
        let fv = topo.faces_of(v);
        if fixed[v] || fv.is_empty() {
            *o = x[v];
            return;
        }
        let mut d = DVec3::ZERO;
        for &f in fv {
            let nf = normals[f as usize];
            d += nf * nf.dot(c[f as usize] - x[v]);
        }
        *o = x[v] + d / fv.len() as f64;
    });
}

/// `iterations` vertex iterations from `x0` (two buffers, swapped).
fn fit_vertices(
    mesh: &Mesh,
    fixed: &[bool],
    normals: &[DVec3],
    x0: &[DVec3],
    iterations: usize,
) -> Vec<DVec3> {
    let mut x = x0.to_vec();
    let mut next = vec![DVec3::ZERO; x.len()];
    let mut c = Vec::new();
    for _ in 0..iterations {
        vertex_update(mesh, fixed, normals, &x, &mut c, &mut next);
        std::mem::swap(&mut x, &mut next);
    }
    x
}

/// RMS displacement of the free vertices between `a` and `b` (absolute; sequential sum).
fn rms_free(a: &[DVec3], b: &[DVec3], fixed: &[bool]) -> f64 {
    let (mut sum, mut count) = (0.0f64, 0usize);
    for i in 0..a.len() {
        if !fixed[i] {
            sum += (a[i] - b[i]).length_squared();
            count += 1;
        }
    }
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    }
}

/// Median over the free vertices of `|a_i − b_i|` (0 when every vertex is fixed).
fn median_free(a: &[DVec3], b: &[DVec3], fixed: &[bool]) -> f64 {
    let mut d: Vec<f64> = (0..a.len())
        .filter(|&i| !fixed[i])
        .map(|i| (a[i] - b[i]).length())
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    *d.select_nth_unstable_by(mid, |x, y| x.total_cmp(y)).1
}

/// Runs bilateral normal filtering (see the module docs) and returns the result with a report.
/// `progress` is called after every iteration; returning `false` stops the run and returns the
/// current iterate ([`BnfStop::Cancelled`]).
///
/// # Errors
/// [`BnfError`] for an invalid option, a mesh without edges or an out-of-range pin.
///
/// # Example
/// ```
/// use crease::flow::bnf::{bilateral_normal_filter, BnfOptions};
/// let cube = crease::shapes::cube(6);
/// let noisy = crease::shapes::add_normal_noise(&cube, 0.2, 3);
/// let (out, report) = bilateral_normal_filter(&noisy, &BnfOptions::default(), &mut |_| true).unwrap();
/// assert_eq!(out.faces(), noisy.faces());
/// assert_eq!(report.normal_iterations, 20);
/// ```
pub fn bilateral_normal_filter(
    mesh: &Mesh,
    opts: &BnfOptions,
    progress: &mut dyn FnMut(&BnfProgress) -> bool,
) -> Result<(Mesh, BnfReport), BnfError> {
    use crate::mesh::scale::{pow2_exponent, scale_point_pow2, scale_pow2};
    let k = pow2_exponent(mesh);
    if k.abs() <= UNSCALED_POW2 {
        return filter(mesh, opts, None, progress).map(|f| (f.mesh, f.report));
    }
    // Far from unit size the squared lengths of the area vectors leave the floats (the filter
    // returned its input at 1e±80): it runs on the mesh scaled by 2⁻ᵏ into a unit box, which is
    // exact, and its result is scaled back (the same bits as at unit size, scaled).
    let (unit, _) = mesh.pow2_normalised();
    let mut scaled = Vec::new();
    let f = filter(&unit, opts, None, &mut |p| {
        scaled.clear();
        scaled.extend(p.positions.iter().map(|q| scale_point_pow2(*q, k)));
        progress(&BnfProgress {
            step: p.step,
            total: p.total,
            positions: &scaled,
        })
    })?;
    let (mut out, mut report) = (f.mesh, f.report);
    out.scale_by_pow2(k);
    report.mean_edge_length = scale_pow2(report.mean_edge_length, k);
    report.sigma_c = scale_pow2(report.sigma_c, k);
    Ok((out, report))
}

/// Meshes whose size is within `2^±UNSCALED_POW2` of a unit box are filtered as they are
/// ([`bilateral_normal_filter`]).
const UNSCALED_POW2: i32 = 64;

/// Bilateral normal filtering whose number of normal iterations is set by the discrepancy
/// principle: after normal iteration `k` of a schedule (every iteration from [`FIRST_CHECK`] to
/// 8, then ×1.2, and `opts.normal_iterations`, the most it may take), the vertices are fitted to the current
/// normals (`opts.vertex_iterations` vertex iterations from the input) and the filter stops at
/// the first `k` whose RMS displacement of the free vertices reaches `target` (absolute
/// length), keeping whichever of that `k` and the previous one checked has its displacement
/// closer to `target`. If no `k` reaches it, the result is that of `opts.normal_iterations`.
///
/// Why: on a part made of smooth or flat pieces the displacement levels off below the noise
/// level as the normals converge (more iterations only sharpen), while on a part with fine
/// detail it keeps growing past the noise level as the filter starts to remove the detail; the
/// noise level tells the two apart without knowing the shape.
///
/// # Errors
/// As [`bilateral_normal_filter`]; also [`BnfError::InvalidOption`] for a target that is not
/// finite and positive.
pub fn bilateral_normal_filter_to_noise_level(
    mesh: &Mesh,
    opts: &BnfOptions,
    target: f64,
    progress: &mut dyn FnMut(&BnfProgress) -> bool,
) -> Result<(Mesh, BnfReport), BnfError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(BnfError::InvalidOption(format!(
            "the target displacement must be finite and > 0, got {target}"
        )));
    }
    filter(mesh, opts, Some(Target::Fixed(target)), progress).map(|f| (f.mesh, f.report))
}

/// [`bilateral_normal_filter_to_noise_level`] for a target estimated from the mesh: `sigma_hat`
/// (absolute length, from [`crate::flow::estimate_noise`]) is the target when the noise is
/// dense and white; at the first check the filter reads whether it is
/// ([`super::noise_kind`]), and on correlated or sparse noise, which `σ̂` underestimates, the
/// target becomes a multiple of the displacement found at that check. On a curved surface
/// under sparse noise (seen at the first check, [`NoiseReading::widened_range`]) or under
/// dense noise, white or correlated (seen where the filter stops,
/// [`NoiseReading::widened_range_at_stop`]) the
/// filter then starts again from the input, once, with a wider range parameter, and reads the
/// noise again at that run's first check ([`BnfReport::widened_from`]). On correlated noise,
/// and on strong white noise (a kernel widened to [`super::noise_kind::STRONG_SIGMA_S`] or
/// more by the caller), and on weaker white noise that looks partly correlated (the target
/// reached within [`super::noise_kind::MIXED_MAX_ITERATIONS`] normal iterations, the normal
/// spread's drop at the first check below [`super::noise_kind::MIXED_DROP`]), the filter also
/// makes a narrow run ([`NoiseReading::narrowed_range`], [`NoiseReading::narrow_run`]): on
/// strong white noise it runs again, with the narrow kernel, on the result of the run to the
/// target, for the normal iterations that run left of `opts.normal_iterations` (at least
/// [`FIRST_CHECK`]); on correlated and partly correlated noise it runs from the input for all
/// of them (or is the run to the target, when that run had the narrow kernel for all of
/// them). Its result is returned instead when its surface is made of flat pieces
/// ([`super::noise_kind::keeps_narrow`], [`BnfReport::narrowed_from`]) and, on partly
/// correlated noise, its displacement exceeds [`super::noise_kind::MIXED_RATIO`] `σ̂`
/// ([`NoiseReading::keeps_narrow_displacement`]), on correlated and partly correlated noise
/// after [`super::noise_kind::CORRELATED_EXTRA_VERTEX_ITERATIONS`] more vertex iterations
/// towards the same normals: stopped at its target the filter leaves noise in (and a wide
/// kernel run on rounds creases), where the narrow one, run on, removes the noise and keeps
/// them. The reading is in [`BnfReport::noise`].
///
/// # Errors
/// As [`bilateral_normal_filter_to_noise_level`].
pub fn bilateral_normal_filter_to_estimated_noise(
    mesh: &Mesh,
    opts: &BnfOptions,
    sigma_hat: f64,
    progress: &mut dyn FnMut(&BnfProgress) -> bool,
) -> Result<(Mesh, BnfReport), BnfError> {
    if !(sigma_hat.is_finite() && sigma_hat > 0.0) {
        return Err(BnfError::InvalidOption(format!(
            "the noise estimate must be finite and > 0, got {sigma_hat}"
        )));
    }
    let mut last = (0, 0);
    let first = filter(mesh, opts, Some(Target::Estimated(sigma_hat)), &mut |p| {
        last = (p.step, p.total);
        progress(p)
    })?;
    // decided on the kernel asked for: a restart with a wider one does not count
    let (Some(narrow), Some(reading)) = (
        match (first.report.stop, first.report.noise) {
            (BnfStop::Completed, Some(reading)) => reading.narrowed_range(
                opts.sigma_s,
                first.report.widened_from.is_some(),
                first.report.normal_iterations,
            ),
            _ => None,
        },
        first.report.noise,
    ) else {
        return Ok((first.mesh, first.report));
    };
    let plan = reading.narrow_run(opts.sigma_s);
    // the run to the target may have been that very run (the narrow kernel, every iteration)
    let same = !plan.continues
        && first.report.widened_from.is_none()
        && opts.sigma_s == narrow
        && first.report.normal_iterations == opts.normal_iterations;
    // the narrow run (`None`: it was the run to the target)
    let run = if same {
        None
    } else {
        let (from, normal_iterations) = if plan.continues {
            let left = opts
                .normal_iterations
                .saturating_sub(first.report.normal_iterations);
            (&first.mesh, left.max(FIRST_CHECK))
        } else {
            (mesh, opts.normal_iterations)
        };
        let narrow_opts = BnfOptions {
            sigma_s: narrow,
            normal_iterations,
            ..opts.clone()
        };
        // progress counts on from the run to the target
        let (done, total) = last;
        Some(filter(from, &narrow_opts, None, &mut |p| {
            progress(&BnfProgress {
                step: done + p.step,
                total: total + p.total,
                positions: p.positions,
            })
        })?)
    };
    let seconds = first.report.seconds + run.as_ref().map_or(0.0, |r| r.report.seconds);
    let narrow_run = run.as_ref().unwrap_or(&first);
    let cancelled = narrow_run.report.stop != BnfStop::Completed;
    // a cancelled narrow run gives back the run to the target, a finished filtering, as the
    // result so far (its report says cancelled)
    let keep = !cancelled && {
        let spread = normal_spread(narrow_run.mesh.positions(), mesh.faces(), mesh.topology());
        keeps_narrow(spread)
            && reading.keeps_narrow_spread(opts.sigma_s, || {
                let target = normal_spread(first.mesh.positions(), mesh.faces(), mesh.topology());
                (spread, target)
            })
            && reading.keeps_narrow_displacement(opts.sigma_s, || {
                rms_free(
                    narrow_run.mesh.positions(),
                    mesh.positions(),
                    &narrow_run.fixed,
                ) / first.report.mean_edge_length
            })
            && reading.keeps_narrow_median(|| {
                (
                    median_free(
                        narrow_run.mesh.positions(),
                        mesh.positions(),
                        &narrow_run.fixed,
                    ),
                    median_free(first.mesh.positions(), mesh.positions(), &first.fixed),
                )
            })
    };
    if !keep {
        let stop = if cancelled {
            BnfStop::Cancelled
        } else {
            first.report.stop
        };
        return Ok((
            first.mesh,
            BnfReport {
                seconds,
                stop,
                ..first.report
            },
        ));
    }
    // the run to the target's report (small: its per-iteration changes and checks)
    let first_report = first.report.clone();
    let Filtered {
        mesh: mut b,
        report: mut br,
        normals,
        fixed,
    } = run.unwrap_or(first);
    if let (Some(normals), true) = (
        normals.as_deref(),
        plan.extra_vertex_iterations > 0 && !cancelled,
    ) {
        let x = fit_vertices(
            mesh,
            &fixed,
            normals,
            b.positions(),
            plan.extra_vertex_iterations,
        );
        b.set_positions(x);
        br.vertex_iterations += plan.extra_vertex_iterations;
    }
    if plan.continues && !same {
        // one filtering of the input: the run to the target, then the narrow run from it
        br.normal_iterations += first_report.normal_iterations;
        br.vertex_iterations += first_report.vertex_iterations;
        let mut change = first_report.normal_change_deg.clone();
        change.extend_from_slice(&br.normal_change_deg);
        br.normal_change_deg = change;
        br.widened_from = first_report.widened_from;
    }
    br.mean_edge_length = first_report.mean_edge_length;
    br.sigma_c = first_report.sigma_c;
    br.mean_neighbourhood = first_report.mean_neighbourhood;
    br.rms_displacement = rms_free(b.positions(), mesh.positions(), &fixed) / br.mean_edge_length;
    br.target = first_report.target;
    br.checks = first_report.checks;
    br.reached_target = first_report.reached_target;
    br.noise = first_report.noise;
    br.narrowed_from = Some(opts.sigma_s);
    br.seconds = seconds;
    Ok((b, br))
}

/// The displacement target of [`filter`] (absolute).
#[derive(Debug, Clone, Copy)]
enum Target {
    /// Stop at this displacement.
    Fixed(f64),
    /// Start from this noise estimate, adapted at the first check ([`read_noise`]).
    Estimated(f64),
}

/// The first check of [`bilateral_normal_filter_to_noise_level`]: at least this many normal
/// iterations are always done. The noise estimate reads low on impulsive and spatially
/// correlated noise (it sees the finest scale only), and fewer iterations then leave most of the
/// noise in; on the shared benchmark pairs only fertility at σ = 0.1 would stop earlier (4).
pub const FIRST_CHECK: usize = 5;

/// The normal iterations after which [`bilateral_normal_filter_to_noise_level`] checks the
/// displacement: [`FIRST_CHECK`], …, 8, then ×1.2 (rounded), and `max`.
fn check_schedule(max: usize) -> Vec<usize> {
    let mut ks = Vec::new();
    let mut k = FIRST_CHECK.min(max);
    while k < max {
        ks.push(k);
        k = if k < 8 {
            k + 1
        } else {
            ((k as f64 * 1.2).round() as usize).max(k + 1)
        };
    }
    ks.push(max);
    ks
}

fn filter(
    mesh: &Mesh,
    opts: &BnfOptions,
    target: Option<Target>,
    progress: &mut dyn FnMut(&BnfProgress) -> bool,
) -> Result<Filtered, BnfError> {
    if !(opts.sigma_s.is_finite() && opts.sigma_s > 0.0) {
        return Err(BnfError::InvalidOption(format!(
            "sigma_s must be finite and > 0, got {}",
            opts.sigma_s
        )));
    }
    let start = Instant::now();
    let topo = mesh.topology();
    let faces = mesh.faces();
    let n = mesh.num_vertices();
    let h = mesh.mean_edge_length();
    if topo.edges.is_empty() || h.is_nan() || h <= 0.0 {
        return Err(BnfError::NoEdges);
    }
    let fixed = topo
        .held_vertices(opts.fix_boundary, &opts.pins)
        .map_err(|v| BnfError::PinOutOfRange(v, n))?;
    let fixed_count = fixed.iter().filter(|&&f| f).count();
    let p0 = mesh.positions();
    let area_vectors: Vec<DVec3> = (0..faces.len())
        .into_par_iter()
        .map(|f| mesh.face_area_vector(f))
        .collect();
    let areas: Vec<f64> = area_vectors.iter().map(|a| a.length()).collect();
    let centroids: Vec<DVec3> = faces.par_iter().map(|f| centroid(p0, f)).collect();
    // σ_c: mean centroid distance over edges with exactly two faces (sequential sum)
    let (mut sum, mut count) = (0.0f64, 0usize);
    for e in 0..topo.edges.len() {
        if let [a, b] = topo.faces_of_edge(e) {
            sum += (centroids[*a as usize] - centroids[*b as usize]).length();
            count += 1;
        }
    }
    let sigma_c = if count > 0 && sum > 0.0 {
        sum / count as f64
    } else {
        h
    };
    // The normal iterations run on the faces in Morton order of their centroids, so that the
    // neighbours a face reads are near it in memory (on a large scan in file order they are
    // not, and the iterations wait on memory). Each face still sums its neighbours in the
    // original order: the normals are the same bits as without the reordering.
    let (order, inv) = morton_order(&centroids);
    let inv_2c2 = 1.0 / (2.0 * sigma_c * sigma_c);
    let (p_offsets, p_neigh, p_spatial) =
        morton_kernel(mesh, &order, &inv, &areas, &centroids, inv_2c2);
    drop((areas, centroids));
    let normals0: Vec<DVec3> = area_vectors.iter().map(|a| a.normalize_or_zero()).collect();
    drop(area_vectors);
    let mut report = BnfReport {
        options: opts.clone(),
        mean_edge_length: h,
        sigma_c,
        mean_neighbourhood: p_neigh.len() as f64 / faces.len().max(1) as f64,
        normal_iterations: 0,
        vertex_iterations: 0,
        normal_change_deg: Vec::new(),
        rms_displacement: 0.0,
        fixed_vertices: fixed_count,
        stop: BnfStop::Completed,
        target: target.map(|t| match t {
            Target::Fixed(t) | Target::Estimated(t) => t / h,
        }),
        checks: Vec::new(),
        reached_target: false,
        noise: None,
        widened_from: None,
        narrowed_from: None,
        seconds: 0.0,
    };
    if fixed_count == n {
        report.stop = BnfStop::NothingToMove;
        report.seconds = start.elapsed().as_secs_f64();
        return Ok(Filtered {
            mesh: mesh.clone(),
            report,
            normals: Some(normals0),
            fixed,
        });
    }
    let mut total = opts.normal_iterations + opts.vertex_iterations;
    let inv_2s2 = 1.0 / (2.0 * opts.sigma_s * opts.sigma_s);
    let mut x = p0.to_vec();
    let mut cancelled = false;
    let p_twin = twins(&p_offsets, &p_neigh);
    let mut kernel = Kernel {
        offsets: &p_offsets,
        neigh: &p_neigh,
        spatial: &p_spatial,
        twin: &p_twin,
        inv_2s2,
    };
    let permute =
        |n: &[DVec3]| -> Vec<DVec3> { order.par_iter().map(|&o| n[o as usize]).collect() };
    let unpermute =
        |n: &[DVec3]| -> Vec<DVec3> { inv.par_iter().map(|&q| n[q as usize]).collect() };
    let mut normals_p = permute(&normals0);
    drop(normals0);
    let schedule = match target {
        Some(_) if opts.normal_iterations > 0 => check_schedule(opts.normal_iterations),
        _ => Vec::new(),
    };
    // the last check: (iterations, fitted positions, displacement)
    let mut previous: Option<(usize, Vec<DVec3>, f64)> = None;
    // the positions fitted at the check the filter stopped at, and the normals they were fitted
    // to if that was the last iteration and the reading may add vertex iterations to them
    // (`NarrowRun::extra_vertex_iterations`; they are not kept otherwise: memory on large scans)
    let mut fitted: Option<(Vec<DVec3>, Option<Vec<DVec3>>)> = None;
    // iterations done before a restart with a wider range kernel (progress only)
    let mut offset = 0;
    let mut it = 0;
    // Starts the filter again from the input's normals with the range parameter `$wider`,
    // after the `it + 1` normal iterations done so far (once: see `NoiseReading::widened_range`).
    macro_rules! restart_with {
        ($wider:expr) => {{
            let wider: f64 = $wider;
            report.widened_from = Some(report.options.sigma_s);
            report.options.sigma_s = wider;
            kernel.inv_2s2 = 1.0 / (2.0 * wider * wider);
            let normals: Vec<DVec3> = (0..faces.len())
                .into_par_iter()
                .map(|f| mesh.face_area_vector(f).normalize_or_zero())
                .collect();
            normals_p = permute(&normals);
            report.normal_change_deg.clear();
            report.checks.clear();
            report.noise = None;
            report.target = target.map(|t| match t {
                Target::Fixed(t) | Target::Estimated(t) => t / h,
            });
            report.normal_iterations = 0;
            report.reached_target = false;
            previous = None;
            offset += it + 1;
            total += it + 1;
            it = 0;
            continue;
        }};
    }
    while it < opts.normal_iterations {
        let next = kernel.filter(&normals_p);
        // per face in the original order, summed in that order
        let change: Vec<f64> = inv
            .par_iter()
            .map(|&q| {
                let q = q as usize;
                normals_p[q].dot(next[q]).clamp(-1.0, 1.0).acos()
            })
            .collect();
        report
            .normal_change_deg
            .push(change.iter().sum::<f64>().to_degrees() / faces.len().max(1) as f64);
        normals_p = next;
        report.normal_iterations = it + 1;
        if let (Some(tk), true) = (target, schedule.contains(&(it + 1))) {
            let normals = unpermute(&normals_p);
            let xk = fit_vertices(mesh, &fixed, &normals, p0, opts.vertex_iterations);
            let r = rms_free(&xk, p0, &fixed);
            report.checks.push((it + 1, r / h));
            let t = match tk {
                Target::Fixed(t) => t,
                Target::Estimated(sigma_hat) => {
                    let reading = *report.noise.get_or_insert_with(|| {
                        let lengths: Vec<f64> = (0..n)
                            .into_par_iter()
                            .filter(|&i| !fixed[i])
                            .map(|i| (xk[i] - p0[i]).length())
                            .collect();
                        let spread = (
                            normal_spread(p0, faces, topo),
                            normal_spread(&xk, faces, topo),
                        );
                        read_noise(&lengths, sigma_hat, h, spread)
                    });
                    let reading = match (report.checks.len(), report.noise.as_mut()) {
                        (2, Some(second)) => {
                            second.second_check(r / h);
                            *second
                        }
                        _ => reading,
                    };
                    report.target = Some(reading.target);
                    if let (None, Some(wider)) = (
                        report.widened_from,
                        reading.widened_range(report.options.sigma_s),
                    ) {
                        restart_with!(wider);
                    }
                    reading.absolute_target(sigma_hat, h)
                }
            };
            let stop = if r >= t {
                report.reached_target = true;
                match previous.take() {
                    Some((k, xp, rp)) if t - rp < r - t => {
                        report.normal_iterations = k;
                        report.normal_change_deg.truncate(k);
                        Some((xp, None))
                    }
                    _ => Some((xk, Some(normals))),
                }
            } else if it + 1 == opts.normal_iterations {
                Some((xk, Some(normals)))
            } else {
                previous = Some((it + 1, xk, r));
                None
            };
            if let Some((xs, ns)) = stop {
                // whether this very run is the narrow run its reading asks for, to be polished
                // with more vertex iterations (the `same` case of
                // `bilateral_normal_filter_to_estimated_noise`)
                let sigma_s = report.options.sigma_s;
                let wanted = it + 1 == opts.normal_iterations
                    && report.widened_from.is_none()
                    && report.noise.is_some_and(|n| {
                        let plan = n.narrow_run(sigma_s);
                        !plan.continues
                            && plan.extra_vertex_iterations > 0
                            && n.narrowed_range(sigma_s, false, it + 1) == Some(sigma_s)
                    });
                let ns = ns.filter(|_| wanted);
                if let (None, Some(reading)) = (report.widened_from, report.noise) {
                    if let Some(wider) = reading
                        .widened_range_at_stop(report.options.sigma_s, || {
                            normal_spread(&xs, faces, topo)
                        })
                    {
                        restart_with!(wider);
                    }
                }
                report.vertex_iterations = opts.vertex_iterations;
                fitted = Some((xs, ns));
                break;
            }
        }
        if !progress(&BnfProgress {
            step: offset + it + 1,
            total,
            positions: &x,
        }) {
            cancelled = true;
            break;
        }
        it += 1;
    }
    if cancelled && fitted.is_none() {
        // the vertices fitted at the last check are the filter's result so far
        if let Some((_, xp, _)) = previous.take() {
            x = xp;
        }
    }
    let normals = match fitted {
        Some((xf, nf)) => {
            x = xf;
            nf
        }
        None => {
            let normals = unpermute(&normals_p);
            if !cancelled {
                let mut next = vec![DVec3::ZERO; x.len()];
                let mut c = Vec::new();
                for it in 0..opts.vertex_iterations {
                    vertex_update(mesh, &fixed, &normals, &x, &mut c, &mut next);
                    std::mem::swap(&mut x, &mut next);
                    report.vertex_iterations = it + 1;
                    if !progress(&BnfProgress {
                        step: offset + opts.normal_iterations + it + 1,
                        total,
                        positions: &x,
                    }) {
                        cancelled = true;
                        break;
                    }
                }
            }
            Some(normals)
        }
    };
    if cancelled {
        report.stop = BnfStop::Cancelled;
    }
    report.rms_displacement = rms_free(&x, p0, &fixed) / h;
    report.seconds = start.elapsed().as_secs_f64();
    let mut out = mesh.clone();
    out.set_positions(x);
    Ok(Filtered {
        mesh: out,
        report,
        normals,
        fixed,
    })
}

/// A run of [`filter`]: the result, its report, the face normals its vertices were fitted to
/// (when they are kept: after every normal iteration, and for a run to a target only on a
/// reading that may add vertex iterations) and the vertices it held fixed.
struct Filtered {
    mesh: Mesh,
    report: BnfReport,
    normals: Option<Vec<DVec3>>,
    fixed: Vec<bool>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// One normal iteration on `mesh`'s own normals, with the twins found or with none.
    fn one_iteration(mesh: &Mesh, with_twins: bool) -> (Vec<DVec3>, usize) {
        let faces = mesh.faces();
        let areas: Vec<f64> = (0..faces.len())
            .map(|f| mesh.face_area_vector(f).length())
            .collect();
        let centroids: Vec<DVec3> = faces
            .iter()
            .map(|f| centroid(mesh.positions(), f))
            .collect();
        let (order, inv) = morton_order(&centroids);
        let (offsets, neigh, spatial) = morton_kernel(mesh, &order, &inv, &areas, &centroids, 2.0);
        let twin = if with_twins {
            twins(&offsets, &neigh)
        } else {
            vec![NO_TWIN; neigh.len()]
        };
        let shared = twin.iter().filter(|&&t| t != NO_TWIN).count();
        let kernel = Kernel {
            offsets: &offsets,
            neigh: &neigh,
            spatial: &spatial,
            twin: &twin,
            inv_2s2: 1.0 / (2.0 * 0.35 * 0.35),
        };
        let normals: Vec<DVec3> = order
            .iter()
            .map(|&o| mesh.face_area_vector(o as usize).normalize_or_zero())
            .collect();
        (kernel.filter(&normals), shared * 1000 / neigh.len())
    }

    #[test]
    fn range_weights_read_from_twins_give_the_normals_of_one_exponential_per_entry() {
        // a noisy cube over several blocks, and a fan whose rows reach 3 · MAX_FAN entries
        let cube = shapes::add_normal_noise(&shapes::cube(40), 0.3, 5);
        let fan = shapes::add_normal_noise(&shapes::cone_patch(MAX_FAN, 0.3), 0.2, 1);
        for mesh in [cube, fan] {
            let (direct, none) = one_iteration(&mesh, false);
            let (shared, per_mille) = one_iteration(&mesh, true);
            assert_eq!(none, 0);
            // about half the entries read their twin's weight (all but those across blocks)
            assert!(per_mille > 400, "{per_mille}‰ shared");
            assert!(direct
                .iter()
                .zip(&shared)
                .all(|(a, b)| a.to_array().map(f64::to_bits) == b.to_array().map(f64::to_bits)));
        }
    }

    #[test]
    fn the_centre_of_a_large_fan_does_not_join_the_neighbourhoods() {
        // every face of a fan shares its centre: up to MAX_FAN faces they are all neighbours
        let small = shapes::cone_patch(MAX_FAN, 0.3);
        let (_, r) =
            bilateral_normal_filter(&small, &BnfOptions::default(), &mut |_| true).unwrap();
        assert_eq!(r.mean_neighbourhood, (MAX_FAN - 1) as f64);
        // beyond, a face's neighbours are the two that share an edge with it: the kernel of a
        // 20000-face fan took 6.4 GB
        let large = shapes::cone_patch(20_000, 0.3);
        let (out, r) =
            bilateral_normal_filter(&large, &BnfOptions::default(), &mut |_| true).unwrap();
        assert_eq!(r.mean_neighbourhood, 2.0);
        assert!(out.positions().iter().all(|p| p.is_finite()));
    }

    #[test]
    fn far_from_unit_size_the_result_is_the_unit_result_scaled() {
        let m = shapes::add_normal_noise(&shapes::cube(6), 0.3, 2);
        let (unit, ru) =
            bilateral_normal_filter(&m, &BnfOptions::default(), &mut |_| true).unwrap();
        // at 2^±300 the filter returned its input unchanged
        for k in [300, -300] {
            let mut big = m.clone();
            big.scale_by_pow2(k);
            let mut steps = 0;
            let (out, r) = bilateral_normal_filter(&big, &BnfOptions::default(), &mut |p| {
                steps += 1;
                assert!(
                    p.positions[0].length() > 2f64.powi(k - 2),
                    "progress in input units"
                );
                true
            })
            .unwrap();
            assert!(steps > 0);
            let mut back = out.clone();
            back.scale_by_pow2(-k);
            assert_eq!(back.positions(), unit.positions(), "2^{k}");
            assert_eq!(r.mean_edge_length, ru.mean_edge_length * 2f64.powi(k));
        }
    }

    #[test]
    fn exp_neg_matches_the_library_exponential() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = -40.0 * i as f64 / 200_000.0;
            let (a, b) = (exp_neg(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst < 1e-15, "relative error {worst}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(-1000.0), 0.0);
    }

    #[test]
    fn bad_options_are_errors() {
        let m = shapes::cube(2);
        for s in [0.0, -1.0, f64::NAN] {
            let o = BnfOptions {
                sigma_s: s,
                ..Default::default()
            };
            assert!(matches!(
                bilateral_normal_filter(&m, &o, &mut |_| true),
                Err(BnfError::InvalidOption(_))
            ));
        }
        let o = BnfOptions {
            pins: vec![10_000],
            ..Default::default()
        };
        assert!(matches!(
            bilateral_normal_filter(&m, &o, &mut |_| true),
            Err(BnfError::PinOutOfRange(10_000, _))
        ));
    }
}
