//! Error type of the crate.

/// Everything that can go wrong when setting up or running an integral.
///
/// Setup problems (domain, weight, sampler, options) are reported before any integrand
/// evaluation; [`Error::ZeroWeight`] after a complete run whose weight vanished everywhere.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The domain has no dimension at all.
    #[error("the domain has no dimensions")]
    EmptyDomain,
    /// `lower` and `upper` have different lengths.
    #[error("lower bounds have {lower} entries but upper bounds have {upper}")]
    LengthMismatch {
        /// Length of `lower`.
        lower: usize,
        /// Length of `upper`.
        upper: usize,
    },
    /// A bound is NaN or infinite.
    #[error("dimension {dim}: bound is not finite (lower {lower}, upper {upper})")]
    NonFiniteBound {
        /// Dimension index.
        dim: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// `lower >= upper` for a dimension (a zero-width range must be integrated out with
    /// [`crate::Domain::fix`] instead).
    #[error("dimension {dim}: lower bound {lower} is not below upper bound {upper}")]
    InvertedBound {
        /// Dimension index.
        dim: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A dimension index past the end of the domain.
    #[error("dimension {dim} does not exist (the domain has {n} dimensions)")]
    NoSuchDimension {
        /// The offending index.
        dim: usize,
        /// Number of dimensions of the domain.
        n: usize,
    },
    /// The value at which a dimension is held is not finite or lies outside its range.
    #[error("dimension {dim}: fixed value {value} is outside [{lower}, {upper}]")]
    FixedOutOfRange {
        /// Dimension index.
        dim: usize,
        /// The requested value.
        value: f64,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// Every dimension is integrated out: there is nothing left to sample.
    #[error("every dimension is integrated out: nothing to sample")]
    NoFreeDimensions,
    /// More free dimensions than the sampler supports.
    #[error("{free} free dimensions exceed the limit of {max} of this sampler")]
    TooManyDimensions {
        /// Number of free dimensions.
        free: usize,
        /// Largest supported number.
        max: usize,
    },
    /// Bad sampler parameters (zero points, order out of range, too many points).
    #[error("invalid sampler: {0}")]
    InvalidSampler(String),
    /// Bad weight parameters (margin fraction, conditioning band).
    #[error("invalid weight: {0}")]
    InvalidWeight(String),
    /// Bad integration options (replicates, chunk size, quantile levels).
    #[error("invalid options: {0}")]
    InvalidOptions(String),
    /// The integrand declares no metric.
    #[error("the integrand declares no metrics")]
    NoMetrics,
    /// The local rayon thread pool could not be built.
    #[error("could not build the thread pool: {0}")]
    ThreadPool(String),
    /// A complete run found no sample with positive weight (and a finite, valid value), so the
    /// weighted mean `∫Cw/∫w` is undefined.
    #[error(
        "the total weight is zero: none of the {n_samples} samples has w > 0 \
         ({n_excluded} excluded as invalid or non-finite)"
    )]
    ZeroWeight {
        /// Number of samples evaluated.
        n_samples: u64,
        /// Number of samples with w > 0 that were excluded.
        n_excluded: u64,
    },
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
