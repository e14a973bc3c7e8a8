//! Weighted means over a fixed point set and their gradients with respect to p parameters η
//! (common random numbers, SPEC §5): the integrand reports each metric's value and gradient
//! and the gradients of its conditioning and task-space factor; the weight's gradient follows
//! by the chain rule and the means by the quotient rule,
//!
//! `d mean = (Σ ρ (w dC + C dw) − mean Σ ρ dw) / Σ ρ w`,
//!
//! and std/mean through `var = Σ ρ w C² / Σ ρ w − mean²`.

use rayon::prelude::*;
use serde::Serialize;

use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::integrand::{Integrand, SampleInfo};
use crate::sampler::PointSet;
use crate::weight::Weight;

/// Where a [`DifferentiableIntegrand`] writes a sample's derivatives (each prefilled with 0).
#[derive(Debug)]
pub struct SampleGradients<'a> {
    /// ∂C_k/∂η_j, metric-major: entry `k * p + j`.
    pub metrics: &'a mut [f64],
    /// ∂r/∂η_j of the conditioning [`SampleInfo::conditioning`].
    pub conditioning: &'a mut [f64],
    /// ∂/∂η_j of [`SampleInfo::task_factor`].
    pub task_factor: &'a mut [f64],
}

/// An [`Integrand`] that also gives the derivatives of its metrics, conditioning and task
/// factor with respect to p parameters (by dual numbers, or by hand).
pub trait DifferentiableIntegrand: Integrand {
    /// The number of parameters p.
    fn parameters(&self) -> usize;

    /// [`Integrand::eval`] with the derivatives written into `grad`.
    fn eval_gradient(
        &self,
        q: &[f64],
        scratch: &mut Self::Scratch,
        out: &mut [f64],
        grad: SampleGradients<'_>,
    ) -> SampleInfo;
}

/// A metric's weighted mean and std/mean over a point set, with their gradients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeanGradient {
    /// The metric's name.
    pub name: String,
    /// Σ ρ w C / Σ ρ w over the samples where C is finite.
    pub mean: f64,
    /// ∂mean/∂η.
    pub mean_gradient: Vec<f64>,
    /// Weighted standard deviation over |mean| (0 when the mean is 0).
    pub std_over_mean: f64,
    /// ∂(std/mean)/∂η (0 where the std is 0).
    pub std_over_mean_gradient: Vec<f64>,
}

/// Per-metric sums over a chunk of samples and their gradients.
#[derive(Debug, Clone)]
struct Sums {
    p: usize,
    /// Σ ρw, Σ ρwC, Σ ρwC² per metric.
    s: Vec<[f64; 3]>,
    /// Their gradients, metric-major (k * 3 + which) * p + j.
    ds: Vec<f64>,
}

impl Sums {
    fn new(m: usize, p: usize) -> Self {
        Sums {
            p,
            s: vec![[0.0; 3]; m],
            ds: vec![0.0; m * 3 * p],
        }
    }

    fn merge(&mut self, o: &Sums) {
        for (a, b) in self.s.iter_mut().zip(&o.s) {
            for i in 0..3 {
                a[i] += b[i];
            }
        }
        for (a, b) in self.ds.iter_mut().zip(&o.ds) {
            *a += b;
        }
    }
}

/// Weighted means and std/mean of every metric of `integrand` over `points` (in `domain`,
/// weighted by `weight` times each point's ρ), with their gradients. Chunks of samples are
/// evaluated in parallel and folded in order, so the result is the same for any thread
/// count. A sample counts for a metric where its weight is positive and the metric's value
/// finite; an invalid sample ([`SampleInfo::valid`] false) or a non-finite weight counts for
/// none.
///
/// # Errors
/// [`Error::NoMetrics`] without metrics; the errors of [`Weight::validate`];
/// [`Error::ZeroWeight`] when no sample has a positive weight.
pub fn integrate_gradient<I: DifferentiableIntegrand>(
    domain: &Domain,
    weight: &Weight,
    points: &PointSet,
    integrand: &I,
) -> Result<Vec<MeanGradient>> {
    weight.validate(domain)?;
    let names = integrand.metric_names();
    let (m, p) = (names.len(), integrand.parameters());
    if m == 0 {
        return Err(Error::NoMetrics);
    }
    const CHUNK: usize = 64;
    let prepared = weight.prepare(domain);
    let parts: Vec<(Sums, u64)> = (0..points.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut scratch = integrand.scratch();
            let mut sums = Sums::new(m, p);
            let mut out = vec![0.0; m];
            let mut grad = vec![0.0; m * p];
            let (mut dr, mut dt, mut dw) = (vec![0.0; p], vec![0.0; p], vec![0.0; p]);
            let mut excluded = 0;
            for k in c * CHUNK..((c + 1) * CHUNK).min(points.len()) {
                let q = points.point(k);
                out.fill(f64::NAN);
                for v in [&mut grad, &mut dr, &mut dt] {
                    v.fill(0.0);
                }
                let info = integrand.eval_gradient(
                    q,
                    &mut scratch,
                    &mut out,
                    SampleGradients {
                        metrics: &mut grad,
                        conditioning: &mut dr,
                        task_factor: &mut dt,
                    },
                );
                let w = prepared.eval_gradient(q, &info, &dr, &dt, &mut dw);
                if w == 0.0 {
                    continue;
                }
                if !info.valid || !w.is_finite() {
                    excluded += 1;
                    continue;
                }
                let rho = points.rho[k];
                for (kk, &x) in out.iter().enumerate() {
                    if !x.is_finite() {
                        continue;
                    }
                    let s = &mut sums.s[kk];
                    let rw = rho * w;
                    s[0] += rw;
                    s[1] += rw * x;
                    s[2] += rw * x * x;
                    let g = &grad[kk * p..(kk + 1) * p];
                    let ds = &mut sums.ds[kk * 3 * p..(kk + 1) * 3 * p];
                    for j in 0..p {
                        let (dwj, dxj) = (rho * dw[j], rho * g[j]);
                        ds[j] += dwj;
                        ds[p + j] += dwj * x + w * dxj;
                        ds[2 * p + j] += dwj * x * x + 2.0 * w * x * dxj;
                    }
                }
            }
            (sums, excluded)
        })
        .collect();
    let mut total = Sums::new(m, p);
    let mut excluded = 0;
    for (s, e) in &parts {
        total.merge(s);
        excluded += e;
    }
    if total.s.iter().all(|s| s[0] <= 0.0) {
        return Err(Error::ZeroWeight {
            n_samples: points.len() as u64,
            n_excluded: excluded,
        });
    }
    Ok(names
        .into_iter()
        .enumerate()
        .map(|(k, name)| {
            reduce(
                name,
                &total.s[k],
                &total.ds[k * 3 * p..(k + 1) * 3 * p],
                total.p,
            )
        })
        .collect())
}

/// The mean, std/mean and their gradients from the sums of one metric (quotient rule).
fn reduce(name: String, s: &[f64; 3], ds: &[f64], p: usize) -> MeanGradient {
    let (s0, s1, s2) = (s[0], s[1], s[2]);
    if s0 <= 0.0 {
        return MeanGradient {
            name,
            mean: 0.0,
            mean_gradient: vec![0.0; p],
            std_over_mean: 0.0,
            std_over_mean_gradient: vec![0.0; p],
        };
    }
    let mean = s1 / s0;
    let second = s2 / s0;
    let var = (second - mean * mean).max(0.0);
    let std = var.sqrt();
    let mut mean_gradient = vec![0.0; p];
    let mut rel_gradient = vec![0.0; p];
    for j in 0..p {
        let (d0, d1, d2) = (ds[j], ds[p + j], ds[2 * p + j]);
        let dmean = (d1 - mean * d0) / s0;
        mean_gradient[j] = dmean;
        if std > 0.0 && mean != 0.0 {
            let dvar = (d2 - second * d0) / s0 - 2.0 * mean * dmean;
            let dstd = dvar / (2.0 * std);
            rel_gradient[j] = dstd / mean.abs() - std * dmean * mean.signum() / (mean * mean);
        }
    }
    MeanGradient {
        name,
        mean,
        mean_gradient,
        std_over_mean: if mean != 0.0 { std / mean.abs() } else { 0.0 },
        std_over_mean_gradient: rel_gradient,
    }
}
