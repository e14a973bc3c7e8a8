//! The backtracking line search on the l1 merit function, with the second-order correction.

use super::context::Ctx;
use super::linalg::{dot, jac_times, l1, norm_inf};
use super::state::{Derivs, Point};
use crate::problem::FusedProblem;
use crate::qp::{QpData, QpOutcome, QpSolver, QpStep};

/// A second-order-correction point is evaluated only when the correction
/// `d̃ − d` is no longer than the step `d` itself (∞-norm). Near a solution the
/// correction is `O(‖d‖²)`; a correction longer than the step means the
/// constraint linearization does not hold at the step's scale, and such a point
/// (HS007: violation 4.7e3 against 12 at the iterate) is never accepted.
const SOC_MAX_CORRECTION: f64 = 1.0;

/// How the line search ended.
pub(super) enum LineSearch {
    Accepted {
        point: Point,
        derivs: Derivs,
        alpha: f64,
    },
    Failed,
}

impl<P: FusedProblem + ?Sized> Ctx<'_, P> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn line_search(
        &mut self,
        pt: &Point,
        dv: &Derivs,
        st: &QpStep,
        qp: &mut QpSolver,
        hess: &[f64],
        mu_e: &[f64],
        mu_i: &[f64],
        dphi: f64,
        elastic: bool,
    ) -> LineSearch {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let s = self.settings.clone();
        let phi0 = pt.f + l1(&pt.ce, &pt.ci, mu_e, mu_i);
        let slack = 10.0 * f64::EPSILON * phi0.abs();
        let d = &st.d;
        let mut alpha = 1.0;
        let mut tried_soc = false;
        for _ in 0..s.max_line_search {
            let mut xt: Vec<f64> = (0..n).map(|j| pt.x[j] + alpha * d[j]).collect();
            self.project(&mut xt);
            let trial = match self.eval_point(&xt) {
                Ok(trial) => trial,
                Err(_) => {
                    alpha *= 0.25;
                    if alpha < s.min_step_length {
                        return LineSearch::Failed;
                    }
                    continue;
                }
            };
            let phit = trial.f + l1(&trial.ce, &trial.ci, mu_e, mu_i);
            if phit <= phi0 + s.armijo * alpha * dphi + slack {
                match self.eval_derivs(&trial.x) {
                    Ok(derivs) => {
                        return LineSearch::Accepted {
                            point: trial,
                            derivs,
                            alpha,
                        }
                    }
                    Err(_) => {
                        // Derivatives failed: reject the point like a failed value.
                        alpha *= 0.25;
                        if alpha < s.min_step_length {
                            return LineSearch::Failed;
                        }
                        continue;
                    }
                }
            }
            // Second-order correction (when the full step lowered f but raised
            // the violation): re-solve the QP with the constraint values of the
            // trial point, c(x+d) + J (d̃ − d).
            let ones_e = vec![1.0; me];
            let ones_i = vec![1.0; mi];
            let theta_x = l1(&pt.ce, &pt.ci, &ones_e, &ones_i);
            let theta_t = l1(&trial.ce, &trial.ci, &ones_e, &ones_i);
            if alpha == 1.0
                && !tried_soc
                && !elastic
                && s.second_order_correction
                && theta_t > theta_x.max(1e-12)
                && trial.f <= pt.f + s.armijo * dot(&dv.g, d).min(0.0)
            {
                tried_soc = true;
                let lin_e = jac_times(&dv.je, d, me, n);
                let lin_i = jac_times(&dv.ji, d, mi, n);
                let ce2: Vec<f64> = (0..me).map(|i| trial.ce[i] - lin_e[i]).collect();
                let ci2: Vec<f64> = (0..mi).map(|i| trial.ci[i] - lin_i[i]).collect();
                let dl: Vec<f64> = (0..n).map(|j| self.lower[j] - pt.x[j]).collect();
                let du: Vec<f64> = (0..n).map(|j| self.upper[j] - pt.x[j]).collect();
                let data = QpData {
                    hess,
                    g: &dv.g,
                    ce: &ce2,
                    je: &dv.je,
                    ci: &ci2,
                    ji: &dv.ji,
                    dl: &dl,
                    du: &du,
                };
                let soc = match qp.solve(&data, 0.0) {
                    QpOutcome::Solved(soc) => {
                        let corr: Vec<f64> = (0..n).map(|j| soc.d[j] - d[j]).collect();
                        (norm_inf(&corr) <= SOC_MAX_CORRECTION * norm_inf(d)).then_some(soc)
                    }
                    _ => None,
                };
                if let Some(soc) = soc {
                    let mut xs: Vec<f64> = (0..n).map(|j| pt.x[j] + soc.d[j]).collect();
                    self.project(&mut xs);
                    if let Ok(ts) = self.eval_point(&xs) {
                        let phis = ts.f + l1(&ts.ce, &ts.ci, mu_e, mu_i);
                        if phis <= phi0 + s.armijo * dphi + slack {
                            if let Ok(derivs) = self.eval_derivs(&ts.x) {
                                return LineSearch::Accepted {
                                    point: ts,
                                    derivs,
                                    alpha: 1.0,
                                };
                            }
                        }
                    }
                }
            }
            // Backtrack with safeguarded quadratic interpolation.
            let curv = phit - phi0 - dphi * alpha;
            let mut next = if curv > 0.0 {
                -dphi * alpha * alpha / (2.0 * curv)
            } else {
                0.5 * alpha
            };
            next = next.clamp(0.1 * alpha, 0.5 * alpha);
            alpha = next;
            if alpha < s.min_step_length {
                return LineSearch::Failed;
            }
        }
        LineSearch::Failed
    }
}
