//! Render speed: a 1M-triangle torus and a CAD-like part (both generated in code) at 800 × 600
//! with 3 × 3 supersampling (2400 × 1800 samples), smooth shading, with and without a colour map
//! and wireframe; and a line plot to PNG.
//!
//! Run with `cargo bench -p crease --bench render`.

use crease::render::{render_mesh, ColorMapSpec, LinePlot, RenderOptions, Shading};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("render");
    g.sample_size(10);
    // 1000 × 500 quads, 1,000,000 triangles.
    let torus = crease::shapes::torus(1.0, 0.35, 1000, 500);
    let cad = crease::shapes::cad_part(0.05);
    let opts = RenderOptions::default();
    let scalars: Vec<f64> = torus.positions().iter().map(|p| p.z).collect();
    g.bench_function("torus_1m_smooth_800x600_ss3", |b| {
        b.iter(|| black_box(render_mesh(&torus, None, &ColorMapSpec::default(), &opts).unwrap()))
    });
    let flat = RenderOptions {
        shading: Shading::Flat,
        ..opts.clone()
    };
    g.bench_function("torus_1m_flat_scalars_800x600_ss3", |b| {
        b.iter(|| {
            black_box(render_mesh(&torus, Some(&scalars), &ColorMapSpec::default(), &flat).unwrap())
        })
    });
    let wire = RenderOptions {
        wireframe: true,
        ..opts.clone()
    };
    let label = format!("cad_{}k_tris_wireframe_800x600_ss3", cad.num_faces() / 1000);
    g.bench_function(label.as_str(), |b| {
        b.iter(|| black_box(render_mesh(&cad, None, &ColorMapSpec::default(), &wire).unwrap()))
    });
    let pts: Vec<(f64, f64)> = (0..500)
        .map(|i| (i as f64, (i as f64 * 0.05).sin()))
        .collect();
    let plot = LinePlot::new("bench")
        .x_label("x")
        .y_label("y")
        .line("sin", pts);
    g.bench_function("line_plot_png_800x500", |b| {
        b.iter(|| black_box(plot.to_image().unwrap().encode_png().unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
