//! Speed of the total absolute Gaussian curvature flow: energy + gradient, and one explicit
//! step (gradient, velocities, step control, energy check), on a noisy 1M-vertex torus and a
//! 100k-vertex one.
//!
//! `cargo bench -p crease --bench flow`

use crease::flow::gradient::{energy_and_gradient, GradientWorkspace};
use crease::flow::{curvature_flow, Descent, Energy, FlowOptions, Strength};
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
        let opts = FlowOptions {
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
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
