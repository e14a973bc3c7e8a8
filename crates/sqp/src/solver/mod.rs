//! The line-search SQP driver: [`Solver`] and the `solve` functions.
//!
//! A major iteration ([`Solver::step`], module `iteration`) runs in phases: the QP step (with
//! the fallbacks of `fallback` when the QP as given does not answer), the convergence tests,
//! the penalty update, the line search (`line_search`), and the BFGS update (`context`, with
//! the evaluation, scaling and KKT measures) with the move to the accepted point. What a run
//! carries between iterations and its serializable snapshot are in `state`.

#![allow(clippy::needless_range_loop)] // dense linear algebra reads clearer with indices

mod context;
mod fallback;
mod iteration;
mod linalg;
mod line_search;
mod state;

use std::ops::ControlFlow;

use context::Ctx;
use linalg::identity;
pub use state::SolverState;
use state::{Finished, Iterate};

use crate::problem::{FusedProblem, Problem};
use crate::qp::{QpSolver, QpStep};
use crate::settings::SqpSettings;
use crate::solution::{IterationRecord, SqpError, SqpSolution, SqpStatus};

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
    let mut problem = problem;
    solve_fused(&mut problem, x0, settings, observer)
}

/// Solves a [`FusedProblem`] from `x0`, calling `observer` with every
/// [`IterationRecord`]; `ControlFlow::Break(())` stops with
/// [`SqpStatus::UserStopped`] at the last accepted iterate. `Err` only for
/// misuse, as [`solve`]. Every [`Problem`] is a `FusedProblem`.
pub fn solve_fused<P, F>(
    problem: &mut P,
    x0: &[f64],
    settings: &SqpSettings,
    mut observer: F,
) -> Result<SqpSolution, SqpError>
where
    P: FusedProblem + ?Sized,
    F: FnMut(&IterationRecord) -> ControlFlow<()>,
{
    let mut solver = Solver::new(problem, settings, x0)?;
    while solver.step_with(&mut observer).is_none() {}
    Ok(solver.into_solution())
}

/// An SQP run advanced one major iteration at a time.
///
/// ```
/// # use artisan_sqp::{testproblems, Solver, SolverState, SqpSettings, SqpStatus};
/// let mut p = testproblems::hs071();
/// let x0 = p.x0.clone();
/// let settings = SqpSettings::default();
/// let mut solver = Solver::new(&mut p, &settings, &x0)?;
/// solver.step();
/// let state: SolverState = solver.state();
/// let mut solver = Solver::resume(&mut p, &settings, state)?;
/// let sol = solver.run();
/// assert_eq!(sol.status, SqpStatus::Converged);
/// # Ok::<(), artisan_sqp::SqpError>(())
/// ```
pub struct Solver<'a, P: FusedProblem + ?Sized> {
    ctx: Ctx<'a, P>,
    it: Iterate,
    qp: QpSolver,
    qp_el: Option<QpSolver>,
    /// QP failure count at the start of the current iteration.
    qp_failures_mark: usize,
}

impl<'a, P: FusedProblem + ?Sized> Solver<'a, P> {
    /// Starts a run from `x0` (projected onto the bounds) and evaluates the
    /// start point (values and derivatives). A failed start evaluation is not an
    /// `Err`: the run is then finished with [`SqpStatus::EvaluationFailure`].
    pub fn new(problem: &'a mut P, settings: &SqpSettings, x0: &[f64]) -> Result<Self, SqpError> {
        let mut ctx = Ctx::new(problem, settings)?;
        let n = ctx.n;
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
        let mut x = x0.to_vec();
        ctx.project(&mut x);
        let (me, mi) = (ctx.me, ctx.mi);
        let (point, derivs, failure) = ctx.eval_start(&x);
        let it = Iterate {
            point,
            derivs,
            hess: identity(n),
            first_update: true,
            mu_e: vec![0.0; me],
            mu_i: vec![0.0; mi],
            rho: ctx.settings.elastic_penalty,
            iteration: 0,
            acceptable_streak: 0,
            last_step: None,
            last_penalty: 0.0,
            last_elastic: false,
            finished: None,
        };
        let qp = ctx.new_qp(false);
        let mut solver = Self {
            ctx,
            it,
            qp,
            qp_el: None,
            qp_failures_mark: 0,
        };
        if let Some(message) = failure {
            solver.finish(
                SqpStatus::EvaluationFailure,
                None,
                f64::NAN,
                0.0,
                false,
                Some(message),
                &mut |_| ControlFlow::Continue(()),
            );
        }
        Ok(solver)
    }

    /// Continues a run from `state` (from [`Solver::state`]) with the same
    /// problem and settings; the continued run is bit for bit the
    /// uninterrupted one.
    pub fn resume(
        problem: &'a mut P,
        settings: &SqpSettings,
        state: SolverState,
    ) -> Result<Self, SqpError> {
        let mut ctx = Ctx::new(problem, settings)?;
        let (n, me, mi) = (ctx.n, ctx.me, ctx.mi);
        let it = &state.iterate;
        for (what, expected, got) in [
            ("state variables", n, state.n),
            ("state equality constraints", me, state.me),
            ("state inequality constraints", mi, state.mi),
            ("state iterate", n, it.point.x.len()),
            ("state equality values", me, it.point.ce.len()),
            ("state inequality values", mi, it.point.ci.len()),
            ("state gradient", n, it.derivs.g.len()),
            ("state equality Jacobian", me * n, it.derivs.je.len()),
            ("state inequality Jacobian", mi * n, it.derivs.ji.len()),
            ("state Hessian", n * n, it.hess.len()),
            ("state equality penalties", me, it.mu_e.len()),
            ("state inequality penalties", mi, it.mu_i.len()),
            ("state equality scales", me, state.se.len()),
            ("state inequality scales", mi, state.si.len()),
        ] {
            if expected != got {
                return Err(SqpError::DimensionMismatch {
                    what,
                    expected,
                    got,
                });
            }
        }
        ctx.sf = state.sf;
        ctx.se = state.se;
        ctx.si = state.si;
        ctx.counts = state.counts;
        ctx.history = state.history;
        let mut qp = ctx.new_qp(false);
        if let Some(o) = &state.qp_origin {
            qp.restore(o);
        }
        let qp_el = state.elastic_qp_origin.as_ref().map(|o| {
            let mut el = ctx.new_qp(true);
            el.restore(o);
            el
        });
        Ok(Self {
            ctx,
            it: state.iterate,
            qp,
            qp_el,
            qp_failures_mark: 0,
        })
    }

    /// A serializable snapshot of the run (see [`SolverState`]).
    pub fn state(&self) -> SolverState {
        SolverState {
            n: self.ctx.n,
            me: self.ctx.me,
            mi: self.ctx.mi,
            sf: self.ctx.sf,
            se: self.ctx.se.clone(),
            si: self.ctx.si.clone(),
            counts: self.ctx.counts,
            history: self.ctx.history.clone(),
            iterate: self.it.clone(),
            qp_origin: self.qp.origin().cloned(),
            elastic_qp_origin: self.qp_el.as_ref().and_then(|q| q.origin().cloned()),
        }
    }

    /// The problem being solved.
    pub fn problem(&self) -> &P {
        self.ctx.problem
    }

    /// The current iterate `x_k` (the final point once finished).
    pub fn x(&self) -> &[f64] {
        &self.it.point.x
    }

    /// Major iterations taken.
    pub fn iteration(&self) -> usize {
        self.it.iteration
    }

    /// The final status, once the run has ended.
    pub fn status(&self) -> Option<SqpStatus> {
        self.it.finished.as_ref().map(|f| f.status)
    }

    /// Performs one major iteration (QP, line search, BFGS update); `Some`
    /// with the final status once the run has ended (also on every later call).
    pub fn step(&mut self) -> Option<SqpStatus> {
        self.step_with(&mut |_| ControlFlow::Continue(()))
    }

    /// Like [`step`](Self::step), passing each new [`IterationRecord`] to
    /// `observer`; `ControlFlow::Break(())` ends the run with
    /// [`SqpStatus::UserStopped`].
    pub fn step_with(
        &mut self,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> Option<SqpStatus> {
        if let Some(f) = &self.it.finished {
            return Some(f.status);
        }
        self.iterate(observer);
        self.status()
    }

    /// Runs until the end and returns the solution.
    pub fn run(&mut self) -> SqpSolution {
        while self.step().is_none() {}
        self.solution()
    }

    /// Ends the run with [`SqpStatus::UserStopped`] at the current iterate
    /// (no-op if it has ended).
    pub fn interrupt(&mut self) {
        if self.it.finished.is_none() {
            let step = self.it.last_step.clone();
            let (penalty, elastic) = (self.it.last_penalty, self.it.last_elastic);
            self.finish(
                SqpStatus::UserStopped,
                step,
                f64::NAN,
                penalty,
                elastic,
                None,
                &mut |_| ControlFlow::Continue(()),
            );
        }
    }

    /// The solution at the current iterate: the final one once the run has
    /// ended, else with status [`SqpStatus::UserStopped`] (the run is not ended).
    pub fn solution(&self) -> SqpSolution {
        let (status, step, kkt, message) = match &self.it.finished {
            Some(f) => (f.status, f.step.as_ref(), f.kkt, f.message.clone()),
            None => (
                SqpStatus::UserStopped,
                self.it.last_step.as_ref(),
                f64::NAN,
                None,
            ),
        };
        let c = &self.ctx;
        let p = &self.it.point;
        let sf = c.sf;
        let (lambda_eq, lambda_ineq, lambda_lower, lambda_upper) = match step {
            Some(st) => (
                st.lam_e
                    .iter()
                    .zip(&c.se)
                    .map(|(l, s)| l * s / sf)
                    .collect(),
                st.lam_i
                    .iter()
                    .zip(&c.si)
                    .map(|(l, s)| l * s / sf)
                    .collect(),
                st.lam_l.iter().map(|l| l / sf).collect(),
                st.lam_u.iter().map(|l| l / sf).collect(),
            ),
            None => (
                vec![0.0; c.me],
                vec![0.0; c.mi],
                vec![0.0; c.n],
                vec![0.0; c.n],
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
            constraint_violation: c.violation(p),
            kkt_residual: kkt,
            iterations: self.it.iteration,
            evaluations: c.counts,
            history: c.history.clone(),
            eval_error: message,
        }
    }

    /// [`solution`](Self::solution), consuming the solver.
    pub fn into_solution(self) -> SqpSolution {
        self.solution()
    }

    /// Ends the run with `status`; the final record is passed to `observer`
    /// and kept in the history unless the status is `UserStopped`.
    #[allow(clippy::too_many_arguments)]
    fn finish(
        &mut self,
        status: SqpStatus,
        step: Option<QpStep>,
        kkt: f64,
        penalty: f64,
        elastic: bool,
        message: Option<String>,
        observer: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) {
        if status != SqpStatus::UserStopped {
            let rec = IterationRecord {
                iteration: self.it.iteration,
                objective: self.it.point.f_raw,
                constraint_violation: self.ctx.violation(&self.it.point),
                kkt_residual: kkt,
                step_length: 0.0,
                penalty,
                elastic,
                qp_failures: self.qp_failures_now(),
            };
            let _ = self.ctx.record(rec, observer);
        }
        self.it.finished = Some(Finished {
            status,
            step,
            kkt,
            message,
        });
    }

    /// Failed QP solves since the start of the current iteration.
    fn qp_failures_now(&self) -> usize {
        self.qp.failures + self.qp_el.as_ref().map_or(0, |q| q.failures) - self.qp_failures_mark
    }
}
