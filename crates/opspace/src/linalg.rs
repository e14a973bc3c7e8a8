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
                let (c, s, _) = jacobi_rotation(a[(p, p)], a[(q, q)], apq);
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
    // Ascending, the eigenvectors permuted alike.
    let mut w = SVector::<T, M>::from_fn(|i, _| a[(i, i)]);
    sort_ascending(&mut w, |i, j| {
        if let Some(v) = vectors.as_deref_mut() {
            v.swap_columns(i, j);
        }
    });
    w
}

/// Sorts `w` ascending in place by insertion (m ≤ 6: fewer comparisons than a general sort,
/// and `T` is only partially ordered), calling `swapped(i, i + 1)` after each exchange of
/// neighbours so that companion data (eigenvectors) can follow.
pub(crate) fn sort_ascending<T: Scalar, const M: usize>(
    w: &mut SVector<T, M>,
    mut swapped: impl FnMut(usize, usize),
) {
    for i in 1..M {
        let mut j = i;
        while j > 0 && w[j - 1] > w[j] {
            w.swap_rows(j - 1, j);
            swapped(j - 1, j);
            j -= 1;
        }
    }
}

/// Eigenvalues (ascending) of a symmetric m×m matrix: closed forms for m = 2 and m = 3
/// (the trigonometric solution of the characteristic cubic, with the close pair of a near-double
/// eigenvalue re-solved on the complement of the separated one's eigenvector), Householder + QL
/// otherwise. The absolute error is of the order of ε·‖A‖ (≤ 9 ε‖A‖ measured for m = 3), as for
/// any backward-stable method. The input must be finite.
pub fn symmetric_eigenvalues<T: Scalar, const M: usize>(a: &SMatrix<T, M, M>) -> SVector<T, M> {
    let mut w = SVector::<T, M>::zeros();
    if M == 2 {
        (w[0], w[1]) = eigenvalues2(a[(0, 0)], a[(1, 1)], a[(1, 0)]);
        return w;
    }
    if M != 3 {
        return tridiagonal_ql_eigenvalues(a);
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
    // cos(φ + 2π/3) = −cos φ / 2 − (√3/2) sin φ: one sin_cos instead of two cos.
    let (s, c) = phi.sin_cos();
    let half_sqrt3: T = lit(0.5 * 3f64.sqrt());
    let l_max = q + p * lit::<T>(2.0) * c;
    let l_min = q - p * (c + lit::<T>(2.0) * half_sqrt3 * s);
    w[0] = l_min;
    w[1] = q * lit(3.0) - l_min - l_max;
    w[2] = l_max;
    // Near a double eigenvalue (|r| → 1) acos amplifies the rounding of r by 1/√(1 − r²):
    // the close pair would carry errors up to √ε·p. Past |r| = 0.98 (factor 5; ≤ 9 ε‖A‖
    // measured below it) keep the separated eigenvalue (its error stays O(ε p)) and take the
    // pair from the 2×2 projection of B onto the complement of its eigenvector, whose error
    // is second order in that vector's (Rayleigh-Ritz).
    if r.abs() > lit(0.98) {
        let upper = r > T::zero(); // the largest eigenvalue is the separated one
                                   // The shift without its dual part (acos's derivative is unusable here, infinite at
                                   // |r| = 1): the Ritz values and the Rayleigh quotient below are stationary in the
                                   // basis, so their derivatives are right to first order whatever the basis's.
        let real = |x: T| lit::<T>(x.to_subset().unwrap_or(f64::NAN));
        let t = real((if upper { l_max } else { l_min }) - q);
        let rows = [
            [b00 - t, a10, a20],
            [a10, b11 - t, a21],
            [a20, a21, b22 - t],
        ];
        if let Some((lo, hi, rayleigh)) =
            deflated_pair(&rows, [[b00, a10, a20], [a10, b11, a21], [a20, a21, b22]])
        {
            let (lo, hi) = (q + lo, q + hi);
            // The separated eigenvalue keeps the value above, but for dual numbers takes the
            // derivative of the Rayleigh quotient vᵀBv, vᵀ dB v (exact to first order), not
            // acos's, which near |r| = 1 divides by a √(1 − r²) that rounding dominates
            // (measured 5 % off on a 6e-10-relative double pair). For f64 this adds 0.
            let separated = if upper { l_max } else { l_min };
            let sep = real(separated) + (q + rayleigh - real(q + rayleigh));
            if upper {
                w[0] = lo;
                w[1] = hi;
                w[2] = sep;
            } else {
                w[0] = sep;
                w[1] = lo;
                w[2] = hi;
            }
            // Rounding cannot cross the separated eigenvalue by more than O(ε p); keep order.
            for i in 1..3 {
                if w[i - 1] > w[i] {
                    w.swap_rows(i - 1, i);
                }
            }
            if w[0] > w[1] {
                w.swap_rows(0, 1);
            }
        }
    }
    w
}

/// The eigenvalues (lo ≤ hi) of the symmetric 3×3 `b` on the plane orthogonal to the null
/// vector of `rows` (the rows of b − λI for its separated eigenvalue λ): that vector is the
/// longest cross product of two rows, the plane is spanned by u = v × e_k (k the axis least
/// aligned with v) and w = v × u, and the 2×2 [uᵀbu, uᵀbw; wᵀbu, wᵀbw] is solved in closed
/// form; also the Rayleigh quotient vᵀbv. `None` if `rows` has rank below 2 (no separated
/// eigenvalue).
#[inline]
fn deflated_pair<T: Scalar>(rows: &[[T; 3]; 3], b: [[T; 3]; 3]) -> Option<(T, T, T)> {
    let cross = |x: &[T; 3], y: &[T; 3]| {
        [
            x[1] * y[2] - x[2] * y[1],
            x[2] * y[0] - x[0] * y[2],
            x[0] * y[1] - x[1] * y[0],
        ]
    };
    let norm2 = |x: &[T; 3]| x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    let mut v = cross(&rows[0], &rows[1]);
    let mut n = norm2(&v);
    for x in [cross(&rows[0], &rows[2]), cross(&rows[1], &rows[2])] {
        let nx = norm2(&x);
        if nx > n {
            (v, n) = (x, nx);
        }
    }
    if !(n > T::zero() && n.is_finite()) {
        return None;
    }
    let inv = T::one() / n.sqrt();
    let v = v.map(|x| x * inv);
    let k = if v[0].abs() <= v[1].abs() && v[0].abs() <= v[2].abs() {
        0
    } else if v[1].abs() <= v[2].abs() {
        1
    } else {
        2
    };
    let mut e = [T::zero(); 3];
    e[k] = T::one();
    let u = cross(&v, &e);
    let inv = T::one() / norm2(&u).sqrt();
    let u = u.map(|x| x * inv);
    let w = cross(&v, &u);
    let bx = |x: &[T; 3]| {
        [
            b[0][0] * x[0] + b[0][1] * x[1] + b[0][2] * x[2],
            b[1][0] * x[0] + b[1][1] * x[1] + b[1][2] * x[2],
            b[2][0] * x[0] + b[2][1] * x[1] + b[2][2] * x[2],
        ]
    };
    let dot = |x: &[T; 3], y: &[T; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (bu, bw) = (bx(&u), bx(&w));
    let (lo, hi) = eigenvalues2(dot(&u, &bu), dot(&w, &bw), dot(&u, &bw));
    Some((lo, hi, dot(&v, &bx(&v))))
}

/// The eigenvalues (lo ≤ hi) of the symmetric 2×2 [p r; r q]: (p + q)/2 ∓ √(((p − q)/2)² + r²),
/// the square root with a zero dual part at an exact double eigenvalue (where its derivative is
/// 0·∞ for dual numbers).
#[inline]
pub(crate) fn eigenvalues2<T: Scalar>(p: T, q: T, r: T) -> (T, T) {
    let mean = (p + q) * lit(0.5);
    let h = (p - q) * lit(0.5);
    let d2 = h * h + r * r;
    let d = if d2 > T::zero() { d2.sqrt() } else { T::zero() };
    (mean - d, mean + d)
}

/// (c, s, t) of the Jacobi rotation that zeroes γ in the symmetric 2×2 [α γ; γ β] (γ ≠ 0): with
/// ζ = (β − α)/(2γ), t = tan θ = sgn ζ / (|ζ| + √(1 + ζ²)) (the smaller angle; t = 1 at ζ = 0),
/// c = 1/√(1 + t²), s = c t. Applied to columns x, y: x ← c x − s y, y ← s x + c y, which
/// turns α, β into α − t γ, β + t γ. Two-sided (eigenvalues) and one-sided (singular values)
/// Jacobi share it.
#[inline]
pub(crate) fn jacobi_rotation<T: Scalar>(alpha: T, beta: T, gamma: T) -> (T, T, T) {
    let zeta = (beta - alpha) / (gamma + gamma);
    let t = zeta.signum() / (zeta.abs() + (zeta * zeta + T::one()).sqrt());
    let t = if zeta == T::zero() { T::one() } else { t };
    let c = T::one() / (t * t + T::one()).sqrt();
    (c, t * c, t)
}

/// Eigenvalues (ascending) of a symmetric m×m matrix by Householder reduction to tridiagonal
/// form and the implicit QL algorithm with Wilkinson shifts: about 10 m³/3 operations, against
/// the ~6 sweeps of m²/2 rotations of Jacobi.
fn tridiagonal_ql_eigenvalues<T: Scalar, const M: usize>(m: &SMatrix<T, M, M>) -> SVector<T, M> {
    let mut a = *m;
    let two: T = lit(2.0);
    // Householder: zero column k below the subdiagonal, A ← H A H on the trailing block.
    for k in 0..M.saturating_sub(2) {
        let mut norm2 = T::zero();
        for i in k + 1..M {
            norm2 += a[(i, k)] * a[(i, k)];
        }
        if norm2 == T::zero() {
            continue;
        }
        let x0 = a[(k + 1, k)];
        let alpha = if x0 >= T::zero() {
            -norm2.sqrt()
        } else {
            norm2.sqrt()
        };
        let mut v = SVector::<T, M>::zeros();
        for i in k + 1..M {
            v[i] = a[(i, k)];
        }
        v[k + 1] -= alpha;
        let vn2 = v.norm_squared();
        if vn2 == T::zero() {
            continue;
        }
        // p = A v / (vᵀv/2), w = p − (vᵀp / vᵀv) v; A ← A − v wᵀ − w vᵀ.
        let beta = two / vn2;
        let p = SVector::<T, M>::from_fn(|i, _| {
            let mut s = T::zero();
            for j in k + 1..M {
                s += a[(i, j)] * v[j];
            }
            s * beta
        });
        let kf = v.dot(&p) * beta / two;
        let w = p - v * kf;
        for i in k..M {
            for j in k..M {
                a[(i, j)] -= v[i] * w[j] + w[i] * v[j];
            }
        }
    }
    let mut d = SVector::<T, M>::from_fn(|i, _| a[(i, i)]);
    let mut e = SVector::<T, M>::from_fn(|i, _| if i + 1 < M { a[(i + 1, i)] } else { T::zero() });
    let eps: T = lit(f64::EPSILON);
    for l in 0..M {
        for _iter in 0..64 {
            let mut mm = l;
            while mm + 1 < M {
                let dd = d[mm].abs() + d[mm + 1].abs();
                if e[mm].abs() <= eps * dd {
                    break;
                }
                mm += 1;
            }
            if mm == l {
                break;
            }
            let mut g = (d[l + 1] - d[l]) / (two * e[l]);
            let mut r = (g * g + T::one()).sqrt();
            let sr = if g >= T::zero() { r } else { -r };
            g = d[mm] - d[l] + e[l] / (g + sr);
            let (mut s, mut c, mut p) = (T::one(), T::one(), T::zero());
            let mut deflated = false;
            for i in (l..mm).rev() {
                let f = s * e[i];
                let b = c * e[i];
                r = (f * f + g * g).sqrt();
                e[i + 1] = r;
                if r == T::zero() {
                    d[i + 1] -= p;
                    e[mm] = T::zero();
                    deflated = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + two * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[mm] = T::zero();
        }
    }
    sort_ascending(&mut d, |_, _| {});
    d
}

/// A unit vector orthogonal to the `k` = m − 1 vectors `rows` (the normal of the hyperplane
/// they span), by Gaussian elimination with complete pivoting; zero when they are dependent
/// (a pivot below 1e-12 of the largest entry).
pub fn null_vector<T: Scalar, const M: usize>(rows: &[SVector<T, M>]) -> SVector<T, M> {
    let k = rows.len();
    let mut u = [[T::zero(); 6]; 6];
    for (r, row) in rows.iter().enumerate() {
        for c in 0..M {
            u[r][c] = row[c];
        }
    }
    let mut perm: [usize; 6] = std::array::from_fn(|i| i);
    let mut scale = T::zero();
    for row in u.iter().take(k) {
        for x in row.iter().take(M) {
            if x.abs() > scale {
                scale = x.abs();
            }
        }
    }
    let tol = scale * lit::<T>(1e-12);
    for r in 0..k {
        // Complete pivoting: the largest entry of the remaining block.
        let (mut pr, mut pc, mut best) = (r, r, T::zero());
        for (i, row) in u.iter().enumerate().take(k).skip(r) {
            for (j, &pj) in perm.iter().enumerate().take(M).skip(r) {
                if row[pj].abs() > best {
                    best = row[pj].abs();
                    pr = i;
                    pc = j;
                }
            }
        }
        if best <= tol || best == T::zero() {
            return SVector::zeros();
        }
        u.swap(r, pr);
        perm.swap(r, pc);
        let pivot = u[r][perm[r]];
        let top = u[r];
        for row in u.iter_mut().take(k).skip(r + 1) {
            let f = row[perm[r]] / pivot;
            for &c in perm.iter().take(M).skip(r) {
                row[c] -= f * top[c];
            }
        }
    }
    // The free column is perm[k]; back substitution for the pivot columns.
    let mut x = SVector::<T, M>::zeros();
    x[perm[k]] = T::one();
    for r in (0..k).rev() {
        let mut s = T::zero();
        for &c in perm.iter().take(M).skip(r + 1) {
            s += u[r][c] * x[c];
        }
        x[perm[r]] = -s / u[r][perm[r]];
    }
    let n = x.norm();
    x / n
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

/// Whether the symmetric positive semi-definite matrix G (e.g. W J Jᵀ W) certainly has
/// λ_min/λ_max ≥ `ratio2`, by the bound λ_min/λ_max ≥ 1/(tr G · tr G⁻¹) (from λ_max ≤ tr G and
/// 1/λ_min ≤ tr G⁻¹), which is tight to a factor m², with a factor 2 of margin for rounding.
/// `false` means "not certain", not "ill-conditioned": then compute the eigenvalues.
pub fn certainly_well_conditioned<T: Scalar, const M: usize>(
    g: &SMatrix<T, M, M>,
    ratio2: T,
) -> bool {
    let tr = g.trace();
    if !(tr > T::zero() && tr.is_finite()) {
        return false;
    }
    if M == 3 {
        // tr G⁻¹ = g₀₀ tr adj(G) / (g₀₀ det G): the test needs no division.
        let (c, g00_det) = adjugate3(g);
        let g00 = g[(0, 0)];
        return g00 > T::zero()
            && c[2][2] > T::zero()
            && g00_det > T::zero()
            && g00_det.is_finite()
            && (ratio2 + ratio2) * tr * g00 * (c[0][0] + c[1][1] + c[2][2]) <= g00_det;
    }
    // tr G⁻¹ = Σ_k (1/d_k) Σ_j X_kj² for G⁻¹ = Xᵀ D⁻¹ X.
    let (mut x, mut dinv) = ([[T::zero(); M]; M], [T::zero(); M]);
    if !ldl_inverse_factor(g, &mut x, &mut dinv) {
        return false;
    }
    let mut tr_inv = T::zero();
    for k in 0..M {
        let row = x[k][..k].iter().fold(T::one(), |r, &v| r + v * v);
        tr_inv += row * dinv[k];
    }
    tr_inv.is_finite() && (ratio2 + ratio2) * tr * tr_inv <= T::one()
}

/// The inverse of a symmetric positive-definite m×m matrix, `None` when it is not positive
/// definite (a pivot ≤ 0) or not finite: m = 3 by its adjugate over the determinant (one
/// division; Sylvester's leading minors as the test; the determinant as in `adjugate3`),
/// other m by LDLᵀ (no square roots). The error is O(ε κ) in both, like a Cholesky inverse's.
pub fn spd_inverse<T: Scalar, const M: usize>(a: &SMatrix<T, M, M>) -> Option<SMatrix<T, M, M>> {
    let mut inv = SMatrix::<T, M, M>::zeros();
    spd_inverse_into(a, &mut inv).then_some(inv)
}

/// [`spd_inverse`] into `inv`, `false` (with `inv` unspecified) when A is not positive definite
/// or the inverse is not finite.
pub fn spd_inverse_into<T: Scalar, const M: usize>(
    a: &SMatrix<T, M, M>,
    inv: &mut SMatrix<T, M, M>,
) -> bool {
    if M == 3 {
        let (c, a00_det) = adjugate3(a);
        if !(a[(0, 0)] > T::zero() && c[2][2] > T::zero() && a00_det > T::zero()) {
            return false;
        }
        let r = a[(0, 0)] / a00_det;
        for j in 0..M {
            for i in 0..M {
                inv[(i, j)] = c[i][j] * r;
            }
        }
    } else if !spd_inverse_ldl(a, inv) {
        return false;
    }
    // For a positive-definite result |A⁻¹_ij| ≤ √(A⁻¹_ii A⁻¹_jj): finite diagonals suffice.
    (0..M).all(|k| inv[(k, k)].is_finite())
}

/// The adjugate (cofactor matrix) of the symmetric 3×3 matrix in the top-left corner of `a`
/// (M = 3) and a₀₀ det A, which is positive iff A is positive definite once a₀₀ > 0 and
/// c₂₂ > 0 (Sylvester). The determinant is taken from the Desnanot–Jacobi identity
/// a₀₀ det A = c₁₁c₂₂ − c₁₂², whose rounding error is that of the last LDLᵀ pivot
/// (O(ε a₂₂) relative to d₂, as c₂₂ = d₀d₁ and a₀₀ det A = d₀²d₁d₂): the cofactor expansion
/// Σ a₀ⱼc₀ⱼ cancels down to O(ε λ_max³) and loses every digit when two eigenvalues are small.
#[inline(always)]
fn adjugate3<T: Scalar, const M: usize>(a: &SMatrix<T, M, M>) -> ([[T; 3]; 3], T) {
    let m = |r: usize, c: usize| a[(r, c)];
    let c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(1, 2);
    let c01 = m(0, 2) * m(1, 2) - m(0, 1) * m(2, 2);
    let c02 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
    let c11 = m(0, 0) * m(2, 2) - m(0, 2) * m(0, 2);
    let c12 = m(0, 1) * m(0, 2) - m(0, 0) * m(1, 2);
    let c22 = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1);
    let a00_det = c11 * c22 - c12 * c12;
    ([[c00, c01, c02], [c01, c11, c12], [c02, c12, c22]], a00_det)
}

/// The orthogonal projector v vᵀ onto the eigenvector of the symmetric m×m `s` (m ≤ 3) at its
/// simple eigenvalue `lambda`: adj(s − λI) / tr adj(s − λI) (the adjugate of `adjugate3` for
/// m = 3). A simple eigenvalue λ has dλ = tr(P dS) for a symmetric change dS. Zero when λ is not
/// resolved as simple (tr adj ≤ 1e-12 ‖s‖ᵐ⁻¹), and for m > 3.
pub fn eigenprojector<const M: usize>(s: &SMatrix<f64, M, M>, lambda: f64) -> SMatrix<f64, M, M> {
    let d = s - SMatrix::<f64, M, M>::identity() * lambda;
    let mut adj = SMatrix::<f64, M, M>::zeros();
    match M {
        1 => adj[(0, 0)] = 1.0,
        2 => {
            adj[(0, 0)] = d[(1, 1)];
            adj[(1, 1)] = d[(0, 0)];
            adj[(0, 1)] = -d[(0, 1)];
            adj[(1, 0)] = -d[(1, 0)];
        }
        3 => {
            let (c, _) = adjugate3(&d);
            for (i, row) in c.iter().enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    adj[(i, j)] = x;
                }
            }
        }
        _ => return SMatrix::zeros(),
    }
    let t = adj.trace();
    let scale = s.norm().max(f64::MIN_POSITIVE);
    if t.abs() > 1e-12 * scale.powi(M as i32 - 1) {
        adj / t
    } else {
        SMatrix::zeros()
    }
}

/// A⁻¹ = Xᵀ D⁻¹ X (X = L⁻¹) for A = L D Lᵀ, on plain arrays with loops of constant trip count
/// (the triangular bounds are tests on the indices, so the compiler unrolls every loop and
/// folds the tests away), into `inv`. `false` when a pivot is not > 0 and finite.
#[inline(always)]
fn spd_inverse_ldl<T: Scalar, const M: usize>(
    a: &SMatrix<T, M, M>,
    inv: &mut SMatrix<T, M, M>,
) -> bool {
    let (mut x, mut dinv) = ([[T::zero(); M]; M], [T::zero(); M]);
    if !ldl_inverse_factor(a, &mut x, &mut dinv) {
        return false;
    }
    // y[k][j] = X_kj / d_k, then A⁻¹_ij = Σ_{k ≥ max(i,j)} X_ki y_kj.
    let mut y = [[T::zero(); M]; M];
    for k in 0..M {
        for j in 0..M {
            if j < k {
                y[k][j] = x[k][j] * dinv[k];
            } else if j == k {
                y[k][j] = dinv[k];
            }
        }
    }
    for j in 0..M {
        for i in 0..M {
            if i >= j {
                let mut s = y[i][j];
                for k in 0..M {
                    if k > i {
                        s += x[k][i] * y[k][j];
                    }
                }
                inv[(i, j)] = s;
                inv[(j, i)] = s;
            }
        }
    }
    true
}

/// The columns of A = L D Lᵀ one pivot after the other: `l` (L below the diagonal), `w`
/// (L_ik d_k) and 1/D; `None` when a pivot is not > 0 and finite.
///
/// The m×m factorization of this crate's inverses and certificates, apart from the workspace's
/// general Cholesky (`artisan_dynamics::cholesky_factor`, run-time size, column-major slices,
/// a square root per pivot) because it is on the hot path of Λ: measured, the 6×6 SPD inverse
/// takes 47–49 ns through this LDLᵀ against 103–122 ns through the same Cholesky loops with
/// A⁻¹ = L⁻ᵀL⁻¹ (min of 15 rounds of 2·10⁶ calls, release profile, this project's 2-core VM).
#[inline(always)]
fn ldl_columns<T: Scalar, const M: usize>(
    a: &SMatrix<T, M, M>,
    l: &mut [[T; M]; M],
    w: &mut [[T; M]; M],
    dinv: &mut [T; M],
) -> Option<()> {
    for j in 0..M {
        let mut d = a[(j, j)];
        for k in 0..M {
            if k < j {
                d -= l[j][k] * w[j][k];
            }
        }
        if !(d > T::zero() && d.is_finite()) {
            return None;
        }
        let r = T::one() / d;
        dinv[j] = r;
        for i in 0..M {
            if i > j {
                let mut s = a[(i, j)];
                for k in 0..M {
                    if k < j {
                        s -= l[i][k] * w[j][k];
                    }
                }
                w[i][j] = s;
                l[i][j] = s * r;
            }
        }
    }
    Some(())
}

/// X = L⁻¹ (unit lower triangular, `x[i][j]` for j < i) and 1/D for the factorization
/// A = L D Lᵀ of a symmetric positive-definite matrix, so that A⁻¹ = Xᵀ D⁻¹ X; `false` when a
/// pivot is not > 0 and finite (Sylvester: A is then not positive definite). Loops of constant
/// trip count, as in [`spd_inverse_ldl`].
#[inline(always)]
fn ldl_inverse_factor<T: Scalar, const M: usize>(
    a: &SMatrix<T, M, M>,
    x: &mut [[T; M]; M],
    dinv: &mut [T; M],
) -> bool {
    // l[i][k] = L_ik and w[i][k] = L_ik d_k for k < i (row-major, lower triangle).
    let mut l = [[T::zero(); M]; M];
    let mut w = [[T::zero(); M]; M];
    if ldl_columns(a, &mut l, &mut w, dinv).is_none() {
        return false;
    }
    for j in 0..M {
        for i in 0..M {
            if i > j {
                let mut s = -l[i][j];
                for k in 0..M {
                    if k > j && k < i {
                        s -= l[i][k] * x[k][j];
                    }
                }
                x[i][j] = s;
            }
        }
    }
    true
}
