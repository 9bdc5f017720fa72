//! What kind of noise a mesh carries, read from the first check of the bilateral filter, and the
//! displacement target that follows from it.
//!
//! The noise estimate `σ̂` ([`super::noise_estimate`]) sees the finest scale only, through a
//! median of second differences: it is right for dense white noise, reads far too low on
//! spatially correlated noise (second differences see only its rough part: 0.02–0.10 `h` at an
//! RMS of 0.3–0.5 `h`) and on sparse impulsive noise (the median ignores the outliers: 0.03–0.16
//! `h` at an RMS of 0.16–0.26 `h`). Stopping the filter at `σ̂` then leaves most of such noise
//! in. The filter's own displacement after its first check, `d₁` (RMS over the free vertices
//! of `|x_i − y_i|`, `y` the filtered positions after [`super::bnf::FIRST_CHECK`] normal
//! iterations), tells the three apart together with the shape of the distribution of the
//! per-vertex displacements `|x_i − y_i|`:
//!
//! ```text
//! tail = RMS(|x − y|) / median(|x − y|)
//! drop = s(x) / s(y)        (s: the normal spread of [`super::normal_spread`])
//! sparse      if tail ≥ 2, unless as below                 target = 1.1 · d₁
//! correlated  if tail < 2, d₁ > 1.4 · σ̂ and drop ≥ 1.5,    target = 1.6 · d₁
//!             or 2 ≤ tail < 3.5, d₁ > 1.75 · σ̂, drop ≥ 1.5
//!             and s(y) ≤ 0.05 (a level varying over flat pieces)
//! white       otherwise                                    target = σ̂
//! ```
//!
//! and on white noise, at the second check (one normal iteration later, displacement `d₂`):
//!
//! ```text
//! white, converged   if d₂ / d₁ − 1 < 0.03        target = min(σ̂, 1.1 · d₁)
//! ```
//!
//! On a curved surface the filter starts again from the input, once, with a wider range kernel
//! (and reads the noise again at that run's first check):
//!
//! ```text
//! sparse,            s(y) > 0.05 at the first check          σ_s ← max(σ_s, 0.425)
//! white, correlated  s(y) > 0.05 where the filter stops      σ_s ← max(σ_s, 0.425)
//! ```
//!
//! and on correlated and strong white noise the filter also runs with the narrow kernel for all
//! its iterations, from the input and with no target, and keeps that result on a part made of
//! flat pieces:
//!
//! ```text
//! correlated,        narrow run: σ_s = 0.35, every iteration    kept if s(y_narrow) < 0.05
//! white, σ_s ≥ 0.4
//! white, σ_s < 0.4, σ̂ reached within 8 iterations,            kept if s(y_narrow) < 0.05
//!   drop < 9.3 (partly correlated)                              and d_narrow > 1.1 σ̂
//!   or tail > 1.8 (a varying level)                             (tail only: and 1.5 s(y_narrow) ≤ s(y))
//! sparse, tail < 2.5 (a level varying across the part),        kept if s(y_narrow) < 0.05
//!   not widened: narrow run σ_s = 0.35, every iteration        and m_narrow ≤ 1.15 m
//! ```
//!
//! where `d_narrow` is the narrow run's RMS displacement from the input, and `m_narrow`, `m`
//! the median displacements `|x_i − y_i|` of the narrow run and of the run to the target. The last line is white
//! noise with a correlated part, as a scanner's: `σ̂` sees the white part only, the filter
//! reaches it at once and stops with the correlated part left in; that part survives the
//! first iterations (the normal spread drops less than under white noise alone) and the
//! narrow run, run on, removes it (its displacement exceeds `σ̂`). The sparse line with a
//! moderate tail is dense noise whose level varies across the part (a scanner's noise grows
//! with range and incidence): its loud regions give the displacements a heavier tail than
//! Gaussian noise's, but not the tail of isolated outliers over a quiet surface, and the
//! early stop of the sparse target leaves the loud regions noisy.
//!
//! (`tail` is 1.48 for displacements that are Gaussian along the normals: `1 / 0.6745`.) The
//! `drop` condition tells correlated noise from smooth detail: the filter removes correlated
//! noise's bumps and the normals between neighbours come much closer, while on a clean curved
//! surface they turn by about as much after filtering as before (only the displacement grows,
//! as the filter begins to flatten the surface into facets). The cap on converged white noise
//! corrects σ̂ where it reads high: at low noise the shape's own second differences (creases,
//! corners, curved patches) are a noticeable part of the median, σ̂ comes out up to 28% above the
//! noise (at σ = 0.1 on the shared pairs), and the filter then runs on, rounding creases, to reach a displacement the noise never
//! had. Once the displacement has stopped growing, the filter has removed the noise.
//!
//! # Evidence
//! Measured on 103 pairs (the 31 shared CNR pairs and a development set of 6 clean meshes ×
//! 12 noise cases: Gaussian along the normals σ 0.1–0.7, random directions σ 0.3/0.5, impulsive
//! (fraction, amplitude) (0.05, 1.0)/(0.2, 0.6)/(0.3, 0.3), correlated (σ, rings) (0.3, 2)/(0.3,
//! 4)/(0.5, 2)), with `σ_s` from [`crate::flow::init_sigma_s`]:
//! - `tail` at the first check: 1.36–1.53 for Gaussian and correlated noise, 1.64–1.92 for
//!   random directions, 2.2–8.9 for impulsive noise: the threshold 2 separates sparse noise.
//! - `d₁ / σ̂`: 0.73–1.08 for Gaussian noise, 0.97–1.18 for random directions, 1.62–5.3 for
//!   correlated noise: 1.4 lies between the two groups.
//! - `drop` at the first check: 1.45–3.3 on correlated noise, 1.03–1.37 on the clean smooth
//!   meshes (fertility, rocker-arm, spot, sharp_sphere), whose `d₁` is 1.4–8 `σ̂` too: without
//!   this condition the correlated target moved their normals by 7.2° instead of 5.0°
//!   (rocker-arm) and 7.0° instead of 5.1° (spot). Only fertility with correlation over 4 rings
//!   (1.45) falls below 1.5 and keeps the white target.
//! - The best number of normal iterations (mean normal angle to the clean mesh) lies at a
//!   displacement of 1.45–1.9 `d₁` on correlated noise over CAD parts (1.1–1.75 over smooth
//!   shapes) and 1.0–1.2 `d₁` on impulsive noise; the factors 1.6 and 1.1 are the middle of flat
//!   optima (1.5–1.8 and 1.05–1.15 gave the same averages within 2%).
//! - Growth `d₂ / d₁ − 1` on white noise: 0.009–0.018 at σ = 0.1 on CAD parts, 0.016–0.028 at
//!   σ = 0.2, 0.039–0.057 at σ = 0.3 (still removing noise), 0.035–0.052 on the smooth meshes,
//!   whose displacement keeps growing as they are flattened. The cap changed only pairs at
//!   σ ≤ 0.2, all for the better (whole default, mean normal angle: fandisk 1.78° → 1.39°,
//!   part_Lp 1.78° → 1.37°, sharp_sphere 3.93° → 3.20° at σ = 0.1; shared-set averages 1.944° →
//!   1.795° at σ = 0.1, 2.701° → 2.600° at σ = 0.2, unchanged at 0.3); parts of flat faces only
//!   (cube, Pyramid), whose displacement never grows past 1.1 `d₁`, keep all 40 iterations.
//! - The filtered spread `s(y)` at the first check on sparse noise, where most vertices were
//!   never displaced so that `s(y)` is the surface's own turn from face to face: 0.011–0.036 on
//!   the CAD parts (fandisk, block, part_Lp), 0.060–0.100 on the curved ones (sharp_sphere,
//!   fertility, rocker-arm); 0.05 lies between. The bilateral filter tuned per pair picks a wider
//!   range kernel on all nine curved pairs (σ_s 0.5 on eight, against 0.35 on all nine CAD
//!   pairs). With the restart at `σ_s` = 0.4 / 0.425 / 0.45 / 0.475 / 0.5 the whole default
//!   averaged 3.94° / 3.91° / 3.93° / 3.97° / 4.02° over the 18 impulsive pairs (4.10° without;
//!   0.6: 4.26°): 0.425 is the middle of the flat optimum. It changed only the nine curved pairs,
//!   all for the better (sharp_sphere with 20% at 0.6 h 5.71° → 4.82°, rocker-arm 7.82° →
//!   7.38°, fertility 4.71° → 4.53°). No shared pair and
//!   no pair of Gaussian or correlated noise reads as sparse.
//! - On correlated noise `s(y)` at the first check also holds the noise the filter has not yet
//!   removed, and the two groups overlap there (0.038–0.075 on the CAD parts, 0.071–0.117 on the
//!   curved ones: a threshold between them took the CAD parts at σ = 0.5 from 8.0° to 11.3°).
//!   Where the filter stops (14–40 normal iterations) the noise is gone and they come apart:
//!   0.024–0.044 on the CAD parts, 0.059–0.096 on the curved ones, on either side of the same
//!   0.05. The restart there at `σ_s` = 0.425 / 0.5 / 0.6 averaged 7.74° / 7.72° / 7.96° over the
//!   18 correlated pairs (8.09° without); 0.425, the value for sparse noise, changed the eight
//!   curved pairs read as correlated, all for the better (fertility σ = 0.5 over 2 rings 9.97° →
//!   8.82°, rocker-arm 13.94° → 12.51°, sharp_sphere σ = 0.3 over 2 rings 9.19° → 8.28°), and no
//!   other pair.
//! - On white noise `s(y)` where the filter stops is 0.002–0.028 on the CAD parts at σ ≤ 0.3
//!   (22 shared and 9 development pairs), 0.038–0.041 on the finely tessellated sphere and
//!   0.059–0.113 on the curved meshes (fertility, sharp_sphere, rocker-arm), where the filter
//!   tuned per pair picks `σ_s` 0.5 on every white pair. The same restart (0.05, 0.425) changed
//!   12 development pairs, all for the better (fertility σ = 0.3 5.06° → 4.48°, sharp_sphere
//!   σ = 0.3 6.57° → 6.13°, two CAD parts at σ = 0.5 in random directions, whose surface still
//!   holds noise there, by 0.04–0.07°), and the six shared fertility and sharp_sphere pairs
//!   (sharp_sphere_n2 4.81° → 4.41°; 31-pair mean 2.583° → 2.524°, with 0.5 instead 2.530°).
//!   On 32 held-out pairs (8 other meshes, seed 13) it restarted 5, on the two organic meshes:
//!   4 better (spot σ = 0.2 7.61° → 6.73°), armadillo in random directions 10.46° → 10.53°.
//! - Strong white noise (σ ≥ 0.4: the input's spread makes the start's `σ_s` 0.39–0.72, 0.41
//!   or more on every part of flat pieces, against at most 0.387 at σ ≤ 0.3 on every white
//!   pair measured, 91 of them): the wide kernel stopped at `σ̂`
//!   (5–12 normal iterations) leaves noise in, and run on to 40 it rounds the creases (fandisk
//!   σ = 0.5: 7.79° stopped, 13.70° run on); the narrow one stopped at `σ̂` keeps the noise
//!   (σ = 0.7: 11.88° → 13.22°), but run to the end it removes it and keeps the creases
//!   (6.47°). On smooth and curved meshes the narrow run facets the surface (spot σ = 0.4
//!   11.70° → 12.86°, armadillo 11.33° → 13.29°), and its surface says so: `s(y)` after it is
//!   0.010–0.046 on the parts of flat pieces at σ 0.4–0.5 and 0.054–0.18 on the curved ones
//!   (and 0.078–0.10 on the CAD parts at σ = 0.7, whose noise it does not remove: kept out).
//!   Kept below 0.05, it changed 5 of the 36 white development pairs, all for the better
//!   (fandisk σ = 0.5 7.79° → 6.47°, block 0.5 in random directions 5.96° → 4.62°), no shared
//!   pair, and on 52 held-out pairs (σ 0.2, 0.4, 0.6 on 8 other meshes, σ 0.4 and 0.6 on the
//!   development meshes, 0.3 and 0.45 in random directions; seed 13) 17, of which 12 better
//!   (Pyramid σ = 0.6 7.24° → 4.60°, joint 6.97° → 5.06°, sphere 5.63° → 3.98°, cube σ = 0.4
//!   3.70° → 2.96°) and 5 worse (trim-star, whose thin ridges a longer filter rounds, σ = 0.4
//!   7.00° → 7.33° and 0.6 10.38° → 10.77°; sphere σ = 0.4 2.505° → 2.514°, cube σ = 0.6 7.79°
//!   → 7.83°, fandisk σ = 0.6 9.71° → 9.76°). Below 0.4 the narrow run is the start's own
//!   kernel without the `σ̂` stop, and that stop is what keeps fine detail (trim-star σ = 0.1
//!   3.43° → 5.20° without it).
//! - Correlated noise, whose target (1.6 `d₁`) stops the filter after 14–40 iterations: run to
//!   the end, the narrow kernel (the start's own σ_s there) removes more of the noise on parts
//!   of flat pieces, and the same check keeps it only there. It changed 6 of the 18 correlated
//!   development pairs, all for the better (the CAD parts over 4 rings, and at σ = 0.5 over 2
//!   rings: fandisk 8.20° → 7.43°, part_Lp 7.98° → 7.11°; over 2 rings at σ = 0.3 the filter
//!   already ran to the end), and on 24 held-out pairs (σ 0.3 over 2 and 4 rings, 0.5 over 2, on
//!   the 8 other meshes; seed 13) 13, of which 11 better (cube σ = 0.5 over 2 rings 8.23° →
//!   6.69°, sphere 7.69° → 6.40°, smooth-feature 7.90° → 6.63°) and 2 worse (trim-star σ = 0.3
//!   over 4 rings 8.10° → 8.61°, over 2 rings 7.70° → 7.77°). Sparse noise keeps its target:
//!   the same run there changed the impulsive pairs both ways (fandisk 30% at 0.3 1.88° →
//!   2.13°, cube 20% at 0.6 2.26° → 1.56°, trim-star 20% at 0.6 4.92° → 5.99°).
//! - The narrow run's length is the start's own maximum (40). Over the 96 pairs of those
//!   checks it applies to, 60 / 80 / 120 iterations averaged 7.48° / 7.50° / 7.56° against
//!   7.59° with 40: longer runs gain at σ = 0.6 (cube 7.83° → 5.76° at 60) and lose on thin
//!   ridges and at σ = 0.4 (trim-star over 2 rings 7.77° → 8.33°, Pyramid σ = 0.4 2.90° →
//!   3.30°), for 1.5–3× the filter's cost; at σ = 0.7 even 120 leaves the CAD parts' surface
//!   above 0.05 (0.059–0.062), so they keep the run to the target.
//! - How the narrow run is made ([`NoiseReading::narrow_run`]). On strong white noise it
//!   continues from the run to the target: the filter runs again, with the narrow kernel, on the
//!   surface the wide one left (its noise removed, its creases rounded), for the normal
//!   iterations left of the 40 (at least 5), so that the narrow kernel sharpens the creases
//!   instead of reading the noise as detail; at σ = 0.7 that run removes the noise the run from
//!   the input kept, and the CAD parts pass the keep test (spread 0.078–0.10 before). On correlated noise the run to the target had the
//!   narrow kernel already, and what held the result back was the vertex update: Sun et al.'s
//!   iteration flattens long bumps slowly, and 10 iterations leave the vertices well short of
//!   the filtered normals; a kept result gets 40 more (50 in all; the keep test is made before
//!   them, on the filter's own 10, since with more iterations a faceted curved surface also
//!   turns little from face to face and would pass it). Measured on 237 pairs (the 72
//!   development pairs, the 31 shared ones and the 134 held-out pairs of the earlier checks,
//!   seeds 11 and 13), against the narrow run from the input with 10 vertex iterations:
//!   continuing on white noise with the iterations left 5.91° over the 60 pairs along the
//!   normals (6.64° before; with 40 more iterations instead of the ones left 5.91° too, but
//!   trim-star and σ = 0.4 worse; with 20 or 40 vertex iterations, curved meshes passed the
//!   keep test and lost up to 4°); on correlated noise, 20 / 30 / 50 / 100 vertex iterations
//!   6.70° / 6.48° / 6.31° / 6.20° over 63 pairs (7.25° before), continuing from the run to the
//!   target with 50 6.41°. The chosen pair changed 72 of the 237 pairs, 66 better (cube σ = 0.6
//!   along the normals 7.83° → 3.61°, σ = 0.3 over 2 rings 3.88° → 1.77°, fandisk σ = 0.7 11.88°
//!   → 7.91°) and 6 worse (trim-star over 2 and 4 rings at σ = 0.3 by 0.36–0.99°, whose thin
//!   ridges more iterations round; fandisk and part_Lp at σ = 0.4 by 0.11° and 0.15°); no shared
//!   pair. On a further held-out set made for this check (seed 17, noise levels used nowhere
//!   else: σ 0.45 and 0.65 along the normals, 0.4 in random directions, 0.4 over 2 and 3 rings,
//!   0.6 over 2 rings, on 11 meshes: 66 pairs) it changed 38 pairs, all for the better
//!   (correlated 8.62° → 7.33°, along the normals 7.80° → 6.07°; cube σ = 0.65 9.87° → 3.66°).
//! - White noise with a correlated part ([`MIXED_MAX_ITERATIONS`], [`MIXED_DROP`],
//!   [`MIXED_RATIO`]). Such noise was made as white noise added to correlated noise (0.25 h
//!   smoothed over 2 rings plus 0.15 h white along the normals on 5 meshes, seed 23; with
//!   `crease noise --correlation R` and then `crease noise` on its result, 0.2 h over 2 rings
//!   plus 0.2 h and 0.3 h over 3 rings plus 0.1 h along the normals, 0.35 h over 2 rings plus
//!   0.15 h in random directions on 10 meshes, seeds 29 and 31: 35 pairs). Where its white part is the larger at the finest scale it reads as white
//!   (`d₁ / σ̂` 0.92–1.33), and stopped at `σ̂` the filter left the correlated part in (cube
//!   6.89°, fandisk 6.13°, block 6.65°). On the parts of flat pieces the filter reached `σ̂`
//!   within 5–8 iterations there, the drop at the first check was 4.0–9.2 and the narrow
//!   run's displacement 1.12–2.01 `σ̂`. On the same parts white noise alone along the normals
//!   reaches `σ̂` after
//!   10–40 iterations (trim-star σ = 0.1: 7, with a drop of 10.4), and its narrow run, when
//!   kept, lost up to 4° (trim-star) and 1.2° (fandisk σ = 0.1); in random directions it reaches
//!   `σ̂` within 5–7 iterations, with drops of 9.5–18 on most parts (sphere 6.9, block 9.0,
//!   whose narrow run displaced 1.07 `σ̂`). The three conditions kept the narrow run on 16 of
//!   the 35 pairs (the others read as correlated already, are curved, or, part_Lp with its
//!   white part in random directions, were widened where the filter stopped), 14 better (cube 6.89°
//!   → 2.06°, sphere 6.60° → 2.51°, joint 5.69° → 2.19°, fandisk 6.13° → 3.94°, part_Lp 6.68° →
//!   4.53°) and trim-star's two worse, whose thin ridges the run rounds (6.96° → 8.40°, 8.42° →
//!   8.56°); mean 7.38° → 6.38° over the 30 pairs of seeds 29 and 31. Of the 237 pairs of the
//!   earlier checks they changed one (sphere σ = 0.3 in random directions 2.62° → 2.12°): no
//!   development or shared pair. Held out, made after the rule was fixed (seeds 37, 41, 43:
//!   0.25 h over 2 rings plus 0.25 h white, 0.4 h over 3 rings plus 0.2 h, 0.2 h over 4 rings
//!   plus 0.1 h in random directions, and white noise alone at σ 0.25 and 0.35 along the
//!   normals and 0.35 in random directions, on 14 meshes: 84 pairs), they changed 16 pairs, 14
//!   better (cube 6.11° → 1.83°, joint 6.30° → 2.31°, sphere 6.42° → 2.32°, fandisk 6.30° →
//!   4.15°, part_Lp 6.17° → 4.46°) and 2 worse, both white noise in random directions (trim-star
//!   5.55° → 8.14°, part_Lp 3.40° → 3.81°); mean 6.52° → 6.14°. Curved and organic meshes keep
//!   the run to the target (their spread where it stops widens the kernel, or the narrow run's
//!   surface is not flat).
//! - Dense noise whose level varies across the part ([`VARYING_TAIL`],
//!   [`VARYING_MEDIAN_RATIO`]). Made in numpy, along the normals unless said: σ growing
//!   linearly from 0 to 0.5 `h` along x (seed 31) or to 0.4 `h` along y, 0.1 `h` on one half
//!   of the part and 0.4 `h` on the other, 0.05 → 0.45 `h` with the distance from the
//!   centroid, 0.1–0.4 `h` growing with the incidence to a view direction (seeds 41–53, 12
//!   meshes), and on 5 meshes σ = 0.3 along one view direction (depth noise) and σ = 0.1 with
//!   2% of the vertices pushed ±3 `h` (seed 23). Read as sparse with `tail` 2.0–2.33 at the
//!   first check where the quiet part is large; the 55 impulsive pairs of the earlier checks
//!   (5–30% of the vertices) had `tail` 2.19–2.33 on three organic meshes (armadillo, spot,
//!   rocker-arm), whose surface widens the kernel at the first check, and 2.83–12.2 on every
//!   other mesh: none of the 237 development, shared and held-out pairs changes. With the
//!   sparse target the filter stopped after 7 iterations and the loud regions kept their
//!   noise; the narrow run, with the keep test and the added vertex iterations of correlated
//!   noise, changed 11 of the 83 pairs, all for the better (whole default, mean normal angle:
//!   smooth-feature with σ 0 → 0.5 `h` 5.23° → 2.21°, cube with σ 0 → 0.4 `h` 2.95° → 0.92°,
//!   joint 3.21° → 1.67°, block 4.68° → 3.40°, smooth-feature with outliers 5.74° → 4.10°,
//!   depth noise 1.78° → 1.27°); curved parts widen the kernel and keep the run to the target.
//!   The same run on every sparse reading (`tail` ≥ 2.5 too) changed the impulsive pairs both
//!   ways: parts of large flat faces gained (cube with 20% at 0.6 `h` 2.40° → 0.84°), those
//!   with thin ridges or small fillets lost (trim-star 4.2–5.1° → 7.5–8.1°, part_Lp with 30%
//!   at 0.3 `h` 1.87° → 2.98°). On trim-star that run moved the median vertex 1.19–1.49 times
//!   as far as the run to the target did (it rounds the ridges), on the gaining parts 0.81–1.18
//!   times, on the varying pairs 1.03–1.09 times: the keep test's median ratio of 1.15 lies
//!   between. It matters where half the vertices carry impulses (seed 59, 0.4 `h` on 50% of
//!   the vertices, 8 meshes, `tail` below 2.5): with it block 3.80° → 3.04°, fandisk 3.53° →
//!   3.34°, part_Lp 3.20° → 3.41°, and trim-star keeps 5.12° (7.92° without it). Held out,
//!   made after the rule was fixed (seed 61, 12 meshes: σ 0.05 → 0.4 `h` growing with the
//!   square of the height, 0.15 `h` on 30% of the part and 0.35 `h` on the rest, depth noise
//!   of 0.2 and 0.4 `h`, σ 0.4 → 0.05 `h` from the centroid out: 60 pairs), it changed 8, 7
//!   better (cube 2.91° → 1.07°, joint 2.47° → 1.66°, sphere 2.33° → 1.92°, smooth-feature
//!   1.30° → 1.00°) and one worse (sphere under depth noise of 0.2 `h`, 1.94° → 1.97°).
//! - Correlated noise whose level varies ([`VARYING_CORRELATED_TAIL`],
//!   [`VARYING_CORRELATED_RATIO`]). Made in numpy (a unit Gaussian per vertex, averaged over
//!   its one-ring 2 or 3 times and scaled to RMS 1, times a level along the normals): σ 0 →
//!   0.5 `h` along x over 2 rings (seed 71, 9 meshes), 0 → 0.4 `h` along y over 3 rings, 0.05
//!   `h` on one half and 0.4 `h` on the other over 2 rings, 0 → 0.45 `h` from the centroid out
//!   (seed 73, 12 meshes). The quiet regions give the displacements a heavy tail (2.0–3.4) and
//!   the noise read as sparse: the filter stopped after 6 iterations (cube 5.39°, against 4.00°
//!   for the bilateral filter at its default). The signature of correlated noise stayed: `d₁`
//!   1.77–6.1 `σ̂` and a drop of the normal spread of 1.5–3.4 at the first check. Dense impulses
//!   (20–30% of the vertices) have `d₁` 1.07–1.77 `σ̂`, with tails of 3.8 or more where `d₁`
//!   passes 1.6 `σ̂` on a part of flat pieces, and sparse ones (5%) drop the spread by 1.13 at
//!   most; on curved parts both overlap the varying noise, which is read as correlated only
//!   where the filtered spread is that of flat pieces (`s(y)` ≤ 0.05). It changed 19 of the 54
//!   pairs, 18 better (cube with two levels 5.04° → 1.78°, with σ 0 → 0.5 `h` 5.40° → 1.59°,
//!   smooth-feature 5.41° → 2.02°, fandisk 5.38° → 3.83°) and trim-star with two levels worse
//!   (6.94° → 7.78°), and none of the 237 development, shared and held-out pairs of the earlier
//!   checks, nor of the sets above. Held out, made after the rule was fixed (seed 79, 12
//!   meshes: σ 0.05 → 0.45 `h` along z over 2 rings, 0.1 `h` on 40% of the part and 0.35 `h`
//!   on the rest over 4 rings, 0 → 0.4 `h` from the centroid out over 3 rings with white
//!   noise of 0.05 `h`; and `crease noise --impulsive` 15% and 25% at 0.45 `h` on 8 meshes,
//!   seed 83: 52 pairs), it changed 5, all for the better (cube σ 0.05 → 0.45 `h` 5.33° →
//!   1.67°, Pyramid with two levels 5.15° → 1.98°, smooth-feature 4.60° → 1.50°, part_Lp 3.93°
//!   → 2.84°), and no impulsive pair.
//! - The same noise read as white ([`MIXED_TAIL`], [`MIXED_TAIL_SPREAD_DROP`]): where the level
//!   changes in a step (0.1 `h` on one half, 0.4 `h` on the other) the displacements at the
//!   first check have `tail` 1.88–1.99, below the sparse threshold; `σ̂`, a median, lies
//!   between the two levels, the filter reaches it at the first check, and the drop of the
//!   normal spread there (10.6–14.4) is that of white noise alone, so the narrow run of partly
//!   correlated noise was not tried and the loud half kept its noise (cube 4.94°, joint 4.43°,
//!   against 2.52° and 2.49° for the bilateral filter at its default). Gaussian noise along the
//!   normals has `tail` 1.36–1.53; above 1.8 the narrow run is now tried whatever the drop,
//!   with the keep tests of partly correlated noise, where it reached the keep decision on 12
//!   of the 344 pairs of these checks (the 237 of the earlier checks, the 48 of the
//!   development set above, the 35 of `bench/stress.py`, 24 impulsive ones at 10–50%). The
//!   drop of the normal spread from the run to the target's surface to the narrow run's was
//!   1.60–4.72 on the ten where the narrow run gained and 1.27 and 1.41 on the two where it
//!   lost (fandisk and part_Lp at σ = 0.3 in random directions, 2.47° → 3.16° and 2.65° →
//!   3.16°: the narrow run removed no roughness there and rounded their curved patches): the
//!   narrow run admitted by the tail alone is kept where that drop is at least 1.5. It changed
//!   10 pairs, 9 better (cube with two levels 4.94° → 1.24°, smooth-feature 4.76° → 1.69°,
//!   Pyramid 4.05° → 1.56°, joint 4.43° → 1.89°, Pyramid with σ 0 → 0.4 `h` 2.57° → 1.06°; held
//!   out, in random directions, cube σ = 0.45 4.17° → 1.68°, Pyramid 3.55° → 1.77°,
//!   smooth-feature σ = 0.3 2.14° → 1.20°, joint 2.44° → 1.68°) and one worse (fandisk with σ 0
//!   → 0.4 `h` 3.02° → 3.19°); no development or shared pair. Held out, made before the rule
//!   (the seed 61 set above): 2 of 60 changed, both better (depth noise of 0.2 `h` on joint
//!   1.82° → 1.41°, smooth-feature 1.21° → 0.85°); where the quiet part is the smaller (0.15
//!   `h` on 30% of the part, 0.35 `h` on the rest) the tail is 1.52–1.59 and nothing changes.
//! - The filter alone, per noise kind (mean normal angle, degrees; white-noise pairs unchanged):
//!   correlated 10.91 → 8.55 (best count per pair 8.17), impulsive 4.77 → 4.39 (4.12).
//!
//! A mesh whose `σ̂` is below 0.005 `h` carries no measurable dense noise (a clean CAD model:
//! flat faces have no second differences), and the ratio `d₁ / σ̂` means nothing there: such
//! meshes keep the white-noise target.
//!
//! # Limits
//! Correlated noise and fine detail look alike to any local measure: on a clean detailed shape
//! (a scanned statue) `d₁` can exceed 1.4 `σ̂` and the correlated target then removes more of
//! the detail than the white one would.

use serde::{Deserialize, Serialize};

/// The kind of noise read from the first check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseKind {
    /// Dense and independent from vertex to vertex: the target is `σ̂`.
    White,
    /// Dense but spatially correlated: `σ̂` sees only its rough part.
    Correlated,
    /// Sparse outliers (impulsive noise): `σ̂`, a median, ignores them.
    Sparse,
}

impl NoiseKind {
    /// The kind's name in reports: "white", "correlated", "sparse".
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::White => "white",
            NoiseKind::Correlated => "correlated",
            NoiseKind::Sparse => "sparse",
        }
    }
}

/// [`read_noise`]'s threshold on `tail` above which the noise is sparse.
pub const SPARSE_TAIL: f64 = 2.0;
/// Below this `tail` a sparse reading is dense noise whose level varies across the part rather
/// than isolated outliers ([`NoiseReading::varying`]): the filter also makes the narrow run
/// there ([`NoiseReading::narrowed_range`]).
pub const VARYING_TAIL: f64 = 2.5;
/// On sparse noise whose level varies, the largest ratio of the narrow run's median vertex
/// displacement to the run to the target's at which the narrow run is kept
/// ([`NoiseReading::keeps_narrow_median`]).
pub const VARYING_MEDIAN_RATIO: f64 = 1.15;
/// Below this `tail` (and at or above [`SPARSE_TAIL`]) the displacements of correlated noise
/// whose level varies across a part of flat pieces are told from isolated outliers by
/// correlated noise's signature ([`VARYING_CORRELATED_RATIO`], [`CORRELATED_SPREAD_DROP`]):
/// [`read_noise`] reads them as correlated.
pub const VARYING_CORRELATED_TAIL: f64 = 3.5;
/// The `d₁ / σ̂` above which a heavy tail below [`VARYING_CORRELATED_TAIL`] is correlated noise
/// whose level varies ([`read_noise`]): above the 1.07–1.77 of dense impulses (20–30% of the
/// vertices), whose tails are heavier than that bound where they come close to it.
pub const VARYING_CORRELATED_RATIO: f64 = 1.75;
/// [`read_noise`]'s threshold on `d₁ / σ̂` above which dense noise is correlated.
pub const CORRELATED_RATIO: f64 = 1.4;
/// The target on sparse noise, in units of `d₁`.
pub const SPARSE_FACTOR: f64 = 1.1;
/// The target on correlated noise, in units of `d₁`.
pub const CORRELATED_FACTOR: f64 = 1.6;
/// [`read_noise`]'s threshold on the drop of the normal spread for correlated noise.
pub const CORRELATED_SPREAD_DROP: f64 = 1.5;
/// Growth of the displacement over the iteration after the first check below which the filter
/// has converged on white noise ([`NoiseReading::second_check`]).
pub const CONVERGED_GROWTH: f64 = 0.03;
/// Below this `σ̂` (relative to the mean edge length) the mesh is taken as free of dense noise.
pub const MIN_NOISE: f64 = 0.005;
/// Normal spread of the filtered surface above which it is curved: at the first check under
/// sparse noise ([`NoiseReading::widened_range`]), where the filter stops under dense (white or
/// correlated) noise ([`NoiseReading::widened_range_at_stop`]).
pub const CURVED_SPREAD: f64 = 0.05;
/// The range parameter `σ_s` of the filter on a curved surface
/// ([`NoiseReading::widened_range`], [`NoiseReading::widened_range_at_stop`]).
pub const CURVED_SIGMA_S: f64 = 0.425;

/// The range parameter at or above which the filter, on white noise, also runs with the narrow
/// kernel [`NARROW_SIGMA_S`] for all its iterations ([`NoiseReading::narrowed_range`]): the
/// input's normals are so spread (strong noise) that the start widened its kernel by at least
/// 0.05 beyond [`NARROW_SIGMA_S`].
pub const STRONG_SIGMA_S: f64 = 0.4;
/// The narrow range parameter of [`NoiseReading::narrowed_range`]: the start's smallest,
/// [`crate::flow::INIT_MIN_SIGMA_S`] (0.35).
pub const NARROW_SIGMA_S: f64 = crate::flow::INIT_MIN_SIGMA_S;

/// Vertex iterations added, on correlated noise, to a narrow run whose result is kept
/// ([`NarrowRun::extra_vertex_iterations`]): 50 in all with the filter's 10.
pub const CORRELATED_EXTRA_VERTEX_ITERATIONS: usize = 40;

/// On weaker white noise, the last normal iteration at which reaching the target still lets
/// the filter try the narrow run ([`NoiseReading::narrowed_range`]): the target `σ̂` was
/// reached at one of the first four checks (5, 6, 7, 8).
pub const MIXED_MAX_ITERATIONS: usize = 8;
/// On weaker white noise, the drop `s(x) / s(y)` of the normal spread at the first check below
/// which part of the roughness survived the filter's first iterations, as a correlated part of
/// the noise does ([`NoiseReading::narrowed_range`]).
pub const MIXED_DROP: f64 = 9.3;
/// On weaker white noise, the displacement of the narrow run, in units of `σ̂`, above which its
/// result may be kept ([`NoiseReading::keeps_narrow_displacement`]): the filter found more noise
/// than the estimate sees.
pub const MIXED_RATIO: f64 = 1.1;
/// On weaker white noise, the `tail` of the displacements at the first check above which the
/// filter tries the narrow run whatever the drop of the normal spread
/// ([`NoiseReading::narrowed_range`]): heavier than that of Gaussian noise along the normals
/// (1.36–1.53), as noise whose level varies across the part leaves it (or noise in random
/// directions).
pub const MIXED_TAIL: f64 = 1.8;
/// The least drop `s(y) / s(y_narrow)` of the normal spread from the run to the target's
/// surface to the narrow run's at which the narrow run admitted by [`MIXED_TAIL`] alone is kept
/// ([`NoiseReading::keeps_narrow_spread`]): it removed roughness the run to the target left.
pub const MIXED_TAIL_SPREAD_DROP: f64 = 1.5;

/// How the narrow run of [`NoiseReading::narrowed_range`] is made ([`NoiseReading::narrow_run`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NarrowRun {
    /// Whether it continues from the result of the run to the target (the filter run again on
    /// that surface, for the normal iterations the run to the target left of the filter's
    /// budget, at least [`crate::flow::bnf::FIRST_CHECK`]), rather than starting from the input
    /// for all of them.
    pub continues: bool,
    /// Vertex iterations added, towards the same normals, once its result is kept (the decision
    /// is made on the filter's own vertex iterations).
    pub extra_vertex_iterations: usize,
}

/// What [`read_noise`] found. Lengths relative to the mean edge length `h`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseReading {
    /// The kind of noise.
    pub kind: NoiseKind,
    /// The noise estimate `σ̂`.
    pub sigma_hat: f64,
    /// `d₁`: RMS displacement of the free vertices at the first check.
    pub first_displacement: f64,
    /// `RMS / median` of the per-vertex displacements at the first check.
    pub tail: f64,
    /// Normal spread of the input and of the filtered surface at the first check.
    pub spread: (f64, f64),
    /// The displacement target that follows.
    pub target: f64,
    /// Growth of the displacement from the first check to the second, `d₂ / d₁ − 1` (once the
    /// second check is done).
    #[serde(default)]
    pub growth: Option<f64>,
    /// Whether the white target was capped at `1.1 d₁` because the filter had converged.
    #[serde(default)]
    pub capped: bool,
}

impl NoiseReading {
    /// Whether a sparse reading's tail is below [`VARYING_TAIL`]: dense noise whose level
    /// varies across the part, whose loud regions make the tail heavy (see the module docs).
    pub fn varying(&self) -> bool {
        self.kind == NoiseKind::Sparse && self.tail < VARYING_TAIL
    }

    /// How reports name the reading: the kind's name, "sparse with a moderate tail" for a
    /// sparse reading that is [`Self::varying`] (most often noise whose level varies across
    /// the part), "correlated with a heavy tail" for correlated noise whose level varies.
    pub fn label(&self) -> &'static str {
        if self.varying() {
            "sparse with a moderate tail"
        } else if self.kind == NoiseKind::Correlated && self.tail >= SPARSE_TAIL {
            "correlated with a heavy tail"
        } else {
            self.kind.name()
        }
    }

    /// The wider range parameter the filter should start again with, if any: on sparse noise
    /// over a curved surface (filtered spread `s(y)` above [`CURVED_SPREAD`]) it is
    /// [`CURVED_SIGMA_S`] when `sigma_s`, the one the reading was made with, is
    /// smaller; `None` otherwise (see the module docs).
    pub fn widened_range(&self, sigma_s: f64) -> Option<f64> {
        (self.kind == NoiseKind::Sparse
            && self.spread.1 > CURVED_SPREAD
            && sigma_s < CURVED_SIGMA_S)
            .then_some(CURVED_SIGMA_S)
    }

    /// As [`Self::widened_range`], for dense (white or correlated) noise, where the filter
    /// stops: `spread` gives the normal spread of the filtered surface there, and is called
    /// only on a dense reading whose `sigma_s` could be widened (other runs skip the pass over
    /// the edges). On dense noise the spread at the first check still holds the noise the
    /// filter has not yet removed, and only the surface the filter leaves at its stop shows the
    /// shape's own turning (see the module docs). Sparse readings are widened at the first
    /// check or not at all.
    pub fn widened_range_at_stop(&self, sigma_s: f64, spread: impl FnOnce() -> f64) -> Option<f64> {
        (self.kind != NoiseKind::Sparse && sigma_s < CURVED_SIGMA_S && spread() > CURVED_SPREAD)
            .then_some(CURVED_SIGMA_S)
    }

    /// The narrow range parameter the filter should also run with, for all its iterations and
    /// with no target, if any: [`NARROW_SIGMA_S`] on correlated noise unless the filter was
    /// `widened` where it stopped (the noise removed, the surface was curved there:
    /// [`Self::widened_range_at_stop`]), and on white noise filtered with a kernel `sigma_s` at
    /// least [`STRONG_SIGMA_S`] wide (widened or not: strong white noise may not be gone where
    /// the filter stops), and on sparse noise whose level varies ([`Self::varying`]) unless the
    /// filter was `widened` at the first check (a curved surface); `None` otherwise (isolated
    /// outliers, weaker white noise). That run's
    /// result is kept if its surface turns by less than [`CURVED_SPREAD`] from face to face (a
    /// part made of flat pieces, [`keeps_narrow`]), the target's otherwise (see the module
    /// docs).
    ///
    /// On weaker white noise (a kernel narrower than [`STRONG_SIGMA_S`]) the narrow run is
    /// tried too when the noise looks partly correlated (white noise with a correlated part, as
    /// a scanner's): the run to the target was not `widened` and reached `σ̂` within
    /// [`MIXED_MAX_ITERATIONS`] normal iterations (`normal_iterations`, those it ran), and the
    /// drop of the normal spread at the first check is below [`MIXED_DROP`] or the `tail` of
    /// its displacements above [`MIXED_TAIL`]. Its result must then also have moved the surface
    /// by more than [`MIXED_RATIO`] `σ̂` ([`Self::keeps_narrow_displacement`]), and where only
    /// the tail admitted it, have turned its surface [`MIXED_TAIL_SPREAD_DROP`] times less
    /// from face to face than the run to the target did ([`Self::keeps_narrow_spread`]).
    pub fn narrowed_range(
        &self,
        sigma_s: f64,
        widened: bool,
        normal_iterations: usize,
    ) -> Option<f64> {
        match self.kind {
            NoiseKind::Correlated => (!widened).then_some(NARROW_SIGMA_S),
            NoiseKind::White if sigma_s >= STRONG_SIGMA_S => Some(NARROW_SIGMA_S),
            NoiseKind::White => (!widened
                && self.sigma_hat >= MIN_NOISE
                && normal_iterations <= MIXED_MAX_ITERATIONS
                && (self.spread.0 < MIXED_DROP * self.spread.1 || self.tail > MIXED_TAIL))
                .then_some(NARROW_SIGMA_S),
            NoiseKind::Sparse => (self.varying() && !widened).then_some(NARROW_SIGMA_S),
        }
    }

    /// Whether the narrow run's result may be kept, beside [`keeps_narrow`]: on weaker white
    /// noise (the reading made with a kernel `sigma_s` below [`STRONG_SIGMA_S`]) only if its RMS
    /// displacement from the input, which `displacement` gives (relative to `h`; called only
    /// there), exceeds [`MIXED_RATIO`] `σ̂`; always on the other kinds.
    pub fn keeps_narrow_displacement(
        &self,
        sigma_s: f64,
        displacement: impl FnOnce() -> f64,
    ) -> bool {
        self.kind != NoiseKind::White
            || sigma_s >= STRONG_SIGMA_S
            || displacement() > MIXED_RATIO * self.sigma_hat
    }

    /// Whether a white reading's spread dropped at the first check as under white noise alone
    /// ([`MIXED_DROP`] or more), so that on weaker white noise only its `tail` (above
    /// [`MIXED_TAIL`]) can admit the narrow run ([`Self::narrowed_range`]): a level varying
    /// across the part rather than a correlated part.
    pub fn white_by_tail(&self) -> bool {
        self.kind == NoiseKind::White && self.spread.0 >= MIXED_DROP * self.spread.1
    }

    /// Whether the narrow run's result may be kept, beside [`keeps_narrow`]: on weaker white
    /// noise (a kernel `sigma_s` below [`STRONG_SIGMA_S`]) whose narrow run only the `tail`
    /// admitted (the drop of the normal spread at the first check was [`MIXED_DROP`] or more,
    /// [`Self::narrowed_range`]) only if the narrow run's surface turns at least
    /// [`MIXED_TAIL_SPREAD_DROP`] times less from face to face than the run to the target's
    /// (`spreads` gives the two normal spreads, narrow run first; called only there); always
    /// otherwise. A narrow run that smooths the surface little more than the run to the target
    /// removes no noise that run left, and rounds what it did not (curved patches, fillets).
    pub fn keeps_narrow_spread(&self, sigma_s: f64, spreads: impl FnOnce() -> (f64, f64)) -> bool {
        if sigma_s >= STRONG_SIGMA_S || !self.white_by_tail() {
            return true;
        }
        let (narrow, target) = spreads();
        MIXED_TAIL_SPREAD_DROP * narrow <= target
    }

    /// Whether the narrow run's result may be kept, beside [`keeps_narrow`] and
    /// [`Self::keeps_narrow_displacement`]: on sparse noise whose level varies
    /// ([`Self::varying`]) only if the median vertex moved at most [`VARYING_MEDIAN_RATIO`]
    /// times as far from the input as in the run to the target (`medians` gives the two
    /// medians of `|x_i − y_i|`, narrow run first; called only there); always on the other
    /// readings. The noise the narrow run removes beyond the target's lies in the loud
    /// regions, the tail of the displacements; a run that moves the median vertex much
    /// further is rounding the shape (thin ridges) instead.
    pub fn keeps_narrow_median(&self, medians: impl FnOnce() -> (f64, f64)) -> bool {
        if !self.varying() {
            return true;
        }
        let (narrow, target) = medians();
        narrow <= VARYING_MEDIAN_RATIO * target
    }

    /// How the narrow run is made (see the module docs): on strong white noise it continues from
    /// the run to the target (the wide kernel has removed the noise there, the narrow one then
    /// sharpens the creases it rounded), with no added vertex iterations; on correlated noise it
    /// starts from the input (the run to the target had the same kernel) and its result, when
    /// kept, gets [`CORRELATED_EXTRA_VERTEX_ITERATIONS`] more vertex iterations (the vertex
    /// update flattens the noise's long bumps slowly, so that 10 iterations leave the vertices
    /// well short of the filtered normals).
    ///
    /// On weaker white noise that looks partly correlated (`sigma_s` below [`STRONG_SIGMA_S`],
    /// see [`Self::narrowed_range`]) it is made as on correlated noise: the run to the target
    /// had the narrow kernel already. So on sparse noise whose level varies
    /// ([`Self::varying`]): the run to the target stopped early, at the sparse target.
    pub fn narrow_run(&self, sigma_s: f64) -> NarrowRun {
        let strong_white = self.kind == NoiseKind::White && sigma_s >= STRONG_SIGMA_S;
        match self.kind {
            NoiseKind::Correlated | NoiseKind::White | NoiseKind::Sparse if !strong_white => {
                NarrowRun {
                    continues: false,
                    extra_vertex_iterations: CORRELATED_EXTRA_VERTEX_ITERATIONS,
                }
            }
            _ => NarrowRun {
                continues: true,
                extra_vertex_iterations: 0,
            },
        }
    }

    /// The target as an absolute length for a mesh of mean edge length `h`; `sigma_hat` is the
    /// absolute estimate the reading was made with, returned as it is (not rounded through
    /// `h`) while it is the target, so the filter stops exactly where it does at `σ̂`.
    pub fn absolute_target(&self, sigma_hat: f64, h: f64) -> f64 {
        if self.kind == NoiseKind::White && !self.capped {
            sigma_hat
        } else {
            self.target * h
        }
    }

    /// Updates a white reading at the second check, one normal iteration after the first,
    /// where the displacement is `second` (relative to `h`): if it grew by less than
    /// [`CONVERGED_GROWTH`] the filter has converged on the noise, and the target becomes
    /// `min(σ̂, 1.1 d₁)` (see the module docs). Other kinds are left as they are.
    pub fn second_check(&mut self, second: f64) {
        if self.kind != NoiseKind::White
            || self.first_displacement.is_nan()
            || self.first_displacement <= 0.0
        {
            return;
        }
        let growth = second / self.first_displacement - 1.0;
        self.growth = Some(growth);
        let cap = SPARSE_FACTOR * self.first_displacement;
        if self.sigma_hat >= MIN_NOISE && growth < CONVERGED_GROWTH && cap < self.target {
            self.target = cap;
            self.capped = true;
        }
    }
}

/// Whether the result of the narrow run of [`NoiseReading::narrowed_range`], whose surface has
/// the normal spread `spread`, is kept: a surface of flat pieces (below [`CURVED_SPREAD`]).
pub fn keeps_narrow(spread: f64) -> bool {
    spread < CURVED_SPREAD
}

/// Reads the kind of noise from the per-vertex displacement lengths `|x_i − y_i|` of the free
/// vertices at the first check (any unit), the noise estimate `sigma_hat` (same unit) and the
/// normal spreads `spread` = (input, filtered), and returns the reading with lengths divided by
/// `h`. See the module docs for the rule.
pub fn read_noise(
    displacements: &[f64],
    sigma_hat: f64,
    h: f64,
    spread: (f64, f64),
) -> NoiseReading {
    let m = displacements.len();
    let rms = if m == 0 {
        0.0
    } else {
        (displacements.iter().map(|d| d * d).sum::<f64>() / m as f64).sqrt()
    };
    let median = if m == 0 {
        0.0
    } else {
        let mut d = displacements.to_vec();
        let mid = m / 2;
        *d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
    };
    let tail = if rms > 0.0 && median > 0.0 {
        rms / median
    } else if rms > 0.0 {
        f64::INFINITY
    } else {
        1.0
    };
    let measurable = rms > 0.0 && sigma_hat >= MIN_NOISE * h;
    let correlated =
        |ratio: f64| rms > ratio * sigma_hat && spread.0 >= CORRELATED_SPREAD_DROP * spread.1;
    // a heavy tail with correlated noise's signature, on a part of flat pieces: correlated
    // noise whose level varies across the part
    let varying_correlated = tail < VARYING_CORRELATED_TAIL
        && spread.1 <= CURVED_SPREAD
        && correlated(VARYING_CORRELATED_RATIO);
    let (kind, target) = if !measurable {
        (NoiseKind::White, sigma_hat)
    } else if tail >= SPARSE_TAIL && !varying_correlated {
        (NoiseKind::Sparse, SPARSE_FACTOR * rms)
    } else if tail >= SPARSE_TAIL || correlated(CORRELATED_RATIO) {
        (NoiseKind::Correlated, CORRELATED_FACTOR * rms)
    } else {
        (NoiseKind::White, sigma_hat)
    };
    NoiseReading {
        kind,
        sigma_hat: sigma_hat / h,
        first_displacement: rms / h,
        tail,
        spread,
        target: target / h,
        growth: None,
        capped: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::StableRng;

    /// Normal spreads of a rough input whose filtered normals came much closer.
    const ROUGH: (f64, f64) = (0.15, 0.05);

    /// 19000 small displacements and 1000 outliers of 1: what sparse (impulsive) noise leaves.
    fn sparse_displacements() -> Vec<f64> {
        let mut d = gaussian(19000, 0.02, 3);
        d.extend(std::iter::repeat_n(1.0, 1000));
        d
    }

    /// `|N(0, σ_i)|` with `σ_i` growing linearly from 0 to 1 over the `n` values: a noise level
    /// growing across the part (RMS / median ≈ 2.2).
    fn growing_level(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = StableRng::new(seed);
        (0..n)
            .map(|i| (rng.normal() * i as f64 / n as f64).abs())
            .collect()
    }

    fn gaussian(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = StableRng::new(seed);
        (0..n).map(|_| (sigma * rng.normal()).abs()).collect()
    }

    #[test]
    fn gaussian_displacements_have_the_gaussian_tail_ratio() {
        // |N(0, σ)|: RMS σ, median 0.6745 σ
        let r = read_noise(&gaussian(20001, 0.3, 1), 0.3, 1.0, ROUGH);
        assert!((r.tail - 1.0 / 0.6745).abs() < 0.03, "{}", r.tail);
        assert_eq!(r.kind, NoiseKind::White);
        assert_eq!(r.target, 0.3);
    }

    #[test]
    fn dense_displacements_well_above_the_estimate_are_correlated() {
        let d = gaussian(20001, 0.3, 2);
        let r = read_noise(&d, 0.1, 1.0, ROUGH);
        assert_eq!(r.kind, NoiseKind::Correlated);
        assert!((r.target - CORRELATED_FACTOR * r.first_displacement).abs() < 1e-12);
        // just below the ratio it is white
        let w = read_noise(
            &d,
            r.first_displacement / (CORRELATED_RATIO - 0.01),
            1.0,
            ROUGH,
        );
        assert_eq!(w.kind, NoiseKind::White);
        // so it is when the filter left the normals as spread as they were (smooth detail)
        let smooth = read_noise(&d, 0.1, 1.0, (0.1, 0.1 / (CORRELATED_SPREAD_DROP - 0.01)));
        assert_eq!(smooth.kind, NoiseKind::White);
    }

    #[test]
    fn a_few_large_outliers_are_sparse() {
        // 95% small, 5% at 1.0: the median sees the small ones only
        let d = sparse_displacements();
        let r = read_noise(&d, 0.03, 1.0, ROUGH);
        assert_eq!(r.kind, NoiseKind::Sparse);
        assert!(r.tail > 5.0);
        assert!((r.target - SPARSE_FACTOR * r.first_displacement).abs() < 1e-12);
    }

    #[test]
    fn dense_noise_widens_the_range_kernel_on_a_surface_curved_where_the_filter_stops() {
        let dense = gaussian(20001, 0.3, 2);
        let unmeasured = || -> f64 { panic!("spread measured") };
        // σ̂ 0.1: correlated (d₁ well above σ̂); σ̂ 0.3: white
        for (sigma_hat, kind) in [(0.1, NoiseKind::Correlated), (0.3, NoiseKind::White)] {
            let r = read_noise(&dense, sigma_hat, 1.0, ROUGH);
            assert_eq!(r.kind, kind);
            assert_eq!(r.widened_range(0.35), None);
            assert_eq!(
                r.widened_range_at_stop(0.35, || CURVED_SPREAD + 0.01),
                Some(CURVED_SIGMA_S)
            );
            assert_eq!(r.widened_range_at_stop(0.35, || CURVED_SPREAD - 0.01), None);
            // a kernel already as wide is left alone without measuring the spread
            assert_eq!(r.widened_range_at_stop(CURVED_SIGMA_S, unmeasured), None);
        }
        // sparse readings never widen at the stop, nor measure the spread
        let d = sparse_displacements();
        let sp = read_noise(&d, 0.03, 1.0, (0.15, 0.01));
        assert_eq!(sp.kind, NoiseKind::Sparse);
        assert_eq!(sp.widened_range_at_stop(0.35, unmeasured), None);
    }

    #[test]
    fn a_noise_level_growing_across_the_part_reads_as_varying_and_outliers_do_not() {
        let d = growing_level(20001, 5);
        // σ̂ close to d₁ (≈ 0.58): no correlated signature
        let r = read_noise(&d, 0.5, 1.0, ROUGH);
        assert_eq!(r.kind, NoiseKind::Sparse);
        assert!(r.tail > SPARSE_TAIL && r.tail < VARYING_TAIL, "{}", r.tail);
        assert!(r.varying());
        assert_eq!(r.label(), "sparse with a moderate tail");
        // the sparse target, and the narrow run from the input with the added vertex
        // iterations, unless a curved surface widened the kernel at the first check
        assert!((r.target - SPARSE_FACTOR * r.first_displacement).abs() < 1e-12);
        assert_eq!(r.narrowed_range(0.35, false, 7), Some(NARROW_SIGMA_S));
        assert_eq!(r.narrowed_range(CURVED_SIGMA_S, true, 5), None);
        assert_eq!(
            r.narrow_run(0.35),
            NarrowRun {
                continues: false,
                extra_vertex_iterations: CORRELATED_EXTRA_VERTEX_ITERATIONS
            }
        );
        // its result is kept if the median vertex moved at most 1.15 times as far as in the
        // run to the target
        assert!(r.keeps_narrow_median(|| (1.1, 1.0)));
        assert!(!r.keeps_narrow_median(|| (VARYING_MEDIAN_RATIO + 0.01, 1.0)));
        // isolated outliers over a quiet surface: a far heavier tail, no narrow run
        let sp = read_noise(&sparse_displacements(), 0.03, 1.0, ROUGH);
        assert!(sp.tail >= VARYING_TAIL && !sp.varying(), "{}", sp.tail);
        // other readings never measure the medians
        let unmeasured = || -> (f64, f64) { panic!("the medians were measured") };
        assert!(sp.keeps_narrow_median(unmeasured));
        assert_eq!(sp.label(), "sparse");
        assert_eq!(sp.narrowed_range(0.35, false, 7), None);
        // dense readings are never varying
        let w = read_noise(&gaussian(20001, 0.3, 1), 0.3, 1.0, ROUGH);
        assert!(!w.varying());
        assert_eq!(w.label(), "white");
    }

    #[test]
    fn a_heavy_tail_with_correlated_noises_signature_over_flat_pieces_is_correlated() {
        let d = growing_level(20001, 9);
        let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
        let flat = (0.15, 0.03);
        // d₁ well above σ̂ and the spread dropped by 5 over flat pieces: correlated
        let c = read_noise(&d, rms / 3.0, 1.0, flat);
        assert!(
            c.tail >= SPARSE_TAIL && c.tail < VARYING_CORRELATED_TAIL,
            "{}",
            c.tail
        );
        assert_eq!(c.kind, NoiseKind::Correlated);
        assert!((c.target - CORRELATED_FACTOR * c.first_displacement).abs() < 1e-12);
        assert_eq!(c.label(), "correlated with a heavy tail");
        // on a curved surface, with d₁ close to σ̂, or a spread that barely dropped: sparse
        let curved = (0.3, CURVED_SPREAD + 0.01);
        assert_eq!(
            read_noise(&d, rms / 3.0, 1.0, curved).kind,
            NoiseKind::Sparse
        );
        let close = read_noise(&d, rms / (VARYING_CORRELATED_RATIO - 0.01), 1.0, flat);
        assert_eq!(close.kind, NoiseKind::Sparse);
        let kept = (0.03 * (CORRELATED_SPREAD_DROP - 0.01), 0.03);
        assert_eq!(read_noise(&d, rms / 3.0, 1.0, kept).kind, NoiseKind::Sparse);
        // isolated outliers: a tail far above the bound, sparse whatever the rest says
        let sp = read_noise(&sparse_displacements(), 0.01, 1.0, flat);
        assert!(sp.tail >= VARYING_CORRELATED_TAIL);
        assert_eq!(sp.kind, NoiseKind::Sparse);
        assert_eq!(
            read_noise(&gaussian(20001, 0.3, 2), 0.1, 1.0, ROUGH).label(),
            "correlated"
        );
    }

    #[test]
    fn only_sparse_noise_on_a_curved_surface_widens_the_range_kernel() {
        let d = sparse_displacements();
        let curved = (0.15, CURVED_SPREAD + 0.01);
        let flat = (0.15, CURVED_SPREAD - 0.01);
        let r = read_noise(&d, 0.03, 1.0, curved);
        assert_eq!(r.kind, NoiseKind::Sparse);
        assert_eq!(r.widened_range(0.35), Some(CURVED_SIGMA_S));
        // never narrower than the kernel it started with, and never widened twice
        assert_eq!(r.widened_range(0.5), None);
        assert_eq!(r.widened_range(CURVED_SIGMA_S), None);
        assert_eq!(read_noise(&d, 0.03, 1.0, flat).widened_range(0.35), None);
        // dense noise keeps its kernel, whatever the spread
        let dense = gaussian(20001, 0.3, 2);
        for sh in [0.1, 0.3] {
            let w = read_noise(&dense, sh, 1.0, (0.5, 0.2));
            assert_ne!(w.kind, NoiseKind::Sparse);
            assert_eq!(w.widened_range(0.35), None);
        }
    }

    #[test]
    fn correlated_noise_and_white_noise_under_a_widened_kernel_try_the_narrow_one() {
        let dense = gaussian(20001, 0.3, 2);
        let w = read_noise(&dense, 0.3, 1.0, ROUGH);
        assert_eq!(w.kind, NoiseKind::White);
        assert_eq!(
            w.narrowed_range(STRONG_SIGMA_S, false, 40),
            Some(NARROW_SIGMA_S)
        );
        assert_eq!(w.narrowed_range(0.6, false, 40), Some(NARROW_SIGMA_S));
        assert_eq!(w.narrowed_range(STRONG_SIGMA_S - 0.01, false, 40), None);
        assert_eq!(w.narrowed_range(NARROW_SIGMA_S, false, 40), None);
        let c = read_noise(&dense, 0.1, 1.0, ROUGH);
        assert_eq!(c.kind, NoiseKind::Correlated);
        assert_eq!(
            c.narrowed_range(NARROW_SIGMA_S, false, 40),
            Some(NARROW_SIGMA_S)
        );
        assert_eq!(c.narrowed_range(0.6, false, 40), Some(NARROW_SIGMA_S));
        // a correlated run widened where it stopped was on a curved surface; white ones may
        // still hold noise there
        assert_eq!(c.narrowed_range(CURVED_SIGMA_S, true, 40), None);
        assert_eq!(w.narrowed_range(0.6, true, 40), Some(NARROW_SIGMA_S));
        let d = sparse_displacements();
        let sp = read_noise(&d, 0.03, 1.0, ROUGH);
        assert_eq!(sp.kind, NoiseKind::Sparse);
        assert_eq!(sp.narrowed_range(0.6, false, 40), None);
        // strong white noise continues from the run to the target; correlated noise starts
        // from the input and polishes a kept result with more vertex iterations
        assert_eq!(
            w.narrow_run(0.6),
            NarrowRun {
                continues: true,
                extra_vertex_iterations: 0
            }
        );
        assert_eq!(
            c.narrow_run(NARROW_SIGMA_S),
            NarrowRun {
                continues: false,
                extra_vertex_iterations: CORRELATED_EXTRA_VERTEX_ITERATIONS
            }
        );
        assert!(keeps_narrow(CURVED_SPREAD - 0.01));
        assert!(!keeps_narrow(CURVED_SPREAD));
    }

    #[test]
    fn weaker_white_noise_that_looks_partly_correlated_tries_the_narrow_run() {
        let dense = gaussian(20001, 0.3, 2);
        // the normal spread dropped by 3 at the first check: roughness survived the filter
        let w = read_noise(&dense, 0.3, 1.0, ROUGH);
        assert_eq!(w.kind, NoiseKind::White);
        let weak = NARROW_SIGMA_S;
        for its in 5..=MIXED_MAX_ITERATIONS {
            assert_eq!(w.narrowed_range(weak, false, its), Some(NARROW_SIGMA_S));
        }
        // the target reached later, a widened run, or a drop as white noise's: no narrow run
        assert_eq!(
            w.narrowed_range(weak, false, MIXED_MAX_ITERATIONS + 1),
            None
        );
        assert_eq!(w.narrowed_range(weak, true, 5), None);
        let smooth = (MIXED_DROP * 0.05 + 1e-9, 0.05);
        assert_eq!(
            read_noise(&dense, 0.3, 1.0, smooth).narrowed_range(weak, false, 5),
            None
        );
        let below = (MIXED_DROP * 0.05 - 1e-9, 0.05);
        assert!(read_noise(&dense, 0.3, 1.0, below)
            .narrowed_range(weak, false, 5)
            .is_some());
        // no measurable noise: nothing to read
        let clean = read_noise(&dense, 0.001, 1.0, ROUGH);
        assert_eq!(clean.narrowed_range(weak, false, 5), None);
        // made as on correlated noise, and kept only past MIXED_RATIO σ̂
        assert_eq!(
            w.narrow_run(weak),
            read_noise(&dense, 0.1, 1.0, ROUGH).narrow_run(weak)
        );
        assert!(!w.narrow_run(weak).continues);
        assert!(w.keeps_narrow_displacement(weak, || MIXED_RATIO * 0.3 + 1e-9));
        assert!(!w.keeps_narrow_displacement(weak, || MIXED_RATIO * 0.3 - 1e-9));
        // a drop as white noise's, but a tail heavier than Gaussian noise's: tried, and kept
        // only if the narrow run's surface turns 1.5 times less than the target run's
        let mut heavy = read_noise(&dense, 0.3, 1.0, smooth);
        assert!(heavy.tail < MIXED_TAIL);
        heavy.tail = MIXED_TAIL + 0.01;
        assert_eq!(heavy.narrowed_range(weak, false, 5), Some(NARROW_SIGMA_S));
        assert_eq!(
            heavy.narrowed_range(weak, false, MIXED_MAX_ITERATIONS + 1),
            None
        );
        assert!(heavy.keeps_narrow_spread(weak, || (0.02, MIXED_TAIL_SPREAD_DROP * 0.02)));
        assert!(!heavy.keeps_narrow_spread(weak, || (0.02, MIXED_TAIL_SPREAD_DROP * 0.02 - 1e-9)));
        // admitted by the drop, by a strong kernel, or another kind: never measured
        let unmeasured = || -> (f64, f64) { panic!("the spreads were measured") };
        assert!(w.keeps_narrow_spread(weak, unmeasured));
        assert!(heavy.keeps_narrow_spread(STRONG_SIGMA_S, unmeasured));
        let c = read_noise(&dense, 0.1, 1.0, ROUGH);
        assert!(c.keeps_narrow_spread(weak, unmeasured));
        // strong white noise and correlated noise have no such condition
        assert!(w.keeps_narrow_displacement(STRONG_SIGMA_S, || 0.0));
        let c = read_noise(&dense, 0.1, 1.0, ROUGH);
        assert_eq!(c.kind, NoiseKind::Correlated);
        assert!(c.keeps_narrow_displacement(weak, || 0.0));
    }

    #[test]
    fn a_converged_white_reading_caps_its_target() {
        let d = gaussian(5001, 0.1, 5);
        let base = read_noise(&d, 0.13, 1.0, ROUGH);
        assert_eq!((base.kind, base.target), (NoiseKind::White, 0.13));
        let d1 = base.first_displacement;
        // still growing: σ̂ stays
        let mut growing = base;
        growing.second_check(d1 * (1.0 + CONVERGED_GROWTH + 0.01));
        assert_eq!((growing.target, growing.capped), (0.13, false));
        // converged: capped at 1.1 d₁ when that is lower than σ̂
        let mut converged = base;
        converged.second_check(d1 * 1.01);
        assert!(converged.capped);
        assert!((converged.target - SPARSE_FACTOR * d1).abs() < 1e-12);
        assert!((converged.growth.unwrap() - 0.01).abs() < 1e-9);
        // never raised above σ̂, and other kinds are left alone
        let mut low = read_noise(&d, 0.5 * d1, 1.0, ROUGH);
        assert_eq!(low.kind, NoiseKind::Correlated);
        low.second_check(d1);
        assert_eq!((low.target, low.growth), (CORRELATED_FACTOR * d1, None));
        let mut high = read_noise(&d, d1, 1.0, ROUGH);
        high.second_check(d1);
        assert_eq!((high.target, high.capped), (d1, false));
    }

    #[test]
    fn the_reading_is_unit_free_and_needs_measurable_noise() {
        let d = gaussian(5001, 0.3, 4);
        let a = read_noise(&d, 0.1, 1.0, ROUGH);
        let scaled: Vec<f64> = d.iter().map(|x| x * 1024.0).collect();
        let b = read_noise(&scaled, 0.1 * 1024.0, 1024.0, ROUGH);
        assert_eq!(a, b);
        // a noise-free input (σ̂ ≈ 0) keeps the white target whatever the filter did
        let c = read_noise(&d, 0.001, 1.0, ROUGH);
        assert_eq!(c.kind, NoiseKind::White);
        assert_eq!(c.target, 0.001);
        // nothing moved
        let z = read_noise(&[0.0; 10], 0.1, 1.0, ROUGH);
        assert_eq!((z.kind, z.tail), (NoiseKind::White, 1.0));
    }
}
