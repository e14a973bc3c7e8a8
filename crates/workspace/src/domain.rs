//! The integration box `Dq` and the dimensions integrated out of it.

use serde::Serialize;

use crate::error::{Error, Result};

/// The integration domain: a box `[lower_i, upper_i]` per dimension (for a manipulator: the
/// joint ranges, rad or m), some of whose dimensions may be *integrated out*.
///
/// A dimension that is integrated out is not sampled: the integrand always sees it at its
/// fixed value, the integral is taken over the remaining (free) dimensions only and the
/// weight gets no joint-limit factor for it (SPEC §5: a first joint whose axis is parallel to
/// gravity leaves every metric unchanged). The result lists these dimensions in
/// [`crate::Stats::dropped`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Domain {
    lower: Vec<f64>,
    upper: Vec<f64>,
    fixed: Vec<Option<f64>>,
}

/// A dimension held at a fixed value instead of being sampled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct DroppedDim {
    /// Index of the dimension in the domain (0-based).
    pub index: usize,
    /// The value at which it is held (same unit as its bounds).
    pub value: f64,
}

impl Domain {
    /// A box with the given bounds, every dimension free.
    ///
    /// # Errors
    /// [`Error::EmptyDomain`], [`Error::LengthMismatch`], [`Error::NonFiniteBound`] (NaN or
    /// infinite bound) or [`Error::InvertedBound`] (`lower_i >= upper_i`).
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        if lower.len() != upper.len() {
            return Err(Error::LengthMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(Error::EmptyDomain);
        }
        for (dim, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(Error::NonFiniteBound {
                    dim,
                    lower: lo,
                    upper: hi,
                });
            }
            if lo >= hi {
                return Err(Error::InvertedBound {
                    dim,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        let n = lower.len();
        Ok(Self {
            lower,
            upper,
            fixed: vec![None; n],
        })
    }

    /// Integrates dimension `dim` out: it is held at `value` (which must lie in its range)
    /// and no longer sampled. Calling it again for the same dimension replaces the value.
    ///
    /// # Errors
    /// [`Error::NoSuchDimension`] or [`Error::FixedOutOfRange`].
    pub fn fix(mut self, dim: usize, value: f64) -> Result<Self> {
        let n = self.dim();
        if dim >= n {
            return Err(Error::NoSuchDimension { dim, n });
        }
        let (lower, upper) = (self.lower[dim], self.upper[dim]);
        if !(value >= lower && value <= upper) {
            return Err(Error::FixedOutOfRange {
                dim,
                value,
                lower,
                upper,
            });
        }
        self.fixed[dim] = Some(value);
        Ok(self)
    }

    /// Makes an integrated-out dimension free again (no-op if it was free).
    ///
    /// # Errors
    /// [`Error::NoSuchDimension`].
    pub fn unfix(mut self, dim: usize) -> Result<Self> {
        let n = self.dim();
        if dim >= n {
            return Err(Error::NoSuchDimension { dim, n });
        }
        self.fixed[dim] = None;
        Ok(self)
    }

    /// Total number of dimensions (free and integrated out): the length of the
    /// configuration vector handed to the integrand.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds, one per dimension.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds, one per dimension.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The value at which dimension `dim` is held, `None` if it is free (or does not exist).
    pub fn fixed_value(&self, dim: usize) -> Option<f64> {
        self.fixed.get(dim).copied().flatten()
    }

    /// Indices of the free (sampled) dimensions, ascending.
    pub fn free_dims(&self) -> Vec<usize> {
        (0..self.dim())
            .filter(|&i| self.fixed[i].is_none())
            .collect()
    }

    /// The integrated-out dimensions with their values, ascending by index.
    pub fn dropped(&self) -> Vec<DroppedDim> {
        self.fixed
            .iter()
            .enumerate()
            .filter_map(|(index, v)| v.map(|value| DroppedDim { index, value }))
            .collect()
    }

    /// Measure of the free sub-box, `Π_{i free} (upper_i − lower_i)` (unit: product of the
    /// free dimensions' units, e.g. rad^d).
    pub fn free_volume(&self) -> f64 {
        self.free_dims()
            .iter()
            .map(|&i| self.upper[i] - self.lower[i])
            .product()
    }
}
