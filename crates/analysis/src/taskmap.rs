//! Task-space maps: the metrics over a plane of operational-point positions, with, at each
//! position, every configuration that reaches it (SPEC §4 "Redundancy", §7).
//!
//! For each point x* of a [`PlaneGrid`] (world coordinates, m) [`task_map`] finds the
//! configurations q with x(q) = x* on the task rows (position rows 0-2 of the Jacobian only):
//!
//! * **Inverse kinematics**: damped least squares (Levenberg-Marquardt on ½‖x* − x(q)‖², the
//!   Jacobian from [`artisan_dynamics::jacobian`]) from a deterministic set of seeds
//!   (Owen-scrambled Sobol points over the joint box). Joint limits are respected: a joint at
//!   a limit whose step points outward is locked for that step (active set), every step is
//!   clamped into the box. A revolute joint whose range is exactly 2π (or unbounded) is
//!   periodic: it wraps instead of clamping, and distances use the shorter way round.
//!   Converged when ‖x* − x(q)‖ < [`TaskMapOptions::position_tolerance`] (default 1e-10 m).
//! * **Non-redundant arm** (n = m): the family is the finite set of IK branches found from the
//!   seeds (e.g. elbow up and elbow down), deduplicated with
//!   [`TaskMapOptions::dedup_tolerance`] (rad, joint space).
//! * **Redundant arm** (n > m, redundancy r = n − m): the self-motion through each converged
//!   seed solution is traced by null-space continuation: predictor step of
//!   [`TaskMapOptions::self_motion_step`] (rad, Euclidean norm in joint space) along the unit
//!   null-space direction of J, then Gauss-Newton (minimum-norm) re-projection onto x*, until
//!   the walk reaches a joint limit (it lands on the limit), returns to a part of the family
//!   already traced (closed loop or another walk), passes a singularity, or takes
//!   [`TaskMapOptions::max_self_motion_steps`] steps (reported as truncated). Each walk starts
//!   in both directions of every null-space basis vector at its seed; later seeds that lie
//!   within one step of the traced family start no new walk. For r = 1 this samples the whole
//!   connected component of the self-motion through every seed at spacing ≈ one step; for
//!   r ≥ 2 it samples curves through the seeds (the null-space direction is transported by
//!   projecting the previous one), not the whole r-dimensional manifold.
//!
//! At each configuration the [`METRICS`] are evaluated (zero velocity); a
//! configuration flagged singular ([`artisan_opspace::Flags::is_singular`]) is counted and left
//! out of the statistics. Per point and metric the map reports min, max and mean over the
//! non-singular configurations (the mean is the plain mean of the samples: for r = 1
//! approximately the joint-space arc-length mean over the self-motion). The extreme values of
//! one chosen metric come with their configurations, so that a report can draw e.g. the
//! configuration with the largest eigenvalues of Λ, as the paper's inertia figure does.
//!
//! The grid points are computed in parallel with rayon, one scratch per worker, and collected
//! in grid order: every point is a pure function of its position, so the map is bit-for-bit
//! the same for any thread count.

#![allow(clippy::needless_range_loop)] // dense linear algebra reads clearer with indices

use crate::robot::{is_continuous, joint_ranges, rest_value, robot_request, write_metrics};
use artisan_dynamics::{forward_kinematics, jacobian, Data, JointKind, Model};
use artisan_opspace::METRICS;
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::{Error, Result, Sobol};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

const NM: usize = METRICS.len();

// ---------------------------------------------------------------------------------- grid

/// A rectangular grid of operational-point positions in a plane, world coordinates (m).
///
/// Point (i, j) is `origin + s_i u + t_j v` with `s_i` spaced evenly over `extent_u` (both
/// ends included; the midpoint when `nu = 1`) and `t_j` likewise over `extent_v`. Points are
/// numbered `k = j·nu + i` (u fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaneGrid {
    /// A point of the plane, world coordinates, m.
    pub origin: [f64; 3],
    /// First in-plane direction, unit, world axes.
    pub u: [f64; 3],
    /// Second in-plane direction, unit and orthogonal to `u`, world axes.
    pub v: [f64; 3],
    /// Number of points along `u` (≥ 1).
    pub nu: usize,
    /// Number of points along `v` (≥ 1).
    pub nv: usize,
    /// Range of the coordinate along `u`, m (lower ≤ upper).
    pub extent_u: (f64, f64),
    /// Range of the coordinate along `v`, m (lower ≤ upper).
    pub extent_v: (f64, f64),
}

impl PlaneGrid {
    /// The world x–z plane at y = `y0` (m): u = world x, v = world z, `nx × nz` points over
    /// `extent_x × extent_z` (m). At joint 1 = 0 this is the vertical plane of an arm whose
    /// first joint is vertical and whose links lie in that plane (ARTISAN, the planar 2R arm).
    pub fn xz(y0: f64, extent_x: (f64, f64), extent_z: (f64, f64), nx: usize, nz: usize) -> Self {
        PlaneGrid {
            origin: [0.0, y0, 0.0],
            u: [1.0, 0.0, 0.0],
            v: [0.0, 0.0, 1.0],
            nu: nx,
            nv: nz,
            extent_u: extent_x,
            extent_v: extent_z,
        }
    }

    /// The x–z plane at y = `y0` (m), `n × n` points over a square centred on the first
    /// joint's origin (x and z) with half-width 1.02 × [`reach_bound`] of `model` with the
    /// operational point of `settings`: the whole reachable section of the plane.
    pub fn covering_reach(model: &Model, settings: &Settings, y0: f64, n: usize) -> Self {
        let c = model
            .joints()
            .first()
            .map(|j| [j.origin_translation.x, j.origin_translation.z])
            .unwrap_or([0.0, 0.0]);
        let r = 1.02 * reach_bound(model, settings);
        Self::xz(y0, (c[0] - r, c[0] + r), (c[1] - r, c[1] + r), n, n)
    }

    /// The arm's vertical plane at joint 1 = 0 (SPEC §7): [`PlaneGrid::covering_reach`] at
    /// y0 = the world y of the operational point at q = 0 (each joint clamped into its
    /// limits): 0 for ARTISAN and the planar 2R arm, the shoulder offset for the PUMA 560.
    pub fn arm_plane(model: &Model, settings: &Settings, n: usize) -> Self {
        let q: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| rest_value(j.lower, j.upper))
            .collect();
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &q);
        let (p, _) = artisan_dynamics::operational_frame(model, &data, &settings.point.into());
        Self::covering_reach(model, settings, p.y, n)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nu * self.nv
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The in-plane coordinates (s, t) of point (i, j), m.
    pub fn coords(&self, i: usize, j: usize) -> (f64, f64) {
        let lerp = |(a, b): (f64, f64), k: usize, n: usize| {
            if n <= 1 {
                0.5 * (a + b)
            } else {
                a + (b - a) * (k as f64 / (n - 1) as f64)
            }
        };
        (
            lerp(self.extent_u, i, self.nu),
            lerp(self.extent_v, j, self.nv),
        )
    }

    /// Point number `k = j·nu + i`: its indices (i, j) and world position, m.
    pub fn point(&self, k: usize) -> ([usize; 2], [f64; 3]) {
        let (i, j) = (k % self.nu, k / self.nu);
        let (s, t) = self.coords(i, j);
        let p = std::array::from_fn(|a| self.origin[a] + s * self.u[a] + t * self.v[a]);
        ([i, j], p)
    }

    /// Checks sizes, finiteness, ordering of the extents and orthonormality of u, v (1e-9).
    ///
    /// # Errors
    /// [`Error::InvalidOptions`] naming the offending field.
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::InvalidOptions(format!("plane grid: {s}")));
        if self.nu == 0 || self.nv == 0 {
            return bad(format!("{} x {} points", self.nu, self.nv));
        }
        let all = self
            .origin
            .iter()
            .chain(&self.u)
            .chain(&self.v)
            .chain(&[
                self.extent_u.0,
                self.extent_u.1,
                self.extent_v.0,
                self.extent_v.1,
            ])
            .all(|x| x.is_finite());
        if !all {
            return bad("non-finite origin, direction or extent".into());
        }
        if self.extent_u.0 > self.extent_u.1 || self.extent_v.0 > self.extent_v.1 {
            return bad(format!(
                "extents {:?}, {:?} must be (lower, upper)",
                self.extent_u, self.extent_v
            ));
        }
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        if (dot(&self.u, &self.u) - 1.0).abs() > 1e-9
            || (dot(&self.v, &self.v) - 1.0).abs() > 1e-9
            || dot(&self.u, &self.v).abs() > 1e-9
        {
            return bad(format!(
                "u {:?} and v {:?} must be orthonormal",
                self.u, self.v
            ));
        }
        Ok(())
    }
}

/// An upper bound of the distance of the operational point from the first joint's origin, m:
/// the sum of the distances between consecutive joint origins, plus the operational point's
/// distance from the last one, plus the largest |travel| of each prismatic joint.
pub fn reach_bound(model: &Model, settings: &Settings) -> f64 {
    let joints = model.joints();
    let mut r: f64 = joints
        .iter()
        .skip(1)
        .map(|j| j.origin_translation.norm())
        .sum();
    r += joints
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .map(|j| j.lower.abs().max(j.upper.abs()))
        .filter(|x| x.is_finite())
        .sum::<f64>();
    r + model.operational_point(&settings.point.into()).norm()
}

// ------------------------------------------------------------------------------- options

/// Options of [`task_map`] and [`reaching_configurations`]; `Default` gives the values below.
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
    /// that stops there marks its point [`PointResult::truncated`].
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

// -------------------------------------------------------------------------------- output

/// A metric's name and unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricInfo {
    /// Name, as in [`METRICS`].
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

/// One configuration of a point's family (with [`TaskMapOptions::keep_configurations`]).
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
    /// A self-motion walk stopped at [`TaskMapOptions::max_self_motion_steps`]: the family
    /// may be incomplete.
    pub truncated: bool,
    /// Per metric (order of [`TaskMap::metrics`]), statistics over the non-singular
    /// configurations; `None` when there is no such configuration with a finite value.
    pub metrics: Vec<Option<MetricSummary>>,
    /// Extremes of the chosen metric with their configurations.
    pub extremes: Option<Extremes>,
    /// Every configuration, with [`TaskMapOptions::keep_configurations`].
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

/// The configurations that reach one position (see [`reaching_configurations`]).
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

// ------------------------------------------------------------------------------- solver

/// Cholesky solve of the symmetric positive definite M×M system `g y = b` in place (`b`
/// becomes `y`). False when a pivot is not positive relative to the diagonal's scale.
fn chol_solve<const M: usize>(g: &mut [[f64; M]; M], b: &mut [f64; M]) -> bool {
    let scale = (0..M).fold(0.0f64, |s, a| s.max(g[a][a].abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return false;
    }
    for c in 0..M {
        let mut d = g[c][c];
        for k in 0..c {
            d -= g[c][k] * g[c][k];
        }
        if d.is_nan() || d <= 1e-14 * scale {
            return false;
        }
        let d = d.sqrt();
        g[c][c] = d;
        for a in c + 1..M {
            let mut s = g[a][c];
            for k in 0..c {
                s -= g[a][k] * g[c][k];
            }
            g[a][c] = s / d;
        }
    }
    for a in 0..M {
        let mut s = b[a];
        for k in 0..a {
            s -= g[a][k] * b[k];
        }
        b[a] = s / g[a][a];
    }
    for a in (0..M).rev() {
        let mut s = b[a];
        for k in a + 1..M {
            s -= g[k][a] * b[k];
        }
        b[a] = s / g[a][a];
    }
    true
}

fn norm<const M: usize>(e: &[f64; M]) -> f64 {
    e.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The IK, continuation and joint-space geometry of one model and task, with scratch.
struct Solver<'a, const M: usize> {
    model: &'a Model,
    offset: [f64; 3],
    rows: [usize; M],
    lo: Vec<f64>,
    hi: Vec<f64>,
    periodic: Vec<bool>,
    data: Data,
    /// Jacobian columns (task rows) at the current iterate.
    jac: Vec<[f64; M]>,
    /// Jacobian columns at the last `eval`.
    jac_trial: Vec<[f64; M]>,
    dq: Vec<f64>,
    q_trial: Vec<f64>,
    active: Vec<bool>,
    tol: f64,
    max_iterations: usize,
    corrector_iterations: usize,
}

impl<'a, const M: usize> Solver<'a, M> {
    fn new(model: &'a Model, settings: &Settings, rows: [usize; M], o: &TaskMapOptions) -> Self {
        let n = model.nq();
        let (lo, hi) = joint_ranges(model);
        let mut periodic = vec![false; n];
        for (i, j) in model.joints().iter().enumerate() {
            let unbounded = is_continuous(j.lower, j.upper);
            periodic[i] = j.kind == JointKind::Revolute
                && (unbounded || ((hi[i] - lo[i]) - 2.0 * PI).abs() <= 1e-9);
        }
        Solver {
            model,
            offset: settings.point,
            rows,
            lo,
            hi,
            periodic,
            data: Data::new(model),
            jac: vec![[0.0; M]; n],
            jac_trial: vec![[0.0; M]; n],
            dq: vec![0.0; n],
            q_trial: vec![0.0; n],
            active: vec![false; n],
            tol: o.position_tolerance,
            max_iterations: o.max_iterations,
            corrector_iterations: o.corrector_iterations,
        }
    }

    fn n(&self) -> usize {
        self.lo.len()
    }

    /// Residual x* − x(q) on the task rows; the task-row Jacobian columns into `jac_trial`.
    fn eval(&mut self, q: &[f64], target: &[f64; M]) -> [f64; M] {
        forward_kinematics(self.model, &mut self.data, q);
        jacobian(self.model, &mut self.data, &self.offset.into());
        for (i, col) in self.jac_trial.iter_mut().enumerate() {
            for (a, c) in col.iter_mut().enumerate() {
                *c = self.data.jacobian[(self.rows[a], i)];
            }
        }
        std::array::from_fn(|a| target[a] - self.data.op_position[self.rows[a]])
    }

    /// Moves joint i into its range: wrap (periodic) or clamp.
    fn wrap_or_clamp(&self, i: usize, x: f64) -> f64 {
        if self.periodic[i] {
            if x < self.lo[i] || x >= self.hi[i] {
                self.lo[i] + (x - self.lo[i]).rem_euclid(2.0 * PI)
            } else {
                x
            }
        } else {
            x.clamp(self.lo[i], self.hi[i])
        }
    }

    /// dq = J_Fᵀ (J_F J_Fᵀ + λI)⁻¹ e over the free joints F into `self.dq` (the others 0),
    /// from `self.jac`; a joint at a limit whose step points outward leaves F. False when the
    /// system is singular.
    fn step(&mut self, q: &[f64], e: &[f64; M], lambda: f64) -> bool {
        let n = self.n();
        self.active.fill(false);
        for _ in 0..=n {
            let mut g = [[0.0; M]; M];
            for (col, _) in self.jac.iter().zip(&self.active).filter(|(_, &a)| !a) {
                for a in 0..M {
                    for c in 0..=a {
                        g[a][c] += col[a] * col[c];
                    }
                }
            }
            for a in 0..M {
                g[a][a] += lambda;
                for c in a + 1..M {
                    g[a][c] = g[c][a];
                }
            }
            let mut y = *e;
            if !chol_solve(&mut g, &mut y) {
                return false;
            }
            let mut blocked = false;
            for i in 0..n {
                if self.active[i] {
                    self.dq[i] = 0.0;
                    continue;
                }
                let d: f64 = (0..M).map(|a| self.jac[i][a] * y[a]).sum();
                self.dq[i] = d;
                if !self.periodic[i]
                    && ((q[i] >= self.hi[i] && d > 0.0) || (q[i] <= self.lo[i] && d < 0.0))
                {
                    self.active[i] = true;
                    blocked = true;
                }
            }
            if !blocked {
                return true;
            }
        }
        true
    }

    /// Levenberg-Marquardt from `q` (moved into the box first); on convergence `q` holds the
    /// solution, `self.jac` its Jacobian, and the position error is returned. Gives up after
    /// `max_iterations`, when λ exceeds 1e8 m², or after 5 accepted steps in a row that each
    /// reduce the error by less than 5 % (stagnation at a residual minimum).
    fn ik(&mut self, q: &mut [f64], target: &[f64; M]) -> Option<f64> {
        for i in 0..q.len() {
            q[i] = self.wrap_or_clamp(i, q[i]);
        }
        let mut e = self.eval(q, target);
        std::mem::swap(&mut self.jac, &mut self.jac_trial);
        let mut err = norm(&e);
        let mut lambda = 1e-3;
        // Accepted steps in a row that gained less than 5 %: a residual minimum that is not a
        // solution (the target is out of reach from here); at that rate the tolerance is not
        // reached within the iteration budget anyway.
        let mut slow = 0;
        for _ in 0..self.max_iterations {
            if err < self.tol {
                return Some(err);
            }
            if !self.step(q, &e, lambda) {
                return None;
            }
            let mut qt = std::mem::take(&mut self.q_trial);
            for i in 0..q.len() {
                qt[i] = self.wrap_or_clamp(i, q[i] + self.dq[i]);
            }
            let et = self.eval(&qt, target);
            let errt = norm(&et);
            if errt < err {
                slow = if errt > 0.95 * err { slow + 1 } else { 0 };
                q.copy_from_slice(&qt);
                std::mem::swap(&mut self.jac, &mut self.jac_trial);
                e = et;
                err = errt;
                lambda = (lambda * 0.1).max(1e-15);
            } else {
                lambda *= 10.0;
            }
            self.q_trial = qt;
            if lambda > 1e8 || slow >= 5 {
                return None;
            }
        }
        (err < self.tol).then_some(err)
    }

    /// Gauss-Newton (minimum-norm, λ = 0) re-projection of `q` onto the target, keeping it in
    /// the box; on success `self.jac` is the Jacobian at the result.
    fn correct(&mut self, q: &mut [f64], target: &[f64; M]) -> Option<f64> {
        for it in 0..=self.corrector_iterations {
            let e = self.eval(q, target);
            std::mem::swap(&mut self.jac, &mut self.jac_trial);
            let err = norm(&e);
            if err < self.tol {
                return Some(err);
            }
            if it == self.corrector_iterations || !err.is_finite() || !self.step(q, &e, 0.0) {
                return None;
            }
            for i in 0..q.len() {
                q[i] = self.wrap_or_clamp(i, q[i] + self.dq[i]);
            }
        }
        None
    }

    /// t ← (I − Jᵀ(JJᵀ)⁻¹J) t with `self.jac`; false at a singularity.
    fn project_null(&self, t: &mut [f64]) -> bool {
        let mut g = [[0.0; M]; M];
        let mut jt = [0.0; M];
        for (col, &ti) in self.jac.iter().zip(t.iter()) {
            for a in 0..M {
                jt[a] += col[a] * ti;
                for c in 0..M {
                    g[a][c] += col[a] * col[c];
                }
            }
        }
        if !chol_solve(&mut g, &mut jt) {
            return false;
        }
        for (col, ti) in self.jac.iter().zip(t.iter_mut()) {
            *ti -= (0..M).map(|a| col[a] * jt[a]).sum::<f64>();
        }
        true
    }

    /// An orthonormal basis of the null space of `self.jac` (r vectors), by pivoted
    /// Gram-Schmidt on the columns of the projector; fewer at a singularity.
    fn null_basis(&self, r: usize) -> Vec<Vec<f64>> {
        let n = self.n();
        let mut cols: Vec<Vec<f64>> = (0..n)
            .filter_map(|i| {
                let mut t = vec![0.0; n];
                t[i] = 1.0;
                self.project_null(&mut t).then_some(t)
            })
            .collect();
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(r);
        while basis.len() < r {
            let norms: Vec<f64> = cols.iter().map(|c| sq(c)).collect();
            let Some((best, &nb)) = norms.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))
            else {
                break;
            };
            if nb.sqrt() < 1e-8 {
                break;
            }
            let b: Vec<f64> = cols[best].iter().map(|x| x / nb.sqrt()).collect();
            for c in &mut cols {
                let d: f64 = c.iter().zip(&b).map(|(x, y)| x * y).sum();
                for (x, y) in c.iter_mut().zip(&b) {
                    *x -= d * y;
                }
            }
            basis.push(b);
        }
        basis
    }

    /// Joint-space distance, rad (periodic joints the shorter way round).
    fn dist(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..a.len() {
            let mut d = (a[i] - b[i]).abs();
            if self.periodic[i] {
                d = d.min(2.0 * PI - d);
            }
            s += d * d;
        }
        s.sqrt()
    }

    /// Whether some member of `fam` other than number `except` is closer to `q` than `r`.
    fn near(&self, fam: &[f64], q: &[f64], r: f64, except: usize) -> bool {
        fam.chunks_exact(q.len())
            .enumerate()
            .any(|(k, m)| k != except && self.dist(m, q) < r)
    }

    /// The largest s ≥ 0 with q + s t inside the box on the non-periodic joints.
    fn room(&self, q: &[f64], t: &[f64]) -> f64 {
        let mut s = f64::INFINITY;
        for i in 0..q.len() {
            if self.periodic[i] || t[i] == 0.0 {
                continue;
            }
            let lim = if t[i] > 0.0 { self.hi[i] } else { self.lo[i] };
            s = s.min(((lim - q[i]) / t[i]).max(0.0));
        }
        s
    }

    /// Continuation walk from family member `start` along the unit null-space direction `t`;
    /// appends the members it finds. Returns whether it stopped at the step limit.
    fn walk(
        &mut self,
        fam: &mut Vec<f64>,
        errs: &mut Vec<f64>,
        start: usize,
        mut t: Vec<f64>,
        target: &[f64; M],
        o: &TaskMapOptions,
    ) -> bool {
        let (h, dedup, max_steps) = (
            o.self_motion_step,
            o.dedup_tolerance,
            o.max_self_motion_steps,
        );
        let n = self.n();
        let mut prev = start;
        let mut q: Vec<f64> = fam[start * n..(start + 1) * n].to_vec();
        let mut qn = vec![0.0; n];
        let mut tn = vec![0.0; n];
        for _ in 0..max_steps {
            let room = self.room(&q, &t);
            let (mut s, mut at_limit) = if room < h { (room, true) } else { (h, false) };
            if s < 1e-3 * h {
                return false;
            }
            let mut found = None;
            for _ in 0..6 {
                for i in 0..n {
                    qn[i] = self.wrap_or_clamp(i, q[i] + s * t[i]);
                }
                if let Some(err) = self.correct(&mut qn, target) {
                    found = Some(err);
                    break;
                }
                s *= 0.5;
                at_limit = false;
            }
            let Some(err) = found else {
                return false;
            };
            // Reaching the traced family (a closed loop, or another walk) ends the walk; the
            // point is still kept, so that no gap is wider than one step.
            let merged = self.near(fam, &qn, 0.75 * h, prev);
            if merged && self.near(fam, &qn, dedup, usize::MAX) {
                return false;
            }
            fam.extend_from_slice(&qn);
            errs.push(err);
            prev = errs.len() - 1;
            if at_limit || merged {
                return false;
            }
            // Transport the direction: project the previous one onto the new null space.
            tn.copy_from_slice(&t);
            if !self.project_null(&mut tn) {
                return false;
            }
            let l = sq(&tn).sqrt();
            if l.is_nan() || l <= 1e-6 {
                return false;
            }
            for (a, b) in t.iter_mut().zip(&tn) {
                *a = b / l;
            }
            std::mem::swap(&mut q, &mut qn);
        }
        true
    }

    /// Every configuration reaching `target` from the seeds (flattened, n per seed).
    fn family(&mut self, seeds: &[f64], target: &[f64; M], o: &TaskMapOptions) -> Family {
        let n = self.n();
        let r = n.saturating_sub(M);
        let mut fam: Vec<f64> = Vec::new();
        let mut errs: Vec<f64> = Vec::new();
        let mut q = vec![0.0; n];
        let (mut n_conv, mut n_walks, mut truncated) = (0, 0, false);
        for seed in seeds.chunks_exact(n) {
            q.copy_from_slice(seed);
            let Some(err) = self.ik(&mut q, target) else {
                continue;
            };
            n_conv += 1;
            if r == 0 {
                if !self.near(&fam, &q, o.dedup_tolerance, usize::MAX) {
                    fam.extend_from_slice(&q);
                    errs.push(err);
                }
                continue;
            }
            if self.near(&fam, &q, o.self_motion_step, usize::MAX) {
                continue;
            }
            fam.extend_from_slice(&q);
            errs.push(err);
            let start = errs.len() - 1;
            n_walks += 1;
            for b in self.null_basis(r) {
                for sign in [1.0, -1.0] {
                    // `self.jac` is overwritten by each walk: restore it at the start.
                    let s0: Vec<f64> = fam[start * n..(start + 1) * n].to_vec();
                    self.eval(&s0, target);
                    std::mem::swap(&mut self.jac, &mut self.jac_trial);
                    let t: Vec<f64> = b.iter().map(|x| sign * x).collect();
                    truncated |= self.walk(&mut fam, &mut errs, start, t, target, o);
                }
            }
        }
        Family {
            n_joints: n,
            q: fam,
            position_errors: errs,
            redundancy: r,
            n_converged_seeds: n_conv,
            n_walks,
            truncated,
        }
    }
}

/// Squared Euclidean norm.
fn sq(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum()
}

/// The IK seeds: the first `n_seeds` scrambled Sobol points over the joint box, flattened.
fn seeds(model: &Model, o: &TaskMapOptions) -> Result<Vec<f64>> {
    let n = model.nq();
    let (lo, hi) = joint_ranges(model);
    let sobol = Sobol::scrambled(n, o.seed)?;
    let mut out = vec![0.0; n * o.n_seeds];
    for (k, s) in out.chunks_exact_mut(n.max(1)).enumerate() {
        sobol.point(k as u32, s);
        for i in 0..n {
            s[i] = lo[i] + (hi[i] - lo[i]) * s[i];
        }
    }
    Ok(out)
}

fn check_rows<const M: usize>(model: &Model, rows: &[usize; M]) -> Result<()> {
    if M == 0 || rows.iter().any(|&r| r > 2) || (1..M).any(|k| rows[..k].contains(&rows[k])) {
        return Err(Error::InvalidOptions(format!(
            "task map: rows {rows:?} must be distinct position rows 0-2"
        )));
    }
    if model.nq() == 0 {
        return Err(Error::InvalidOptions(
            "task map: the model has no joint".into(),
        ));
    }
    Ok(())
}

/// Every configuration of `model` whose operational point (`settings.point`, tip link frame)
/// is at `target` (world, m) on the task `rows`, found as [`task_map`] does at one grid point
/// (see the module documentation): the IK branches (r = 0) or the sampled self-motion (r ≥ 1).
///
/// # Errors
/// [`Error::InvalidOptions`] for bad options or rows (they must be distinct, in 0-2).
pub fn reaching_configurations<const M: usize>(
    model: &Model,
    settings: &Settings,
    rows: [usize; M],
    target: [f64; 3],
    options: &TaskMapOptions,
) -> Result<Family> {
    options.validate()?;
    check_rows(model, &rows)?;
    let seeds = seeds(model, options)?;
    let mut s = Solver::new(model, settings, rows, options);
    let t = std::array::from_fn(|a| target[rows[a]]);
    Ok(s.family(&seeds, &t, options))
}

/// Per-worker scratch of [`task_map`].
struct Worker<'a, const M: usize> {
    solver: Solver<'a, M>,
    data: Data,
    metrics: Metrics<f64, M>,
    qd: Vec<f64>,
}

#[derive(Clone, Copy)]
struct Acc {
    min: f64,
    max: f64,
    sum: f64,
    n: usize,
    nonfinite: usize,
}

/// The task-space map of `model` over `grid` (see the module documentation).
///
/// `rows` are the position rows of the task (e.g. `[0, 1, 2]`, or `[0, 2]` for an arm moving
/// in the x–z plane); the metrics use the same rows ([`Metrics::with_rows`]), `settings` and
/// `weights`, at zero velocity. Runs on the current rayon pool.
///
/// # Errors
/// [`Error::InvalidOptions`] for a bad grid, options, settings or rows.
pub fn task_map<const M: usize>(
    model: &Model,
    settings: &Settings,
    weights: &CostWeights,
    rows: [usize; M],
    grid: &PlaneGrid,
    options: &TaskMapOptions,
) -> Result<TaskMap> {
    task_map_cancellable(model, settings, weights, rows, grid, options, None)
        .map(|m| m.expect("a map without a cancel flag is never cancelled"))
}

/// [`task_map`] that stops when `cancel` is set (checked before each grid point): `Ok(None)`.
///
/// # Errors
/// As [`task_map`].
pub fn task_map_cancellable<const M: usize>(
    model: &Model,
    settings: &Settings,
    weights: &CostWeights,
    rows: [usize; M],
    grid: &PlaneGrid,
    options: &TaskMapOptions,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Option<TaskMap>> {
    let stop = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    grid.validate()?;
    options.validate()?;
    settings
        .validate()
        .map_err(|e| Error::InvalidOptions(format!("task map: {e}")))?;
    check_rows(model, &rows)?;
    let seeds = seeds(model, options)?;
    let extreme = options.extreme_metric.as_deref().and_then(metric_index);
    let n = model.nq();
    let r = n.saturating_sub(M);

    let points: Option<Vec<PointResult>> = (0..grid.len())
        .into_par_iter()
        .map_init(
            || Worker {
                solver: Solver::new(model, settings, rows, options),
                data: Data::new(model),
                metrics: Metrics::with_rows(model, rows),
                qd: vec![0.0; n],
            },
            |w, k| {
                if stop() {
                    return None;
                }
                let (index, position) = grid.point(k);
                let (s, t) = grid.coords(index[0], index[1]);
                let target = std::array::from_fn(|a| position[rows[a]]);
                let fam = w.solver.family(&seeds, &target, options);
                let mut acc = [Acc {
                    min: f64::INFINITY,
                    max: f64::NEG_INFINITY,
                    sum: 0.0,
                    n: 0,
                    nonfinite: 0,
                }; NM];
                let mut values = [0.0; NM];
                let mut n_singular = 0;
                let mut ext: Option<(f64, usize, f64, usize)> = None;
                let mut configs = options.keep_configurations.then(Vec::new);
                for (c, q) in fam.configs().enumerate() {
                    evaluate(
                        model,
                        &mut w.data,
                        &mut w.metrics,
                        settings,
                        weights,
                        q,
                        &w.qd,
                        robot_request(),
                    );
                    let singular = w.metrics.flags.is_singular();
                    if let Some(v) = configs.as_mut() {
                        v.push(Configuration {
                            q: q.to_vec(),
                            singular,
                            position_error: fam.position_errors[c],
                        });
                    }
                    if singular {
                        n_singular += 1;
                        continue;
                    }
                    write_metrics(&w.metrics, &mut values);
                    for (a, &x) in acc.iter_mut().zip(&values) {
                        if x.is_finite() {
                            a.min = a.min.min(x);
                            a.max = a.max.max(x);
                            a.sum += x;
                            a.n += 1;
                        } else {
                            a.nonfinite += 1;
                        }
                    }
                    if let Some(e) = extreme {
                        let x = values[e];
                        if x.is_finite() {
                            ext = Some(match ext {
                                None => (x, c, x, c),
                                Some((lo, il, hi, ih)) => {
                                    let (lo, il) = if x < lo { (x, c) } else { (lo, il) };
                                    let (hi, ih) = if x > hi { (x, c) } else { (hi, ih) };
                                    (lo, il, hi, ih)
                                }
                            });
                        }
                    }
                }
                Some(PointResult {
                    index,
                    plane: [s, t],
                    position,
                    reachable: !fam.is_empty(),
                    n_configs: fam.len(),
                    n_singular,
                    max_position_error: fam.position_errors.iter().copied().reduce(f64::max),
                    truncated: fam.truncated,
                    metrics: acc
                        .iter()
                        .map(|a| {
                            (a.n > 0).then(|| MetricSummary {
                                min: a.min,
                                max: a.max,
                                mean: a.sum / a.n as f64,
                                n: a.n,
                                n_nonfinite: a.nonfinite,
                            })
                        })
                        .collect(),
                    extremes: ext.map(|(lo, il, hi, ih)| Extremes {
                        metric: METRICS[extreme.unwrap_or(0)].name.to_string(),
                        min_value: lo,
                        min_config: fam.config(il).to_vec(),
                        max_value: hi,
                        max_config: fam.config(ih).to_vec(),
                    }),
                    configurations: configs,
                })
            },
        )
        .collect();
    let Some(points) = points else {
        return Ok(None);
    };

    let max_err = points
        .iter()
        .filter_map(|p| p.max_position_error)
        .fold(0.0, f64::max);
    let n_truncated = points.iter().filter(|p| p.truncated).count();
    let seeds_text = format!(
        "the first {} points of an Owen-scrambled Sobol sequence (seed {}) over the joint box",
        options.n_seeds, options.seed
    );
    let statement = if r == 0 {
        format!(
            "Non-redundant task (n = m = {n}): each point's configurations are the distinct IK \
             branches found by Levenberg-Marquardt from {seeds_text}; branches closer than \
             {:e} rad are merged. Every configuration reaches its point to {:e} m (largest \
             error found {:e} m). A branch that no seed converges to is missed.",
            options.dedup_tolerance, options.position_tolerance, max_err
        )
    } else {
        format!(
            "Redundant task (n = {n}, m = {M}, redundancy {r}): from every converged IK seed \
             ({seeds_text}) not already on the traced family, the self-motion is traced by \
             null-space continuation with a joint-space step of {} rad, to the joint limits, \
             the closure of a loop or a singularity; min/max/mean are over these samples, so \
             an extreme between samples is missed by at most the change of the metric over \
             half a step. Every configuration reaches its point to {:e} m (largest error found \
             {:e} m). {} point(s) had a walk stopped after {} steps.{}",
            options.self_motion_step,
            options.position_tolerance,
            max_err,
            n_truncated,
            options.max_self_motion_steps,
            if r > 1 {
                " For r > 1 only curves through the seeds are sampled, not the whole manifold."
            } else {
                ""
            }
        )
    };
    Ok(Some(TaskMap {
        robot: model.name().to_string(),
        tip_link: model.tip_link().to_string(),
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        rows: rows.to_vec(),
        settings: settings.clone(),
        weights: *weights,
        grid: grid.clone(),
        metrics: METRICS
            .iter()
            .map(|d| MetricInfo {
                name: d.name.to_string(),
                unit: d.unit.to_string(),
            })
            .collect(),
        accuracy: Accuracy {
            position_tolerance: options.position_tolerance,
            max_position_error: max_err,
            n_seeds: options.n_seeds,
            seeds: seeds_text,
            redundancy: r,
            self_motion_step: (r > 0).then_some(options.self_motion_step),
            dedup_tolerance: options.dedup_tolerance,
            n_truncated,
            statement,
        },
        n_reachable: points.iter().filter(|p| p.reachable).count(),
        points,
    }))
}

// ------------------------------------------------------------------------------ figures

/// The numbers the report's spatial figures show at one grid point of a [`TaskMap`].
///
/// The shape matrices are those of the projection onto the grid's plane of the inertia
/// ellipsoid {Λu : ‖u‖ = 1} (SPEC §3): S = P Λ Λ Pᵀ, with P the 2×m matrix of the plane's
/// directions `u`, `v` restricted to the task rows, kg² (semi-axes √eig(S), kg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigurePoint {
    /// In-plane coordinates (s, t) of the point, m.
    pub plane: [f64; 2],
    /// S at the configuration with the largest ‖Λ‖ (of the self-motion or the IK branches).
    pub shape_max: Option<[[f64; 2]; 2]>,
    /// S at the configuration with the smallest ‖Λ‖.
    pub shape_min: Option<[[f64; 2]; 2]>,
    /// a_min of the best configuration (largest over the family), m/s².
    pub a_min: Option<f64>,
    /// σ_min(E0) of the best configuration (largest), m/s².
    pub sigma_min_e0: Option<f64>,
    /// κ(E0) of the best configuration (smallest); +∞ when it is infinite at every
    /// non-singular configuration.
    pub kappa_e0: Option<f64>,
    /// Reachable, and a_min ≤ 0 at every non-singular configuration: the arm cannot hold
    /// itself there.
    pub cannot_hold: bool,
}

/// The plane coordinates (s, t) of a world point `p` (m) in `grid`'s plane (its orthogonal
/// projection).
pub fn plane_coords(grid: &PlaneGrid, p: [f64; 3]) -> [f64; 2] {
    let d: [f64; 3] = std::array::from_fn(|a| p[a] - grid.origin[a]);
    let dot = |a: &[f64; 3]| d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
    [dot(&grid.u), dot(&grid.v)]
}

/// The stick figure of configuration `q` projected onto `grid`'s plane: the joint origins from
/// base to tip, then the operational point (`settings.point`), plane coordinates, m.
pub fn plane_posture(
    model: &Model,
    settings: &Settings,
    grid: &PlaneGrid,
    q: &[f64],
) -> Vec<[f64; 2]> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let mut out: Vec<[f64; 2]> = data
        .bodies
        .iter()
        .map(|b| plane_coords(grid, [b.translation.x, b.translation.y, b.translation.z]))
        .collect();
    let (p, _) = artisan_dynamics::operational_frame(model, &data, &settings.point.into());
    out.push(plane_coords(grid, [p.x, p.y, p.z]));
    out
}

/// The [`FigurePoint`] of every point of `map` (grid order), computed from the map's
/// per-point summaries and, for the ellipses, Λ re-evaluated at the extreme configurations
/// of `norm_Lambda` (the map must have been computed with that
/// [`TaskMapOptions::extreme_metric`], the default, else the ellipses are `None`). `model`,
/// `settings` and `rows` must be those of the map.
///
/// # Errors
/// [`Error::InvalidOptions`] for bad rows.
pub fn figure_points<const M: usize>(
    model: &Model,
    settings: &Settings,
    rows: [usize; M],
    map: &TaskMap,
) -> Result<Vec<FigurePoint>> {
    check_rows(model, &rows)?;
    let idx = |n: &str| map.metric_index(n);
    let (i_amin, i_sig, i_kap) = (idx("a_min"), idx("sigma_min_E0"), idx("kappa_E0"));
    let mut data = Data::new(model);
    let mut metrics: Metrics<f64, M> = Metrics::with_rows(model, rows);
    let qd = vec![0.0; model.nq()];
    // P restricted to the task rows: P[a][b] = (u or v) · e_{rows[b]}.
    let dirs = [map.grid.u, map.grid.v];
    let p: [[f64; M]; 2] = std::array::from_fn(|a| std::array::from_fn(|b| dirs[a][rows[b]]));
    let mut shape = |q: &[f64]| -> Option<[[f64; 2]; 2]> {
        evaluate(
            model,
            &mut data,
            &mut metrics,
            settings,
            &CostWeights::default(),
            q,
            &qd,
            artisan_opspace::Request::lambda(),
        );
        if metrics.flags.is_singular() {
            return None;
        }
        let l = &metrics.lambda;
        let pl: [[f64; M]; 2] = std::array::from_fn(|a| {
            std::array::from_fn(|c| (0..M).map(|b| p[a][b] * l[(b, c)]).sum())
        });
        let s = std::array::from_fn(|a| {
            std::array::from_fn(|b| (0..M).map(|c| pl[a][c] * pl[b][c]).sum())
        });
        Some(s)
    };
    let mut out = Vec::with_capacity(map.points.len());
    for pt in &map.points {
        let summary = |i: Option<usize>| i.and_then(|i| pt.metrics.get(i).copied().flatten());
        let (shape_max, shape_min) = match &pt.extremes {
            Some(e) if e.metric == "norm_Lambda" => (shape(&e.max_config), shape(&e.min_config)),
            _ => (None, None),
        };
        let regular = pt.n_configs > pt.n_singular;
        let a_min = summary(i_amin).map(|s| s.max);
        let kappa_e0 = match summary(i_kap) {
            Some(s) => Some(s.min),
            None if regular && i_kap.is_some() => Some(f64::INFINITY),
            None => None,
        };
        out.push(FigurePoint {
            plane: pt.plane,
            shape_max,
            shape_min,
            a_min,
            sigma_min_e0: summary(i_sig).map(|s| s.max),
            kappa_e0,
            cannot_hold: regular && a_min.is_some_and(|a| a <= 0.0),
        });
    }
    Ok(out)
}

/// A few postures for the stick figures of a report: the configuration with the largest
/// ‖Λ‖ at the reachable points at 20 %, 50 % and 80 % of the reachable points in grid order
/// (low, middle and high in the plane for the x–z grids).
pub fn sample_postures(map: &TaskMap) -> Vec<Vec<f64>> {
    let reach: Vec<&PointResult> = map.points.iter().filter(|p| p.extremes.is_some()).collect();
    if reach.is_empty() {
        return Vec::new();
    }
    let mut ks: Vec<usize> = [0.2, 0.5, 0.8]
        .iter()
        .map(|f| ((reach.len() - 1) as f64 * f).round() as usize)
        .collect();
    ks.dedup();
    ks.into_iter()
        .filter_map(|k| reach[k].extremes.as_ref().map(|e| e.max_config.clone()))
        .collect()
}
