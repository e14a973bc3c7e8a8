//! The robot integrand: operational-space metrics of a chain over its joint workspace
//! (SPEC §4-§5), and the domain it is integrated over.

use artisan_dynamics::{Data, Model};
use artisan_opspace::{
    evaluate, write_values, CostWeights, Metrics, Request, Settings, METRICS, METRICS_REQUEST,
};
use artisan_workspace::{smoothstep, Domain, Integrand, Result, SampleInfo, Stats};

/// An optional task-space factor of the weight: keeps the operational point at least
/// `min_radius` (m) from `centre` (world, m), blending in over `blend` metres with the
/// smoothstep s((‖x − centre‖ − min_radius) / blend) (SPEC §4, e.g. a minimum distance from
/// the shoulder so that an arm cannot fold into itself).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TaskRegion {
    /// Centre, world coordinates, m.
    pub centre: [f64; 3],
    /// Radius inside which the weight is 0, m.
    pub min_radius: f64,
    /// Width of the blend from 0 to 1, m (> 0).
    pub blend: f64,
}

impl TaskRegion {
    /// The factor in [0, 1] at the operational point `x` (world, m).
    pub fn factor(&self, x: &[f64; 3]) -> f64 {
        let d = ((x[0] - self.centre[0]).powi(2)
            + (x[1] - self.centre[1]).powi(2)
            + (x[2] - self.centre[2]).powi(2))
        .sqrt();
        smoothstep((d - self.min_radius) / self.blend)
    }
}

/// The operational-space metrics of `model` as an [`Integrand`]: per configuration, the
/// values of [`METRICS`] at zero velocity; the weight's conditioning is
/// r(q) = σ_min(WJ)/σ_max(WJ). A kinematically singular configuration is `valid = false`
/// (the default weight is already 0 there). M is the task dimension (3 or 6, or 2 with `rows`).
#[derive(Debug, Clone)]
pub struct RobotIntegrand<'a, const M: usize> {
    /// The chain.
    pub model: &'a Model,
    /// Metric settings (operational point, norm, L, ...).
    pub settings: Settings,
    /// Cost weights α and w of C1-C3 and C.
    pub cost_weights: CostWeights,
    /// Jacobian rows of the task (see [`Metrics::with_rows`]).
    pub rows: [usize; M],
    /// Optional task-space factor of the weight.
    pub region: Option<TaskRegion>,
}

impl<'a, const M: usize> RobotIntegrand<'a, M> {
    /// The integrand for the task made of the first M Jacobian rows.
    pub fn new(model: &'a Model, settings: Settings, cost_weights: CostWeights) -> Self {
        RobotIntegrand {
            model,
            settings,
            cost_weights,
            rows: std::array::from_fn(|a| a),
            region: None,
        }
    }
}

/// Per-worker scratch of a [`RobotIntegrand`].
pub struct RobotScratch<const M: usize> {
    data: Data,
    metrics: Metrics<f64, M>,
    qd: Vec<f64>,
}

/// Writes the values of [`METRICS`] of an evaluated buffer into `out`, in table order (+∞
/// stays +∞: the integrator counts it per metric).
pub fn write_metrics<const M: usize>(m: &Metrics<f64, M>, out: &mut [f64]) {
    write_values(m, out);
}

/// What the bundle of [`METRICS`] needs (no μ, no J̄, no eigenvectors).
pub fn robot_request() -> Request {
    METRICS_REQUEST
}

impl<const M: usize> Integrand for RobotIntegrand<'_, M> {
    type Scratch = RobotScratch<M>;

    fn scratch(&self) -> Self::Scratch {
        RobotScratch {
            data: Data::new(self.model),
            metrics: Metrics::with_rows(self.model, self.rows),
            qd: vec![0.0; self.model.nq()],
        }
    }

    fn metric_names(&self) -> Vec<String> {
        METRICS.iter().map(|d| d.name.to_string()).collect()
    }

    fn eval(&self, q: &[f64], s: &mut Self::Scratch, out: &mut [f64]) -> SampleInfo {
        evaluate(
            self.model,
            &mut s.data,
            &mut s.metrics,
            &self.settings,
            &self.cost_weights,
            q,
            &s.qd,
            robot_request(),
        );
        let m = &s.metrics;
        let task_factor = match &self.region {
            Some(r) => r.factor(&[
                s.data.op_position.x,
                s.data.op_position.y,
                s.data.op_position.z,
            ]),
            None => 1.0,
        };
        if m.flags.is_singular() {
            return SampleInfo {
                conditioning: m.conditioning,
                task_factor,
                valid: false,
            };
        }
        write_metrics(m, out);
        SampleInfo {
            conditioning: m.conditioning,
            task_factor,
            valid: true,
        }
    }
}

/// Whether the first joint is revolute about an axis parallel to gravity: every metric is
/// then independent of it (rotating the whole arm about the vertical changes no norm,
/// eigenvalue or acceleration bound), so it can be integrated out (SPEC §5).
pub fn first_joint_is_vertical(model: &Model) -> bool {
    let Some(j) = model.joints().first() else {
        return false;
    };
    let g = model.gravity();
    if j.kind != artisan_dynamics::JointKind::Revolute || g.norm() == 0.0 {
        return false;
    }
    let axis = j.origin_rotation * j.axis;
    axis.cross(g).norm() <= 1e-12 * g.norm()
}

/// Whether a joint with these limits is continuous (a limit is not finite).
pub fn is_continuous(lower: f64, upper: f64) -> bool {
    !lower.is_finite() || !upper.is_finite()
}

/// The range a joint is sampled and solved over: its limits, or [−π, π] for a continuous
/// joint.
pub fn joint_range(lower: f64, upper: f64) -> [f64; 2] {
    let pi = std::f64::consts::PI;
    if is_continuous(lower, upper) {
        [-pi, pi]
    } else {
        [lower, upper]
    }
}

/// The [`joint_range`]s of every joint of `model`, as lower and upper bounds.
pub fn joint_ranges(model: &Model) -> (Vec<f64>, Vec<f64>) {
    model
        .joints()
        .iter()
        .map(|j| {
            let [l, h] = joint_range(j.lower, j.upper);
            (l, h)
        })
        .unzip()
}

/// The value of a joint that is held rather than sampled (a vertical first joint, the plane
/// of a task map): 0, or the nearest end of its range.
pub fn rest_value(lower: f64, upper: f64) -> f64 {
    0.0f64.clamp(lower, upper)
}

/// The joint box of `model` from its [`joint_range`]s, with the
/// first joint integrated out (held at 0, or its nearest limit) when it is vertical and
/// `drop_vertical` is set. A joint whose lower and upper limits are equal cannot move: it is
/// held at that value (a fixed dimension), as if locked.
pub fn joint_domain(model: &Model, drop_vertical: bool) -> Result<Domain> {
    let (lo, hi) = joint_ranges(model);
    let pinned: Vec<usize> = (0..lo.len()).filter(|&i| lo[i] == hi[i]).collect();
    let widened: Vec<f64> = (0..hi.len())
        .map(|i| if lo[i] == hi[i] { lo[i] + 1.0 } else { hi[i] })
        .collect();
    let mut d = Domain::new(lo.clone(), widened)?;
    for &i in &pinned {
        d = d.fix(i, lo[i])?;
    }
    if drop_vertical && first_joint_is_vertical(model) && !pinned.contains(&0) {
        d = d.fix(0, rest_value(lo[0], hi[0]))?;
    }
    Ok(d)
}

/// The SPEC §4 default cost weights from a calibration integral of a [`RobotIntegrand`] run
/// with α = w = (1, 1, 1): each αᵢ balances the two halves of Cᵢ over the workspace
/// (α1 = mean‖Λ‖ / mean κ(Λ), α2 = mean(1/‖E0‖) / mean κ(E0), α3 likewise with Ev), and
/// wᵢ = 1 / mean Cᵢ, so that every term is 1 at the calibration design. A term whose halves
/// are not finite (e.g. κ(Ev) infinite on the whole workspace) gets wᵢ = 0 and is named in
/// the returned list.
pub fn calibrated_cost_weights(stats: &Stats) -> (CostWeights, Vec<&'static str>) {
    let mean = |n: &str| stats.metric(n).map_or(f64::NAN, |m| m.mean);
    let mut weights = CostWeights::default();
    let mut off = Vec::new();
    let halves = [
        ("C1", mean("norm_Lambda"), mean("kappa_Lambda")),
        ("C2", mean("C2") - mean("kappa_E0"), mean("kappa_E0")),
        ("C3", mean("C3") - mean("kappa_Ev"), mean("kappa_Ev")),
    ];
    for (i, (name, first, kappa)) in halves.into_iter().enumerate() {
        if first.is_finite() && kappa.is_finite() && first > 0.0 && kappa > 0.0 {
            weights.alpha[i] = first / kappa;
            weights.w[i] = 1.0 / (2.0 * first);
        } else {
            weights.alpha[i] = 0.0;
            weights.w[i] = 0.0;
            off.push(name);
        }
    }
    (weights, off)
}
