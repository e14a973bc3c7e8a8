//! The torque bounds at maximum velocity Nv and the transmission Ev = W E Nv (eq. 19), with
//! its singular values, norm and κ, and the velocity polytope's centres.

use super::singular::{norm_and_kappa, saturated_singular_values, tr_mul_vec};
use super::{gravity_torque, w_row, Metrics};
use crate::settings::Settings;
use artisan_dynamics::{
    coriolis_centrifugal, lit, point_acceleration_from_rnea, Data, Model, Scalar,
};
use nalgebra::{Const, Dyn, OMatrix, SVector};

/// z(q̇) = E b(q, q̇) − J̇q̇ (task rows), the velocity term of the task-space dynamics: b̄ = Jᵀ Λ z
/// (eq. 14, since J̄ᵀ = Λ E) and E b̄ = z. Quadratic in q̇. Uses the RNEA scratch.
fn velocity_term<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &mut Data<T>,
    et: &OMatrix<T, Dyn, Const<M>>,
    rows: &[usize; M],
    qd: &[T],
) -> SVector<T, M> {
    coriolis_centrifugal(model, data, qd);
    let h6 = point_acceleration_from_rnea(data);
    let mut z = SVector::<T, M>::from_fn(|a, _| -h6[rows[a]]);
    for i in 0..model.nq() {
        let bi = data.coriolis[i];
        for a in 0..M {
            z[a] += et[(i, a)] * bi;
        }
    }
    z
}

/// Nv and Ev (SPEC §3): β_i = max over s ∈ {±1}ⁿ, s_0 = +1, of |b̄_i(q, s∘q̇max)|, with
/// b̄ = Jᵀ Λ z(s∘q̇max). Also keeps the velocity polytope centres E(ḡ + b̄_s) = Eḡ + z_s.
///
/// z is quadratic in q̇: with v = ρ q̇max, z(s∘v) = Σ_j z(v_j e_j) + Σ_{j<k} s_j s_k P_jk with
/// P_jk = z(v_j e_j + v_k e_k) − z(v_j e_j) − z(v_k e_k). For n ≥ 5 that takes n(n+1)/2 RNEA
/// passes instead of 2ⁿ⁻¹ (21 instead of 32 for n = 6); for n ≤ 4 the signs are run directly.
///
/// Runs the RNEA at the sign vectors (its scratch in `data`); reads `out.et`, `out.lambda`,
/// `out.jt`, `out.gbar` and `out.g`; writes the scratch `qd_s`, `z_single`, `z_pairs` and,
/// with `keep_centres`, `centres_v`; `out.beta`, `out.nv`, `out.evt`, `out.sigma_ev`,
/// `out.norm_ev`, `out.kappa_ev`, the flags `torque_saturated_at_speed` and
/// `ev_rank_deficient`, and `computed.velocity`.
pub(super) fn velocity_bounds<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &mut Data<T>,
    out: &mut Metrics<T, M>,
    settings: &Settings,
    keep_centres: bool,
) {
    let n = model.nq();
    let length: T = lit(settings.length);
    let rho: T = lit(settings.speed_fraction);
    out.beta.fill(T::zero());
    let exact = out.exact_signs;
    let count = if exact { 1usize << (n - 1) } else { 0 };
    let v = |i: usize| rho * model.joints()[i].actuator.max_speed;
    let polarize = !exact || count > n * (n + 1) / 2;
    let mut diag_sum = SVector::<T, M>::zeros();
    if polarize {
        for j in 0..n {
            out.scratch.qd_s.fill(T::zero());
            out.scratch.qd_s[j] = v(j);
            out.scratch.z_single[j] =
                velocity_term(model, data, &out.et, &out.rows, &out.scratch.qd_s);
            diag_sum += out.scratch.z_single[j];
        }
        let mut p = 0;
        for j in 0..n {
            for k in j + 1..n {
                out.scratch.qd_s.fill(T::zero());
                out.scratch.qd_s[j] = v(j);
                out.scratch.qd_s[k] = v(k);
                let zjk = velocity_term(model, data, &out.et, &out.rows, &out.scratch.qd_s);
                out.scratch.z_pairs[p] = zjk - out.scratch.z_single[j] - out.scratch.z_single[k];
                p += 1;
            }
        }
    }
    let e_gbar = tr_mul_vec(&out.et, &out.gbar);
    if !exact {
        // β_i ≤ |b̄_i(z̄)| + Σ_{j<k} |b̄_i(P_jk)|, b̄ linear in z (MAX_EXACT_SIGN_JOINTS).
        let Metrics {
            lambda,
            jt,
            beta,
            scratch,
            ..
        } = &mut *out;
        let bbar_abs = |i: usize, t: &SVector<T, M>| {
            (0..M).fold(T::zero(), |s, a| s + jt[(i, a)] * t[a]).abs()
        };
        let t = *lambda * diag_sum;
        for (i, b) in beta.iter_mut().enumerate() {
            *b = bbar_abs(i, &t);
        }
        for zp in scratch.z_pairs.iter() {
            let t = *lambda * zp;
            for (i, b) in beta.iter_mut().enumerate() {
                *b += bbar_abs(i, &t);
            }
        }
        if keep_centres {
            out.scratch.centres_v[0] = e_gbar + diag_sum;
        }
    }
    let sign = |mask: usize, i: usize| i > 0 && mask & (1 << (i - 1)) != 0;
    for mask in 0..count {
        let z = if polarize {
            let mut z = diag_sum;
            let mut p = 0;
            for j in 0..n {
                for k in j + 1..n {
                    if sign(mask, j) == sign(mask, k) {
                        z += out.scratch.z_pairs[p];
                    } else {
                        z -= out.scratch.z_pairs[p];
                    }
                    p += 1;
                }
            }
            z
        } else {
            for i in 0..n {
                out.scratch.qd_s[i] = if sign(mask, i) { -v(i) } else { v(i) };
            }
            velocity_term(model, data, &out.et, &out.rows, &out.scratch.qd_s)
        };
        let t = out.lambda * z;
        for i in 0..n {
            let mut bbar_i = T::zero();
            for a in 0..M {
                bbar_i += out.jt[(i, a)] * t[a];
            }
            if bbar_i.abs() > out.beta[i] {
                out.beta[i] = bbar_i.abs();
            }
        }
        if keep_centres {
            out.scratch.centres_v[mask] = e_gbar + z;
        }
    }
    for i in 0..n {
        let a = &model.joints()[i].actuator;
        let gi = gravity_torque(out, settings, i);
        let v = a.torque_at_speed(rho * a.max_speed) - gi.abs() - out.beta[i];
        out.nv[i] = if v > T::zero() { v } else { T::zero() };
        out.flags.torque_saturated_at_speed |= out.nv[i] == T::zero();
        for c in 0..M {
            out.evt[(i, c)] = out.et[(i, c)] * w_row(out.rows[c], length) * out.nv[i];
        }
    }
    let (sigma, floored) = saturated_singular_values(&out.evt, &out.nv);
    out.sigma_ev = sigma;
    out.flags.ev_rank_deficient = floored;
    let (ne, ke) = norm_and_kappa(&out.sigma_ev, settings.norm);
    out.norm_ev = ne;
    out.kappa_ev = ke;
    out.computed.velocity = true;
}
