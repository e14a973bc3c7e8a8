//! The problem, bounds, scaling and counters of one run: evaluation, the KKT measures and the
//! BFGS update.

use std::ops::ControlFlow;

use super::linalg::{add_jt_lambda, dot, identity, norm_inf};
use super::state::{Derivs, Point};
use crate::problem::{Evaluation, FusedProblem};
use crate::qp::{QpSolver, QpStep};
use crate::settings::SqpSettings;
use crate::solution::{EvalCounts, IterationRecord, SqpError};

/// Smallest factor of the restricted self-scaling of the BFGS update
/// ([`SqpSettings::bfgs_self_scaling`]): a nearly zero `sᵀy > 0` (a step along
/// which the Lagrangian is almost linear) must not wipe out the curvature `B`
/// holds in every other direction. Every floor from 0 to 0.1 gives the same
/// evaluation counts on the 14 Hock–Schittkowski problems (0.2 costs HS006 one
/// evaluation), so the floor is a safeguard, not a tuned value.
const SELF_SCALING_FLOOR: f64 = 0.01;

/// Problem, settings, bounds, scaling and counters of one run.
pub(super) struct Ctx<'a, P: ?Sized> {
    pub(super) problem: &'a mut P,
    pub(super) settings: SqpSettings,
    pub(super) n: usize,
    pub(super) me: usize,
    pub(super) mi: usize,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) counts: EvalCounts,
    /// Objective scale `s_f` and constraint row scales.
    pub(super) sf: f64,
    pub(super) se: Vec<f64>,
    pub(super) si: Vec<f64>,
    pub(super) history: Vec<IterationRecord>,
    pub(super) buf: Evaluation,
}

/// Checks the bounds and returns `(l, u)`.
fn read_bounds<P: FusedProblem + ?Sized>(problem: &P) -> Result<(Vec<f64>, Vec<f64>), SqpError> {
    let n = problem.dim();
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
    Ok((lower, upper))
}

impl<'a, P: FusedProblem + ?Sized> Ctx<'a, P> {
    pub(super) fn new(problem: &'a mut P, settings: &SqpSettings) -> Result<Self, SqpError> {
        settings.validate()?;
        let n = problem.dim();
        if n == 0 {
            return Err(SqpError::EmptyProblem);
        }
        let (lower, upper) = read_bounds(problem)?;
        let me = problem.num_eq();
        let mi = problem.num_ineq();
        Ok(Self {
            problem,
            settings: settings.clone(),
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
            buf: Evaluation::new(n, me, mi),
        })
    }

    pub(super) fn new_qp(&self, elastic: bool) -> QpSolver {
        let s = &self.settings;
        QpSolver::new(
            self.n,
            self.me,
            self.mi,
            &self.lower,
            &self.upper,
            elastic,
            s.reuse_qp_structure,
            s.qp_max_iter,
            s.qp_tolerance,
        )
    }

    pub(super) fn project(&self, x: &mut [f64]) {
        for (j, v) in x.iter_mut().enumerate() {
            *v = v.clamp(self.lower[j], self.upper[j]);
        }
    }

    /// Calls the problem at `x`, counting; the (unscaled) results are in `buf`.
    pub(super) fn call(
        &mut self,
        x: &[f64],
        values: bool,
        derivatives: bool,
    ) -> Result<(), String> {
        let constrained = self.me + self.mi > 0;
        if values {
            self.counts.objective += 1;
            self.counts.constraints += usize::from(constrained);
        }
        if derivatives {
            self.counts.gradient += 1;
            self.counts.jacobian += usize::from(constrained);
        }
        self.counts.calls += 1;
        self.buf.clear(derivatives);
        self.problem
            .evaluate(x, derivatives, &mut self.buf)
            .map_err(|e| e.message)?;
        let b = &self.buf;
        if !b.objective.is_finite() || b.eq.iter().chain(&b.ineq).any(|v| !v.is_finite()) {
            return Err("non-finite objective or constraint value".into());
        }
        if derivatives
            && b.gradient
                .iter()
                .chain(&b.eq_jacobian)
                .chain(&b.ineq_jacobian)
                .any(|v| !v.is_finite())
        {
            return Err("non-finite gradient or Jacobian entry".into());
        }
        Ok(())
    }

    /// The values in `buf`, scaled.
    pub(super) fn point_from_buf(&self, x: &[f64]) -> Point {
        let b = &self.buf;
        Point {
            x: x.to_vec(),
            f: self.sf * b.objective,
            f_raw: b.objective,
            ce: b.eq.iter().zip(&self.se).map(|(c, s)| c * s).collect(),
            ci: b.ineq.iter().zip(&self.si).map(|(c, s)| c * s).collect(),
        }
    }

    /// The derivatives in `buf`, scaled.
    pub(super) fn derivs_from_buf(&self) -> Derivs {
        let n = self.n;
        let b = &self.buf;
        let scale_rows = |jac: &[f64], sc: &[f64]| -> Vec<f64> {
            let mut j = jac.to_vec();
            for (i, s) in sc.iter().enumerate() {
                for v in &mut j[i * n..(i + 1) * n] {
                    *v *= s;
                }
            }
            j
        };
        Derivs {
            g: b.gradient.iter().map(|v| v * self.sf).collect(),
            je: scale_rows(&b.eq_jacobian, &self.se),
            ji: scale_rows(&b.ineq_jacobian, &self.si),
        }
    }

    /// Values at a trial point (scaled).
    pub(super) fn eval_point(&mut self, x: &[f64]) -> Result<Point, String> {
        self.call(x, true, false)?;
        Ok(self.point_from_buf(x))
    }

    /// Derivatives at an accepted point (scaled).
    pub(super) fn eval_derivs(&mut self, x: &[f64]) -> Result<Derivs, String> {
        self.call(x, false, true)?;
        Ok(self.derivs_from_buf())
    }

    /// Values, derivatives and scaling at the start point; the error message
    /// if the evaluation failed.
    pub(super) fn eval_start(&mut self, x: &[f64]) -> (Point, Derivs, Option<String>) {
        let result = self.call(x, true, true);
        if result.is_ok() {
            self.compute_scaling();
        }
        (self.point_from_buf(x), self.derivs_from_buf(), result.err())
    }

    /// Gradient-based scaling `s = min(1, max_gradient / ‖∇‖∞)` from the
    /// derivatives in `buf`.
    pub(super) fn compute_scaling(&mut self) {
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
        let b = &self.buf;
        self.sf = scale(&b.gradient);
        self.se = (0..self.me)
            .map(|i| scale(&b.eq_jacobian[i * n..(i + 1) * n]))
            .collect();
        self.si = (0..self.mi)
            .map(|i| scale(&b.ineq_jacobian[i * n..(i + 1) * n]))
            .collect();
    }

    /// Unscaled infinity-norm violation `max(‖c_E‖∞, ‖max(c_I,0)‖∞)`.
    pub(super) fn violation(&self, p: &Point) -> f64 {
        let e =
            p.ce.iter()
                .zip(&self.se)
                .fold(0.0, |m: f64, (c, s)| m.max(c.abs() / s));
        p.ci.iter()
            .zip(&self.si)
            .fold(e, |m: f64, (c, s)| m.max(c.max(0.0) / s))
    }

    /// Passes `rec` to `observer` and keeps it in the history.
    pub(super) fn record(
        &mut self,
        rec: IterationRecord,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let flow = observer(&rec);
        if self.settings.record_history {
            self.history.push(rec);
        }
        flow
    }

    /// Stationarity (relative) and complementarity at `p` with QP multipliers.
    pub(super) fn kkt(&self, p: &Point, d: &Derivs, st: &QpStep) -> (f64, f64) {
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

    /// Powell-damped, restricted self-scaled BFGS update
    /// `B ← τ (B − BssᵀB/sᵀBs) + rrᵀ/sᵀr` (`τ = 1` without self-scaling).
    pub(super) fn bfgs(
        &self,
        hess: &mut [f64],
        sv: &[f64],
        yv: &[f64],
        backtracked: bool,
        first: &mut bool,
    ) {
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
}
