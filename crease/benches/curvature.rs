//! Speed of the per-vertex curvatures (`vertex_curvatures`) on meshes of about one million
//! vertices: a noisy torus of revolution (1000 × 1000 vertices) and a noisy icosphere of level 8
//! (655 362 vertices). Run with `cargo bench -p crease --bench curvature`.

use crease::curvature::vertex_curvatures;
use crease::shapes;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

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

criterion_group!(benches, bench);
criterion_main!(benches);
