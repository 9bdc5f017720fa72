//! Speed of the per-vertex curvatures (`vertex_curvatures`) on meshes of about one million
//! vertices: a noisy torus of revolution (1000 × 1000 vertices) and a noisy icosphere of level 8
//! (655 362 vertices); and the hull of one star (`star_hull`) of 6, 64 and 4000 rays around a
//! cone's apex, all of them extreme or a third of them inside the cone of the others. Run with
//! `cargo bench -p crease --bench curvature`.

use crease::curvature::{star_hull, vertex_curvatures, HullScratch};
use crease::shapes;
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use std::hint::black_box;

/// The ring of a cone's apex at the origin: `k` points at depth 0.3 round a circle, in order;
/// with `inner`, every third one drawn in to half the radius (its ray inside the cone).
fn cone_ring(k: usize, inner: bool) -> Vec<DVec3> {
    (0..k)
        .map(|j| {
            let a = std::f64::consts::TAU * j as f64 / k as f64;
            let r = if inner && j % 3 == 1 { 0.5 } else { 1.0 };
            DVec3::new(r * a.cos(), r * a.sin(), -0.3)
        })
        .collect()
}

fn bench_star_hull(c: &mut Criterion) {
    let mut group = c.benchmark_group("star_hull");
    for k in [6, 64, 4000] {
        for inner in [false, true] {
            let ring = cone_ring(k, inner);
            let (mut hull, mut scratch) = (Vec::new(), HullScratch::default());
            let name = format!("cone_{k}{}", if inner { "_third_inside" } else { "" });
            group.bench_function(name, |b| {
                b.iter(|| {
                    black_box(star_hull(
                        DVec3::ZERO,
                        black_box(&ring),
                        &mut hull,
                        &mut scratch,
                    ))
                })
            });
        }
    }
    group.finish();
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("vertex_curvatures");
    group.sample_size(10);
    let cases = [
        (
            "torus_1M_noisy",
            shapes::add_normal_noise(&shapes::torus(2.0, 0.7, 1000, 1000), 0.1, 1),
        ),
        (
            "icosphere8_655k_noisy",
            shapes::add_normal_noise(&shapes::icosphere(8), 0.1, 1),
        ),
        ("torus_1M_clean", shapes::torus(2.0, 0.7, 1000, 1000)),
    ];
    for (name, mesh) in &cases {
        mesh.topology(); // derived once, outside the measurement
        group.bench_function(*name, |b| {
            b.iter(|| black_box(vertex_curvatures(black_box(mesh))))
        });
    }
    group.finish();
}

criterion_group!(benches, bench, bench_star_hull);
criterion_main!(benches);
