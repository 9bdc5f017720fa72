//! Benchmarks of the planar curve models (shapes generated in code):
//! - `polygon_10k_1000_steps`: a noisy circle with 10 000 vertices, 1000 flow steps.
//! - `levelset_256_fig1`: the noisy L (edge spacing 2 cells, noise 0.3 of the spacing) as a
//!   256 × 256 mask, flowed to the result checked by the level-set test (λ = 0.3, time 30).

use crease::curve::{
    level_set_from_mask, polygon_flow, shapes, LevelSetOptions, Mask, PolygonFlowOptions,
};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec2;
use std::time::Duration;

fn polygon(c: &mut Criterion) {
    let noisy = shapes::noisy_circle(DVec2::ZERO, 1.0, 10_000, 0.3, 1);
    let opts = PolygonFlowOptions {
        time: Some(1e9),
        max_steps: 1000,
        ..Default::default()
    };
    let mut g = c.benchmark_group("curve");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("polygon_10k_1000_steps", |b| {
        b.iter(|| {
            let (s, r) = polygon_flow(&noisy, &opts).unwrap();
            assert_eq!(r.steps, 1000);
            s
        })
    });
    g.finish();
}

fn levelset(c: &mut Criterion) {
    let n = 256;
    let spacing = 1.0 / 62.0;
    let dx = spacing / 2.0;
    let noisy = shapes::noisy_l_shape(spacing, 0.3, 1);
    let origin = DVec2::splat(1.0 - 0.5 * (n as f64 - 1.0) * dx);
    let mask = Mask::from_shape(&noisy, n, n, origin, dx);
    let opts = LevelSetOptions {
        lambda: 0.3,
        time: Some(30.0),
        ..Default::default()
    };
    let mut g = c.benchmark_group("curve");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("levelset_256_fig1", |b| {
        b.iter(|| level_set_from_mask(&mask, &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, polygon, levelset);
criterion_main!(benches);
