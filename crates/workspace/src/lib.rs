//! Robot-agnostic weighted workspace integrator (SPEC §4, §5).
//!
//! Computes, for each metric `C_k(q)` of a user-supplied [`Integrand`], the weighted mean
//! over a box of configurations
//!
//! `mean_k = ∫_Dq C_k(q) w(q) dq / ∫_Dq w(q) dq`
//!
//! together with its spread (weighted std, std/mean), extremes, weighted quantiles and an
//! error estimate. The crate knows nothing about robots: the integrand returns the metric
//! values and the conditioning `r(q) = σ_min(J)/σ_max(J)` that the [`Weight`] needs.
//!
//! * [`Domain`]: the box, with dimensions that may be integrated out (held fixed, not
//!   sampled, reported in [`Stats::dropped`]).
//! * [`Weight`]: `w(q) = Π_i s(d_i/δ_i) · s((r − r_lo)/(r_hi − r_lo)) · task_factor`.
//! * [`Sampler`]: Owen-scrambled Sobol (default), tensor Gauss-Legendre, Monte Carlo; the
//!   points are a pure function of the sampler parameters (common random numbers).
//! * [`integrate_gradient`]: the weighted means and std/mean over a fixed [`PointSet`] with
//!   their gradients with respect to design parameters, from a [`DifferentiableIntegrand`]
//!   (the weight's gradient by the chain rule, the means' by the quotient rule).
//! * [`integrate`]: rayon-parallel, chunked, folded in chunk order, hence bit-for-bit the
//!   same result for any thread count; constant memory in the number of samples;
//!   cancellation and progress reporting through [`Options`].
//!
//! Quantiles come from a weighted DDSketch: relative accuracy [`Options::quantile_accuracy`]
//! (default 0.5 %) on the value of the weighted lower quantile of the samples, memory-bounded.
//! Its buckets sum sample weights as integers (scaled to 2^k of the largest weight, k ≤ 52
//! chosen so a pass cannot overflow), so each thread fills its own sketch and the merged one
//! is the same for any thread count and chunk order.
//!
//! ```
//! use artisan_workspace::{integrate, Domain, FnIntegrand, Options, SampleInfo, Sampler, Weight};
//!
//! let domain = Domain::new(vec![0.0, 0.0], vec![1.0, 2.0]).unwrap();
//! let f = FnIntegrand::new(["x+y"], |q: &[f64], out: &mut [f64]| {
//!     out[0] = q[0] + q[1];
//!     SampleInfo::default()
//! });
//! let stats = integrate(&domain, &Weight::uniform(), &Sampler::sobol(1 << 12), &f,
//!                       &Options::default()).unwrap();
//! assert!((stats.metrics[0].mean - 1.5).abs() < 1e-4);
//! ```

#![warn(missing_docs)]

mod accum;
mod domain;
mod error;
mod gradient;
mod integrand;
mod integrate;
mod joe_kuo;
mod options;
mod sampler;
mod stats;
mod weight;

pub use domain::{Domain, DroppedDim};
pub use error::{Error, Result};
pub use gradient::{integrate_gradient, DifferentiableIntegrand, MeanGradient, SampleGradients};
pub use integrand::{FnIntegrand, Integrand, SampleInfo};
pub use integrate::integrate;
pub use options::{Options, ProgressFn, DEFAULT_CHUNK_SIZE};
pub use sampler::{
    gauss_legendre, replicate_seed, PointSet, Sampler, Sobol, GAUSS_MAX_ORDER, MAX_POINTS,
    SOBOL_MAX_DIMS,
};
pub use stats::{ErrorMethod, MetricStats, Quantile, Stats};
pub use weight::{smoothstep, smoothstep_slope, ConditioningBand, LimitMargin, Weight};
