//! The steps taken when the QP as given does not answer: constraint rows scaled to unit norm,
//! the elastic QP, its Cauchy step, and steepest descent on the violation.

use super::linalg::{add_jt_lambda, dot, identity, jac_times, norm_inf};
use super::state::{Derivs, Point};
use crate::qp::{QpData, QpOutcome, QpSolver, QpStep};

/// Constraint rows scaled to unit gradient norm: `r_i = 1 / ‖∇c_i‖∞`
/// (1 for a zero row), `(r_i c_i, r_i ∇c_i)`.
pub(super) struct RowScaled {
    pub(super) re: Vec<f64>,
    pub(super) ri: Vec<f64>,
    pub(super) ce: Vec<f64>,
    pub(super) ci: Vec<f64>,
    pub(super) je: Vec<f64>,
    pub(super) ji: Vec<f64>,
}

impl RowScaled {
    pub(super) fn new(pt: &Point, dv: &Derivs, n: usize) -> Self {
        let factors = |jac: &[f64], m: usize| -> Vec<f64> {
            (0..m)
                .map(|i| {
                    let r = norm_inf(&jac[i * n..(i + 1) * n]);
                    if r > 0.0 {
                        1.0 / r
                    } else {
                        1.0
                    }
                })
                .collect()
        };
        let scale_rows = |jac: &[f64], r: &[f64]| -> Vec<f64> {
            let mut j = jac.to_vec();
            for (i, ri) in r.iter().enumerate() {
                j[i * n..(i + 1) * n].iter_mut().for_each(|v| *v *= ri);
            }
            j
        };
        let re = factors(&dv.je, pt.ce.len());
        let ri = factors(&dv.ji, pt.ci.len());
        Self {
            ce: pt.ce.iter().zip(&re).map(|(c, r)| c * r).collect(),
            ci: pt.ci.iter().zip(&ri).map(|(c, r)| c * r).collect(),
            je: scale_rows(&dv.je, &re),
            ji: scale_rows(&dv.ji, &ri),
            re,
            ri,
        }
    }

    /// Multipliers of the scaled rows to those of the problem's rows (`λ_i r_i`).
    pub(super) fn unscale(&self, st: &mut QpStep) {
        st.lam_e.iter_mut().zip(&self.re).for_each(|(l, r)| *l *= r);
        st.lam_i.iter_mut().zip(&self.ri).for_each(|(l, r)| *l *= r);
    }
}

/// Elastic-QP model `gᵀd + ½ dᵀBd + ρ θ(c + J d)` (`θ` the l1 violation).
fn elastic_model(hess: &[f64], pt: &Point, dv: &Derivs, d: &[f64], rho: f64) -> f64 {
    let n = d.len();
    let theta_lin = linearized_violation(pt, dv, d);
    let bd: f64 = (0..n)
        .map(|i| d[i] * dot(&hess[i * n..(i + 1) * n], d))
        .sum();
    dot(&dv.g, d) + 0.5 * bd + rho * theta_lin
}

/// An elastic-QP step at `pt`, by the first of these that works:
/// the elastic QP as given; with every constraint row `(c_i, ∇c_i)` scaled to
/// `‖∇c_i‖∞ = 1`; the same with `B = I`; an inexact Clarabel result of any of
/// these that lowers the elastic model below its value `ρθ` at `d = 0`;
/// the Cauchy step of the elastic model ([`cauchy_step`], flagged `true`).
/// Multipliers of inexact results are clipped to `[−ρ, ρ]` (`[0, ρ]`), their
/// range at an elastic-QP solution.
#[allow(clippy::too_many_arguments)]
pub(super) fn elastic_step(
    el: &mut QpSolver,
    hess: &[f64],
    pt: &Point,
    dv: &Derivs,
    rows: &RowScaled,
    dl: &[f64],
    du: &[f64],
    rho: f64,
    theta: f64,
) -> (QpStep, bool) {
    let eye = identity(dl.len());
    let model0 = rho * theta;
    let mut inexact: Option<QpStep> = None;
    for (h, scaled) in [(hess, false), (hess, true), (&eye[..], true)] {
        let data = if scaled {
            QpData {
                hess: h,
                g: &dv.g,
                ce: &rows.ce,
                je: &rows.je,
                ci: &rows.ci,
                ji: &rows.ji,
                dl,
                du,
            }
        } else {
            QpData {
                hess: h,
                g: &dv.g,
                ce: &pt.ce,
                je: &dv.je,
                ci: &pt.ci,
                ji: &dv.ji,
                dl,
                du,
            }
        };
        let (mut st, exact) = match el.solve(&data, rho) {
            QpOutcome::Solved(st) => (st, true),
            QpOutcome::Inexact(st) => (st, false),
            _ => continue,
        };
        if !exact {
            if inexact.is_some() || elastic_model(hess, pt, dv, &st.d, rho) >= model0 {
                continue;
            }
            st.lam_e.iter_mut().for_each(|l| *l = l.clamp(-rho, rho));
            st.lam_i.iter_mut().for_each(|l| *l = l.clamp(0.0, rho));
        }
        if scaled {
            rows.unscale(&mut st);
        }
        if exact {
            return (st, false);
        }
        inexact = Some(st);
    }
    match inexact {
        Some(st) => (st, false),
        None => (cauchy_step(hess, pt, dv, dl, du, rho), true),
    }
}

/// `θ(c + J d) = Σ |c_E,i + ∇c_E,iᵀd| + Σ max(c_I,j + ∇c_I,jᵀd, 0)`.
pub(super) fn linearized_violation(pt: &Point, dv: &Derivs, d: &[f64]) -> f64 {
    let n = d.len();
    let lin_e = jac_times(&dv.je, d, pt.ce.len(), n);
    let lin_i = jac_times(&dv.ji, d, pt.ci.len(), n);
    pt.ce
        .iter()
        .zip(&lin_e)
        .map(|(c, l)| (c + l).abs())
        .sum::<f64>()
        + pt.ci
            .iter()
            .zip(&lin_i)
            .map(|(c, l)| (c + l).max(0.0))
            .sum::<f64>()
}

/// Cauchy step of the elastic model `m(d) = gᵀd + ½ dᵀBd + ρ θ(c + J d)`:
/// `d = t* p` along the steepest-descent direction `p = −(g + ρ ∇θ)` with the
/// components that point out of the bounds at a bound set to 0, where `t*`
/// minimizes the convex piecewise quadratic `m(t p)` over `0 ≤ t ≤ t_max`
/// (`t_max` keeps `x + t p` within the bounds); zero multipliers.
pub(super) fn cauchy_step(
    hess: &[f64],
    pt: &Point,
    dv: &Derivs,
    dl: &[f64],
    du: &[f64],
    rho: f64,
) -> QpStep {
    let n = dl.len();
    let (me, mi) = (pt.ce.len(), pt.ci.len());
    let sign_e: Vec<f64> = pt
        .ce
        .iter()
        .map(|c| c.signum() * f64::from(*c != 0.0))
        .collect();
    let act_i: Vec<f64> = pt.ci.iter().map(|c| f64::from(*c > 0.0)).collect();
    let mut p: Vec<f64> = dv.g.iter().map(|g| -g).collect();
    let mut grad_theta = vec![0.0; n];
    add_jt_lambda(&dv.je, &sign_e, n, &mut grad_theta);
    add_jt_lambda(&dv.ji, &act_i, n, &mut grad_theta);
    let mut t_max = f64::INFINITY;
    for j in 0..n {
        p[j] -= rho * grad_theta[j];
        if (p[j] > 0.0 && du[j] <= 0.0) || (p[j] < 0.0 && dl[j] >= 0.0) {
            p[j] = 0.0;
        } else if p[j] > 0.0 {
            t_max = t_max.min(du[j] / p[j]);
        } else if p[j] < 0.0 {
            t_max = t_max.min(dl[j] / p[j]);
        }
    }
    // m(t p) = a t + ½ b t² + ρ Σ |c_i + t q_i| (+ ρ Σ max(c_j + t q_j, 0)).
    let a = dot(&dv.g, &p);
    let b: f64 = (0..n)
        .map(|i| p[i] * dot(&hess[i * n..(i + 1) * n], &p))
        .sum();
    let qe = jac_times(&dv.je, &p, me, n);
    let qi = jac_times(&dv.ji, &p, mi, n);
    let slope = |t: f64| -> f64 {
        // Right derivative of m(t p).
        let mut s = a + b * t;
        for (c, q) in pt.ce.iter().zip(&qe) {
            let v = c + t * q;
            s += rho
                * if v > 0.0 || (v == 0.0 && *q > 0.0) {
                    *q
                } else {
                    -q
                };
        }
        for (c, q) in pt.ci.iter().zip(&qi) {
            let v = c + t * q;
            if v > 0.0 || (v == 0.0 && *q > 0.0) {
                s += rho * q;
            }
        }
        s
    };
    let mut breaks: Vec<f64> = pt
        .ce
        .iter()
        .zip(&qe)
        .chain(pt.ci.iter().zip(&qi))
        .filter(|(_, q)| **q != 0.0)
        .map(|(c, q)| -c / q)
        .filter(|t| *t > 0.0 && *t < t_max)
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.push(t_max);
    let mut t0 = 0.0;
    let mut t = 0.0;
    for &t1 in &breaks {
        let s0 = slope(t0);
        if s0 >= 0.0 {
            t = t0;
            break;
        }
        // On (t0, t1) the slope is s0 + b (t − t0).
        let stationary = if b > 0.0 { t0 - s0 / b } else { f64::INFINITY };
        if stationary <= t1 {
            t = stationary;
            break;
        }
        t = t1;
        t0 = t1;
    }
    let t = if t.is_finite() { t } else { 0.0 };
    let d = (0..n)
        .map(|j| (t * p[j]).clamp(dl[j].min(0.0), du[j].max(0.0)))
        .collect();
    QpStep {
        d,
        lam_e: vec![0.0; me],
        lam_i: vec![0.0; mi],
        lam_l: vec![0.0; n],
        lam_u: vec![0.0; n],
    }
}

/// Steepest descent on the l1 violation `θ`: `d = −t ∇θ` with
/// `∇θ = Σ sign(c_E,i) ∇c_E,i + Σ_{c_I,j > 0} ∇c_I,j` and `t = θ / ‖∇θ‖²`
/// (the step at which the linear model of `θ` reaches 0), clipped to the
/// bounds; zero multipliers.
pub(super) fn violation_descent_step(
    pt: &Point,
    dv: &Derivs,
    dl: &[f64],
    du: &[f64],
    theta: f64,
) -> QpStep {
    let n = dl.len();
    let (me, mi) = (pt.ce.len(), pt.ci.len());
    let mut grad = vec![0.0; n];
    let sign_e: Vec<f64> = pt
        .ce
        .iter()
        .map(|c| c.signum() * f64::from(*c != 0.0))
        .collect();
    let act_i: Vec<f64> = pt.ci.iter().map(|c| f64::from(*c > 0.0)).collect();
    add_jt_lambda(&dv.je, &sign_e, n, &mut grad);
    add_jt_lambda(&dv.ji, &act_i, n, &mut grad);
    let gg = dot(&grad, &grad);
    let t = if gg > 0.0 { theta / gg } else { 0.0 };
    let d = (0..n)
        .map(|j| (-t * grad[j]).clamp(dl[j].min(0.0), du[j].max(0.0)))
        .collect();
    QpStep {
        d,
        lam_e: vec![0.0; me],
        lam_i: vec![0.0; mi],
        lam_l: vec![0.0; n],
        lam_u: vec![0.0; n],
    }
}
