//! The dynamically consistent inverse J̄ with Nᵀ, p and ḡ (eq. 7, 8, 11, 15), and the velocity
//! terms μ and b̄ (eq. 10, 14).

use super::singular::tr_mul_vec;
use super::Metrics;
use artisan_dynamics::{coriolis_centrifugal, point_acceleration_from_rnea, Data, Model, Scalar};
use nalgebra::SVector;

/// Jᵀ, J̄ = Eᵀ Λ, p = J̄ᵀ g, ḡ = Jᵀ p and Nᵀ = I − Jᵀ J̄ᵀ.
///
/// Reads the task rows of J (scratch), `out.et`, `out.lambda` and `out.g`; writes `out.jt`,
/// `out.jbar`, `out.p`, `out.gbar`, `out.n_t` and `computed.jbar`.
pub(super) fn consistent_inverse<T: Scalar, const M: usize>(out: &mut Metrics<T, M>) {
    let n = out.scratch.jrows.len();
    for i in 0..n {
        for a in 0..M {
            out.jt[(i, a)] = out.scratch.jrows[i][a];
        }
    }
    // J̄ = Eᵀ Λ; p = J̄ᵀ g; ḡ = Jᵀ p; Nᵀ = I − Jᵀ J̄ᵀ.
    out.et.mul_to(&out.lambda, &mut out.jbar);
    out.p = tr_mul_vec(&out.jbar, &out.g);
    out.jt.mul_to(&out.p, &mut out.gbar);
    for i in 0..n {
        for k in 0..n {
            let mut s = T::zero();
            for a in 0..M {
                s += out.jt[(i, a)] * out.jbar[(k, a)];
            }
            out.n_t[(i, k)] = if i == k { T::one() - s } else { -s };
        }
    }
    out.computed.jbar = true;
}

/// b(q, q̇), h = J̇q̇ (task rows), μ = J̄ᵀ b − Λ h and b̄ = Jᵀ μ at the velocity `qd`.
///
/// Runs the RNEA at `qd` (its scratch in `data`); reads `out.jbar`, `out.lambda`, `out.jt`;
/// writes `out.b`, `out.h`, `out.mu`, `out.bbar` and `computed.mu`.
pub(super) fn mu<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &mut Data<T>,
    out: &mut Metrics<T, M>,
    qd: &[T],
) {
    coriolis_centrifugal(model, data, qd);
    out.b.copy_from(&data.coriolis);
    let h6 = point_acceleration_from_rnea(data);
    out.h = SVector::from_fn(|a, _| h6[out.rows[a]]);
    out.mu = tr_mul_vec(&out.jbar, &out.b) - out.lambda * out.h;
    out.jt.mul_to(&out.mu, &mut out.bbar);
    out.computed.mu = true;
}
