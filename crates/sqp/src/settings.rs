//! Solver settings and their validated builder.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// An invalid setting value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SettingsError {
    /// A setting is out of its admissible range.
    #[error("invalid setting `{name}` = {value}: {requirement}")]
    InvalidValue {
        /// Setting name.
        name: &'static str,
        /// Offending value (as `f64`).
        value: f64,
        /// Admissible range.
        requirement: &'static str,
    },
}

/// SQP settings. Build with [`SqpSettings::builder`] (validated) or use
/// [`SqpSettings::default`]. Defaults are given per field. Serializable (to
/// keep with a [`SolverState`](crate::SolverState)); a deserialized value is
/// checked by [`validate`](Self::validate) when a solve starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SqpSettings {
    /// Maximum number of major (QP) iterations. Default `200`.
    pub max_iter: usize,
    /// Stationarity tolerance: `‖∇f + J_Eᵀλ_E + J_Iᵀλ_I + λ_u − λ_l‖∞ ≤ tol · max(1, ‖∇f‖∞)`
    /// on the scaled problem. Default `1e-6`.
    pub tol_stationarity: f64,
    /// Feasibility tolerance on the unscaled constraints:
    /// `max(‖c_E‖∞, ‖max(c_I, 0)‖∞) ≤ tol`. Default `1e-8`.
    pub tol_feasibility: f64,
    /// Complementarity tolerance: `max_i |λ_i c_i|` over inequalities and
    /// finite bounds (scaled problem). Default `1e-6`.
    pub tol_complementarity: f64,
    /// Objective (predicted-change) tolerance of the second convergence test,
    /// the relative form of SLSQP's/NLPQL's: a feasible iterate (within
    /// `tol_feasibility`, complementarity within `tol_complementarity`) is also
    /// converged when the QP step `d` just computed predicts a first-order change
    /// of the l1 merit model `|∇fᵀd| + Σ|λ_i c_i| ≤ tol · max(1, |f|)` (scaled
    /// problem) and the stationarity residual is within
    /// `10 · tol_stationarity`. Near a solution `f − f*` is of the size of that
    /// predicted change, so this stops one major iteration (one objective
    /// evaluation) earlier than the plain KKT test when `f` is already accurate
    /// to about `tol` relative. `0` disables the test. Default `1e-9`.
    pub tol_objective: f64,
    /// Infeasibility tolerance: the problem is declared infeasible when the
    /// linearized constraints are inconsistent and the elastic QP predicts a
    /// reduction of the l1 violation `θ` below `tol · max(1, θ)`. Default `1e-9`.
    pub tol_infeasibility: f64,
    /// Maximum number of trial points per line search. Default `40`.
    pub max_line_search: usize,
    /// Armijo sufficient-decrease constant `η`: accept `φ(x+αd) ≤ φ(x) + η α Dφ(x; d)`,
    /// in `(0, 0.5)`. Default `1e-4`.
    pub armijo: f64,
    /// Smallest step length before the line search gives up, in `(0, 1)`. Default `1e-12`.
    pub min_step_length: f64,
    /// Powell damping threshold `δ` of the BFGS update: if `sᵀy < δ sᵀBs`,
    /// `y` is replaced by `θy + (1−θ)Bs` with `θ = (1−δ) sᵀBs / (sᵀBs − sᵀy)`.
    /// In `[0, 1)`. Default `0.2`.
    pub bfgs_damping: f64,
    /// If the first line search backtracked (`α < 1`), rescale the identity
    /// initial Hessian to `(sᵀy / sᵀs) I` before the first BFGS update
    /// (Oren–Luenberger sizing: the curvature measured along the first step).
    /// Default `true`.
    pub initial_hessian_scaling: bool,
    /// Restricted self-scaling of the BFGS update (Al-Baali): before every
    /// update but the first, `B` is multiplied by
    /// `τ = min(1, max(sᵀy / sᵀBs, 0.01))`, so the update is
    /// `B ← τ (B − BssᵀB/sᵀBs) + rrᵀ/sᵀr` (Powell damping then measured
    /// against `τB`). When the curvature measured along the step is smaller
    /// than `B`'s, every eigenvalue is shrunk at once, instead of the one
    /// direction `s` per update of plain BFGS, which corrects a too-large `B`
    /// only slowly; `B` is never enlarged (`τ ≤ 1`). Default `true`.
    pub bfgs_self_scaling: bool,
    /// Try a second-order correction when the full step is rejected (Maratos
    /// effect); the corrected point is evaluated only when the correction is no
    /// longer than the step (∞-norm). Default `true`.
    pub second_order_correction: bool,
    /// Scale objective and constraints by gradient norms at the start point:
    /// `s = min(1, max_gradient / ‖∇(·)‖∞)`. Default `true`.
    pub scaling: bool,
    /// Target gradient norm of the scaling (see [`scaling`](Self::scaling)), `> 0`. Default `100`.
    pub max_gradient: f64,
    /// Initial l1 penalty of the elastic QP (scaled problem), `> 0`. Default `100`.
    pub elastic_penalty: f64,
    /// Largest elastic penalty; the penalty grows ×10 per elastic iteration up to it. Default `1e8`.
    pub elastic_penalty_max: f64,
    /// A feasible iterate with `f(x) <` this value stops with
    /// [`SqpStatus::Unbounded`](crate::SqpStatus::Unbounded). Default `-1e20`.
    pub unbounded_objective: f64,
    /// Feasible iterates with `‖x‖∞ >` this value stop with `Unbounded`. Default `1e10`.
    pub unbounded_x: f64,
    /// Maximum interior-point iterations per Clarabel QP. Default `100`.
    pub qp_max_iter: u32,
    /// Clarabel gap and feasibility tolerances. Default `1e-10`.
    pub qp_tolerance: f64,
    /// Reuse the Clarabel solver across iterations by updating `P`, `q`, `A`, `b`
    /// in place (same sparsity pattern). Default `true`.
    pub reuse_qp_structure: bool,
    /// Keep the per-iteration history in the solution. Default `true`.
    pub record_history: bool,
    /// The run ends as [`SqpStatus::Acceptable`](crate::SqpStatus::Acceptable) after this many
    /// consecutive iterates that are feasible (`tol_feasibility`, not elastic) with
    /// stationarity and complementarity within 100 × their tolerances (IPOPT's
    /// `acceptable_iter`): where the objective has a kink at the solution (a largest
    /// eigenvalue or singular value that two branches share), BFGS steps keep the residual at
    /// that level without reaching the tolerance. `0` disables the test. Default `15`.
    #[serde(default = "default_acceptable_iterations")]
    pub acceptable_iterations: usize,
}

impl Default for SqpSettings {
    fn default() -> Self {
        Self {
            max_iter: 200,
            tol_stationarity: 1e-6,
            tol_feasibility: 1e-8,
            tol_complementarity: 1e-6,
            tol_objective: 1e-9,
            tol_infeasibility: 1e-9,
            max_line_search: 40,
            armijo: 1e-4,
            min_step_length: 1e-12,
            bfgs_damping: 0.2,
            initial_hessian_scaling: true,
            bfgs_self_scaling: true,
            second_order_correction: true,
            scaling: true,
            max_gradient: 100.0,
            elastic_penalty: 100.0,
            elastic_penalty_max: 1e8,
            unbounded_objective: -1e20,
            unbounded_x: 1e10,
            qp_max_iter: 100,
            qp_tolerance: 1e-10,
            reuse_qp_structure: true,
            record_history: true,
            acceptable_iterations: default_acceptable_iterations(),
        }
    }
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(SettingsError::InvalidValue {
            name,
            value,
            requirement,
        })
    }
}

impl SqpSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> SqpSettingsBuilder {
        SqpSettingsBuilder {
            settings: Self::default(),
        }
    }

    /// Checks every value against its admissible range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check("max_iter", self.max_iter as f64, self.max_iter > 0, "> 0")?;
        check(
            "tol_stationarity",
            self.tol_stationarity,
            pos(self.tol_stationarity),
            "finite, > 0",
        )?;
        check(
            "tol_feasibility",
            self.tol_feasibility,
            pos(self.tol_feasibility),
            "finite, > 0",
        )?;
        check(
            "tol_complementarity",
            self.tol_complementarity,
            pos(self.tol_complementarity),
            "finite, > 0",
        )?;
        check(
            "tol_objective",
            self.tol_objective,
            self.tol_objective.is_finite() && self.tol_objective >= 0.0,
            "finite, >= 0",
        )?;
        check(
            "tol_infeasibility",
            self.tol_infeasibility,
            pos(self.tol_infeasibility),
            "finite, > 0",
        )?;
        check(
            "max_line_search",
            self.max_line_search as f64,
            self.max_line_search > 0,
            "> 0",
        )?;
        check(
            "armijo",
            self.armijo,
            self.armijo > 0.0 && self.armijo < 0.5,
            "in (0, 0.5)",
        )?;
        check(
            "min_step_length",
            self.min_step_length,
            self.min_step_length > 0.0 && self.min_step_length < 1.0,
            "in (0, 1)",
        )?;
        check(
            "bfgs_damping",
            self.bfgs_damping,
            self.bfgs_damping >= 0.0 && self.bfgs_damping < 1.0,
            "in [0, 1)",
        )?;
        check(
            "max_gradient",
            self.max_gradient,
            pos(self.max_gradient),
            "finite, > 0",
        )?;
        check(
            "elastic_penalty",
            self.elastic_penalty,
            pos(self.elastic_penalty),
            "finite, > 0",
        )?;
        check(
            "elastic_penalty_max",
            self.elastic_penalty_max,
            pos(self.elastic_penalty_max) && self.elastic_penalty_max >= self.elastic_penalty,
            "finite, >= elastic_penalty",
        )?;
        check(
            "unbounded_objective",
            self.unbounded_objective,
            !self.unbounded_objective.is_nan(),
            "not NaN",
        )?;
        check(
            "unbounded_x",
            self.unbounded_x,
            self.unbounded_x > 0.0,
            "> 0",
        )?;
        check(
            "qp_max_iter",
            f64::from(self.qp_max_iter),
            self.qp_max_iter > 0,
            "> 0",
        )?;
        check(
            "qp_tolerance",
            self.qp_tolerance,
            pos(self.qp_tolerance) && self.qp_tolerance < 1e-2,
            "in (0, 1e-2)",
        )?;
        Ok(())
    }
}

/// Builder for [`SqpSettings`]; [`build`](Self::build) validates.
#[derive(Debug, Clone)]
pub struct SqpSettingsBuilder {
    settings: SqpSettings,
}

macro_rules! setter {
    ($($name:ident : $t:ty),* $(,)?) => {
        $(
            #[doc = concat!("Sets [`SqpSettings::", stringify!($name), "`].")]
            pub fn $name(mut self, value: $t) -> Self {
                self.settings.$name = value;
                self
            }
        )*
    };
}

fn default_acceptable_iterations() -> usize {
    15
}

impl SqpSettingsBuilder {
    setter!(
        max_iter: usize,
        tol_stationarity: f64,
        tol_feasibility: f64,
        tol_complementarity: f64,
        tol_objective: f64,
        tol_infeasibility: f64,
        max_line_search: usize,
        armijo: f64,
        min_step_length: f64,
        bfgs_damping: f64,
        initial_hessian_scaling: bool,
        bfgs_self_scaling: bool,
        second_order_correction: bool,
        scaling: bool,
        max_gradient: f64,
        elastic_penalty: f64,
        elastic_penalty_max: f64,
        unbounded_objective: f64,
        unbounded_x: f64,
        qp_max_iter: u32,
        qp_tolerance: f64,
        reuse_qp_structure: bool,
        record_history: bool,
        acceptable_iterations: usize,
    );

    /// Sets all three KKT tolerances (stationarity, feasibility, complementarity) to `tol`.
    pub fn tolerance(mut self, tol: f64) -> Self {
        self.settings.tol_stationarity = tol;
        self.settings.tol_feasibility = tol;
        self.settings.tol_complementarity = tol;
        self
    }

    /// Validates and returns the settings.
    pub fn build(self) -> Result<SqpSettings, SettingsError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}
