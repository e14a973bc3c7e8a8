//! Small dense helpers for the fixed m×m matrices (m = 3 or 6), generic over the scalar.

use artisan_dynamics::{lit, Scalar};
use nalgebra::{SMatrix, SVector};

/// Eigen-decomposition of a symmetric m×m matrix by cyclic Jacobi rotations: eigenvalues in
/// ascending order and, when `vectors` is given, the matching unit eigenvectors as its columns.
///
/// Jacobi keeps small eigenvalues to high relative accuracy, works for any [`Scalar`] (dual
/// numbers included) and needs no allocation. The input must be finite.
pub fn symmetric_eigen<T: Scalar, const M: usize>(
    a: &SMatrix<T, M, M>,
    mut vectors: Option<&mut SMatrix<T, M, M>>,
) -> SVector<T, M> {
    let mut a = *a;
    if let Some(v) = vectors.as_deref_mut() {
        *v = SMatrix::identity();
    }
    let eps: T = lit(f64::EPSILON * f64::EPSILON);
    for _sweep in 0..60 {
        let mut off = T::zero();
        let mut diag = T::zero();
        for p in 0..M {
            diag += a[(p, p)] * a[(p, p)];
            for q in p + 1..M {
                off += a[(p, q)] * a[(p, q)];
            }
        }
        if off <= eps * diag || off == T::zero() {
            break;
        }
        for p in 0..M {
            for q in p + 1..M {
                let apq = a[(p, q)];
                if apq == T::zero() {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (apq + apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + T::one()).sqrt());
                let t = if theta == T::zero() { T::one() } else { t };
                let c = T::one() / (t * t + T::one()).sqrt();
                let s = t * c;
                for k in 0..M {
                    let akp = a[(k, p)];
                    let akq = a[(k, q)];
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..M {
                    let apk = a[(p, k)];
                    let aqk = a[(q, k)];
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                if let Some(v) = vectors.as_deref_mut() {
                    for k in 0..M {
                        let vkp = v[(k, p)];
                        let vkq = v[(k, q)];
                        v[(k, p)] = c * vkp - s * vkq;
                        v[(k, q)] = s * vkp + c * vkq;
                    }
                }
            }
        }
    }
    // Sort ascending (insertion sort; m ≤ 6), permuting the eigenvectors alike.
    let mut w = SVector::<T, M>::from_fn(|i, _| a[(i, i)]);
    for i in 1..M {
        let mut j = i;
        while j > 0 && w[j - 1] > w[j] {
            w.swap_rows(j - 1, j);
            if let Some(v) = vectors.as_deref_mut() {
                v.swap_columns(j - 1, j);
            }
            j -= 1;
        }
    }
    w
}

/// Eigenvalues (ascending) of a symmetric m×m matrix: closed forms for m = 2 and m = 3
/// (the trigonometric solution of the characteristic cubic), Jacobi otherwise. The absolute
/// error is of the order of ε·‖A‖, as for any backward-stable method. The input must be finite.
pub fn symmetric_eigenvalues<T: Scalar, const M: usize>(a: &SMatrix<T, M, M>) -> SVector<T, M> {
    let mut w = SVector::<T, M>::zeros();
    if M == 2 {
        let (p, q, r) = (a[(0, 0)], a[(1, 1)], a[(1, 0)]);
        let mean = (p + q) * lit(0.5);
        let d = ((p - q) * lit(0.5)).hypot(r);
        w[0] = mean - d;
        w[1] = mean + d;
        return w;
    }
    if M != 3 {
        return symmetric_eigen(a, None);
    }
    let (a00, a11, a22) = (a[(0, 0)], a[(1, 1)], a[(2, 2)]);
    let (a10, a20, a21) = (a[(1, 0)], a[(2, 0)], a[(2, 1)]);
    let off = a10 * a10 + a20 * a20 + a21 * a21;
    let third: T = lit(1.0 / 3.0);
    let q = (a00 + a11 + a22) * third;
    let (b00, b11, b22) = (a00 - q, a11 - q, a22 - q);
    let p2 = (b00 * b00 + b11 * b11 + b22 * b22 + off + off) * lit(1.0 / 6.0);
    if p2 <= T::zero() {
        w.fill(q);
        return w;
    }
    let p = p2.sqrt();
    // det(B)/2 with B = (A − qI)/p, clamped to [−1, 1] against rounding.
    let det_b = b00 * (b11 * b22 - a21 * a21) - a10 * (a10 * b22 - a21 * a20)
        + a20 * (a10 * a21 - b11 * a20);
    let r = det_b / (p2 * p * lit(2.0));
    let r = if r < -T::one() {
        -T::one()
    } else if r > T::one() {
        T::one()
    } else {
        r
    };
    let phi = r.acos() * third;
    let two_pi_3: T = lit(2.0 * std::f64::consts::PI / 3.0);
    let l_max = q + p * lit::<T>(2.0) * phi.cos();
    let l_min = q + p * lit::<T>(2.0) * (phi + two_pi_3).cos();
    w[0] = l_min;
    w[1] = q * lit(3.0) - l_min - l_max;
    w[2] = l_max;
    w
}

/// Determinant of the leading k×k block of `a` (k ≤ 6) by Gaussian elimination with partial
/// pivoting.
pub fn det<T: Scalar>(mut a: [[T; 6]; 6], k: usize) -> T {
    let mut d = T::one();
    for c in 0..k {
        let mut p = c;
        for r in c + 1..k {
            if a[r][c].abs() > a[p][c].abs() {
                p = r;
            }
        }
        if a[p][c] == T::zero() {
            return T::zero();
        }
        if p != c {
            a.swap(p, c);
            d = -d;
        }
        d *= a[c][c];
        let pivot = a[c];
        for row in a.iter_mut().take(k).skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, &p) in row[c..k].iter_mut().zip(&pivot[c..k]) {
                *x -= f * p;
            }
        }
    }
    d
}
