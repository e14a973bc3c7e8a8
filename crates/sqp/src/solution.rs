//! Solution, status, history and errors.

use crate::settings::SettingsError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Serde for an `f64` that may be non-finite: finite values as numbers,
/// `NaN`, `inf`, `-inf` as strings (JSON has no non-finite numbers).
pub(crate) mod any_f64 {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else if v.is_nan() {
            s.serialize_str("NaN")
        } else if *v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    struct F64Visitor;

    impl Visitor<'_> for F64Visitor {
        type Value = f64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a number, \"NaN\", \"inf\" or \"-inf\"")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
            match v {
                "NaN" => Ok(f64::NAN),
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
            }
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        d.deserialize_any(F64Visitor)
    }
}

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SqpStatus {
    /// The KKT test passed (stationarity, feasibility, complementarity), or a
    /// feasible iterate passed the predicted-objective-change test of
    /// [`SqpSettings::tol_objective`](crate::SqpSettings::tol_objective).
    Converged,
    /// A feasible point that passes the KKT test with stationarity and
    /// complementarity tolerances ×100 where no further progress is possible
    /// (the line search fails, typically at round-off level), or after
    /// [`SqpSettings::acceptable_iterations`](crate::SqpSettings::acceptable_iterations)
    /// such iterates in a row.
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
    /// No step could be computed. A QP that Clarabel fails (or stops early
    /// on) is retried with constraint rows scaled to unit gradient norm, then
    /// also with `B = I`; then the elastic QP is tried the same three ways, an
    /// early-stopped elastic result that lowers the elastic model is accepted,
    /// and the last resort is the Cauchy step of the elastic model
    /// `gᵀd + ½dᵀBd + ρ θ(c + J d)` along its projected steepest-descent
    /// direction. So this status needs non-finite QP data.
    NumericalTrouble,
    /// The evaluation at the start point failed (an `Err` or non-finite
    /// values); the message is [`SqpSolution::eval_error`].
    EvaluationFailure,
    /// The observer asked to stop, or [`Solver::interrupt`](crate::Solver::interrupt)
    /// was called; `x` is the last accepted iterate.
    UserStopped,
}

impl SqpStatus {
    /// `true` for [`SqpStatus::Converged`].
    pub fn is_converged(self) -> bool {
        self == SqpStatus::Converged
    }
}

/// Evaluation counts.
///
/// Each evaluation at a new point (the start point, every line-search trial
/// and second-order-correction point) counts one `objective` (and one
/// `constraints` if there are constraints); each evaluation with derivatives
/// (the start point, every accepted iterate) counts one `gradient` (and one
/// `jacobian`). An accepted trial point is evaluated a second time, with
/// derivatives, so [`calls`](Self::calls) `= objective + gradient − 1`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EvalCounts {
    /// Points at which objective and constraint values were evaluated.
    pub objective: usize,
    /// Evaluations with derivatives.
    pub gradient: usize,
    /// Points at which constraint values were evaluated (0 without constraints).
    pub constraints: usize,
    /// Evaluations with constraint Jacobians (0 without constraints).
    pub jacobian: usize,
    /// Calls to [`FusedProblem::evaluate`](crate::FusedProblem::evaluate).
    pub calls: usize,
}

/// One major iteration, as recorded in the history and passed to the observer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration index (0 = start point).
    pub iteration: usize,
    /// Objective `f(x_k)` (unscaled).
    #[serde(with = "any_f64")]
    pub objective: f64,
    /// Constraint violation `max(‖c_E‖∞, ‖max(c_I, 0)‖∞)` at `x_k` (unscaled).
    #[serde(with = "any_f64")]
    pub constraint_violation: f64,
    /// KKT residual at `x_k`: max of the stationarity residual (relative) and complementarity.
    #[serde(with = "any_f64")]
    pub kkt_residual: f64,
    /// Step length `α` taken from `x_k` (0 if none was taken).
    #[serde(with = "any_f64")]
    pub step_length: f64,
    /// Largest l1 merit penalty weight `max_i ν_i` used for the step.
    #[serde(with = "any_f64")]
    pub penalty: f64,
    /// `true` if the step came from the elastic QP (inconsistent linearization).
    pub elastic: bool,
    /// QP solves of this iteration that Clarabel failed or stopped early
    /// (each was followed by a fallback, see [`SqpStatus::NumericalTrouble`]).
    pub qp_failures: usize,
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
    /// Message of the failed start-point evaluation
    /// ([`SqpStatus::EvaluationFailure`]), else `None`.
    pub eval_error: Option<String>,
}
