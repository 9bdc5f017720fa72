//! Speed of the total absolute Gaussian curvature flow: energy + gradient, one explicit step
//! (gradient, velocities, step control, energy check), the bilateral-normal-filtering
//! initialisation, and the whole default denoiser, on noisy tori (100k and 1M vertices) and a
//! noisy CAD-like part (~100k vertices).
//!
//! `cargo bench -p crease --bench flow`
//!
//! Work per vertex per iteration: `one_explicit_step/torus_100k` divided by 100k is the cost of
//! one iteration of the default scheme's descent stage, per vertex.

use crease::flow::bnf::{bilateral_normal_filter_to_noise_level, BnfOptions};
use crease::flow::gradient::{energy_and_gradient, energy_of, GradientWorkspace};
use crease::flow::{curvature_flow, estimate_noise, Descent, Energy, FlowOptions, Init, Strength};
use crease::shapes;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("flow");
    g.sample_size(10);
    for (name, nu, nv) in [("torus_100k", 400, 250), ("torus_1M", 1000, 1000)] {
        let mesh = shapes::add_normal_noise(&shapes::torus(2.0, 0.7, nu, nv), 0.2, 1);
        let topo = mesh.topology();
        let mut ws = GradientWorkspace::new(topo);
        let mut grad = Vec::new();
        g.bench_function(format!("energy_and_gradient/{name}"), |b| {
            b.iter(|| {
                energy_and_gradient(
                    mesh.positions(),
                    topo,
                    mesh.faces(),
                    Energy::Tagc,
                    &mut ws,
                    &mut grad,
                )
            })
        });
        g.bench_function(format!("energy/{name}"), |b| {
            b.iter(|| energy_of(mesh.positions(), topo, mesh.faces(), Energy::Tagc))
        });
        let opts = FlowOptions {
            init: Init::None,
            strength: Strength::Time(1e30),
            descent: Descent::Explicit,
            max_steps: 1,
            record_steps: false,
            ..Default::default()
        };
        g.bench_function(format!("one_explicit_step/{name}"), |b| {
            b.iter(|| curvature_flow(&mesh, &opts, &mut |_| true).expect("flow"))
        });
    }
    // a CAD-like part of ~100k vertices at noise 0.2 h: the initialisation and the default
    let part = shapes::cad_part(0.016);
    let noisy = shapes::add_normal_noise(&part, 0.2, 7);
    let name = format!("cad_part_{}k", noisy.num_vertices() / 1000);
    let target = estimate_noise(&noisy);
    let init = BnfOptions {
        normal_iterations: crease::flow::curvature_flow::INIT_MAX_NORMAL_ITERATIONS,
        ..Default::default()
    };
    g.bench_function(format!("bnf_initialisation/{name}"), |b| {
        b.iter(|| {
            bilateral_normal_filter_to_noise_level(&noisy, &init, target, &mut |_| true)
                .expect("bnf")
        })
    });
    let defaults = FlowOptions {
        record_steps: false,
        ..Default::default()
    };
    g.bench_function(format!("default_denoise/{name}"), |b| {
        b.iter(|| curvature_flow(&noisy, &defaults, &mut |_| true).expect("flow"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
