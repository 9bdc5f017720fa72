//! Speed of the evaluation tools: mean curvature flow (symbolic + numeric factorisation and one
//! implicit step on a 100k-vertex mesh) and `compare` on two 1M-vertex meshes.
//!
//! Run with `cargo bench -p crease --bench eval`. The meshes are generated in code.

use crease::eval::metrics::compare;
use crease::eval::noise::{add_noise, NoiseOptions};
use crease::flow::mcf::{mean_curvature_flow, McfOptions};
use crease::shapes;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn noisy_torus(nu: usize, nv: usize) -> (crease::Mesh, crease::Mesh) {
    let clean = shapes::torus(2.0, 0.7, nu, nv);
    let (noisy, _) = add_noise(&clean, &NoiseOptions::default()).unwrap();
    // build the topologies outside the timed region (they are cached on the mesh)
    let _ = (clean.topology(), noisy.topology());
    (noisy, clean)
}

fn mcf(c: &mut Criterion) {
    let (noisy, _) = noisy_torus(400, 250); // 100 000 vertices
    let opts = McfOptions {
        time: 1.0,
        steps: 1,
        ..Default::default()
    };
    let mut g = c.benchmark_group("mcf");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("100k_vertices_factor_and_one_step", |b| {
        b.iter(|| black_box(mean_curvature_flow(&noisy, &opts).unwrap()))
    });
    g.finish();
}

fn compare_1m(c: &mut Criterion) {
    let (noisy, clean) = noisy_torus(1000, 1000); // 1 000 000 vertices each
    let mut g = c.benchmark_group("compare");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("1m_vertices", |b| {
        b.iter(|| black_box(compare(&noisy, &clean).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, mcf, compare_1m);
criterion_main!(benches);
