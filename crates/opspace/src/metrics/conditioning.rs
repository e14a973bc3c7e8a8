//! The singularity test and the conditioning of WJ: σ(WJ), r(q) = σ_min/σ_max, κ(WJ).
//!
//! Exact singular values when asked for or when a cheap bound cannot certify σ_min/σ_max ≥ the
//! threshold: for m ≤ 3 (and whenever Λ is not computed) the bound 1/(tr G · tr G⁻¹) on
//! G = W J Jᵀ W ([`test_from_jacobian`]); for m > 3 with Λ, the test waits for Λ and first tries
//! a bound from Λ and the rotor inertias ([`test_from_lambda`]).

use super::singular::gram_of_rows;
use super::{w_row, Metrics};
use crate::linalg::{certainly_well_conditioned, symmetric_eigenvalues};
use artisan_dynamics::{lit, Data, Model, Scalar};
use nalgebra::SMatrix;

/// The singularity test of one [`evaluate`](super::evaluate) call.
#[derive(Clone, Copy)]
pub(super) struct SingularityTest<T> {
    /// The threshold on σ_min(WJ)/σ_max(WJ).
    pub ratio: T,
    /// The length L of the task weighting W.
    pub length: T,
    /// The number of joints.
    pub n: usize,
    /// Whether the test waits for Λ ([`test_from_lambda`]): a task of more than 3 rows asking
    /// for Λ and not for the exact conditioning, on a chain of at least m joints.
    pub deferred: bool,
}

/// The test before Λ: certified by the bound on G = W J Jᵀ W unless `exact_asked`, else the
/// exact singular values. `true` when the configuration is singular or the task has more rows
/// than joints.
///
/// Reads the task rows of J (scratch); writes, when the bound does not certify,
/// `out.sigma_j`, `out.conditioning`, `out.kappa_j`, `computed.conditioning` and the flags
/// `task_exceeds_joints`, `kinematic_singularity`.
#[inline(always)] // the Λ-alone path, see `evaluate`
pub(super) fn test_from_jacobian<T: Scalar, const M: usize>(
    out: &mut Metrics<T, M>,
    test: &SingularityTest<T>,
    exact_asked: bool,
) -> bool {
    let (ratio, n) = (test.ratio, test.n);
    let wjjw = wjjw_of(out, test.length);
    let certified = n >= M && !exact_asked && certainly_well_conditioned(&wjjw, ratio * ratio);
    !certified && exact_conditioning(out, &wjjw, ratio, n)
}

/// The deferred test, after Λ: certified by the bound from Λ and the rotor inertias
/// ([`lambda_certifies_conditioning`]), falling back to the bound on G (tighter, and dearer),
/// then to the exact test. `true` when the configuration is singular.
///
/// Reads `out.lambda`, `out.lambda_inv`, `data.mass_matrix` and the task rows of J; writes
/// what [`test_from_jacobian`] writes when neither bound certifies.
pub(super) fn test_from_lambda<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &Data<T>,
    out: &mut Metrics<T, M>,
    test: &SingularityTest<T>,
) -> bool {
    let (ratio, length, n) = (test.ratio, test.length, test.n);
    let kappa_a = kappa_mass_matrix_bound(model, data);
    if !lambda_certifies_conditioning(out, kappa_a, length, ratio) {
        let wjjw = wjjw_of(out, length);
        if !certainly_well_conditioned(&wjjw, ratio * ratio)
            && exact_conditioning(out, &wjjw, ratio, n)
        {
            return true;
        }
    }
    false
}

/// The exact test ([`exact_conditioning`]), for a configuration found singular by another
/// route, so that its σ(WJ) are known.
pub(super) fn exact<T: Scalar, const M: usize>(out: &mut Metrics<T, M>, test: &SingularityTest<T>) {
    exact_conditioning(out, &wjjw_of(out, test.length), test.ratio, test.n);
}

/// G = W J Jᵀ W of the task rows (m×m).
fn wjjw_of<T: Scalar, const M: usize>(out: &Metrics<T, M>, length: T) -> SMatrix<T, M, M> {
    let mut wjjw = gram_of_rows(out.scratch.jrows.iter().copied());
    if out.rows.iter().any(|&r| r >= 3) {
        for a in 0..M {
            for c in 0..M {
                wjjw[(a, c)] *= w_row(out.rows[a], length) * w_row(out.rows[c], length);
            }
        }
    }
    wjjw
}

/// The exact singular values of WJ from `wjjw` = W J Jᵀ W, r(q) = σ_min/σ_max and κ(J) into
/// `out`; `true` (with the flag set) when the configuration is singular or the task has more
/// rows than joints.
fn exact_conditioning<T: Scalar, const M: usize>(
    out: &mut Metrics<T, M>,
    wjjw: &SMatrix<T, M, M>,
    ratio: T,
    n: usize,
) -> bool {
    let s2 = symmetric_eigenvalues(wjjw);
    out.sigma_j = s2.map(|x| if x > T::zero() { x.sqrt() } else { T::zero() });
    let (smin, smax) = (out.sigma_j[0], out.sigma_j[M - 1]);
    out.conditioning = if smax > T::zero() {
        smin / smax
    } else {
        T::zero()
    };
    out.kappa_j = if smin > T::zero() {
        smax / smin
    } else {
        lit(f64::INFINITY)
    };
    out.computed.conditioning = true;
    if n < M {
        out.flags.task_exceeds_joints = true;
        return true;
    }
    if out.conditioning < ratio || smax == T::zero() {
        out.flags.kinematic_singularity = true;
        return true;
    }
    false
}

/// An upper bound on κ(WJ)² (n ≥ m) from Λ and an upper bound `kappa_a` on κ(A): with
/// K = WJ, W Λ⁻¹ W = K A⁻¹ Kᵀ, so σ_min(K)² ≥ λ_min(A) λ_min(WΛ⁻¹W) and
/// σ_max(K)² ≤ λ_max(A) λ_max(WΛ⁻¹W), hence κ(K)² ≤ κ(A) κ(WΛ⁻¹W), and
/// κ(WΛ⁻¹W) ≤ tr(WΛ⁻¹W) · tr(W⁻¹ΛW⁻¹).
fn kappa_wj_squared_bound<T: Scalar, const M: usize>(
    out: &Metrics<T, M>,
    kappa_a: T,
    length: T,
) -> T {
    // Linear rows weigh 1, angular rows L: tr(WΛ⁻¹W) = lin(Λ⁻¹) + L² ang(Λ⁻¹) and
    // tr(W⁻¹ΛW⁻¹) = lin(Λ) + ang(Λ)/L², with one division.
    let (mut lin_inv, mut ang_inv, mut lin, mut ang) = (T::zero(), T::zero(), T::zero(), T::zero());
    for a in 0..M {
        if out.rows[a] < 3 {
            lin_inv += out.lambda_inv[(a, a)];
            lin += out.lambda[(a, a)];
        } else {
            ang_inv += out.lambda_inv[(a, a)];
            ang += out.lambda[(a, a)];
        }
    }
    let l2 = length * length;
    (lin_inv + l2 * ang_inv) * (lin + ang / l2) * kappa_a
}

/// Whether the bound of [`kappa_wj_squared_bound`] certifies σ_min(WJ)/σ_max(WJ) ≥ `ratio`,
/// with a factor 2 of margin for rounding. `false` means "not certain": then try the other
/// bound or compute the singular values.
fn lambda_certifies_conditioning<T: Scalar, const M: usize>(
    out: &Metrics<T, M>,
    kappa_a: T,
    length: T,
    ratio: T,
) -> bool {
    let bound = kappa_wj_squared_bound(out, kappa_a, length);
    bound.is_finite() && bound > T::zero() && (ratio * ratio + ratio * ratio) * bound <= T::one()
}

/// κ(A) ≤ tr A / min armature: A is the links' (positive semi-definite) mass matrix plus the
/// diagonal of reflected rotor inertias, so λ_min(A) is at least the smallest of those, and
/// λ_max(A) ≤ tr A. +∞ (or NaN) without rotor inertia on every joint.
fn kappa_mass_matrix_bound<T: Scalar>(model: &Model<T>, data: &Data<T>) -> T {
    let n = model.nq();
    let tr_a = (0..n).fold(T::zero(), |t, i| t + data.mass_matrix[(i, i)]);
    let min_armature = model
        .joints()
        .iter()
        .map(|j| j.actuator.armature())
        .fold(lit::<T>(f64::INFINITY), |m, a| if a < m { a } else { m });
    if min_armature > T::zero() {
        tr_a / min_armature
    } else {
        lit(f64::INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{evaluate, CostWeights, Request, Settings};
    use artisan_dynamics::{ActuatorTable, ChainOptions, RobotDescription};

    /// The bound behind the 6-D certificate is an upper bound on the exact κ(WJ)², with the
    /// mass-matrix bound above the exact κ(A), over PUMA 560 configurations that include
    /// near-singular ones. The smallest slack bound/κ² seen is ≈ 63, so an error making the
    /// bound more than that much too small fails here; the slack also stays below 100 (a
    /// looser bound would send more configurations to the dearer tests).
    #[test]
    fn lambda_bound_is_above_the_exact_condition_number() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/puma560/");
        let model = RobotDescription::from_file(format!("{root}puma560.urdf"))
            .unwrap()
            .build_model(&ChainOptions {
                tip: Some("link6".into()),
                locks: vec![],
                actuators: Some(ActuatorTable::from_file(format!("{root}actuators.toml")).unwrap()),
            })
            .unwrap();
        let mut data = Data::new(&model);
        let mut m = Metrics::<f64, 6>::new(&model);
        let s = Settings::default().with_singular_ratio(0.0);
        let (lo, hi) = model.limits();
        let mut x: u64 = 7;
        let mut min_slack = f64::INFINITY;
        for k in 0..4000 {
            let mut q: Vec<f64> = (0..6)
                .map(|i| {
                    x = x
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    lo[i] + (hi[i] - lo[i]) * ((x >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect();
            if k % 2 == 1 {
                q[4] = 10f64.powf(-5.0 * (k as f64 / 4000.0));
            }
            evaluate(
                &model,
                &mut data,
                &mut m,
                &s,
                &CostWeights::default(),
                &q,
                &[0.0; 6],
                // Λ and σ(WJ) only: the spectrum would flag Λ⁻¹ numerically singular.
                Request {
                    conditioning: true,
                    ..Request::lambda()
                },
            );
            assert!(m.computed.lambda && m.computed.conditioning);
            let exact = (m.kappa_j * m.kappa_j).min(1e300);
            let bound = kappa_wj_squared_bound(&m, kappa_mass_matrix_bound(&model, &data), 1.0);
            let ka = data.mass_matrix.symmetric_eigenvalues();
            assert!(kappa_mass_matrix_bound(&model, &data) >= ka.max() / ka.min() * (1.0 - 1e-12));
            assert!(
                bound >= exact * (1.0 - 1e-9),
                "q {q:?}: bound {bound} < κ² {exact}"
            );
            min_slack = min_slack.min(bound / exact);
        }
        assert!(min_slack < 100.0, "smallest slack {min_slack}");
    }
}
