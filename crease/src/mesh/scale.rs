//! Exact power-of-two scaling, so that computations work for any finite coordinates.
//!
//! Multiplying by `2^k` changes only the exponent of a floating-point number: it is exact unless
//! the result overflows or falls below `2^−1022` (subnormal). A mesh scaled so that its bounding
//! box's largest side lies in `[0.5, 1)` has squared lengths, areas and cross products of order 1,
//! far from both ends of the `f64` range, and a mesh scaled by `2^j` beforehand gives exactly the
//! same scaled copy. So every computation that runs on the scaled copy gives, for inputs that
//! differ by a power of two, results that differ by exactly that power of two.
//!
//! Only a scale is applied, never a translation: translating would round coordinates and make
//! results of ordinary inputs differ from an unscaled run.

use super::Mesh;
use glam::DVec3;

/// Largest exponent used in one multiplication (`2^1000` and `2^−1000` are normal numbers).
const STEP: i32 = 1000;

/// `2^k` for `−1022 ≤ k ≤ 1023`, built from its bits.
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `x · 2^k`, computed exactly whenever the result is a normal number (in at most three
/// multiplications by normal powers of two; the result may round only when it is subnormal).
/// Infinite for results beyond `f64::MAX`, as the product would be.
pub fn scale_pow2(x: f64, k: i32) -> f64 {
    let mut x = x;
    let mut k = k;
    while k > STEP {
        x *= pow2(STEP);
        k -= STEP;
    }
    while k < -STEP {
        x *= pow2(-STEP);
        k += STEP;
    }
    x * pow2(k)
}

/// `p · 2^k`, coordinate by coordinate ([`scale_pow2`]).
pub(crate) fn scale_point_pow2(p: DVec3, k: i32) -> DVec3 {
    DVec3::new(scale_pow2(p.x, k), scale_pow2(p.y, k), scale_pow2(p.z, k))
}

/// The binary exponent `e` with `2^(e−1) ≤ |x| < 2^e` (for finite non-zero `x`, subnormals
/// included); 0 for zero.
fn exponent(x: f64) -> i32 {
    let x = x.abs();
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        // Subnormal: value = mantissa · 2^−1074.
        let m = bits & ((1u64 << 52) - 1);
        64 - m.leading_zeros() as i32 - 1074
    } else {
        biased - 1022
    }
}

/// The exponent `k` that [`Mesh::pow2_normalised`] divides by: the largest side `s` of the
/// bounding box goes into `[0.5, 1)` (`k` = the binary exponent of `s`), raised where needed so
/// that no scaled coordinate exceeds `2^64` in magnitude (a far-off vertex). A mesh whose
/// vertices all coincide uses its largest coordinate instead; all zero gives 0.
pub fn pow2_exponent(mesh: &Mesh) -> i32 {
    positions_exponent(mesh.positions())
}

/// [`pow2_exponent`] of a list of positions.
pub(crate) fn positions_exponent(p: &[DVec3]) -> i32 {
    let Some(&first) = p.first() else {
        return 0;
    };
    let (lo, hi) = p
        .iter()
        .fold((first, first), |(lo, hi), &q| (lo.min(q), hi.max(q)));
    // `hi − lo` can overflow for coordinates of opposite sign near f64::MAX: halve first.
    let half = (hi * 0.5 - lo * 0.5).max_element();
    let largest = lo.abs().max(hi.abs()).max_element();
    let mut k = if half > 0.0 {
        exponent(half) + 1
    } else {
        exponent(largest)
    };
    let top = exponent(largest);
    if top - k > 64 {
        k = top - 64;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents() {
        assert_eq!(exponent(1.0), 1);
        assert_eq!(exponent(0.75), 0);
        assert_eq!(exponent(0.5), 0);
        assert_eq!(exponent(f64::MAX), 1024);
        assert_eq!(exponent(f64::MIN_POSITIVE), -1021);
        assert_eq!(exponent(5e-324), -1073);
        for x in [1e-300, 3.7, 1e300, 1e-310] {
            let e = exponent(x);
            assert!(scale_pow2(x, -e) >= 0.5 && scale_pow2(x, -e) < 1.0, "{x}");
        }
    }

    #[test]
    fn scaling_is_exact_and_invertible() {
        for x in [1.0, 1.0 / 3.0, -7.25e-300, 1e300, f64::MAX, 5e-324, 1e-310] {
            for k in [-2000, -1074, -900, -1, 0, 1, 900, 1074, 2000] {
                let y = scale_pow2(x, k);
                if y.is_finite() && y.abs() >= f64::MIN_POSITIVE && x.abs() >= f64::MIN_POSITIVE {
                    assert_eq!(scale_pow2(y, -k).to_bits(), x.to_bits(), "{x} {k}");
                }
            }
        }
        assert_eq!(scale_pow2(3.0, 2), 12.0);
        assert_eq!(scale_pow2(1.0, 1023), 2f64.powi(1023));
        assert_eq!(scale_pow2(1.0, -1074), 5e-324);
        assert!(scale_pow2(1.0, 1024).is_infinite());
    }
}
