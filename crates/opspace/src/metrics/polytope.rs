//! The minimum available acceleration a_min at rest and a_min_v at maximum velocity (SPEC §3),
//! from the zonotope of accelerations the torque bounds allow.

use super::singular::singular_values;
use super::{w_row, Metrics};
use crate::linalg::null_vector;
use artisan_dynamics::{lit, Model, Scalar};
use nalgebra::{Const, Dyn, OMatrix, SVector};

/// a_min and a_min_v (SPEC §3): the radius of the largest ball about ẍ = 0 inside the zonotope
/// {c + Σ t_i e_i : |t_i| ≤ 1}, min over facet normals u of Σ|uᵀe_i| − |uᵀc|. The facet normals
/// are the unit normals of every set of m−1 independent directions W E[:, i]. The centre at zero
/// velocity is −W E ḡ = −W E g (the identity E Jᵀ J̄ᵀ = E makes both gravity bounds agree).
///
/// Reads `out.et`, `out.g`, the torque bounds and, for `velocity_case`, the centres and the
/// P_jk of [`velocity_bounds`](super::velocity::velocity_bounds) (scratch); writes the
/// scratch `dirs` and `normals`, `out.a_min` (`static_case`), `out.a_min_v`
/// (`velocity_case`), the flags `cannot_hold` and `cannot_hold_at_speed`, and
/// `computed.polytope`, `computed.polytope_velocity`.
pub(super) fn polytope<T: Scalar, const M: usize>(
    model: &Model<T>,
    out: &mut Metrics<T, M>,
    length: T,
    static_case: bool,
    velocity_case: bool,
    speed_fraction: T,
) {
    let n = model.nq();
    // Directions d_i = W E[:, i] (rows of Eᵀ, W-scaled).
    let rows = out.rows;
    for i in 0..n {
        out.scratch.dirs[i] =
            SVector::<T, M>::from_fn(|a, _| out.et[(i, a)] * w_row(rows[a], length));
    }
    out.scratch.normals.clear();
    if out.exact_facets {
        facet_normals(&out.scratch.dirs[..n], &mut out.scratch.normals);
    }
    let exact_facets = out.exact_facets;
    let exact_signs = out.exact_signs;
    let w = SVector::<T, M>::from_fn(|a, _| w_row(rows[a], length));
    let peak = |i: usize| model.joints()[i].actuator.peak_torque;
    let at_speed = |i: usize| {
        let a = &model.joints()[i].actuator;
        a.torque_at_speed(speed_fraction * a.max_speed)
    };
    if static_case {
        let mut c = SVector::<T, M>::zeros();
        for i in 0..n {
            c += out.scratch.dirs[i] * out.g[i];
        }
        out.a_min = if exact_facets {
            let support = |u: &SVector<T, M>| support(&out.scratch.dirs[..n], u, &peak);
            min_over(
                out.scratch
                    .normals
                    .iter()
                    .map(|u| support(u) - u.dot(&c).abs()),
            )
        } else {
            ball_radius(&out.scratch.dirs[..n], &mut out.scratch.nm, &peak) - c.norm()
        };
        out.flags.cannot_hold = out.a_min <= T::zero();
    }
    if velocity_case {
        let count = if exact_signs { 1usize << (n - 1) } else { 0 };
        let centres = &out.scratch.centres_v[..count];
        // Without the sign vectors, the centres are c̄ + Σ_{j<k} ±P_jk (W-scaled).
        let c_bar = out.scratch.centres_v[0].component_mul(&w);
        let pairs = &out.scratch.z_pairs;
        // Σ |uᵀP_jk| per normal costs normals × pairs; past 2²² the u-independent Σ ‖P_jk‖
        // (larger, still conservative) bounds it instead.
        let per_normal = out.scratch.normals.len().saturating_mul(pairs.len()) <= 1 << 22;
        let pair_norms = if exact_signs || per_normal {
            T::zero()
        } else {
            pairs
                .iter()
                .fold(T::zero(), |m, p| m + p.component_mul(&w).norm())
        };
        out.a_min_v = if exact_facets {
            let worst = |u: &SVector<T, M>| {
                if exact_signs {
                    centres.iter().fold(T::zero(), |m, c| {
                        let v = u.dot(&c.component_mul(&w)).abs();
                        if v > m {
                            v
                        } else {
                            m
                        }
                    })
                } else if per_normal {
                    pairs.iter().fold(u.dot(&c_bar).abs(), |m, p| {
                        m + u.dot(&p.component_mul(&w)).abs()
                    })
                } else {
                    u.dot(&c_bar).abs() + pair_norms
                }
            };
            let support = |u: &SVector<T, M>| support(&out.scratch.dirs[..n], u, &at_speed);
            min_over(out.scratch.normals.iter().map(|u| support(u) - worst(u)))
        } else {
            let farthest = if exact_signs {
                centres.iter().fold(T::zero(), |m, c| {
                    let v = c.component_mul(&w).norm();
                    if v > m {
                        v
                    } else {
                        m
                    }
                })
            } else {
                pairs
                    .iter()
                    .fold(c_bar.norm(), |m, p| m + p.component_mul(&w).norm())
            };
            ball_radius(&out.scratch.dirs[..n], &mut out.scratch.nm, &at_speed) - farthest
        };
        out.flags.cannot_hold_at_speed = out.a_min_v <= T::zero();
    }
    out.computed.polytope = static_case;
    out.computed.polytope_velocity = velocity_case;
}

/// Σ_i |uᵀ d_i τ_i|: the zonotope's support in direction u.
fn support<T: Scalar, const M: usize>(
    dirs: &[SVector<T, M>],
    u: &SVector<T, M>,
    torque: &impl Fn(usize) -> T,
) -> T {
    dirs.iter()
        .enumerate()
        .fold(T::zero(), |acc, (i, d)| acc + (u.dot(d) * torque(i)).abs())
}

/// The smallest value, 0 for none.
fn min_over<T: Scalar>(values: impl Iterator<Item = T>) -> T {
    values
        .fold(None, |best: Option<T>, v| match best {
            Some(b) if b <= v => Some(b),
            _ => Some(v),
        })
        .unwrap_or(T::zero())
}

/// σ_min of the m×n matrix with columns d_i τ_i: the radius of the ball about the centre
/// inside its image of the unit ball, hence inside the zonotope (‖t‖₂ ≤ 1 ⊂ ‖t‖_∞ ≤ 1).
fn ball_radius<T: Scalar, const M: usize>(
    dirs: &[SVector<T, M>],
    scratch: &mut OMatrix<T, Dyn, Const<M>>,
    torque: &impl Fn(usize) -> T,
) -> T {
    for (i, d) in dirs.iter().enumerate() {
        for a in 0..M {
            scratch[(i, a)] = d[a] * torque(i);
        }
    }
    singular_values(scratch)[0]
}

/// The unit normals of every set of m−1 independent directions (the zonotope's facets).
fn facet_normals<T: Scalar, const M: usize>(
    dirs: &[SVector<T, M>],
    normals: &mut Vec<SVector<T, M>>,
) {
    let n = dirs.len();
    let dir = |i: usize| dirs[i];
    let k = M - 1;
    let mut idx = [0usize; 6];
    for (j, slot) in idx.iter_mut().enumerate().take(k) {
        *slot = j;
    }
    let tiny: T = lit(1e-12);
    loop {
        // Generalized cross product of the k directions: u_j = (−1)^j det(D without column j)
        // (for m = 3 the cross product, for m = 2 the perpendicular).
        let mut u = SVector::<T, M>::zeros();
        let mut scale = T::one();
        for &i in &idx[..k] {
            scale *= dir(i).norm();
        }
        if M == 3 {
            let (d0, d1) = (dir(idx[0]), dir(idx[1]));
            u[0] = d0[1] * d1[2] - d0[2] * d1[1];
            u[1] = d0[2] * d1[0] - d0[0] * d1[2];
            u[2] = d0[0] * d1[1] - d0[1] * d1[0];
        } else if M == 2 {
            let d0 = dir(idx[0]);
            u[0] = d0[1];
            u[1] = -d0[0];
        } else if M == 1 {
            // A 1-D task: the zonotope is an interval, its "facet normal" the unit.
            u[0] = T::one();
        }
        if M > 3 {
            let mut sel = [SVector::<T, M>::zeros(); 6];
            for (r, &i) in idx[..k].iter().enumerate() {
                sel[r] = dir(i);
            }
            u = null_vector(&sel[..k]) * scale;
        }
        let un = u.norm();
        if un > tiny * scale && un > T::zero() {
            normals.push(u / un);
        }
        // Next combination of k indices out of n.
        let mut p = k;
        loop {
            if p == 0 {
                break;
            }
            p -= 1;
            if idx[p] < n - k + p {
                idx[p] += 1;
                for r in p + 1..k {
                    idx[r] = idx[r - 1] + 1;
                }
                p = usize::MAX;
                break;
            }
        }
        if p != usize::MAX {
            break;
        }
    }
}
