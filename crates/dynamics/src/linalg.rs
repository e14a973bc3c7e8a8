//! Dense linear algebra of the workspace's kernels: the Cholesky factorization and its solve.

use crate::model::Scalar;

/// Cholesky factorization A = L Lᵀ of the symmetric positive-definite n×n matrix `a`
/// (column-major, element (i, j) at `j * n + i`; only its lower triangle is read) into `l`
/// (L on and below the diagonal, column-major; the strict upper triangle is not written) and
/// `inv_diag` (1/L_ii, so that triangular solves multiply instead of divide).
///
/// `Err(j)` names the first column j whose pivot is not > 0 and finite: A is then not
/// positive definite, and `l` is not usable.
///
/// This is the factorization every kernel of arbitrary size uses (the mass matrix of
/// [`crate::cholesky`]). The m×m (m ≤ 6) inverses of the operational-space metrics keep a
/// fixed-size LDLᵀ of their own (`artisan-opspace`'s `linalg`), where it measured twice as fast.
pub fn cholesky_factor<T: Scalar>(
    a: &[T],
    n: usize,
    l: &mut [T],
    inv_diag: &mut [T],
) -> Result<(), usize> {
    let r = inv_diag;
    // Column-major: element (i, j) at j * n + i.
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            let ljk = l[k * n + j];
            d -= ljk * ljk;
        }
        if !(d > T::zero() && d.is_finite()) {
            return Err(j);
        }
        let ljj = d.sqrt();
        let rj = T::one() / ljj;
        l[j * n + j] = ljj;
        r[j] = rj;
        for i in j + 1..n {
            let mut s = a[j * n + i];
            for k in 0..j {
                s -= l[k * n + i] * l[k * n + j];
            }
            l[j * n + i] = s * rj;
        }
    }
    Ok(())
}

/// Solves A x = b in place with the factor of [`cholesky_factor`] (`l` column-major n×n,
/// `inv_diag` = 1/L_ii, n = `b.len()`): L y = b forward, then Lᵀ x = y backward. `V` is a
/// scalar, or a vector for several right-hand sides at once (one per entry's component).
pub fn cholesky_solve<T, V>(l: &[T], inv_diag: &[T], b: &mut [V])
where
    T: Scalar,
    V: Copy + core::ops::Sub<Output = V> + core::ops::Mul<T, Output = V>,
{
    let n = b.len();
    for i in 0..n {
        let mut row = b[i];
        for k in 0..i {
            row = row - b[k] * l[k * n + i];
        }
        b[i] = row * inv_diag[i];
    }
    for i in (0..n).rev() {
        let mut row = b[i];
        for k in i + 1..n {
            row = row - b[k] * l[i * n + k];
        }
        b[i] = row * inv_diag[i];
    }
}
