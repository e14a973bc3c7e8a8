//! One major iteration of [`Solver`], in phases: the QP step, the convergence tests, the
//! penalty update, the line search (its failure handled apart), and the BFGS update with the
//! move to the accepted point.

use std::ops::ControlFlow;

use super::fallback::{elastic_step, linearized_violation, violation_descent_step, RowScaled};
use super::linalg::{add_jt_lambda, dot, identity, jac_times, l1, norm_inf};
use super::line_search::LineSearch;
use super::state::{Derivs, Point};
use super::Solver;
use crate::problem::FusedProblem;
use crate::qp::{QpData, QpOutcome, QpStep};
use crate::solution::{IterationRecord, SqpStatus};

/// When the line search fails at a feasible point whose stationarity and
/// complementarity are within this factor of the tolerances, or
/// [`SqpSettings::acceptable_iterations`](crate::SqpSettings::acceptable_iterations) iterates
/// in a row are, the status is [`SqpStatus::Acceptable`].
const ACCEPTABLE_FACTOR: f64 = 100.0;

/// The predicted-objective-change test ([`SqpSettings::tol_objective`]) also
/// requires stationarity within this factor of `tol_stationarity`: the
/// predicted change `≈ dᵀBd` understates `f − f*` when `B` is too large, and
/// with a factor of 100 HS113 stopped at an unscaled stationarity residual of
/// 2.2e-4.
const OBJECTIVE_TEST_STATIONARITY_FACTOR: f64 = 10.0;

impl<P: FusedProblem + ?Sized> Solver<'_, P> {
    /// The QP step at the current iterate: normal QP, else (inconsistent or
    /// failed) elastic QP. Returns the step, whether it is elastic, the
    /// predicted reduction of the l1 violation (elastic) and the violation `θ`.
    fn qp_step(&mut self, penalty_now: f64) -> (Option<QpStep>, bool, f64, f64) {
        let (n, me, mi) = (self.ctx.n, self.ctx.me, self.ctx.mi);
        let s = &self.ctx.settings;
        let it = &mut self.it;
        let pt = &it.point;
        let dv = &it.derivs;
        let dl: Vec<f64> = (0..n).map(|j| self.ctx.lower[j] - pt.x[j]).collect();
        let du: Vec<f64> = (0..n).map(|j| self.ctx.upper[j] - pt.x[j]).collect();
        let mut elastic = false;
        let mut step = None;
        // The QP as given; with unit-norm constraint rows (the same QP, solved
        // on better-conditioned data); with unit rows and `B = I`.
        let rows = RowScaled::new(pt, dv, n);
        for attempt in 0..3 {
            if attempt == 2 {
                it.hess = identity(n);
                it.first_update = true;
            }
            let (ce, je, ci, ji) = if attempt == 0 {
                (&pt.ce, &dv.je, &pt.ci, &dv.ji)
            } else {
                (&rows.ce, &rows.je, &rows.ci, &rows.ji)
            };
            let data = QpData {
                hess: &it.hess,
                g: &dv.g,
                ce,
                je,
                ci,
                ji,
                dl: &dl,
                du: &du,
            };
            match self.qp.solve(&data, 0.0) {
                QpOutcome::Solved(mut st) => {
                    if attempt > 0 {
                        rows.unscale(&mut st);
                    }
                    step = Some(st);
                    break;
                }
                QpOutcome::Infeasible => {
                    elastic = true;
                    break;
                }
                QpOutcome::Failed | QpOutcome::Inexact(_) => elastic = attempt == 2,
            }
        }
        let mut pred_infeas = f64::INFINITY;
        let ones_e = vec![1.0; me];
        let ones_i = vec![1.0; mi];
        let theta = l1(&pt.ce, &pt.ci, &ones_e, &ones_i);
        if elastic {
            let ctx = &self.ctx;
            let el = self.qp_el.get_or_insert_with(|| ctx.new_qp(true));
            it.rho = it.rho.max(10.0 * penalty_now).min(s.elastic_penalty_max);
            loop {
                let (st, fallback) =
                    elastic_step(el, &it.hess, pt, dv, &rows, &dl, &du, it.rho, theta);
                if fallback {
                    // Infeasible only where steepest descent on θ predicts no reduction.
                    let dv_step = violation_descent_step(pt, dv, &dl, &du, theta);
                    pred_infeas = theta - linearized_violation(pt, dv, &dv_step.d);
                    step = Some(st);
                    break;
                }
                pred_infeas = theta - linearized_violation(pt, dv, &st.d);
                step = Some(st);
                if pred_infeas > s.tol_infeasibility * theta.max(1.0)
                    || it.rho >= s.elastic_penalty_max
                {
                    break;
                }
                it.rho = (10.0 * it.rho).min(s.elastic_penalty_max);
            }
        }
        (step, elastic, pred_infeas, theta)
    }

    /// One major iteration (or the end of the run): the QP step, the convergence tests, the
    /// penalty update, the line search and, on an accepted point, the BFGS update and the move
    /// to it. A failed line search is retried once from `B = I`.
    pub(super) fn iterate(
        &mut self,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) {
        self.qp_failures_mark = self.qp.failures + self.qp_el.as_ref().map_or(0, |q| q.failures);
        let mut retried_identity = false;
        loop {
            let penalty_now = self
                .it
                .mu_e
                .iter()
                .chain(&self.it.mu_i)
                .fold(0.0, |m: f64, v| m.max(*v));

            let (step, elastic, pred_infeas, theta) = self.qp_step(penalty_now);
            let Some(st) = step else {
                self.finish(
                    SqpStatus::NumericalTrouble,
                    None,
                    f64::NAN,
                    penalty_now,
                    elastic,
                    None,
                    observer,
                );
                return;
            };

            let tests = self.convergence_tests(&st, elastic, pred_infeas, theta);
            let streak_done = {
                let n = self.ctx.settings.acceptable_iterations;
                n > 0 && tests.acceptable && self.it.acceptable_streak + 1 >= n
            };
            let end = tests.end.or(streak_done.then_some(SqpStatus::Acceptable));
            if let Some(status) = end {
                self.finish(
                    status,
                    Some(st),
                    tests.kkt,
                    penalty_now,
                    elastic,
                    None,
                    observer,
                );
                return;
            }

            let (dphi, penalty) = self.update_penalties(&st);

            let ls = if dphi < 0.0 {
                self.ctx.line_search(
                    &self.it.point,
                    &self.it.derivs,
                    &st,
                    &mut self.qp,
                    &self.it.hess,
                    &self.it.mu_e,
                    &self.it.mu_i,
                    dphi,
                    elastic,
                )
            } else {
                LineSearch::Failed
            };
            match ls {
                LineSearch::Accepted {
                    point,
                    derivs,
                    alpha,
                } => {
                    self.accept(st, point, derivs, alpha, &tests, penalty, elastic, observer);
                    return;
                }
                LineSearch::Failed => {
                    let retry = self.line_search_failed(
                        st,
                        &tests,
                        penalty,
                        elastic,
                        &mut retried_identity,
                        observer,
                    );
                    if !retry {
                        return;
                    }
                }
            }
        }
    }

    /// The KKT measures at the current iterate with the multipliers of the QP step `st`, and
    /// the status the run ends with there, if any: converged (stationarity, or a negligible
    /// predicted change, with complementarity and feasibility), infeasible (an elastic step
    /// that predicts no reduction of the violation `theta`), or out of iterations.
    fn convergence_tests(
        &self,
        st: &QpStep,
        elastic: bool,
        pred_infeas: f64,
        theta: f64,
    ) -> ConvergenceTests {
        let s = &self.ctx.settings;
        let (stat, compl) = self.ctx.kkt(&self.it.point, &self.it.derivs, st);
        let kkt = stat.max(compl);
        let pt = &self.it.point;
        let dv = &self.it.derivs;
        let viol = self.ctx.violation(pt);
        // Second test (SLSQP/NLPQL form, relative): the QP step predicts a
        // negligible change of the merit model, |∇fᵀd| + Σ|λ_i c_i|, with
        // stationarity bounded so that a too-large B (tiny d) cannot fake it.
        let predicted = dot(&dv.g, &st.d).abs()
            + st.lam_e
                .iter()
                .zip(&pt.ce)
                .map(|(l, c)| (l * c).abs())
                .sum::<f64>()
            + st.lam_i
                .iter()
                .zip(&pt.ci)
                .map(|(l, c)| (l * c).abs())
                .sum::<f64>();
        let objective_converged = predicted <= s.tol_objective * pt.f.abs().max(1.0)
            && stat <= OBJECTIVE_TEST_STATIONARITY_FACTOR * s.tol_stationarity;
        let end = if !elastic
            && (stat <= s.tol_stationarity || objective_converged)
            && compl <= s.tol_complementarity
            && viol <= s.tol_feasibility
        {
            Some(SqpStatus::Converged)
        } else if elastic
            && viol > s.tol_feasibility
            && pred_infeas <= s.tol_infeasibility * theta.max(1.0)
        {
            Some(SqpStatus::Infeasible)
        } else if self.it.iteration >= s.max_iter {
            Some(SqpStatus::MaxIterations)
        } else {
            None
        };
        let acceptable = !elastic
            && viol <= s.tol_feasibility
            && stat <= ACCEPTABLE_FACTOR * s.tol_stationarity
            && compl <= ACCEPTABLE_FACTOR * s.tol_complementarity;
        ConvergenceTests {
            kkt,
            viol,
            acceptable,
            end,
        }
    }

    /// Powell's update of the l1 penalty weights from the multipliers of `st`, raised further
    /// where needed so that the step is a descent direction of the merit function by at least
    /// ½ dᵀBd. Returns that directional derivative and the largest weight.
    fn update_penalties(&mut self, st: &QpStep) -> (f64, f64) {
        let (n, me, mi) = (self.ctx.n, self.ctx.me, self.ctx.mi);
        let it = &mut self.it;
        for (m, l) in it.mu_e.iter_mut().zip(&st.lam_e) {
            *m = l.abs().max(0.5 * (*m + l.abs()));
        }
        for (m, l) in it.mu_i.iter_mut().zip(&st.lam_i) {
            *m = l.abs().max(0.5 * (*m + l.abs()));
        }
        let pt = &it.point;
        let dv = &it.derivs;
        let d = &st.d;
        let lin_e = jac_times(&dv.je, d, me, n);
        let lin_i = jac_times(&dv.ji, d, mi, n);
        let red_e: Vec<f64> = (0..me)
            .map(|i| pt.ce[i].abs() - (pt.ce[i] + lin_e[i]).abs())
            .collect();
        let red_i: Vec<f64> = (0..mi)
            .map(|i| pt.ci[i].max(0.0) - (pt.ci[i] + lin_i[i]).max(0.0))
            .collect();
        let mut bd = vec![0.0; n];
        for i in 0..n {
            bd[i] = dot(&it.hess[i * n..(i + 1) * n], d);
        }
        let dbd = dot(d, &bd).max(0.0);
        let gd = dot(&dv.g, d);
        let mut dphi = gd - dot(&it.mu_e, &red_e) - dot(&it.mu_i, &red_i);
        let target = -0.5 * dbd;
        if dphi > target {
            let pos: f64 = red_e.iter().chain(&red_i).filter(|r| **r > 0.0).sum();
            if pos > 0.0 {
                let delta = (dphi - target) / pos;
                for (m, r) in it.mu_e.iter_mut().zip(&red_e) {
                    if *r > 0.0 {
                        *m += delta;
                    }
                }
                for (m, r) in it.mu_i.iter_mut().zip(&red_i) {
                    if *r > 0.0 {
                        *m += delta;
                    }
                }
                dphi = gd - dot(&it.mu_e, &red_e) - dot(&it.mu_i, &red_i);
            }
        }
        let penalty = it
            .mu_e
            .iter()
            .chain(&it.mu_i)
            .fold(0.0, |m: f64, v| m.max(*v));
        (dphi, penalty)
    }

    /// After a failed line search: ends the run as acceptable (feasible, with stationarity
    /// and complementarity within [`ACCEPTABLE_FACTOR`] of the tolerances), or resets
    /// `B = I` for one retry of the iteration (`true`), or ends it as infeasible or as a line
    /// search failure.
    fn line_search_failed(
        &mut self,
        st: QpStep,
        tests: &ConvergenceTests,
        penalty: f64,
        elastic: bool,
        retried_identity: &mut bool,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> bool {
        let s = &self.ctx.settings;
        let infeasible = elastic && tests.viol > s.tol_feasibility;
        if !tests.acceptable && !*retried_identity {
            // Retry the iteration once from a fresh Hessian.
            *retried_identity = true;
            self.it.hess = identity(self.ctx.n);
            self.it.first_update = true;
            return true;
        }
        let status = if tests.acceptable {
            SqpStatus::Acceptable
        } else if infeasible {
            SqpStatus::Infeasible
        } else {
            SqpStatus::LineSearchFailure
        };
        self.finish(
            status,
            Some(st),
            tests.kkt,
            penalty,
            elastic,
            None,
            observer,
        );
        false
    }

    /// The damped BFGS update of the Lagrangian Hessian from the step to the accepted point
    /// and the multipliers of `st`, the move to that point (with its record), and the
    /// unboundedness test there.
    #[allow(clippy::too_many_arguments)]
    fn accept(
        &mut self,
        st: QpStep,
        new_pt: Point,
        new_dv: Derivs,
        alpha: f64,
        tests: &ConvergenceTests,
        penalty: f64,
        elastic: bool,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) {
        let n = self.ctx.n;
        let qp_failures = self.qp_failures_now();
        let it = &mut self.it;
        it.acceptable_streak = if tests.acceptable {
            it.acceptable_streak + 1
        } else {
            0
        };
        let pt = &it.point;
        let dv = &it.derivs;
        let sv: Vec<f64> = (0..n).map(|j| new_pt.x[j] - pt.x[j]).collect();
        let mut gl_new = new_dv.g.clone();
        add_jt_lambda(&new_dv.je, &st.lam_e, n, &mut gl_new);
        add_jt_lambda(&new_dv.ji, &st.lam_i, n, &mut gl_new);
        let mut gl_old = dv.g.clone();
        add_jt_lambda(&dv.je, &st.lam_e, n, &mut gl_old);
        add_jt_lambda(&dv.ji, &st.lam_i, n, &mut gl_old);
        let yv: Vec<f64> = (0..n).map(|j| gl_new[j] - gl_old[j]).collect();
        self.ctx
            .bfgs(&mut it.hess, &sv, &yv, alpha < 1.0, &mut it.first_update);

        let rec = IterationRecord {
            iteration: it.iteration,
            objective: pt.f_raw,
            constraint_violation: tests.viol,
            kkt_residual: tests.kkt,
            step_length: alpha,
            penalty,
            elastic,
            qp_failures,
        };
        it.point = new_pt;
        it.derivs = new_dv;
        it.iteration += 1;
        it.last_step = Some(st);
        it.last_penalty = penalty;
        it.last_elastic = elastic;
        if self.ctx.record(rec, observer).is_break() {
            self.interrupt();
            return;
        }
        let s = &self.ctx.settings;
        let pt = &self.it.point;
        let viol_new = self.ctx.violation(pt);
        if viol_new <= s.tol_feasibility
            && (pt.f_raw < s.unbounded_objective || norm_inf(&pt.x) > s.unbounded_x)
        {
            let step = self.it.last_step.clone();
            self.finish(
                SqpStatus::Unbounded,
                step,
                f64::NAN,
                penalty,
                elastic,
                None,
                observer,
            );
        }
    }
}

/// The measures of [`Solver::convergence_tests`] at the current iterate, and the status the
/// run ends with there, if any.
struct ConvergenceTests {
    /// max(stationarity, complementarity).
    kkt: f64,
    /// Unscaled infinity-norm violation.
    viol: f64,
    /// Feasible (not elastic) with stationarity and complementarity within
    /// [`ACCEPTABLE_FACTOR`] of their tolerances.
    acceptable: bool,
    end: Option<SqpStatus>,
}
