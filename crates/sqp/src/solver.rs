//! The line-search SQP driver.

#![allow(clippy::needless_range_loop)] // dense linear algebra reads clearer with indices

use std::ops::ControlFlow;

use crate::problem::Problem;
use crate::qp::{QpData, QpOutcome, QpSolver, QpStep};
use crate::settings::SqpSettings;
use crate::solution::{EvalCounts, IterationRecord, SqpError, SqpSolution, SqpStatus};

/// When the line search fails at a feasible point whose stationarity and
/// complementarity are within this factor of the tolerances, the status is
/// [`SqpStatus::Acceptable`].
const ACCEPTABLE_FACTOR: f64 = 100.0;

/// The predicted-objective-change test ([`SqpSettings::tol_objective`]) also
/// requires stationarity within this factor of `tol_stationarity`: the
/// predicted change `≈ dᵀBd` understates `f − f*` when `B` is too large, and
/// with a factor of 100 HS113 stopped at an unscaled stationarity residual of
/// 2.2e-4.
const OBJECTIVE_TEST_STATIONARITY_FACTOR: f64 = 10.0;

/// A second-order-correction point is evaluated only when the correction
/// `d̃ − d` is no longer than the step `d` itself (∞-norm). Near a solution the
/// correction is `O(‖d‖²)`; a correction longer than the step means the
/// constraint linearization does not hold at the step's scale, and such a point
/// (HS007: violation 4.7e3 against 12 at the iterate) is never accepted.
const SOC_MAX_CORRECTION: f64 = 1.0;

/// Smallest factor of the restricted self-scaling of the BFGS update
/// ([`SqpSettings::bfgs_self_scaling`]): a nearly zero `sᵀy > 0` (a step along
/// which the Lagrangian is almost linear) must not wipe out the curvature `B`
/// holds in every other direction. Every floor from 0 to 0.1 gives the same
/// evaluation counts on the 14 Hock–Schittkowski problems (0.2 costs HS006 one
/// evaluation), so the floor is a safeguard, not a tuned value.
const SELF_SCALING_FLOOR: f64 = 0.01;

/// Solves `problem` from `x0` (projected onto the bounds first).
///
/// Returns `Err` only for misuse (dimensions, bounds, settings, non-finite
/// start); whether the problem was solved is [`SqpSolution::status`].
pub fn solve<P: Problem + ?Sized>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
) -> Result<SqpSolution, SqpError> {
    solve_with_observer(problem, x0, settings, |_| ControlFlow::Continue(()))
}

/// Like [`solve`], calling `observer` with every [`IterationRecord`] (the
/// same records as [`SqpSolution::history`]); returning
/// `ControlFlow::Break(())` stops with [`SqpStatus::UserStopped`].
pub fn solve_with_observer<P, F>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
    observer: F,
) -> Result<SqpSolution, SqpError>
where
    P: Problem + ?Sized,
    F: FnMut(&IterationRecord) -> ControlFlow<()>,
{
    settings.validate()?;
    let n = problem.dim();
    if n == 0 {
        return Err(SqpError::EmptyProblem);
    }
    if x0.len() != n {
        return Err(SqpError::DimensionMismatch {
            what: "start point",
            expected: n,
            got: x0.len(),
        });
    }
    if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
        return Err(SqpError::NonFiniteStart { index });
    }
    let mut lower = vec![f64::NEG_INFINITY; n];
    let mut upper = vec![f64::INFINITY; n];
    problem.bounds(&mut lower, &mut upper);
    for j in 0..n {
        let (l, u) = (lower[j], upper[j]);
        if l.is_nan() || u.is_nan() || l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
            return Err(SqpError::InvalidBounds {
                index: j,
                lower: l,
                upper: u,
            });
        }
    }
    let mut run = Run::new(problem, lower, upper, settings, observer);
    Ok(run.solve(x0))
}

/// Function values at one point (scaled).
#[derive(Clone)]
struct Point {
    x: Vec<f64>,
    /// Scaled objective.
    f: f64,
    /// Unscaled objective.
    f_raw: f64,
    ce: Vec<f64>,
    ci: Vec<f64>,
}

/// First derivatives at one point (scaled, row-major Jacobians).
#[derive(Clone)]
struct Derivs {
    g: Vec<f64>,
    je: Vec<f64>,
    ji: Vec<f64>,
}

struct Run<'a, P: ?Sized, F> {
    problem: &'a P,
    settings: &'a SqpSettings,
    observer: F,
    n: usize,
    me: usize,
    mi: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    counts: EvalCounts,
    /// Objective scale `s_f` and constraint row scales.
    sf: f64,
    se: Vec<f64>,
    si: Vec<f64>,
    history: Vec<IterationRecord>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// `out += Jᵀ λ` for a row-major `m × n` Jacobian.
fn add_jt_lambda(jac: &[f64], lam: &[f64], n: usize, out: &mut [f64]) {
    for (i, &l) in lam.iter().enumerate() {
        if l != 0.0 {
            let row = &jac[i * n..(i + 1) * n];
            for (o, r) in out.iter_mut().zip(row) {
                *o += l * r;
            }
        }
    }
}

/// `J d` for a row-major `m × n` Jacobian.
fn jac_times(jac: &[f64], d: &[f64], m: usize, n: usize) -> Vec<f64> {
    (0..m).map(|i| dot(&jac[i * n..(i + 1) * n], d)).collect()
}

fn identity(n: usize) -> Vec<f64> {
    let mut b = vec![0.0; n * n];
    for i in 0..n {
        b[i * n + i] = 1.0;
    }
    b
}

enum LineSearch {
    Accepted { point: Point, alpha: f64 },
    Failed,
}

impl<'a, P, F> Run<'a, P, F>
where
    P: Problem + ?Sized,
    F: FnMut(&IterationRecord) -> ControlFlow<()>,
{
    fn new(
        problem: &'a P,
        lower: Vec<f64>,
        upper: Vec<f64>,
        settings: &'a SqpSettings,
        observer: F,
    ) -> Self {
        let n = problem.dim();
        let me = problem.num_eq();
        let mi = problem.num_ineq();
        Self {
            problem,
            settings,
            observer,
            n,
            me,
            mi,
            lower,
            upper,
            counts: EvalCounts::default(),
            sf: 1.0,
            se: vec![1.0; me],
            si: vec![1.0; mi],
            history: Vec::new(),
        }
    }

    fn project(&self, x: &mut [f64]) {
        for (j, v) in x.iter_mut().enumerate() {
            *v = v.clamp(self.lower[j], self.upper[j]);
        }
    }

    /// Evaluates objective and constraints; `None` if anything is non-finite.
    fn eval_point(&mut self, x: &[f64]) -> Option<Point> {
        self.counts.objective += 1;
        let f_raw = self.problem.objective(x);
        let mut ce = vec![0.0; self.me];
        let mut ci = vec![0.0; self.mi];
        if self.me + self.mi > 0 {
            self.counts.constraints += 1;
            self.problem.eq_constraints(x, &mut ce);
            self.problem.ineq_constraints(x, &mut ci);
        }
        if !f_raw.is_finite() || ce.iter().chain(&ci).any(|v| !v.is_finite()) {
            return None;
        }
        for (c, s) in ce.iter_mut().zip(&self.se) {
            *c *= s;
        }
        for (c, s) in ci.iter_mut().zip(&self.si) {
            *c *= s;
        }
        Some(Point {
            x: x.to_vec(),
            f: self.sf * f_raw,
            f_raw,
            ce,
            ci,
        })
    }

    /// Evaluates gradient and Jacobians (unscaled); `None` if non-finite.
    fn eval_derivs_raw(&mut self, x: &[f64]) -> Option<Derivs> {
        let n = self.n;
        self.counts.gradient += 1;
        let mut g = vec![0.0; n];
        self.problem.gradient(x, &mut g);
        let mut je = vec![0.0; self.me * n];
        let mut ji = vec![0.0; self.mi * n];
        if self.me + self.mi > 0 {
            self.counts.jacobian += 1;
            self.problem.eq_jacobian(x, &mut je);
            self.problem.ineq_jacobian(x, &mut ji);
        }
        if g.iter().chain(&je).chain(&ji).any(|v| !v.is_finite()) {
            return None;
        }
        Some(Derivs { g, je, ji })
    }

    fn scale_derivs(&self, d: &mut Derivs) {
        let n = self.n;
        for v in d.g.iter_mut() {
            *v *= self.sf;
        }
        for (i, s) in self.se.iter().enumerate() {
            for v in &mut d.je[i * n..(i + 1) * n] {
                *v *= s;
            }
        }
        for (i, s) in self.si.iter().enumerate() {
            for v in &mut d.ji[i * n..(i + 1) * n] {
                *v *= s;
            }
        }
    }

    fn eval_derivs(&mut self, x: &[f64]) -> Option<Derivs> {
        let mut d = self.eval_derivs_raw(x)?;
        self.scale_derivs(&mut d);
        Some(d)
    }

    /// Gradient-based scaling `s = min(1, max_gradient / ‖∇‖∞)` at the start point.
    fn compute_scaling(&mut self, d: &Derivs) {
        if !self.settings.scaling {
            return;
        }
        let n = self.n;
        let gmax = self.settings.max_gradient;
        let scale = |v: &[f64]| {
            let m = norm_inf(v);
            if m > gmax {
                gmax / m
            } else {
                1.0
            }
        };
        self.sf = scale(&d.g);
        self.se = (0..self.me)
            .map(|i| scale(&d.je[i * n..(i + 1) * n]))
            .collect();
        self.si = (0..self.mi)
            .map(|i| scale(&d.ji[i * n..(i + 1) * n]))
            .collect();
    }

    /// Unscaled infinity-norm violation `max(‖c_E‖∞, ‖max(c_I,0)‖∞)`.
    fn violation(&self, p: &Point) -> f64 {
        let e =
            p.ce.iter()
                .zip(&self.se)
                .fold(0.0, |m: f64, (c, s)| m.max(c.abs() / s));
        p.ci.iter()
            .zip(&self.si)
            .fold(e, |m: f64, (c, s)| m.max(c.max(0.0) / s))
    }

    /// Weighted l1 violation `Σ μ_i |c_E,i| + Σ μ_j max(c_I,j, 0)` (scaled).
    fn l1(ce: &[f64], ci: &[f64], mu_e: &[f64], mu_i: &[f64]) -> f64 {
        ce.iter().zip(mu_e).map(|(c, m)| m * c.abs()).sum::<f64>()
            + ci.iter()
                .zip(mu_i)
                .map(|(c, m)| m * c.max(0.0))
                .sum::<f64>()
    }

    fn record(&mut self, rec: IterationRecord) -> ControlFlow<()> {
        let flow = (self.observer)(&rec);
        if self.settings.record_history {
            self.history.push(rec);
        }
        flow
    }

    /// Stationarity (relative) and complementarity at `p` with QP multipliers.
    fn kkt(&self, p: &Point, d: &Derivs, st: &QpStep) -> (f64, f64) {
        let n = self.n;
        let mut r = d.g.clone();
        add_jt_lambda(&d.je, &st.lam_e, n, &mut r);
        add_jt_lambda(&d.ji, &st.lam_i, n, &mut r);
        for j in 0..n {
            r[j] += st.lam_u[j] - st.lam_l[j];
        }
        let stat = norm_inf(&r) / norm_inf(&d.g).max(1.0);
        let mut compl: f64 = 0.0;
        for (l, c) in st.lam_i.iter().zip(&p.ci) {
            compl = compl.max((l * c).abs());
        }
        for j in 0..n {
            if self.upper[j].is_finite() {
                compl = compl.max((st.lam_u[j] * (self.upper[j] - p.x[j])).abs());
            }
            if self.lower[j].is_finite() {
                compl = compl.max((st.lam_l[j] * (p.x[j] - self.lower[j])).abs());
            }
        }
        (stat, compl)
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &mut self,
        status: SqpStatus,
        p: &Point,
        step: Option<&QpStep>,
        kkt: f64,
        iterations: usize,
        penalty: f64,
        elastic: bool,
        record: bool,
    ) -> SqpSolution {
        let viol = self.violation(p);
        if record {
            let _ = self.record(IterationRecord {
                iteration: iterations,
                objective: p.f_raw,
                constraint_violation: viol,
                kkt_residual: kkt,
                step_length: 0.0,
                penalty,
                elastic,
            });
        }
        let sf = self.sf;
        let (lambda_eq, lambda_ineq, lambda_lower, lambda_upper) = match step {
            Some(st) => (
                st.lam_e
                    .iter()
                    .zip(&self.se)
                    .map(|(l, s)| l * s / sf)
                    .collect(),
                st.lam_i
                    .iter()
                    .zip(&self.si)
                    .map(|(l, s)| l * s / sf)
                    .collect(),
                st.lam_l.iter().map(|l| l / sf).collect(),
                st.lam_u.iter().map(|l| l / sf).collect(),
            ),
            None => (
                vec![0.0; self.me],
                vec![0.0; self.mi],
                vec![0.0; self.n],
                vec![0.0; self.n],
            ),
        };
        SqpSolution {
            status,
            x: p.x.clone(),
            f: p.f_raw,
            lambda_eq,
            lambda_ineq,
            lambda_lower,
            lambda_upper,
            constraint_violation: viol,
            kkt_residual: kkt,
            iterations,
            evaluations: self.counts,
            history: std::mem::take(&mut self.history),
        }
    }

    fn solve(&mut self, x0: &[f64]) -> SqpSolution {
        let (n, me, mi) = (self.n, self.me, self.mi);
        let s = self.settings;
        let mut x = x0.to_vec();
        self.project(&mut x);

        // Start point: values, derivatives, scaling.
        let p0 = self.eval_point(&x);
        let raw = self.eval_derivs_raw(&x);
        let (mut pt, mut dv) = match (p0, raw) {
            (Some(p), Some(d)) => (p, d),
            (p, _) => {
                let p = p.unwrap_or(Point {
                    x: x.clone(),
                    f: f64::NAN,
                    f_raw: f64::NAN,
                    ce: vec![f64::NAN; me],
                    ci: vec![f64::NAN; mi],
                });
                return self.finish(
                    SqpStatus::EvaluationFailure,
                    &p,
                    None,
                    f64::NAN,
                    0,
                    0.0,
                    false,
                    true,
                );
            }
        };
        self.compute_scaling(&dv);
        self.scale_derivs(&mut dv);
        pt.f *= self.sf;
        for (c, sc) in pt.ce.iter_mut().zip(&self.se) {
            *c *= sc;
        }
        for (c, sc) in pt.ci.iter_mut().zip(&self.si) {
            *c *= sc;
        }

        let mut hess = identity(n);
        let mut first_update = true;
        let mut mu_e = vec![0.0; me];
        let mut mu_i = vec![0.0; mi];
        let mut rho = s.elastic_penalty;
        let mut qp = QpSolver::new(
            n,
            me,
            mi,
            &self.lower,
            &self.upper,
            false,
            s.reuse_qp_structure,
            s.qp_max_iter,
            s.qp_tolerance,
        );
        let mut qp_el: Option<QpSolver> = None;
        let mut iter = 0usize;
        let mut retried_identity = false;

        loop {
            let dl: Vec<f64> = (0..n).map(|j| self.lower[j] - pt.x[j]).collect();
            let du: Vec<f64> = (0..n).map(|j| self.upper[j] - pt.x[j]).collect();
            let penalty_now = mu_e.iter().chain(&mu_i).fold(0.0, |m: f64, v| m.max(*v));

            // ---- QP subproblem (normal, else elastic) ----
            let mut elastic = false;
            let mut step = None;
            for attempt in 0..2 {
                let data = QpData {
                    hess: &hess,
                    g: &dv.g,
                    ce: &pt.ce,
                    je: &dv.je,
                    ci: &pt.ci,
                    ji: &dv.ji,
                    dl: &dl,
                    du: &du,
                };
                match qp.solve(&data, 0.0) {
                    QpOutcome::Solved(st) => {
                        step = Some(st);
                        break;
                    }
                    QpOutcome::Infeasible => {
                        elastic = true;
                        break;
                    }
                    QpOutcome::Failed => {
                        if attempt == 0 {
                            hess = identity(n);
                            first_update = true;
                        } else {
                            elastic = true;
                        }
                    }
                }
            }
            let mut pred_infeas = f64::INFINITY;
            let theta = Self::l1(&pt.ce, &pt.ci, &vec![1.0; me], &vec![1.0; mi]);
            if elastic {
                let el = qp_el.get_or_insert_with(|| {
                    QpSolver::new(
                        n,
                        me,
                        mi,
                        &self.lower,
                        &self.upper,
                        true,
                        s.reuse_qp_structure,
                        s.qp_max_iter,
                        s.qp_tolerance,
                    )
                });
                rho = rho.max(10.0 * penalty_now).min(s.elastic_penalty_max);
                loop {
                    let data = QpData {
                        hess: &hess,
                        g: &dv.g,
                        ce: &pt.ce,
                        je: &dv.je,
                        ci: &pt.ci,
                        ji: &dv.ji,
                        dl: &dl,
                        du: &du,
                    };
                    step = match el.solve(&data, rho) {
                        QpOutcome::Solved(st) => Some(st),
                        _ => None,
                    };
                    let Some(st) = step.as_ref() else { break };
                    let lin_e = jac_times(&dv.je, &st.d, me, n);
                    let lin_i = jac_times(&dv.ji, &st.d, mi, n);
                    let ce_l: Vec<f64> = pt.ce.iter().zip(&lin_e).map(|(a, b)| a + b).collect();
                    let ci_l: Vec<f64> = pt.ci.iter().zip(&lin_i).map(|(a, b)| a + b).collect();
                    let theta_lin = Self::l1(&ce_l, &ci_l, &vec![1.0; me], &vec![1.0; mi]);
                    pred_infeas = theta - theta_lin;
                    if pred_infeas > s.tol_infeasibility * theta.max(1.0)
                        || rho >= s.elastic_penalty_max
                    {
                        break;
                    }
                    rho = (10.0 * rho).min(s.elastic_penalty_max);
                }
            }
            let Some(st) = step else {
                return self.finish(
                    SqpStatus::NumericalTrouble,
                    &pt,
                    None,
                    f64::NAN,
                    iter,
                    penalty_now,
                    elastic,
                    true,
                );
            };

            // ---- KKT test at the current iterate ----
            let (stat, compl) = self.kkt(&pt, &dv, &st);
            let kkt = stat.max(compl);
            let viol = self.violation(&pt);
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
            if !elastic
                && (stat <= s.tol_stationarity || objective_converged)
                && compl <= s.tol_complementarity
                && viol <= s.tol_feasibility
            {
                return self.finish(
                    SqpStatus::Converged,
                    &pt,
                    Some(&st),
                    kkt,
                    iter,
                    penalty_now,
                    elastic,
                    true,
                );
            }
            if elastic
                && viol > s.tol_feasibility
                && pred_infeas <= s.tol_infeasibility * theta.max(1.0)
            {
                return self.finish(
                    SqpStatus::Infeasible,
                    &pt,
                    Some(&st),
                    kkt,
                    iter,
                    penalty_now,
                    elastic,
                    true,
                );
            }
            if iter >= s.max_iter {
                return self.finish(
                    SqpStatus::MaxIterations,
                    &pt,
                    Some(&st),
                    kkt,
                    iter,
                    penalty_now,
                    elastic,
                    true,
                );
            }

            // ---- penalty update (Powell) and directional derivative ----
            for (m, l) in mu_e.iter_mut().zip(&st.lam_e) {
                *m = l.abs().max(0.5 * (*m + l.abs()));
            }
            for (m, l) in mu_i.iter_mut().zip(&st.lam_i) {
                *m = l.abs().max(0.5 * (*m + l.abs()));
            }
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
                bd[i] = dot(&hess[i * n..(i + 1) * n], d);
            }
            let dbd = dot(d, &bd).max(0.0);
            let gd = dot(&dv.g, d);
            let mut dphi = gd - dot(&mu_e, &red_e) - dot(&mu_i, &red_i);
            let target = -0.5 * dbd;
            if dphi > target {
                let pos: f64 = red_e.iter().chain(&red_i).filter(|r| **r > 0.0).sum();
                if pos > 0.0 {
                    let delta = (dphi - target) / pos;
                    for (m, r) in mu_e.iter_mut().zip(&red_e) {
                        if *r > 0.0 {
                            *m += delta;
                        }
                    }
                    for (m, r) in mu_i.iter_mut().zip(&red_i) {
                        if *r > 0.0 {
                            *m += delta;
                        }
                    }
                    dphi = gd - dot(&mu_e, &red_e) - dot(&mu_i, &red_i);
                }
            }
            let penalty = mu_e.iter().chain(&mu_i).fold(0.0, |m: f64, v| m.max(*v));

            // ---- line search on the l1 merit function ----
            let ls = if dphi < 0.0 {
                self.line_search(&pt, &dv, &st, &mut qp, &hess, &mu_e, &mu_i, dphi, elastic)
            } else {
                LineSearch::Failed
            };
            let (new_pt, alpha) = match ls {
                LineSearch::Accepted { point, alpha } => (point, alpha),
                LineSearch::Failed => {
                    let acceptable = !elastic
                        && viol <= s.tol_feasibility
                        && stat <= ACCEPTABLE_FACTOR * s.tol_stationarity
                        && compl <= ACCEPTABLE_FACTOR * s.tol_complementarity;
                    if acceptable {
                        return self.finish(
                            SqpStatus::Acceptable,
                            &pt,
                            Some(&st),
                            kkt,
                            iter,
                            penalty,
                            elastic,
                            true,
                        );
                    }
                    if !retried_identity {
                        // Retry the iteration once from a fresh Hessian.
                        retried_identity = true;
                        hess = identity(n);
                        first_update = true;
                        continue;
                    }
                    let status = if elastic && viol > s.tol_feasibility {
                        SqpStatus::Infeasible
                    } else {
                        SqpStatus::LineSearchFailure
                    };
                    return self.finish(status, &pt, Some(&st), kkt, iter, penalty, elastic, true);
                }
            };
            retried_identity = false;

            let Some(new_dv) = self.eval_derivs(&new_pt.x) else {
                return self.finish(
                    SqpStatus::NumericalTrouble,
                    &new_pt,
                    None,
                    f64::NAN,
                    iter + 1,
                    penalty,
                    elastic,
                    true,
                );
            };

            // ---- damped BFGS update of the Lagrangian Hessian ----
            let sv: Vec<f64> = (0..n).map(|j| new_pt.x[j] - pt.x[j]).collect();
            let mut gl_new = new_dv.g.clone();
            add_jt_lambda(&new_dv.je, &st.lam_e, n, &mut gl_new);
            add_jt_lambda(&new_dv.ji, &st.lam_i, n, &mut gl_new);
            let mut gl_old = dv.g.clone();
            add_jt_lambda(&dv.je, &st.lam_e, n, &mut gl_old);
            add_jt_lambda(&dv.ji, &st.lam_i, n, &mut gl_old);
            let yv: Vec<f64> = (0..n).map(|j| gl_new[j] - gl_old[j]).collect();
            self.bfgs(&mut hess, &sv, &yv, alpha < 1.0, &mut first_update);

            let rec = IterationRecord {
                iteration: iter,
                objective: pt.f_raw,
                constraint_violation: viol,
                kkt_residual: kkt,
                step_length: alpha,
                penalty,
                elastic,
            };
            pt = new_pt;
            dv = new_dv;
            iter += 1;
            if self.record(rec).is_break() {
                return self.finish(
                    SqpStatus::UserStopped,
                    &pt,
                    Some(&st),
                    f64::NAN,
                    iter,
                    penalty,
                    elastic,
                    false,
                );
            }
            let viol_new = self.violation(&pt);
            if viol_new <= s.tol_feasibility
                && (pt.f_raw < s.unbounded_objective || norm_inf(&pt.x) > s.unbounded_x)
            {
                return self.finish(
                    SqpStatus::Unbounded,
                    &pt,
                    Some(&st),
                    f64::NAN,
                    iter,
                    penalty,
                    elastic,
                    true,
                );
            }
        }
    }

    /// Powell-damped, restricted self-scaled BFGS update
    /// `B ← τ (B − BssᵀB/sᵀBs) + rrᵀ/sᵀr` (`τ = 1` without self-scaling).
    fn bfgs(&self, hess: &mut [f64], sv: &[f64], yv: &[f64], backtracked: bool, first: &mut bool) {
        let n = self.n;
        let ss = dot(sv, sv);
        if ss == 0.0 || !ss.is_finite() {
            return;
        }
        let sy = dot(sv, yv);
        if *first && self.settings.initial_hessian_scaling && sy > 0.0 && backtracked {
            // Oren–Luenberger sizing sᵀy/sᵀs, the curvature along the step; it
            // is ≤ the Shanno–Phua yᵀy/sᵀy (Cauchy–Schwarz), and BFGS corrects
            // too-small eigenvalues much faster than too-large ones.
            let scale = sy / ss;
            if scale.is_finite() && scale > 0.0 {
                hess.iter_mut().for_each(|v| *v = 0.0);
                for i in 0..n {
                    hess[i * n + i] = scale;
                }
            }
        }
        let first_update = std::mem::replace(first, false);
        let mut bs: Vec<f64> = (0..n).map(|i| dot(&hess[i * n..(i + 1) * n], sv)).collect();
        let mut sbs = dot(sv, &bs);
        if sbs <= 1e-300 || !sbs.is_finite() {
            return;
        }
        if self.settings.bfgs_self_scaling && !first_update && sy > 0.0 {
            // Restricted self-scaling (Al-Baali): B ← τB with τ ≤ 1 the ratio of
            // the measured to the modelled curvature along s. The first update
            // is left to the initial sizing above (an identity that gave an
            // accepted full step is not shrunk).
            let tau = (sy / sbs).clamp(SELF_SCALING_FLOOR, 1.0);
            if tau < 1.0 {
                hess.iter_mut().for_each(|v| *v *= tau);
                bs.iter_mut().for_each(|v| *v *= tau);
                sbs *= tau;
            }
        }
        let delta = self.settings.bfgs_damping;
        let r: Vec<f64> = if sy < delta * sbs {
            let theta = (1.0 - delta) * sbs / (sbs - sy);
            (0..n)
                .map(|i| theta * yv[i] + (1.0 - theta) * bs[i])
                .collect()
        } else {
            yv.to_vec()
        };
        let sr = dot(sv, &r);
        if sr <= 0.0 || !sr.is_finite() {
            return;
        }
        let mut ok = true;
        for i in 0..n {
            for j in 0..n {
                let v = hess[i * n + j] - bs[i] * bs[j] / sbs + r[i] * r[j] / sr;
                hess[i * n + j] = v;
            }
            let dii = hess[i * n + i];
            if !(dii.is_finite() && dii > 0.0) {
                ok = false;
            }
        }
        if !ok {
            hess.copy_from_slice(&identity(n));
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn line_search(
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
        let s = self.settings;
        let phi0 = pt.f + Self::l1(&pt.ce, &pt.ci, mu_e, mu_i);
        let slack = 10.0 * f64::EPSILON * phi0.abs();
        let d = &st.d;
        let mut alpha = 1.0;
        let mut tried_soc = false;
        for _ in 0..s.max_line_search {
            let mut xt: Vec<f64> = (0..n).map(|j| pt.x[j] + alpha * d[j]).collect();
            self.project(&mut xt);
            let Some(trial) = self.eval_point(&xt) else {
                alpha *= 0.25;
                if alpha < s.min_step_length {
                    return LineSearch::Failed;
                }
                continue;
            };
            let phit = trial.f + Self::l1(&trial.ce, &trial.ci, mu_e, mu_i);
            if phit <= phi0 + s.armijo * alpha * dphi + slack {
                return LineSearch::Accepted {
                    point: trial,
                    alpha,
                };
            }
            // Second-order correction (when the full step lowered f but raised
            // the violation): re-solve the QP with the constraint values of the
            // trial point, c(x+d) + J (d̃ − d).
            let ones_e = vec![1.0; me];
            let ones_i = vec![1.0; mi];
            let theta_x = Self::l1(&pt.ce, &pt.ci, &ones_e, &ones_i);
            let theta_t = Self::l1(&trial.ce, &trial.ci, &ones_e, &ones_i);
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
                    if let Some(ts) = self.eval_point(&xs) {
                        let phis = ts.f + Self::l1(&ts.ce, &ts.ci, mu_e, mu_i);
                        if phis <= phi0 + s.armijo * dphi + slack {
                            return LineSearch::Accepted {
                                point: ts,
                                alpha: 1.0,
                            };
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
