//! Typed results of `metrics`, `analyze` and `compare`: what the CLI writes as JSON and what
//! reports and tests read back.
//!
//! The files are written through `serde_json::Value`, whose objects keep their keys sorted:
//! the key order of a file is alphabetical, whatever the field order here.

use crate::robot::TaskRegion;
use artisan_opspace::{CostWeights, Flags, MetricId, Settings, METRICS};
use artisan_workspace::{MetricStats, Stats, Weight};
use serde::de::{IgnoredAny, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;

// ------------------------------------------------------------------------------- metrics

/// The output of `metrics`: one entry per configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricsOutput {
    /// The configurations, in input order.
    pub configs: Vec<ConfigurationResult>,
    /// The chain's joint names.
    pub joints: Vec<String>,
    /// Whether the run ended before the last configuration (interrupted, or a later
    /// configuration was bad input).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub partial: bool,
}

/// The kinematic and dynamic quantities of one configuration, and with `--all` its
/// operational-space metrics. Matrices are lists of rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfigurationResult {
    /// Configuration, rad or m.
    pub q: Vec<f64>,
    /// Velocity, rad/s or m/s.
    pub qd: Vec<f64>,
    /// Operational point, world frame, m.
    pub position: Vec<f64>,
    /// Geometric Jacobian of the task rows, m×n.
    #[serde(rename = "J")]
    pub j: Vec<Vec<f64>>,
    /// J̇q̇ of the task rows.
    #[serde(rename = "Jdot_qd")]
    pub jdot_qd: Vec<f64>,
    /// Joint-space mass matrix A(q), n×n.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// Gravity torques g(q).
    pub g: Vec<f64>,
    /// Coriolis and centrifugal torques b(q, q̇).
    pub b: Vec<f64>,
    /// The operational-space keys (`--all`).
    #[serde(flatten)]
    pub opspace: Option<OpspaceResult>,
}

impl ConfigurationResult {
    /// The names of the kinematic quantities that are not finite (JSON has no infinity).
    pub fn non_finite(&self) -> Vec<&'static str> {
        let all = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let rows = |m: &[Vec<f64>]| m.iter().all(|r| all(r));
        [
            ("position", all(&self.position)),
            ("J", rows(&self.j)),
            ("Jdot_qd", all(&self.jdot_qd)),
            ("A", rows(&self.a)),
            ("g", all(&self.g)),
            ("b", all(&self.b)),
        ]
        .into_iter()
        .filter(|(_, ok)| !ok)
        .map(|(k, _)| k)
        .collect()
    }
}

/// The operational-space quantities of one configuration; `None` where not computed
/// (written as `null`, as is a non-finite value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpspaceResult {
    /// Why the configuration is flagged, or `None`.
    pub singular: Option<String>,
    /// The flags.
    #[serde(with = "FlagsDef")]
    pub flags: Flags,
    /// Every metric of [`METRICS`], under its name.
    #[serde(flatten)]
    pub metrics: MetricValues,
    /// σ_min(WJ)/σ_max(WJ).
    pub conditioning: Option<f64>,
    /// Λ⁻¹.
    #[serde(rename = "Lambda_inv")]
    pub lambda_inv: Option<Vec<Vec<f64>>>,
    /// Λ.
    #[serde(rename = "Lambda")]
    pub lambda: Option<Vec<Vec<f64>>>,
    /// Eigenvalues of Λ, ascending.
    #[serde(rename = "Lambda_eigenvalues")]
    pub lambda_eigenvalues: Option<Vec<f64>>,
    /// Unit eigenvectors of Λ (columns).
    #[serde(rename = "Lambda_eigenvectors")]
    pub lambda_eigenvectors: Option<Vec<Vec<f64>>>,
    /// J̄, n×m.
    #[serde(rename = "Jbar")]
    pub jbar: Option<Vec<Vec<f64>>>,
    /// Nᵀ, n×n.
    #[serde(rename = "N_T")]
    pub n_t: Option<Vec<Vec<f64>>>,
    /// p = J̄ᵀ g.
    pub p: Option<Vec<f64>>,
    /// ḡ = Jᵀ p.
    pub gbar: Option<Vec<f64>>,
    /// μ.
    pub mu: Option<Vec<f64>>,
    /// b̄ = Jᵀ μ.
    pub bbar: Option<Vec<f64>>,
    /// E = J A⁻¹, m×n.
    #[serde(rename = "E")]
    pub e: Option<Vec<Vec<f64>>>,
    /// Diagonal of N0.
    #[serde(rename = "N0")]
    pub n0: Option<Vec<f64>>,
    /// E0 = W E N0, m×n.
    #[serde(rename = "E0")]
    pub e0: Option<Vec<Vec<f64>>>,
    /// Diagonal of Nv.
    #[serde(rename = "Nv")]
    pub nv: Option<Vec<f64>>,
    /// Ev = W E Nv, m×n.
    #[serde(rename = "Ev")]
    pub ev: Option<Vec<Vec<f64>>>,
    /// √det(E0 E0ᵀ).
    pub manipulability_torque: Option<f64>,
}

/// [`Flags`] as serde sees them (the field list is checked against `Flags` by the compiler).
#[derive(Serialize, Deserialize)]
#[serde(remote = "Flags")]
struct FlagsDef {
    task_exceeds_joints: bool,
    kinematic_singularity: bool,
    mass_matrix_singular: bool,
    cannot_hold: bool,
    cannot_hold_at_speed: bool,
    torque_saturated: bool,
    torque_saturated_at_speed: bool,
    e0_rank_deficient: bool,
    ev_rank_deficient: bool,
}

/// One value per metric of [`METRICS`] (`None`: not computed, or not finite), written as
/// one key per metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricValues(pub [Option<f64>; METRICS.len()]);

impl MetricValues {
    /// The value of metric `id`.
    pub fn get(&self, id: MetricId) -> Option<f64> {
        self.0[id as usize]
    }
}

impl Serialize for MetricValues {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(METRICS.len()))?;
        for (d, v) in METRICS.iter().zip(&self.0) {
            map.serialize_entry(d.name, &v.filter(|x| x.is_finite()))?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for MetricValues {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MetricValues;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of metric values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MetricValues, A::Error> {
                let mut out = [None; METRICS.len()];
                while let Some(key) = map.next_key::<String>()? {
                    match artisan_opspace::metric(&key) {
                        Some(d) => out[d.id as usize] = map.next_value()?,
                        None => {
                            map.next_value::<IgnoredAny>()?;
                        }
                    }
                }
                Ok(MetricValues(out))
            }
        }
        d.deserialize_map(V)
    }
}

// ------------------------------------------------------------------------------- analyze

/// The result of `analyze --json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalyzeResult {
    /// Robot name.
    pub robot: String,
    /// Tip link.
    pub tip: String,
    /// The chain's joint names.
    pub joints: Vec<String>,
    /// `position` or `pose`.
    pub task: String,
    /// Metric settings.
    pub settings: Settings,
    /// Cost weights α and w used.
    pub cost_weights: CostWeights,
    /// Whether the cost weights were calibrated at this design (SPEC §4).
    pub cost_weights_calibrated: bool,
    /// Cost terms switched off by the calibration.
    pub cost_terms_switched_off: Vec<String>,
    /// The workspace weight w(q).
    pub weight: Weight,
    /// Task-space factor of the weight.
    pub task_region: Option<TaskRegion>,
    /// The joint box.
    pub domain: JointBox,
    /// Unit of each metric.
    pub units: BTreeMap<String, String>,
    /// The statistics.
    pub stats: Stats,
}

/// Lower and upper joint bounds of an analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointBox {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

/// The unit of every metric of [`METRICS`], by name.
pub fn metric_units() -> BTreeMap<String, String> {
    METRICS
        .iter()
        .map(|d| (d.name.to_string(), d.unit.to_string()))
        .collect()
}

// ------------------------------------------------------------------------------- compare

/// One design's values of the comparison rows (as `result.json` stores them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparisonRow {
    /// Design name.
    pub name: String,
    /// Row labels.
    pub labels: Vec<String>,
    /// Values in the order of the labels.
    pub values: Vec<f64>,
}

/// A row of the comparison: label, metric, statistic.
pub type ComparisonStatistic = (&'static str, MetricId, fn(&MetricStats) -> f64);

/// The comparison's rows (SPEC §7): label, the metric it reads (its unit from the table), the
/// statistic.
pub const COMPARISON_ROWS: [ComparisonStatistic; 6] = [
    (
        "mean effective inertia, mean",
        MetricId::MeanEffectiveInertia,
        |m| m.mean,
    ),
    ("a_min, mean", MetricId::AMin, |m| m.mean),
    ("a_min, minimum", MetricId::AMin, |m| m.min),
    ("kappa_E0, mean", MetricId::KappaE0, |m| m.mean),
    ("kappa_E0, std/mean", MetricId::KappaE0, |m| m.cv),
    ("kappa_Lambda, mean", MetricId::KappaLambda, |m| m.mean),
];

/// The comparison values of each design (NaN where a design lacks the metric).
pub fn comparison_rows(names: &[String], stats: &[Stats]) -> Vec<ComparisonRow> {
    names
        .iter()
        .zip(stats)
        .map(|(n, st)| ComparisonRow {
            name: n.clone(),
            labels: COMPARISON_ROWS.iter().map(|r| r.0.to_string()).collect(),
            values: COMPARISON_ROWS
                .iter()
                .map(|&(_, m, f)| st.metric(m.def().name).map_or(f64::NAN, f))
                .collect(),
        })
        .collect()
}

/// A plain-text comparison table: the heading `head` over the label column (`width`
/// characters), a unit column, one column per design (names cut to 14 characters) and one
/// ratio column per design after the first, over the first; each row is (label, unit, one
/// value per design).
pub fn ratio_table(
    head: &str,
    width: usize,
    names: &[String],
    rows: &[(&str, &str, &[f64])],
) -> String {
    use std::fmt::Write as _;
    let cut = |n: &str, k: usize| n.chars().take(k).collect::<String>();
    let mut s = String::new();
    let _ = write!(s, "{head:<width$} {:>6}", "unit");
    for n in names {
        let _ = write!(s, " {:>14}", cut(n, 14));
    }
    let ratio_head = format!("/{}", cut(&names[0], 11));
    for _ in 1..names.len() {
        let _ = write!(s, " {ratio_head:>12}");
    }
    let _ = writeln!(s);
    for &(label, unit, values) in rows {
        let _ = write!(s, "{label:<width$} {unit:>6}");
        for v in values {
            let _ = write!(s, " {v:>14.5}");
        }
        for v in values.iter().skip(1) {
            let _ = write!(s, " {:>12.3}", v / values[0]);
        }
        let _ = writeln!(s);
    }
    s
}
