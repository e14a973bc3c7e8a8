//! What an SQP run carries between major iterations, and its serializable snapshot.

use serde::{Deserialize, Serialize};

use crate::qp::{QpOrigin, QpStep};
use crate::solution::{any_f64, EvalCounts, IterationRecord, SqpStatus};

/// Function values at one point (scaled).
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct Point {
    pub(super) x: Vec<f64>,
    /// Scaled objective.
    #[serde(with = "any_f64")]
    pub(super) f: f64,
    /// Unscaled objective.
    #[serde(with = "any_f64")]
    pub(super) f_raw: f64,
    pub(super) ce: Vec<f64>,
    pub(super) ci: Vec<f64>,
}

/// First derivatives at one point (scaled, row-major Jacobians).
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct Derivs {
    pub(super) g: Vec<f64>,
    pub(super) je: Vec<f64>,
    pub(super) ji: Vec<f64>,
}

/// How a finished solve ended.
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct Finished {
    pub(super) status: SqpStatus,
    /// QP multipliers (scaled problem) reported with the solution.
    pub(super) step: Option<QpStep>,
    #[serde(with = "any_f64")]
    pub(super) kkt: f64,
    pub(super) message: Option<String>,
}

/// The iteration's variables between two major iterations.
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct Iterate {
    pub(super) point: Point,
    pub(super) derivs: Derivs,
    /// BFGS approximation `B` of the Lagrangian Hessian (row-major).
    pub(super) hess: Vec<f64>,
    /// The next BFGS update is the first (initial sizing applies).
    pub(super) first_update: bool,
    /// l1 merit penalty weights.
    pub(super) mu_e: Vec<f64>,
    pub(super) mu_i: Vec<f64>,
    /// Elastic-QP penalty `ρ`.
    pub(super) rho: f64,
    /// Major iterations taken.
    pub(super) iteration: usize,
    /// Consecutive accepted iterations whose starting point passed the acceptable test
    /// ([`SqpSettings::acceptable_iterations`](crate::SqpSettings::acceptable_iterations)).
    #[serde(default)]
    pub(super) acceptable_streak: usize,
    /// The last QP step (its multipliers are reported on interruption).
    pub(super) last_step: Option<QpStep>,
    #[serde(with = "any_f64")]
    pub(super) last_penalty: f64,
    pub(super) last_elastic: bool,
    pub(super) finished: Option<Finished>,
}

/// Everything an SQP run needs to continue: iterate, last accepted
/// evaluation, multipliers, BFGS matrix, penalties, scaling, counters,
/// history and the data of the reused QP solvers. Serializable; resume with
/// [`Solver::resume`](crate::Solver::resume) (same problem and settings) to continue bit for bit.
#[derive(Clone, Serialize, Deserialize)]
pub struct SolverState {
    pub(super) n: usize,
    pub(super) me: usize,
    pub(super) mi: usize,
    /// Objective scale `s_f` and constraint row scales.
    pub(super) sf: f64,
    pub(super) se: Vec<f64>,
    pub(super) si: Vec<f64>,
    pub(super) counts: EvalCounts,
    pub(super) history: Vec<IterationRecord>,
    pub(super) iterate: Iterate,
    pub(super) qp_origin: Option<QpOrigin>,
    pub(super) elastic_qp_origin: Option<QpOrigin>,
}

impl SolverState {
    /// Major iterations taken.
    pub fn iteration(&self) -> usize {
        self.iterate.iteration
    }
    /// The current iterate `x_k`.
    pub fn x(&self) -> &[f64] {
        &self.iterate.point.x
    }
    /// `f(x_k)` (unscaled).
    pub fn objective(&self) -> f64 {
        self.iterate.point.f_raw
    }
    /// The final status, once the run has ended.
    pub fn status(&self) -> Option<SqpStatus> {
        self.iterate.finished.as_ref().map(|f| f.status)
    }
    /// Evaluation counts so far.
    pub fn evaluations(&self) -> EvalCounts {
        self.counts
    }
    /// History so far (empty if `record_history` is off).
    pub fn history(&self) -> &[IterationRecord] {
        &self.history
    }
}
