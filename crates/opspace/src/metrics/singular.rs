//! Singular values, norms and condition numbers of the metrics' small matrices (m ≤ 6 columns),
//! and the Gram products they start from.

use crate::linalg::{eigenvalues2, jacobi_rotation, sort_ascending, symmetric_eigenvalues};
use crate::settings::Norm;
use artisan_dynamics::{lit, Scalar};
use nalgebra::{Const, DVector, Dyn, OMatrix, SMatrix, SVector};

/// ‖·‖ and κ of a matrix from its singular values σ (ascending): spectral or Frobenius.
pub(super) fn norm_and_kappa<T: Scalar, const M: usize>(
    sigma: &SVector<T, M>,
    norm: Norm,
) -> (T, T) {
    let smin = sigma[0];
    let smax = sigma[M - 1];
    match norm {
        Norm::Spectral => {
            let k = if smin > T::zero() {
                smax / smin
            } else {
                lit(f64::INFINITY)
            };
            (smax, k)
        }
        Norm::Frobenius => {
            let f = sigma.iter().fold(T::zero(), |a, &s| a + s * s).sqrt();
            let k = if smin > T::zero() {
                f * sigma
                    .iter()
                    .fold(T::zero(), |a, &s| a + T::one() / (s * s))
                    .sqrt()
            } else {
                lit(f64::INFINITY)
            };
            (f, k)
        }
    }
}

/// Σ rᵢ rᵢᵀ over the rows rᵢ (m-vectors), m×m symmetric: the lower triangle accumulated,
/// then mirrored.
#[inline]
pub(super) fn gram_of_rows<T: Scalar, const M: usize>(
    rows: impl IntoIterator<Item = SVector<T, M>>,
) -> SMatrix<T, M, M> {
    let mut g = SMatrix::<T, M, M>::zeros();
    for row in rows {
        add_outer_lower(&mut g, &row);
    }
    mirror_lower(&mut g);
    g
}

/// g += r rᵀ on the lower triangle of g (the upper is left alone).
#[inline]
pub(super) fn add_outer_lower<T: Scalar, const M: usize>(
    g: &mut SMatrix<T, M, M>,
    r: &SVector<T, M>,
) {
    for c in 0..M {
        for a in c..M {
            g[(a, c)] += r[a] * r[c];
        }
    }
}

/// Copies the lower triangle of g onto its upper triangle.
#[inline]
pub(super) fn mirror_lower<T: Scalar, const M: usize>(g: &mut SMatrix<T, M, M>) {
    for c in 0..M {
        for a in c + 1..M {
            g[(c, a)] = g[(a, c)];
        }
    }
}

/// Bᵀ B for an n×m matrix B (m×m, symmetric).
#[inline]
pub(super) fn gram<T: Scalar, const M: usize>(b: &OMatrix<T, Dyn, Const<M>>) -> SMatrix<T, M, M> {
    gram_of_rows((0..b.nrows()).map(|i| SVector::<T, M>::from_fn(|a, _| b[(i, a)])))
}

/// Bᵀ v for an n×m matrix B and an n-vector v.
#[inline]
pub(super) fn tr_mul_vec<T: Scalar, const M: usize>(
    b: &OMatrix<T, Dyn, Const<M>>,
    v: &DVector<T>,
) -> SVector<T, M> {
    let mut r = SVector::<T, M>::zeros();
    for i in 0..b.nrows() {
        for a in 0..M {
            r[a] += b[(i, a)] * v[i];
        }
    }
    r
}

/// Singular values (ascending) of the m×n matrix whose transpose is `at` (n×m).
///
/// The Gram route (eigenvalues of BᵀB, B = `at`) gives σ_min to a relative O(ε κ²); past
/// κ ≈ 32 (and for n ≤ [`JACOBI_MAX_ROWS`]) the values are recomputed by one-sided Jacobi
/// rotations of B's columns (Hestenes), accurate to O(ε κ) relative, which only such
/// configurations pay for.
pub(super) fn singular_values<T: Scalar, const M: usize>(
    at: &OMatrix<T, Dyn, Const<M>>,
) -> SVector<T, M> {
    let gram: SMatrix<T, M, M> = gram(at);
    let sigma =
        symmetric_eigenvalues(&gram).map(|x| if x > T::zero() { x.sqrt() } else { T::zero() });
    let n = at.nrows();
    if n <= JACOBI_MAX_ROWS && sigma[0] * lit(32.0) < sigma[M - 1] {
        one_sided_jacobi(at)
    } else {
        sigma
    }
}

/// The largest n for which [`singular_values`] refines by Jacobi (its columns live on the
/// stack).
const JACOBI_MAX_ROWS: usize = 16;

/// Singular values (ascending) of the n×m matrix B = `at` (n ≤ [`JACOBI_MAX_ROWS`]) by
/// one-sided Jacobi: rotate pairs of columns until they are orthogonal to ε (Hestenes;
/// high relative accuracy, Demmel & Veselić 1992); σᵢ are the column norms.
fn one_sided_jacobi<T: Scalar, const M: usize>(at: &OMatrix<T, Dyn, Const<M>>) -> SVector<T, M> {
    jacobi_on_columns(columns_of(at), at.nrows())
}

/// The M columns of the n×M matrix `at` (n ≤ [`JACOBI_MAX_ROWS`]) on the stack.
fn columns_of<T: Scalar, const M: usize>(
    at: &OMatrix<T, Dyn, Const<M>>,
) -> [[T; JACOBI_MAX_ROWS]; M] {
    let mut b = [[T::zero(); JACOBI_MAX_ROWS]; M];
    for (c, col) in b.iter_mut().enumerate() {
        for (i, x) in col.iter_mut().enumerate().take(at.nrows()) {
            *x = at[(i, c)];
        }
    }
    b
}

/// Singular values (ascending) of the n×M matrix with columns `b` (first n entries), by
/// one-sided Jacobi rotations of the columns (see [`one_sided_jacobi`]).
fn jacobi_on_columns<T: Scalar, const M: usize>(
    mut b: [[T; JACOBI_MAX_ROWS]; M],
    n: usize,
) -> SVector<T, M> {
    let dot = |x: &[T; JACOBI_MAX_ROWS], y: &[T; JACOBI_MAX_ROWS]| {
        (0..n).fold(T::zero(), |s, i| s + x[i] * y[i])
    };
    // Columns count as orthogonal at |cos| ≤ 4 n ε (rounding alone leaves ~n ε); a column
    // below ε‖B‖_F is rounding noise, orthogonal to nothing, and is left alone.
    let tol: T = lit(4.0 * n as f64 * f64::EPSILON);
    // Squared column norms, updated by each rotation (α' = α − tγ, β' = β + tγ).
    let mut norm2 = [T::zero(); M];
    for (c, x) in norm2.iter_mut().enumerate() {
        *x = dot(&b[c], &b[c]);
    }
    let frob2 = norm2.iter().fold(T::zero(), |s, &x| s + x);
    let negligible = frob2 * lit(f64::EPSILON * f64::EPSILON);
    for _sweep in 0..30 {
        let mut rotated = false;
        for p in 0..M {
            for q in p + 1..M {
                let (alpha, beta, gamma) = (norm2[p], norm2[q], dot(&b[p], &b[q]));
                if gamma == T::zero()
                    || alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= tol * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let (c, s, t) = jacobi_rotation(alpha, beta, gamma);
                let (head, tail) = b.split_at_mut(q);
                for (x, y) in head[p].iter_mut().zip(tail[0].iter_mut()).take(n) {
                    (*x, *y) = (c * *x - s * *y, s * *x + c * *y);
                }
                norm2[p] = alpha - t * gamma;
                norm2[q] = beta + t * gamma;
            }
        }
        if !rotated {
            break;
        }
    }
    let mut sigma = SVector::<T, M>::from_fn(|c, _| dot(&b[c], &b[c]).sqrt());
    sort_ascending(&mut sigma, |_, _| {});
    sigma
}

/// Past this spread of the column norms of W E N (a joint whose torque bound dwarfs the
/// others'), a singular value below the Gram floor is recomputed by
/// [`preconditioned_singular_values`], whose error is relative to each column's own scale, and
/// only rounding-level values are floored.
const SCALE_SPREAD: f64 = 1e4;

/// Singular values (ascending) of the M×n matrix E whose transpose is `at` (n ≤
/// [`JACOBI_MAX_ROWS`]): a Householder QR with column pivoting, E P = Q R, then one-sided
/// Jacobi rotations of the rows of R (Drmač & Veselić 2008). For a column-scaled E = C D
/// (here D = N, the torque bounds) R is row-graded, and the rotations keep every singular
/// value to a relative O(ε κ(C)), however large the spread of D.
#[allow(clippy::needless_range_loop)] // rows and columns of a small matrix, by index
fn preconditioned_singular_values<T: Scalar, const M: usize>(
    at: &OMatrix<T, Dyn, Const<M>>,
) -> SVector<T, M> {
    let n = at.nrows();
    // e[a][i] = E[a, i]: the rows of E, each on the stack.
    let mut e = columns_of(at);
    for k in 0..M.min(n) {
        // The remaining column of largest norm (rows k.. of the part not yet reduced).
        let (mut pivot, mut largest) = (k, -T::one());
        for j in k..n {
            let s = (k..M).fold(T::zero(), |s, a| s + e[a][j] * e[a][j]);
            if s > largest {
                (pivot, largest) = (j, s);
            }
        }
        if pivot != k {
            for row in e.iter_mut() {
                row.swap(k, pivot);
            }
        }
        if largest <= T::zero() {
            break;
        }
        // Householder reflector H = I − 2 v vᵀ / vᵀv on rows k.., mapping column k to
        // ∓‖x‖ e_k, with v = x ± ‖x‖ e_k (the sign that avoids cancellation).
        let norm = largest.sqrt();
        let x0 = e[k][k];
        let signed = if x0 < T::zero() { -norm } else { norm };
        let v0 = x0 + signed;
        let vtv = (k + 1..M).fold(v0 * v0, |s, a| s + e[a][k] * e[a][k]);
        for j in k + 1..n {
            let dot = (k + 1..M).fold(v0 * e[k][j], |s, a| s + e[a][k] * e[a][j]);
            let f = (dot + dot) / vtv;
            e[k][j] -= f * v0;
            for a in k + 1..M {
                let vk = e[a][k];
                e[a][j] -= f * vk;
            }
        }
        e[k][k] = -signed;
        for row in e.iter_mut().skip(k + 1) {
            row[k] = T::zero();
        }
    }
    jacobi_on_columns(e, n)
}

/// Singular values (ascending) of W E N for the torque bounds N (E0 or Ev, as `et_n` = (W E N)ᵀ):
/// a joint with N_i = 0 contributes a zero column, so with k joints left the matrix has rank
/// ≤ k and its M − k smallest singular values are exactly 0. They are set so, since the Gram
/// route would return rounding noise of order √ε σ_max (a finite κ of ~1e8 instead of ∞).
/// So is any σ with σ² ≤ 32 ε σ_max² (σ ≤ 8.4e-8 σ_max): where the Gram route answers (κ ≤ 32
/// or n > 16) its eigenvalues carry an absolute error of up to ~16 ε σ_max², so such a value
/// cannot be told from 0, and the same floor keeps the Jacobi route's answer independent of
/// which route was taken. It is reached when the active columns are structurally dependent
/// (e.g. the pitch joints of an arm whose yaw joint is saturated all accelerate the point in
/// one plane): κ then reads ∞, not a rounding-dependent 1e7..1e16.
pub(super) fn saturated_singular_values<T: Scalar, const M: usize>(
    et_n: &OMatrix<T, Dyn, Const<M>>,
    bounds: &DVector<T>,
) -> (SVector<T, M>, bool) {
    let active = bounds.iter().filter(|&&b| b > T::zero()).count();
    // Spread of the active columns' norms (the rows of `et_n`).
    let (mut smallest, mut largest) = (lit::<T>(f64::INFINITY), T::zero());
    for i in (0..et_n.nrows()).filter(|&i| bounds[i] > T::zero()) {
        let c = (0..M).fold(T::zero(), |s, a| s + et_n[(i, a)] * et_n[(i, a)]);
        if c > T::zero() {
            smallest = if c < smallest { c } else { smallest };
            largest = if c > largest { c } else { largest };
        }
    }
    let spread: T = lit(SCALE_SPREAD * SCALE_SPREAD);
    let graded = largest > smallest * spread;
    let mut sigma = if active <= 2 && active < M {
        // The M − active zeros are known; the rest come from the active columns alone (no
        // rank-deficient M×M Gram, whose near-double small eigenvalues cost a deflation).
        let mut cols = (0..et_n.nrows())
            .filter(|&i| bounds[i] > T::zero())
            .map(|i| SVector::<T, M>::from_fn(|a, _| et_n[(i, a)]));
        let mut sigma = SVector::<T, M>::zeros();
        match (cols.next(), cols.next()) {
            (Some(c0), Some(c1)) => {
                let (alpha, beta, gamma) = (c0.dot(&c0), c1.dot(&c1), c0.dot(&c1));
                let two = eigenvalues2(alpha, beta, gamma);
                let (lo, hi) = if two.0 * lit(1024.0) < two.1 && gamma != T::zero() {
                    // κ > 32: one Jacobi rotation makes the two columns orthogonal, and
                    // their norms are the singular values to O(ε κ) (the Gram: O(ε κ²)).
                    let (c, s, _) = jacobi_rotation(alpha, beta, gamma);
                    let (a, b) = ((c0 * c - c1 * s).norm(), (c0 * s + c1 * c).norm());
                    if a < b {
                        (a, b)
                    } else {
                        (b, a)
                    }
                } else {
                    (two.0.max(T::zero()).sqrt(), two.1.max(T::zero()).sqrt())
                };
                sigma[M - 2] = lo;
                sigma[M - 1] = hi;
            }
            (Some(c0), None) => sigma[M - 1] = c0.norm(),
            _ => {}
        }
        sigma
    } else {
        singular_values(et_n)
    };
    let mut floor = sigma[M - 1] * sigma[M - 1] * lit(32.0 * f64::EPSILON);
    // Graded columns are resolved to a relative O(ε) each (the two-column rotation, or the
    // preconditioned Jacobi): a value below the floor above is then recomputed so, and only
    // rounding-level values are zero.
    let below = sigma
        .iter()
        .skip(M.saturating_sub(active))
        .any(|&s| s * s <= floor);
    let resolvable = active <= 2 || et_n.nrows() <= JACOBI_MAX_ROWS;
    if graded && below && resolvable {
        if active > 2 {
            sigma = preconditioned_singular_values(et_n);
        }
        let r: T = lit(32.0 * et_n.nrows() as f64 * f64::EPSILON);
        floor = sigma[M - 1] * sigma[M - 1] * r * r;
    }
    let mut floored = false;
    for (k, s) in sigma.iter_mut().enumerate() {
        if k < M.saturating_sub(active) {
            *s = T::zero();
        } else if *s * *s <= floor {
            *s = T::zero();
            floored = true;
        }
    }
    (sigma, floored)
}
