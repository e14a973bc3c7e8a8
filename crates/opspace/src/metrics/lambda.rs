//! Λ⁻¹ = J A⁻¹ Jᵀ, E = J A⁻¹ and Λ (eq. 9, 13), with the spectrum and eigenvectors of Λ.

use super::conditioning::{self, SingularityTest};
use super::singular::{add_outer_lower, mirror_lower, norm_and_kappa};
use super::Metrics;
use crate::linalg::{spd_inverse_into, symmetric_eigen, symmetric_eigenvalues};
use crate::settings::Norm;
use artisan_dynamics::{cholesky, lit, Data, Model, Scalar};
use nalgebra::SMatrix;

/// A = L Lᵀ ([`cholesky`]); Y = L⁻¹ Jᵀ; Λ⁻¹ = Yᵀ Y; and, when `with_et`, Eᵀ = A⁻¹ Jᵀ = L⁻ᵀ Y.
///
/// Reads `data.mass_matrix` (from the CRBA) and the task rows of J (scratch); writes
/// `data.mass_cholesky`, `data.mass_cholesky_inv_diag`, the scratch `y`, `out.lambda_inv` and,
/// with `with_et`, `out.et`. `false` when A is not positive definite (then only the factor is
/// written, and it is not usable).
#[inline(always)] // the Λ-alone path, see `evaluate`
pub(super) fn lambda_inverse<T: Scalar, const M: usize>(
    data: &mut Data<T>,
    out: &mut Metrics<T, M>,
    with_et: bool,
) -> bool {
    if cholesky(data).is_err() {
        return false;
    }
    let n = out.scratch.jrows.len();
    let l = data.mass_cholesky.as_slice(); // column-major: (i, k) at k * n + i
    let rd = data.mass_cholesky_inv_diag.as_slice();
    let s = &mut out.scratch;
    // Forward substitution L Y = Jᵀ, row by row (each row an m-vector).
    let mut lambda_inv = SMatrix::<T, M, M>::zeros();
    for i in 0..n {
        let mut row = s.jrows[i];
        for k in 0..i {
            row -= s.y[k] * l[k * n + i];
        }
        row *= rd[i];
        s.y[i] = row;
        add_outer_lower(&mut lambda_inv, &row);
    }
    mirror_lower(&mut lambda_inv);
    out.lambda_inv = lambda_inv;
    if with_et {
        // Back substitution Lᵀ Eᵀ = Y.
        for i in (0..n).rev() {
            let mut row = out.scratch.y[i];
            for k in i + 1..n {
                let lki = l[i * n + k];
                for a in 0..M {
                    row[a] -= lki * out.et[(k, a)];
                }
            }
            row *= rd[i];
            for a in 0..M {
                out.et[(i, a)] = row[a];
            }
        }
    }
    true
}

/// Λ = (Λ⁻¹)⁻¹ and trace(Λ)/m; a deferred singularity test ([`SingularityTest::deferred`]) is
/// run here, on Λ.
///
/// Reads `out.lambda_inv` (and for the test, `data.mass_matrix` and the task rows of J);
/// writes `out.lambda`, `out.mean_effective_inertia` and `computed.lambda`. `false` when the
/// configuration is singular: Λ⁻¹ is not positive definite, or the deferred test flags it (its
/// flag and the singular values of WJ are then written).
#[inline(always)] // the Λ-alone path, see `evaluate`
pub(super) fn lambda<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &Data<T>,
    out: &mut Metrics<T, M>,
    test: &SingularityTest<T>,
) -> bool {
    // Λ = (Λ⁻¹)⁻¹; Λ⁻¹ is positive definite when J has full rank and A is.
    if !spd_inverse_into(&out.lambda_inv, &mut out.lambda) {
        if test.deferred {
            conditioning::exact(out, test);
        }
        out.flags.kinematic_singularity = true;
        return false;
    }
    if test.deferred && conditioning::test_from_lambda(model, data, out, test) {
        return false;
    }
    out.mean_effective_inertia = out.lambda.trace() / lit(M as f64);
    out.computed.lambda = true;
    true
}

/// The eigenvalues of Λ (ascending), ‖Λ‖ and κ(Λ) in the norm `norm`.
///
/// Reads `out.lambda_inv`; writes `out.lambda_eigenvalues`, `out.norm_lambda`,
/// `out.kappa_lambda` and `computed.spectrum`. `false` when Λ⁻¹ is numerically singular: the
/// configuration is then flagged singular (with the singular values of WJ) and
/// `computed.lambda` withdrawn.
pub(super) fn spectrum<T: Scalar, const M: usize>(
    out: &mut Metrics<T, M>,
    norm: Norm,
    test: &SingularityTest<T>,
) -> bool {
    // The eigenvalues of Λ are 1/μ for the eigenvalues μ > 0 of Λ⁻¹.
    let mu = symmetric_eigenvalues(&out.lambda_inv);
    let resolved = mu[0] > mu[M - 1] * lit(32.0 * f64::EPSILON);
    if !resolved {
        // Λ⁻¹ is numerically singular (only reachable with a singularity threshold
        // below what `Settings::validate` accepts): flag, as for σ(WJ) below it.
        conditioning::exact(out, test);
        out.flags.kinematic_singularity = true;
        out.computed.lambda = false;
        return false;
    }
    for k in 0..M {
        out.lambda_eigenvalues[M - 1 - k] = T::one() / mu[k];
    }
    let (nl, kl) = norm_and_kappa(&out.lambda_eigenvalues, norm);
    out.norm_lambda = nl;
    out.kappa_lambda = kl;
    out.computed.spectrum = true;
    true
}

/// The unit eigenvectors of Λ (the inertia ellipsoid's axes).
///
/// Reads `out.lambda`; writes `out.lambda_eigenvectors` and `computed.ellipsoid`.
pub(super) fn eigenvectors<T: Scalar, const M: usize>(out: &mut Metrics<T, M>) {
    let mut v = SMatrix::<T, M, M>::identity();
    symmetric_eigen(&out.lambda, Some(&mut v));
    out.lambda_eigenvectors = v;
    out.computed.ellipsoid = true;
}
