//! Smooth (C^∞) building blocks that replace kinks and switches.
//!
//! FMI 2.0 co-simulation has no events, so no model may branch on a
//! continuous quantity (DESIGN.md §5). [`softplus`] and [`logistic`] are
//! fmu-core's, re-exported; [`soft_knee`] computes both with one
//! exponential for the smooth ISA.
//!
//! All functions take a transition *width* `w` (same unit as `x`, `w > 0`
//! and finite). They are evaluated in forms that neither overflow nor lose
//! precision for large `|x|/w`: the only exponential taken is `e^{-|x|/w}`,
//! which lies in `(0, 1]`.
//!
//! The `if`/`max` found in the evaluation below select between two
//! algebraically identical expressions (for numerical stability); they do not
//! switch between different functions.

// softplus and logistic are fmu-core's (one definition for every crate);
// soft_knee below fuses the two for the ISA's hot path.
pub use fmu_core::smooth::{logistic, softplus};

/// Softplus and logistic of one argument, sharing one exponential; see [`soft_knee`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoftKnee {
    /// `sp_w(x)`, same unit as `x`.
    pub softplus: f64,
    /// `σ_w(x)`, the weight of the region above the knee.
    pub above: f64,
    /// `1 − σ_w(x) = σ_w(−x)`, the weight of the region below the knee,
    /// computed without cancellation.
    pub below: f64,
}

/// Beyond `|x|/w ≥ KNEE_CUTOFF` the term `e^{−|x|/w} < 4.3e-18` is dropped by [`soft_knee`].
pub const KNEE_CUTOFF: f64 = 40.0;

/// `sp_w(x)`, `σ_w(x)` and `1 − σ_w(x)` with at most one `exp` and one `ln1p`.
///
/// Hot-path helper for blending two regimes across a knee at `x = 0`.
/// Far from the knee (`|x|/w ≥ 40`) the exponential `e = e^{−|x|/w} < 4.3e-18`
/// is not evaluated: the results are then `max(x, 0)`, and the weights 1 and
/// 0. This changes `softplus` by less than `4.3e-18·w` and the weights by less
/// than `4.3e-18` (the larger weight is exactly 1 in `f64` anyway), i.e. below
/// the rounding error of anything they are combined with, so no visible jump
/// or kink is created; in exchange, callers can skip evaluating a branch whose
/// weight is exactly zero.
#[inline]
pub fn soft_knee(x: f64, w: f64) -> SoftKnee {
    let ax = x.abs();
    // NaN fails this comparison, takes the full path below and propagates.
    if ax >= KNEE_CUTOFF * w {
        let up = x > 0.0;
        return SoftKnee {
            softplus: x.max(0.0),
            above: if up { 1.0 } else { 0.0 },
            below: if up { 0.0 } else { 1.0 },
        };
    }
    let e = (-ax / w).exp();
    let s = 1.0 / (1.0 + e); // σ_w(|x|)
    let small = e * s; // σ_w(−|x|)
    let (above, below) = if x >= 0.0 { (s, small) } else { (small, s) };
    SoftKnee {
        softplus: x.max(0.0) + w * e.ln_1p(),
        above,
        below,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain textbook forms, valid where they do not overflow.
    fn naive_softplus(x: f64, w: f64) -> f64 {
        w * (x / w).exp().ln_1p()
    }
    fn naive_logistic(x: f64, w: f64) -> f64 {
        1.0 / (1.0 + (-x / w).exp())
    }

    #[test]
    fn softplus_matches_definition_where_naive_form_is_accurate() {
        for i in -300..=300 {
            let x = f64::from(i) * 0.1;
            let (a, b) = (softplus(x, 2.0), naive_softplus(x, 2.0));
            assert!(
                (a - b).abs() <= 1e-14 * b.abs().max(1e-300),
                "x={x}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn softplus_is_stable_for_large_arguments() {
        // The naive form overflows to infinity here; the true value is x + w·e^{-x/w} ≈ x.
        assert_eq!(softplus(1e5, 1.0), 1e5);
        assert!(naive_softplus(1e5, 1.0).is_infinite());
        // Far below the knee: w·e^{x/w}, tiny but positive and accurate.
        let v = softplus(-50.0, 1.0);
        assert!((v / (-50.0f64).exp() - 1.0).abs() < 1e-15, "{v}");
        assert_eq!(softplus(-1e6, 1.0), 0.0);
        // At the knee: w·ln 2.
        assert!((softplus(0.0, 3.0) - 3.0 * std::f64::consts::LN_2).abs() < 1e-15);
    }

    #[test]
    fn logistic_matches_definition_and_symmetry() {
        for i in -400..=400 {
            let x = f64::from(i) * 0.25;
            let s = logistic(x, 1.5);
            let n = naive_logistic(x, 1.5);
            assert!((s - n).abs() <= 1e-15 * n.max(1e-300) + 1e-300, "x={x}");
            // σ(x) + σ(−x) = 1
            assert!((s + logistic(-x, 1.5) - 1.0).abs() <= 2.3e-16, "x={x}");
        }
        assert_eq!(logistic(0.0, 7.0), 0.5);
        // Tiny tail keeps relative precision (1 − σ(x) computed naively would be 0).
        let t = logistic(-100.0, 1.0);
        assert!((t / (-100.0f64).exp() - 1.0).abs() < 1e-15, "{t}");
        assert_eq!(logistic(-1e6, 1.0), 0.0);
        assert_eq!(logistic(1e6, 1.0), 1.0);
    }

    #[test]
    fn soft_knee_agrees_with_softplus_and_logistic() {
        // Sweep across the cut-off at |x|/w = 40 as well.
        for i in -5000..=5000 {
            let x = f64::from(i) * 0.01; // −50 … 50 with w = 1
            let k = soft_knee(x, 1.0);
            let sp = softplus(x, 1.0);
            assert!(
                (k.softplus - sp).abs() <= 4.3e-18 + 2.3e-16 * sp.abs(),
                "x={x}"
            );
            let (a, b) = (logistic(x, 1.0), logistic(-x, 1.0));
            assert!((k.above - a).abs() <= 4.3e-18 + 2.3e-16 * a, "x={x}");
            assert!((k.below - b).abs() <= 4.3e-18 + 2.3e-16 * b, "x={x}");
        }
        let k = soft_knee(-1e3, 10.0);
        assert_eq!((k.softplus, k.above, k.below), (0.0, 0.0, 1.0));
        assert!(soft_knee(f64::NAN, 1.0).softplus.is_nan());
    }
}
