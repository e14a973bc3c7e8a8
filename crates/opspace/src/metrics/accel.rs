//! The torque bounds at rest N0 and the transmission E0 = W E N0 (eq. 18) with its singular
//! values, norm and κ; Yoshikawa's dynamic manipulability.

use super::singular::{gram, norm_and_kappa, saturated_singular_values};
use super::{gravity_torque, w_row, Metrics};
use crate::linalg::det;
use crate::settings::Settings;
use artisan_dynamics::{lit, Model, Scalar};
use nalgebra::SMatrix;

/// N0_i = max(τ_i − |ḡ_i|, 0) (or |g_i|, [`GravityBound`](crate::GravityBound)), E0ᵀ and
/// σ(E0), ‖E0‖, κ(E0).
///
/// Reads the peak torques, `out.et` and `out.gbar` or `out.g`; writes `out.n0`, `out.e0t`,
/// `out.sigma_e0`, `out.norm_e0`, `out.kappa_e0`, the flags `torque_saturated` and
/// `e0_rank_deficient`, and `computed.accel`.
pub(super) fn transmission<T: Scalar, const M: usize>(
    model: &Model<T>,
    out: &mut Metrics<T, M>,
    settings: &Settings,
) {
    let length: T = lit(settings.length);
    for i in 0..model.nq() {
        let v = model.joints()[i].actuator.peak_torque - gravity_torque(out, settings, i).abs();
        out.n0[i] = if v > T::zero() { v } else { T::zero() };
        out.flags.torque_saturated |= out.n0[i] == T::zero();
        for a in 0..M {
            out.e0t[(i, a)] = out.et[(i, a)] * w_row(out.rows[a], length) * out.n0[i];
        }
    }
    let (sigma, floored) = saturated_singular_values(&out.e0t, &out.n0);
    out.sigma_e0 = sigma;
    out.flags.e0_rank_deficient = floored;
    let (ne, ke) = norm_and_kappa(&out.sigma_e0, settings.norm);
    out.norm_e0 = ne;
    out.kappa_e0 = ke;
    out.computed.accel = true;
}

/// √det(E Eᵀ) and √det(E0 E0ᵀ) = Π σ(E0).
///
/// Reads `out.et` and `out.sigma_e0`; writes `out.manipulability`,
/// `out.manipulability_torque` and `computed.manipulability`.
pub(super) fn manipulability<T: Scalar, const M: usize>(out: &mut Metrics<T, M>) {
    let gram: SMatrix<T, M, M> = gram(&out.et);
    let mut a = [[T::zero(); 6]; 6];
    for (r, row) in a.iter_mut().enumerate().take(M) {
        for (c, x) in row.iter_mut().enumerate().take(M) {
            *x = gram[(r, c)];
        }
    }
    let d = det(a, M);
    out.manipulability = if d > T::zero() { d.sqrt() } else { T::zero() };
    out.manipulability_torque = out.sigma_e0.iter().fold(T::one(), |a, &s| a * s);
    out.computed.manipulability = true;
}
