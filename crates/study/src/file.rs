//! The design file (TOML): robot, payload, parts, parameters, constraints, workspace, cost and
//! steps. Every table refuses unknown keys; [`DesignFile::from_toml`] reports the line of a
//! syntax or type error, and the compiled design ([`crate::Design`]) the line of the entry a
//! semantic error is in.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use toml::Spanned;

/// A parsed design file (not yet checked against the robot).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Name of the study (the default output folder is `reports/<name>/`).
    pub name: String,
    /// Free text shown in the report.
    #[serde(default)]
    pub description: String,
    /// The preliminary robot.
    pub robot: RobotSpec,
    /// A load at the operational point.
    #[serde(default)]
    pub payload: Option<Spanned<PayloadSpec>>,
    /// Link structures (tubes).
    #[serde(default)]
    pub tube: Vec<Spanned<TubeSpec>>,
    /// Lumped masses on links.
    #[serde(default)]
    pub mass: Vec<Spanned<MassSpec>>,
    /// Actuators chosen along a motor family.
    #[serde(default)]
    pub actuator: Vec<Spanned<ActuatorSpec>>,
    /// Design parameters η.
    #[serde(default)]
    pub parameter: Vec<Spanned<ParameterSpec>>,
    /// Constraints u(η) = 0, v(η) ≤ 0.
    #[serde(default)]
    pub constraint: Vec<Spanned<ConstraintSpec>>,
    /// The joint workspace and its sampling.
    #[serde(default)]
    pub workspace: WorkspaceSpec,
    /// The cost.
    #[serde(default)]
    pub cost: CostSpec,
    /// The steps of the study; default: the paper's three (SPEC §6).
    #[serde(default)]
    pub step: Vec<Spanned<StepSpec>>,
    /// SQP settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Designs the result is compared with at the end (e.g. the PUMA 560).
    #[serde(default)]
    pub baseline: Vec<Spanned<BaselineSpec>>,
}

/// `[[baseline]]`: a robot the optimized design is compared with (SPEC §7).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineSpec {
    /// Name in tables.
    pub name: String,
    /// URDF, relative to the design file (its actuators.toml beside it is used).
    pub urdf: String,
    /// Tip link.
    pub tip: String,
    /// Operational point in the tip frame, m.
    #[serde(default)]
    pub point: [f64; 3],
    /// Locked joints.
    #[serde(default)]
    pub lock: BTreeMap<String, f64>,
    /// Payload at the operational point, kg.
    #[serde(default)]
    pub payload: f64,
}

/// `[robot]`: the preliminary design.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF file, relative to the design file.
    pub urdf: String,
    /// Actuator file, relative to the design file (default: `actuators.toml` beside the URDF
    /// when it exists).
    #[serde(default)]
    pub actuators: Option<String>,
    /// Tip link.
    pub tip: String,
    /// Operational point in the tip link frame, m.
    #[serde(default)]
    pub point: [f64; 3],
    /// `position` (m = 3), `pose` (m = 6) or `planar_xz` (m = 2).
    #[serde(default)]
    pub task: TaskKind,
    /// Joints held rigid at a value (rad or m).
    #[serde(default)]
    pub lock: BTreeMap<String, f64>,
}

/// The task of the operational point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskKind {
    /// The point's position, m = 3.
    #[default]
    Position,
    /// Position and orientation of the tip body, m = 6.
    Pose,
    /// The point's position in the world x-z plane (a planar arm moving in that plane), m = 2.
    PlanarXz,
}

impl TaskKind {
    /// Task dimension m.
    pub fn dim(self) -> usize {
        match self {
            TaskKind::Position => 3,
            TaskKind::Pose => 6,
            TaskKind::PlanarXz => 2,
        }
    }
}

/// `[payload]`: a rigid load at the operational point, carried by the tip link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments about its centre (at the operational point), tip link axes, kg·m².
    #[serde(default)]
    pub inertia: [f64; 3],
}

/// `[[tube]]`: the structure of a link, a tube from the link's frame origin to the origin of
/// its distal joint (SPEC §6.1). It replaces the link's URDF inertia unless `keep_urdf_inertia`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeSpec {
    /// The URDF link.
    pub link: String,
    /// The joint whose origin is the tube's far end (default: the link's child joint on the
    /// chain to the tip).
    #[serde(default)]
    pub distal_joint: Option<String>,
    /// Outer diameter D, m.
    pub outer_diameter: f64,
    /// Wall thickness t, m (t ≤ D/2).
    pub wall: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Keep the URDF inertia of the link and add the tube to it.
    #[serde(default)]
    pub keep_urdf_inertia: bool,
}

/// `[[mass]]`: a lumped mass on a link (end fittings, a counterweight), on the line from the
/// link's origin to its distal joint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassSpec {
    /// Name, for parameters.
    pub name: String,
    /// The URDF link.
    pub link: String,
    /// The joint whose origin sets the link's length (default: the link's child joint on the
    /// chain to the tip).
    #[serde(default)]
    pub distal_joint: Option<String>,
    /// Mass, kg.
    pub mass: f64,
    /// Position as a fraction s of the link's length (0: its origin, 1: the distal joint;
    /// negative: behind the origin, a counterweight). Moves with the length.
    #[serde(default)]
    pub at: f64,
    /// Radius of a solid sphere for its inertia about its centre, m (0: a point mass).
    #[serde(default)]
    pub radius: f64,
}

/// `[[actuator]]`: a joint's actuator from a motor family (SPEC §6.1).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// The URDF joint it drives.
    pub joint: String,
    /// The family file (catalogue points), relative to the design file.
    pub family: String,
    /// Peak joint torque τ, N·m (the size along the family).
    pub peak_torque: f64,
    /// Gear ratio G (default: the family's).
    #[serde(default)]
    pub gear_ratio: Option<f64>,
    /// Housing, bearing, brake and cabling carried with the actuator, kg (at the joint).
    #[serde(default)]
    pub extra_mass: f64,
    /// Whether the actuator's mass is carried by a moving body (default true; false for a
    /// motor in the base).
    #[serde(default = "yes")]
    pub moving: bool,
}

fn yes() -> bool {
    true
}

/// `[[parameter]]`: one design parameter η_k. `kind` says what it changes and which of
/// `joint`, `link`, `mass`, `field` names its target.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Name.
    pub name: String,
    /// What it changes.
    pub kind: ParameterKind,
    /// The joint (`length`, `peak_torque`, `gear_ratio`).
    #[serde(default)]
    pub joint: Option<String>,
    /// The tube's link (`tube_diameter`, `tube_wall`).
    #[serde(default)]
    pub link: Option<String>,
    /// The `[[mass]]` name (`mass`, `mass_position`).
    #[serde(default)]
    pub mass: Option<String>,
    /// The URDF field (`urdf`): `joint.NAME.origin.x|y|z`, `link.NAME.mass`,
    /// `link.NAME.com.x|y|z`, `link.NAME.inertia.ixx|iyy|izz|ixy|ixz|iyz`.
    #[serde(default)]
    pub field: Option<String>,
    /// Start value (default: the current value in the robot or the design file).
    #[serde(default)]
    pub start: Option<f64>,
    /// Lower and upper bounds.
    pub bounds: [f64; 2],
}

/// What a parameter changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParameterKind {
    /// The length of a joint's origin offset (m), its direction kept: everything beyond moves.
    Length,
    /// A tube's outer diameter D, m.
    TubeDiameter,
    /// A tube's wall thickness t, m.
    TubeWall,
    /// A lumped mass, kg.
    Mass,
    /// The position fraction s of a lumped mass along its link.
    MassPosition,
    /// An actuator's peak torque (its size along the family), N·m.
    PeakTorque,
    /// An actuator's gear ratio.
    GearRatio,
    /// Any numeric URDF field.
    Urdf,
}

/// `[[constraint]]`: one constraint; exactly one of `equal`, `max`, `min` is given
/// (`value = equal`, `value ≤ max`, `value ≥ min`). `kind` says what is constrained.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// What is constrained.
    pub kind: ConstraintKind,
    /// Configuration (rad) of `reach` and `deflection` (default q = 0).
    #[serde(default)]
    pub at: Option<Vec<f64>>,
    /// The joint whose origin is the shoulder, for `reach` (default: the second joint).
    #[serde(default)]
    pub from_joint: Option<String>,
    /// Margin of `gravity_holding`, e.g. 0.1.
    #[serde(default)]
    pub margin: Option<f64>,
    /// Coefficients by parameter name, for `linear`.
    #[serde(default)]
    pub terms: Option<BTreeMap<String, f64>>,
    /// Metric name, for `metric` (e.g. `kappa_E0`).
    #[serde(default)]
    pub metric: Option<String>,
    /// Statistic of `metric`.
    #[serde(default)]
    pub statistic: Option<Statistic>,
    /// Equality target.
    #[serde(default)]
    pub equal: Option<f64>,
    /// Upper bound.
    #[serde(default)]
    pub max: Option<f64>,
    /// Lower bound.
    #[serde(default)]
    pub min: Option<f64>,
}

/// A constrained quantity of the design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// Distance of the operational point from the shoulder in the configuration `at`, m
    /// (SPEC §6.1 "Reach").
    Reach,
    /// Mass of the moving bodies, kg (payload included).
    MovingMass,
    /// Σ τ_i, N·m.
    TorqueSum,
    /// Per joint: (1 + margin)·max_q |g_i(q)| − τ_i over the workspace samples, as a smooth
    /// maximum (p-norm, p = 16), N·m; give `max = 0`.
    GravityHolding,
    /// Static deflection of the operational point under gravity and payload in configuration
    /// `at`, m: tubes as cantilevers, gears as torsion springs (SPEC §6.1).
    Deflection,
    /// Σ c_k η_k.
    Linear,
    /// A workspace statistic of a metric (weighted over the samples, SPEC §4).
    Metric,
}

/// A workspace statistic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// Weighted mean.
    #[default]
    Mean,
    /// Weighted standard deviation over the mean.
    StdOverMean,
}

/// `[workspace]`: the joint box, its sampling and the weight w(q) (SPEC §4-§5).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Narrowed joint ranges by joint name, rad or m.
    #[serde(default)]
    pub ranges: BTreeMap<String, [f64; 2]>,
    /// Number of sample points (Sobol; a power of two is best).
    #[serde(default = "default_samples")]
    pub samples: u64,
    /// Seed of the scrambling.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Joint-limit margin of the weight, fraction of each range (0: off).
    #[serde(default = "default_margin")]
    pub limit_margin: f64,
    /// Conditioning band [r_lo, r_hi] of the weight.
    #[serde(default = "default_band")]
    pub conditioning: [f64; 2],
    /// Minimum distance of the operational point from the shoulder (the task-space factor), m.
    #[serde(default)]
    pub min_radius: Option<f64>,
    /// Width of that factor's blend, m.
    #[serde(default = "default_blend")]
    pub blend: f64,
    /// Keep a vertical first joint in the integral (it changes no metric).
    #[serde(default)]
    pub keep_vertical: bool,
}

fn default_samples() -> u64 {
    1024
}
fn default_seed() -> u64 {
    1
}
fn default_margin() -> f64 {
    0.05
}
fn default_band() -> [f64; 2] {
    [0.02, 0.10]
}
fn default_blend() -> f64 {
    0.05
}

impl Default for WorkspaceSpec {
    fn default() -> Self {
        WorkspaceSpec {
            ranges: BTreeMap::new(),
            samples: default_samples(),
            seed: default_seed(),
            limit_margin: default_margin(),
            conditioning: default_band(),
            min_radius: None,
            blend: default_blend(),
            keep_vertical: false,
        }
    }
}

/// `[cost]`: C = Σ wᵢ Cᵢ (SPEC §4).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CostSpec {
    /// w1..w3; default: 1/Cᵢ at the preliminary design.
    #[serde(default)]
    pub weights: Option<[f64; 3]>,
    /// α1..α3; default: balanced at the preliminary design.
    #[serde(default)]
    pub alpha: Option<[f64; 3]>,
    /// `spectral` or `frobenius`.
    #[serde(default)]
    pub norm: artisan_opspace::Norm,
    /// Characteristic length L for m = 6, m.
    #[serde(default = "one")]
    pub length: f64,
    /// Fraction of q̇max at which Nv and Ev are evaluated.
    #[serde(default = "one")]
    pub speed_fraction: f64,
    /// `projected` (the paper's ḡ) or `full` (g).
    #[serde(default)]
    pub gravity_bound: artisan_opspace::GravityBound,
    /// An optional uniformity term: weight × (std/mean of a metric).
    #[serde(default)]
    pub uniformity: Option<UniformitySpec>,
    /// `joint` (the mean over the joint workspace) or `task` (over a grid of positions, the
    /// best configuration of each; SPEC §4 "Redundancy").
    #[serde(default)]
    pub form: CostForm,
    /// Task form: grid points per side in the arm's vertical plane.
    #[serde(default = "task_grid")]
    pub task_grid: usize,
    /// Task form: configurations kept per position (sampled along its self-motion).
    #[serde(default = "task_configurations")]
    pub task_configurations: usize,
    /// Task form: temperature of the soft minimum over a position's configurations, relative
    /// to their mean cost.
    #[serde(default = "task_temperature")]
    pub task_temperature: f64,
}

/// Which integral the cost is (SPEC §4).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CostForm {
    /// The weighted mean over the joint workspace.
    #[default]
    Joint,
    /// The mean over a grid of operational-point positions of the best configuration reaching
    /// each.
    Task,
}

fn one() -> f64 {
    1.0
}

fn task_grid() -> usize {
    11
}

fn task_configurations() -> usize {
    16
}

fn task_temperature() -> f64 {
    0.02
}

impl Default for CostSpec {
    fn default() -> Self {
        CostSpec {
            weights: None,
            alpha: None,
            norm: Default::default(),
            length: 1.0,
            speed_fraction: 1.0,
            gravity_bound: Default::default(),
            uniformity: None,
            form: CostForm::Joint,
            task_grid: task_grid(),
            task_configurations: task_configurations(),
            task_temperature: task_temperature(),
        }
    }
}

/// The uniformity term of the cost.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UniformitySpec {
    /// Metric name.
    pub metric: String,
    /// Its weight in the cost.
    pub weight: f64,
}

/// `[[step]]`: one SQP run of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Name.
    pub name: String,
    /// Free parameters by name (`["*"]`: all); the others are held at their current value.
    pub free: Vec<String>,
    /// Cost terms that count: any of `C1`, `C2`, `C3`, `uniformity`.
    pub terms: Vec<String>,
}

/// `[solver]`: SQP settings.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Iteration limit per step.
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
    /// KKT tolerance (on the scaled problem).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
}

fn default_iterations() -> usize {
    60
}
fn default_tolerance() -> f64 {
    1e-6
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            max_iterations: default_iterations(),
            tolerance: default_tolerance(),
        }
    }
}

/// 1-based line of a byte offset.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl DesignFile {
    /// Parses design TOML. The error carries the line and the message of the TOML reader
    /// (which names the key and what was expected).
    pub fn from_toml(text: &str) -> Result<Self, (Option<usize>, String)> {
        toml::from_str(text).map_err(|e: toml::de::Error| {
            let line = e.span().map(|s| line_of(text, s.start));
            let source = line
                .and_then(|l| text.lines().nth(l - 1))
                .map(|l| format!("`{}`: ", l.trim()))
                .unwrap_or_default();
            (line, format!("{source}{}", e.message()))
        })
    }
}
