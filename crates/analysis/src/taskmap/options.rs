//! The options of a task map.

use artisan_opspace::METRICS;
use artisan_workspace::{Error, Result};
use serde::{Deserialize, Serialize};

/// Options of [`task_map`](super::task_map) and [`reaching_configurations`](super::reaching_configurations); `Default` gives the values below.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskMapOptions {
    /// A configuration reaches x* when ‖x* − x(q)‖ on the task rows is below this, m
    /// (default 1e-10).
    pub position_tolerance: f64,
    /// Number of IK seeds per grid point: the first points of an Owen-scrambled Sobol
    /// sequence over the joint box (default 64).
    pub n_seeds: usize,
    /// Scramble seed of the Sobol seeds (default 0).
    pub seed: u64,
    /// Largest number of Levenberg-Marquardt iterations per seed (default 100).
    pub max_iterations: usize,
    /// Two IK branches of a non-redundant arm closer than this in joint space (Euclidean, rad)
    /// are the same (default 1e-6).
    pub dedup_tolerance: f64,
    /// Redundant arm: step of the self-motion continuation, Euclidean norm in joint space, rad
    /// (default 0.02). Consecutive family members are this far apart (less at a joint limit).
    pub self_motion_step: f64,
    /// Redundant arm: largest number of steps of one continuation walk (default 5000); a walk
    /// that stops there marks its point [`PointResult::truncated`](super::PointResult::truncated).
    pub max_self_motion_steps: usize,
    /// Gauss-Newton iterations of the re-projection after each predictor step (default 8).
    pub corrector_iterations: usize,
    /// The metric (a name of [`METRICS`]) whose extreme configurations are reported per
    /// point; `None`: none (default `Some("norm_Lambda")`, the largest eigenvalue of Λ).
    pub extreme_metric: Option<String>,
    /// Keep every configuration of every point in the output (default false: large).
    pub keep_configurations: bool,
}

impl Default for TaskMapOptions {
    fn default() -> Self {
        TaskMapOptions {
            position_tolerance: 1e-10,
            n_seeds: 64,
            seed: 0,
            max_iterations: 100,
            dedup_tolerance: 1e-6,
            self_motion_step: 0.02,
            max_self_motion_steps: 5000,
            corrector_iterations: 8,
            extreme_metric: Some("norm_Lambda".into()),
            keep_configurations: false,
        }
    }
}

impl TaskMapOptions {
    /// Checks every field.
    ///
    /// # Errors
    /// [`Error::InvalidOptions`].
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::InvalidOptions(format!("task map: {s}")));
        if !(self.position_tolerance.is_finite() && self.position_tolerance > 0.0) {
            return bad(format!(
                "position tolerance {} must be > 0",
                self.position_tolerance
            ));
        }
        if self.n_seeds == 0 || self.n_seeds > u32::MAX as usize {
            return bad(format!("{} seeds", self.n_seeds));
        }
        if self.max_iterations == 0 || self.corrector_iterations == 0 {
            return bad("iteration counts must be ≥ 1".into());
        }
        if !(self.dedup_tolerance.is_finite() && self.dedup_tolerance > 0.0) {
            return bad(format!(
                "dedup tolerance {} must be > 0",
                self.dedup_tolerance
            ));
        }
        if !(self.self_motion_step.is_finite() && self.self_motion_step > 0.0) {
            return bad(format!(
                "self-motion step {} must be > 0",
                self.self_motion_step
            ));
        }
        if let Some(m) = &self.extreme_metric {
            if metric_index(m).is_none() {
                return bad(format!("unknown metric {m:?}"));
            }
        }
        Ok(())
    }
}

/// Index of a metric name in [`METRICS`].
pub fn metric_index(name: &str) -> Option<usize> {
    METRICS.iter().position(|d| d.name == name)
}
