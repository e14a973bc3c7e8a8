//! What a task map holds: per grid point the statistics of every metric over the
//! configurations that reach it, and how accurately they were found.

use super::PlaneGrid;
use artisan_opspace::{CostWeights, Settings};
use serde::{Deserialize, Serialize};

/// A metric's name and unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricInfo {
    /// Name, as in [`METRICS`](artisan_opspace::METRICS).
    pub name: String,
    /// Unit.
    pub unit: String,
}

/// Statistics of one metric over the non-singular configurations of one point, in the
/// metric's unit. Only finite values count (κ is +∞ when a σ_min is 0): `n_nonfinite` says how
/// many were left out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricSummary {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Plain mean of the values.
    pub mean: f64,
    /// Number of finite values.
    pub n: usize,
    /// Number of non-finite values left out.
    pub n_nonfinite: usize,
}

/// The extreme values of the chosen metric at one point and the configurations (rad or m,
/// model joint order) where they occur.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extremes {
    /// The metric's name.
    pub metric: String,
    /// Smallest value.
    pub min_value: f64,
    /// A configuration with the smallest value (the first found).
    pub min_config: Vec<f64>,
    /// Largest value.
    pub max_value: f64,
    /// A configuration with the largest value (the first found).
    pub max_config: Vec<f64>,
}

/// One configuration of a point's family (with [`TaskMapOptions::keep_configurations`](super::TaskMapOptions::keep_configurations)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Configuration {
    /// Joint positions, rad or m, model joint order.
    pub q: Vec<f64>,
    /// Flagged singular by the metrics (left out of the statistics).
    pub singular: bool,
    /// ‖x* − x(q)‖ on the task rows, m.
    pub position_error: f64,
}

/// The result at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointResult {
    /// Grid indices (i along u, j along v).
    pub index: [usize; 2],
    /// In-plane coordinates (s, t), m.
    pub plane: [f64; 2],
    /// Target position x*, world, m.
    pub position: [f64; 3],
    /// At least one configuration reaches x*.
    pub reachable: bool,
    /// Number of configurations found (IK branches, or self-motion samples).
    pub n_configs: usize,
    /// Of these, how many were flagged singular.
    pub n_singular: usize,
    /// Largest ‖x* − x(q)‖ over the configurations, m (`None` when unreachable).
    pub max_position_error: Option<f64>,
    /// A self-motion walk stopped at [`TaskMapOptions::max_self_motion_steps`](super::TaskMapOptions::max_self_motion_steps): the family
    /// may be incomplete.
    pub truncated: bool,
    /// Per metric (order of [`TaskMap::metrics`]), statistics over the non-singular
    /// configurations; `None` when there is no such configuration with a finite value.
    pub metrics: Vec<Option<MetricSummary>>,
    /// Extremes of the chosen metric with their configurations.
    pub extremes: Option<Extremes>,
    /// Every configuration, with [`TaskMapOptions::keep_configurations`](super::TaskMapOptions::keep_configurations).
    pub configurations: Option<Vec<Configuration>>,
}

/// How accurate the map is, as computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Accuracy {
    /// Every configuration reaches its point to better than this, m (task rows).
    pub position_tolerance: f64,
    /// The largest position error of any configuration of the map, m.
    pub max_position_error: f64,
    /// IK seeds per point.
    pub n_seeds: usize,
    /// How the seeds are chosen.
    pub seeds: String,
    /// Redundancy r = n − m.
    pub redundancy: usize,
    /// Self-motion sampling step, rad (joint-space Euclidean); `None` when r = 0.
    pub self_motion_step: Option<f64>,
    /// Joint-space tolerance under which two IK branches are the same, rad (r = 0).
    pub dedup_tolerance: f64,
    /// Number of points with a truncated walk.
    pub n_truncated: usize,
    /// The above in words.
    pub statement: String,
}

/// A task-space map (see the module documentation). Serializes to JSON without NaN or ∞.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskMap {
    /// Robot name.
    pub robot: String,
    /// Tip link.
    pub tip_link: String,
    /// Active joints, the order of every configuration.
    pub joints: Vec<String>,
    /// Jacobian rows of the task (0-2: world x, y, z of the operational point).
    pub rows: Vec<usize>,
    /// Metric settings used.
    pub settings: Settings,
    /// Cost weights used.
    pub weights: CostWeights,
    /// The grid.
    pub grid: PlaneGrid,
    /// Metrics reported, in order.
    pub metrics: Vec<MetricInfo>,
    /// Accuracy statement.
    pub accuracy: Accuracy,
    /// Number of reachable points.
    pub n_reachable: usize,
    /// Per grid point, in grid order `k = j·nu + i`.
    pub points: Vec<PointResult>,
}

/// Which value of the self-motion a position-space average takes at each point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pick {
    /// The smallest value over the configurations.
    Min,
    /// The mean over the configurations.
    Mean,
    /// The largest value over the configurations.
    Max,
}

impl TaskMap {
    /// The result at grid indices (i, j).
    pub fn at(&self, i: usize, j: usize) -> &PointResult {
        &self.points[j * self.grid.nu + i]
    }

    /// Index of a metric by name.
    pub fn metric_index(&self, name: &str) -> Option<usize> {
        self.metrics.iter().position(|m| m.name == name)
    }

    /// The plain mean over the grid points that have a summary of metric `metric` of its
    /// min, mean or max over the self-motion (SPEC §4, task-space form), with the number of
    /// points used; `None` when no point has one.
    pub fn position_average(&self, metric: usize, pick: Pick) -> Option<(f64, usize)> {
        let (mut s, mut n) = (0.0, 0usize);
        for p in &self.points {
            if let Some(Some(m)) = p.metrics.get(metric) {
                s += match pick {
                    Pick::Min => m.min,
                    Pick::Mean => m.mean,
                    Pick::Max => m.max,
                };
                n += 1;
            }
        }
        (n > 0).then(|| (s / n as f64, n))
    }
}

/// The configurations that reach one position (see [`reaching_configurations`](super::reaching_configurations)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Family {
    /// Number of joints n (the stride of `q`).
    pub n_joints: usize,
    /// The configurations, flattened: configuration k is `q[k·n .. (k+1)·n]`, rad or m.
    pub q: Vec<f64>,
    /// ‖x* − x(q)‖ on the task rows of each configuration, m.
    pub position_errors: Vec<f64>,
    /// Redundancy r = n − m.
    pub redundancy: usize,
    /// Number of seeds that converged.
    pub n_converged_seeds: usize,
    /// Number of continuation walks started (r ≥ 1).
    pub n_walks: usize,
    /// Some walk stopped at the step limit.
    pub truncated: bool,
}

impl Family {
    /// Number of configurations.
    pub fn len(&self) -> usize {
        self.position_errors.len()
    }
    /// Whether no configuration was found (the point is unreachable).
    pub fn is_empty(&self) -> bool {
        self.position_errors.is_empty()
    }
    /// Configuration `k`.
    pub fn config(&self, k: usize) -> &[f64] {
        &self.q[k * self.n_joints..(k + 1) * self.n_joints]
    }
    /// The configurations in order.
    pub fn configs(&self) -> impl Iterator<Item = &[f64]> {
        self.q.chunks_exact(self.n_joints.max(1))
    }
}
