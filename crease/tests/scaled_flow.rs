//! The curvature-flow denoiser on scaled inputs: a noisy cube scaled by `2^±200` and `2^±600`
//! denoises to the unscaled result scaled by the same power of two, bit for bit.

use crease::flow::{curvature_flow, FlowOptions};
use crease::shapes;

// The flow runs on `Mesh::pow2_normalised` (its velocity norms square 1/ℓ³ quantities, which
// would under- or overflow far from unit scale).
#[test]
fn noisy_cube_denoises_the_same_at_any_power_of_two_scale() {
    let noisy = shapes::add_normal_noise(&shapes::cube(4), 0.2, 5);
    let opts = FlowOptions {
        max_steps: 20,
        ..FlowOptions::default()
    };
    let (base, r0) = curvature_flow(&noisy, &opts, &mut |_| true).unwrap();
    for k in [-600, -200, 200, 600] {
        let mut m = noisy.clone();
        m.scale_by_pow2(k);
        let (out, r) = curvature_flow(&m, &opts, &mut |_| true).unwrap();
        assert_eq!(r.stop_reason, r0.stop_reason, "2^{k}");
        assert_eq!(r.steps_taken, r0.steps_taken, "2^{k}");
        let mut want = base.clone();
        want.scale_by_pow2(k);
        assert_eq!(out.positions(), want.positions(), "2^{k}");
        assert_eq!(out.faces(), base.faces());
    }
}
