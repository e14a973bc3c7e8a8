//! The result of [`crate::integrate`]: per-metric statistics and the counts of the run.

use serde::{Deserialize, Serialize};

use crate::domain::DroppedDim;
use crate::sampler::Sampler;

/// How [`MetricStats::error`] was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ErrorMethod {
    /// No estimate (Sobol with one replicate, Gauss-Legendre without the extra pass, or too
    /// few samples).
    None,
    /// `K` independent replicates: `error = s_K / √K`, with `s_K` the sample standard
    /// deviation (denominator `K − 1`) of the `K` replicate means.
    Replicates {
        /// Number of replicates used.
        k: usize,
    },
    /// Monte Carlo with one replicate: delta-method standard error of the ratio estimator,
    /// `√(Σ a_j² (C_j − mean)²) / Σ a_j` with `a_j` the sample weights.
    SampleVariance,
    /// Gauss-Legendre: `|mean_n − mean_{n−1}|` against the rule of one order lower (an
    /// estimate of the lower rule's error, hence conservative).
    LowerOrder {
        /// The lower order used.
        order: usize,
    },
}

/// A weighted quantile of one metric.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quantile {
    /// Level in `[0, 1]`.
    pub p: f64,
    /// Value (unit of the metric), within relative error [`Stats::quantile_accuracy`] of the
    /// weighted lower `p`-quantile of the samples.
    #[serde(deserialize_with = "nan_if_null")]
    pub value: f64,
}

/// Statistics of one metric `C` over the samples with `w > 0` (unit of the metric unless
/// said otherwise). NaN when no sample has `w > 0` (only possible for a partial result).
/// A non-finite value is written as JSON `null`, and read back as NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStats {
    /// Name from [`Integrand::metric_names`](crate::Integrand::metric_names).
    pub name: String,
    /// Weighted mean `∫ C w dq / ∫ w dq` (estimated by `Σ a_j C_j / Σ a_j`, `a_j` = point
    /// weight times `w(q_j)`).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Smallest value over the samples with `w > 0`.
    #[serde(deserialize_with = "nan_if_null")]
    pub min: f64,
    /// Largest value over the samples with `w > 0`.
    #[serde(deserialize_with = "nan_if_null")]
    pub max: f64,
    /// Weighted standard deviation over the workspace, `√(∫ (C − mean)² w dq / ∫ w dq)`
    /// (spread of the metric, not the error of the mean).
    #[serde(deserialize_with = "nan_if_null")]
    pub std: f64,
    /// Coefficient of variation `std / |mean|` (dimensionless).
    #[serde(deserialize_with = "nan_if_null")]
    pub cv: f64,
    /// Weighted median (see [`Quantile::value`] for its accuracy).
    #[serde(deserialize_with = "nan_if_null")]
    pub median: f64,
    /// The weighted quantiles asked for in [`Options::quantiles`](crate::Options::quantiles), in that order.
    pub quantiles: Vec<Quantile>,
    /// Error estimate (one standard error) of [`MetricStats::mean`], see
    /// [`Stats::error_method`].
    pub error: Option<f64>,
    /// Samples with `w > 0` at which this metric was not finite (e.g. κ = +∞ where a torque
    /// bound is used up). They are left out of this metric's statistics only.
    pub n_nonfinite: u64,
    /// Fraction of the weight `∫ w` carried by those samples (0 when there are none).
    pub nonfinite_fraction: f64,
}

/// Result of [`integrate`](crate::integrate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// One entry per metric, in the integrand's order.
    pub metrics: Vec<MetricStats>,
    /// `∫ w dq` over the free dimensions (unit: product of their units, e.g. rad^d).
    pub total_weight: f64,
    /// Measure of the free sub-box, `Π (upper_i − lower_i)` over free dimensions.
    pub volume: f64,
    /// `total_weight / volume`: the weighted fraction of the box (dimensionless).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean_weight: f64,
    /// Samples requested in the main pass (`K · n`, or `order^d`).
    pub n_requested: u64,
    /// Samples evaluated in the main pass.
    pub n_samples: u64,
    /// Samples with `w > 0` that entered the statistics.
    pub n_positive: u64,
    /// Samples with `w = 0` (outside the weighted region; their values are ignored).
    pub n_zero_weight: u64,
    /// Samples with `w > 0` but [`crate::SampleInfo::valid`] `== false` (excluded).
    pub n_invalid: u64,
    /// Valid samples with `w > 0` where at least one metric was not finite; each such metric
    /// leaves the sample out of its own statistics (see [`MetricStats::n_nonfinite`]), the
    /// other metrics keep it.
    pub n_nonfinite: u64,
    /// Samples whose weight was not a finite number `>= 0` (NaN conditioning, task-space
    /// factor outside `[0, 1]`; excluded).
    pub n_bad_weight: u64,
    /// `n_invalid + n_bad_weight`: samples left out of every metric.
    pub n_excluded: u64,
    /// Dimensions integrated out, with their values.
    pub dropped: Vec<DroppedDim>,
    /// Dimensions sampled.
    pub free_dims: Vec<usize>,
    /// `true` when the run was cancelled: only the first `n_samples` (in chunk order) were
    /// reduced (for Gauss-Legendre with the extra pass, also when that pass was cut, in
    /// which case the error is `None`).
    pub partial: bool,
    /// The sampler used.
    pub sampler: Sampler,
    /// Replicates of the main pass (1 for Gauss-Legendre).
    pub replicates: usize,
    /// How the error estimates were obtained.
    pub error_method: ErrorMethod,
    /// Relative accuracy `α` of the quantiles.
    pub quantile_accuracy: f64,
}

/// A number written by serde_json, where `null` stands for a value that was not finite.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Option::<f64>::deserialize(d).map(|x| x.unwrap_or(f64::NAN))
}

impl Stats {
    /// The statistics of the metric called `name`.
    pub fn metric(&self, name: &str) -> Option<&MetricStats> {
        self.metrics.iter().find(|m| m.name == name)
    }
}
