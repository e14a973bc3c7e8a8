//! The design cost terms C1 = ‖Λ‖ + α₁κ(Λ), C2 = 1/‖E0‖ + α₂κ(E0), C3 = 1/‖Ev‖ + α₃κ(Ev) and
//! C = Σ wᵢ Cᵢ (SPEC §4).

use super::Metrics;
use crate::settings::CostWeights;
use artisan_dynamics::{lit, Scalar};

/// C1, C2, C3 and C; a term with zero weight is 0, and so is C1 without the spectrum of Λ
/// (`spectrum` false).
///
/// Reads `out.norm_lambda`, `out.kappa_lambda`, `out.norm_e0`, `out.kappa_e0`, `out.norm_ev`,
/// `out.kappa_ev` (those of the terms with non-zero weight); writes `out.cost_terms`,
/// `out.cost` and `computed.cost`.
pub(super) fn costs<T: Scalar, const M: usize>(
    out: &mut Metrics<T, M>,
    weights: &CostWeights,
    spectrum: bool,
) {
    let inf: T = lit(f64::INFINITY);
    let recip = |x: T| if x > T::zero() { T::one() / x } else { inf };
    // α κ with α = 0 is 0 even where κ = ∞ (0·∞ would be NaN).
    let times = |a: T, k: T| if a == T::zero() { T::zero() } else { a * k };
    let [a1, a2, a3] = weights.alpha.map(lit::<T>);
    let [w1, w2, w3] = weights.w.map(lit::<T>);
    let c1 = if spectrum && weights.w[0] != 0.0 {
        out.norm_lambda + times(a1, out.kappa_lambda)
    } else {
        T::zero()
    };
    let c2 = if weights.w[1] != 0.0 {
        recip(out.norm_e0) + times(a2, out.kappa_e0)
    } else {
        T::zero()
    };
    let c3 = if weights.w[2] != 0.0 {
        recip(out.norm_ev) + times(a3, out.kappa_ev)
    } else {
        T::zero()
    };
    out.cost_terms = [c1, c2, c3];
    out.cost = w1 * c1 + w2 * c2 + w3 * c3;
    out.computed.cost = true;
}
