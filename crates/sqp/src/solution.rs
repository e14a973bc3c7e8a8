//! Solution, status, history and errors.

use crate::settings::SettingsError;
use thiserror::Error;

/// Misuse of the solver (the problem was not attempted).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SqpError {
    /// The problem has no variables.
    #[error("problem has no variables")]
    EmptyProblem,
    /// A vector has the wrong length.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A bound pair is invalid (`l > u`, NaN, `l = +∞` or `u = −∞`).
    #[error("invalid bounds for variable {index}: [{lower}, {upper}]")]
    InvalidBounds {
        /// Variable index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The start point has a non-finite entry.
    #[error("start point entry {index} is not finite")]
    NonFiniteStart {
        /// Entry index.
        index: usize,
    },
    /// Invalid settings.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SqpStatus {
    /// The KKT test passed (stationarity, feasibility, complementarity), or a
    /// feasible iterate passed the predicted-objective-change test of
    /// [`SqpSettings::tol_objective`](crate::SqpSettings::tol_objective).
    Converged,
    /// No further progress is possible (the line search fails, typically at
    /// round-off level) at a feasible point that passes the KKT test with
    /// stationarity and complementarity tolerances ×100.
    Acceptable,
    /// `max_iter` major iterations without convergence.
    MaxIterations,
    /// The constraints appear infeasible: `x` is a (local) minimizer of the
    /// l1 constraint violation, which is positive.
    Infeasible,
    /// The objective decreases without bound on the feasible set
    /// (`f < unbounded_objective` or `‖x‖∞ > unbounded_x` at a feasible iterate).
    Unbounded,
    /// The line search found no acceptable step.
    LineSearchFailure,
    /// The QP subproblem could not be solved (Clarabel failure, NaN data).
    NumericalTrouble,
    /// The user's functions returned non-finite values at the start point.
    EvaluationFailure,
    /// The observer callback asked to stop.
    UserStopped,
}

impl SqpStatus {
    /// `true` for [`SqpStatus::Converged`].
    pub fn is_converged(self) -> bool {
        self == SqpStatus::Converged
    }
}

/// Numbers of calls to the user's functions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EvalCounts {
    /// Calls to `objective`.
    pub objective: usize,
    /// Calls to `gradient`.
    pub gradient: usize,
    /// Calls to the constraint functions (equality and inequality together count one).
    pub constraints: usize,
    /// Calls to the Jacobians (equality and inequality together count one).
    pub jacobian: usize,
}

/// One major iteration, as recorded in the history and passed to the observer.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationRecord {
    /// Iteration index (0 = start point).
    pub iteration: usize,
    /// Objective `f(x_k)` (unscaled).
    pub objective: f64,
    /// Constraint violation `max(‖c_E‖∞, ‖max(c_I, 0)‖∞)` at `x_k` (unscaled).
    pub constraint_violation: f64,
    /// KKT residual at `x_k`: max of the stationarity residual (relative) and complementarity.
    pub kkt_residual: f64,
    /// Step length `α` taken from `x_k` (0 if none was taken).
    pub step_length: f64,
    /// Largest l1 merit penalty weight `max_i ν_i` used for the step.
    pub penalty: f64,
    /// `true` if the step came from the elastic QP (inconsistent linearization).
    pub elastic: bool,
}

/// Result of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct SqpSolution {
    /// Final status.
    pub status: SqpStatus,
    /// Final iterate (within the bounds).
    pub x: Vec<f64>,
    /// Objective value at `x`.
    pub f: f64,
    /// Multipliers of `c_E` (Lagrangian `L = f + λ_Eᵀc_E + λ_Iᵀc_I + λ_uᵀ(x−u) + λ_lᵀ(l−x)`).
    pub lambda_eq: Vec<f64>,
    /// Multipliers of `c_I`, `≥ 0`.
    pub lambda_ineq: Vec<f64>,
    /// Multipliers of the lower bounds, `≥ 0` (0 for infinite bounds).
    pub lambda_lower: Vec<f64>,
    /// Multipliers of the upper bounds, `≥ 0` (0 for infinite bounds).
    pub lambda_upper: Vec<f64>,
    /// Constraint violation `max(‖c_E‖∞, ‖max(c_I, 0)‖∞)` at `x`.
    pub constraint_violation: f64,
    /// KKT residual at `x` (see [`IterationRecord::kkt_residual`]).
    pub kkt_residual: f64,
    /// Number of major iterations (QP steps taken).
    pub iterations: usize,
    /// Evaluation counts.
    pub evaluations: EvalCounts,
    /// Per-iteration history (empty if `record_history` is off).
    pub history: Vec<IterationRecord>,
}
