//! The workspace weight `w(q)` of SPEC §4.

use serde::{Deserialize, Serialize};

use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::integrand::SampleInfo;

/// Smoothstep on `[0, 1]`: `s(t) = 3t² − 2t³` for `t ∈ [0, 1]`, 0 below, 1 above (NaN stays
/// NaN).
#[inline]
pub fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The derivative of [`smoothstep`]: `s'(t) = 6t(1 − t)` inside `(0, 1)`, 0 outside.
#[inline]
pub fn smoothstep_slope(t: f64) -> f64 {
    if t > 0.0 && t < 1.0 {
        6.0 * t * (1.0 - t)
    } else {
        0.0
    }
}

/// Width `δ_i` of the band near the joint limits in which the joint-limit factor rises from
/// 0 to 1, as a fraction of each joint's range `upper_i − lower_i`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum LimitMargin {
    /// No joint-limit factor (it is 1).
    Off,
    /// The same fraction for every dimension (default 0.05), in `(0, 0.5]`.
    Fraction(f64),
    /// One fraction per dimension of the domain, each in `(0, 0.5]`, or 0 for no factor on
    /// that dimension.
    PerDim(Vec<f64>),
}

/// The dead zone near singularities: the conditioning factor is
/// `s((r − r_lo) / (r_hi − r_lo))` with `r = σ_min(J)/σ_max(J)` (dimensionless, in `[0, 1]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConditioningBand {
    /// Below this conditioning the weight is 0 (default 0.02).
    pub r_lo: f64,
    /// At and above this conditioning the factor is 1 (default 0.10).
    pub r_hi: f64,
}

impl Default for ConditioningBand {
    fn default() -> Self {
        Self {
            r_lo: 0.02,
            r_hi: 0.10,
        }
    }
}

/// The weight of SPEC §4 (dimensionless, in `[0, 1]`):
///
/// `w(q) = Π_{i free} s(d_i / δ_i) · s((r(q) − r_lo)/(r_hi − r_lo)) · task_factor(q)`
///
/// with `s` = [`smoothstep`], `d_i = min(q_i − lower_i, upper_i − q_i)` the distance of `q_i`
/// to its nearest limit, `δ_i` = [`LimitMargin`] fraction of the range, `r(q)` =
/// [`SampleInfo::conditioning`] and `task_factor` = [`SampleInfo::task_factor`] (the
/// optional task-space factor). Dimensions integrated out get no joint-limit factor. Each
/// factor can be switched off; [`Weight::uniform`] is `w ≡ 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Weight {
    /// The joint-limit factor.
    pub limit_margin: LimitMargin,
    /// The conditioning factor, `None` to switch it off.
    pub conditioning: Option<ConditioningBand>,
    /// Whether to multiply by the integrand's [`SampleInfo::task_factor`].
    pub task_space: bool,
}

impl Default for Weight {
    /// SPEC default: 5 % joint-limit margins, `r_lo = 0.02`, `r_hi = 0.10`, task-space factor
    /// on.
    fn default() -> Self {
        Self {
            limit_margin: LimitMargin::Fraction(0.05),
            conditioning: Some(ConditioningBand::default()),
            task_space: true,
        }
    }
}

impl Weight {
    /// `w ≡ 1`: plain average over the box (conditioning and task-space factor ignored).
    pub fn uniform() -> Self {
        Self {
            limit_margin: LimitMargin::Off,
            conditioning: None,
            task_space: false,
        }
    }

    /// Sets the same joint-limit margin fraction for every dimension (`0` switches the factor
    /// off).
    pub fn with_limit_fraction(mut self, fraction: f64) -> Self {
        self.limit_margin = if fraction == 0.0 {
            LimitMargin::Off
        } else {
            LimitMargin::Fraction(fraction)
        };
        self
    }

    /// Sets the conditioning band `[r_lo, r_hi]`.
    pub fn with_conditioning(mut self, r_lo: f64, r_hi: f64) -> Self {
        self.conditioning = Some(ConditioningBand { r_lo, r_hi });
        self
    }

    /// Switches the conditioning factor off.
    pub fn without_conditioning(mut self) -> Self {
        self.conditioning = None;
        self
    }

    /// Switches the task-space factor on or off.
    pub fn with_task_space(mut self, on: bool) -> Self {
        self.task_space = on;
        self
    }

    /// Checks the parameters against a domain.
    ///
    /// # Errors
    /// [`Error::InvalidWeight`] when a margin fraction is not in `(0, 0.5]` (0 allowed per
    /// dimension), the per-dimension list has the wrong length, or the band is not
    /// `0 <= r_lo < r_hi` (finite).
    pub fn validate(&self, domain: &Domain) -> Result<()> {
        let ok = |f: f64| f > 0.0 && f <= 0.5;
        match &self.limit_margin {
            LimitMargin::Off => {}
            LimitMargin::Fraction(f) => {
                if !ok(*f) {
                    return Err(Error::InvalidWeight(format!(
                        "joint-limit margin fraction {f} is not in (0, 0.5]"
                    )));
                }
            }
            LimitMargin::PerDim(v) => {
                if v.len() != domain.dim() {
                    return Err(Error::InvalidWeight(format!(
                        "{} joint-limit margin fractions for a {}-dimensional domain",
                        v.len(),
                        domain.dim()
                    )));
                }
                if let Some((i, f)) = v.iter().enumerate().find(|(_, &f)| !(f == 0.0 || ok(f))) {
                    return Err(Error::InvalidWeight(format!(
                        "joint-limit margin fraction {f} of dimension {i} is not 0 or in (0, 0.5]"
                    )));
                }
            }
        }
        if let Some(b) = self.conditioning {
            if !(b.r_lo.is_finite() && b.r_hi.is_finite() && b.r_lo >= 0.0 && b.r_lo < b.r_hi) {
                return Err(Error::InvalidWeight(format!(
                    "conditioning band [{}, {}] is not 0 <= r_lo < r_hi",
                    b.r_lo, b.r_hi
                )));
            }
        }
        Ok(())
    }

    /// The joint-limit factor `Π_{i free} s(d_i/δ_i)` alone (1 when off).
    ///
    /// # Panics
    /// As [`Weight::eval`].
    #[inline]
    pub fn limit_factor(&self, domain: &Domain, q: &[f64]) -> f64 {
        limit_product(self.limit_bands(domain), q)
    }

    /// (dimension, lower, upper, 1/δ) of every free dimension with a joint-limit band.
    #[inline]
    fn limit_bands<'a>(
        &'a self,
        domain: &'a Domain,
    ) -> impl Iterator<Item = (usize, f64, f64, f64)> + 'a {
        let (lower, upper) = (domain.lower(), domain.upper());
        (0..lower.len()).filter_map(move |i| {
            let fraction = match &self.limit_margin {
                LimitMargin::Off => return None,
                LimitMargin::Fraction(f) => *f,
                LimitMargin::PerDim(v) => v[i],
            };
            (fraction != 0.0 && domain.fixed_value(i).is_none()).then(|| {
                (
                    i,
                    lower[i],
                    upper[i],
                    1.0 / (fraction * (upper[i] - lower[i])),
                )
            })
        })
    }

    /// `w(q)` for configuration `q` (full length, see [`Domain::dim`]) with the integrand's
    /// sample information. Factors are applied in the order joint limits, conditioning,
    /// task space, and a zero factor short-circuits the rest (so a NaN conditioning at a
    /// joint limit still gives 0). A NaN conditioning, or a task-space factor outside
    /// `[0, 1]`, elsewhere gives NaN (the sample is then excluded and counted).
    ///
    /// # Panics
    /// If `q` is shorter than the domain, or a [`LimitMargin::PerDim`] list is shorter
    /// (call [`Weight::validate`] first; [`crate::integrate`] does).
    #[inline]
    pub fn eval(&self, domain: &Domain, q: &[f64], info: &SampleInfo) -> f64 {
        let w = self.limit_factor(domain, q);
        if w == 0.0 {
            return 0.0;
        }
        self.finish(w, info)
    }

    /// The conditioning and task-space factors on top of the joint-limit factor `w`.
    #[inline]
    fn finish(&self, mut w: f64, info: &SampleInfo) -> f64 {
        if let Some(b) = self.conditioning {
            w *= smoothstep((info.conditioning - b.r_lo) * (1.0 / (b.r_hi - b.r_lo)));
            if w == 0.0 {
                return 0.0;
            }
        }
        if self.task_space {
            let e = info.task_factor;
            if !(0.0..=1.0).contains(&e) {
                return f64::NAN;
            }
            w *= e;
        }
        w
    }

    /// This weight with the per-dimension constants of `domain` computed once, for
    /// evaluating it at many points ([`PreparedWeight::eval`] equals [`Weight::eval`] bit
    /// for bit). `self` must be valid for `domain` ([`Weight::validate`]).
    pub(crate) fn prepare<'w>(&'w self, domain: &Domain) -> PreparedWeight<'w> {
        PreparedWeight {
            weight: self,
            dims: self.limit_bands(domain).collect(),
        }
    }
}

/// Π s(d_i/δ_i) over the bands (dimension, lower, upper, 1/δ), stopping at the first zero.
#[inline]
fn limit_product(bands: impl IntoIterator<Item = (usize, f64, f64, f64)>, q: &[f64]) -> f64 {
    let mut w = 1.0;
    for (i, lo, hi, inv_delta) in bands {
        let d = (q[i] - lo).min(hi - q[i]);
        w *= smoothstep(d * inv_delta);
        if w == 0.0 {
            return 0.0;
        }
    }
    w
}

/// A [`Weight`] prepared for one domain: (dimension, lower, upper, 1/δ) of each dimension
/// with a joint-limit band.
pub(crate) struct PreparedWeight<'w> {
    weight: &'w Weight,
    dims: Vec<(usize, f64, f64, f64)>,
}

impl PreparedWeight<'_> {
    /// [`Weight::eval`] at `q`.
    #[inline]
    pub(crate) fn eval(&self, q: &[f64], info: &SampleInfo) -> f64 {
        let w = limit_product(self.dims.iter().copied(), q);
        if w == 0.0 {
            return 0.0;
        }
        self.weight.finish(w, info)
    }

    /// [`PreparedWeight::eval`] and, into `dw`, its gradient with respect to parameters on
    /// which the conditioning and the task factor depend (gradients `dr`, `dt`): the
    /// joint-limit factor L(q) does not depend on them, so
    /// dw = L (s'(u) du · t + s(u) dt), u = (r − r_lo)/(r_hi − r_lo).
    pub(crate) fn eval_gradient(
        &self,
        q: &[f64],
        info: &SampleInfo,
        dr: &[f64],
        dt: &[f64],
        dw: &mut [f64],
    ) -> f64 {
        dw.fill(0.0);
        let w = self.eval(q, info);
        if w == 0.0 || !w.is_finite() {
            return w;
        }
        let limit = limit_product(self.dims.iter().copied(), q);
        let (band, slope) = match self.weight.conditioning {
            Some(b) => {
                let width = b.r_hi - b.r_lo;
                let u = (info.conditioning - b.r_lo) / width;
                (smoothstep(u), smoothstep_slope(u) / width)
            }
            None => (1.0, 0.0),
        };
        let (task, task_on) = if self.weight.task_space {
            (info.task_factor, 1.0)
        } else {
            (1.0, 0.0)
        };
        for ((d, &r), &t) in dw.iter_mut().zip(dr).zip(dt) {
            *d = limit * (slope * r * task + band * t * task_on);
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The prepared weight the integrator uses equals `Weight::eval` bit for bit, with
        /// per-dimension margins, a zero margin, a fixed dimension and the conditioning band.
        #[test]
        fn prepared_weight_equals_eval(
            u in proptest::collection::vec(0.0f64..1.0, 4),
            r in 0.0f64..0.2,
            extra in 0.0f64..1.0,
        ) {
            let domain = Domain::new(vec![-1.0, 0.0, -3.0, 2.0], vec![1.0, 0.5, 3.0, 2.5])
                .unwrap()
                .fix(3, 2.2)
                .unwrap();
            let q: Vec<f64> = (0..4)
                .map(|i| domain.lower()[i] + u[i] * (domain.upper()[i] - domain.lower()[i]))
                .collect();
            let info = SampleInfo { conditioning: r, task_factor: extra, valid: true };
            for w in [
                Weight::default(),
                Weight::uniform(),
                Weight {
                    limit_margin: LimitMargin::PerDim(vec![0.1, 0.0, 0.5, 0.2]),
                    ..Weight::default()
                }
                .with_task_space(true),
            ] {
                let direct = w.eval(&domain, &q, &info);
                let prepared = w.prepare(&domain).eval(&q, &info);
                prop_assert_eq!(direct.to_bits(), prepared.to_bits());
            }
        }
    }
}
