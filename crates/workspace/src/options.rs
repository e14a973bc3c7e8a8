//! Options of [`crate::integrate`]: thread pool, cancellation, progress, replicates, quantile
//! levels and accuracy, chunk size.

use std::sync::atomic::AtomicBool;

use crate::error::{Error, Result};

/// Default number of samples per chunk (the unit of work, of reduction and of the
/// cancellation / progress checks).
pub const DEFAULT_CHUNK_SIZE: usize = 1024;

/// Progress callback: `(samples done, samples total)`, called once per finished chunk from
/// whichever worker finished it (so calls may arrive out of order; `done` is monotone in
/// real time only up to that race).
pub type ProgressFn<'a> = &'a (dyn Fn(u64, u64) + Sync);

/// Options of [`integrate`](crate::integrate). `Options::default()` is: current rayon pool, no cancellation,
/// no progress, 1 replicate, no extra quantiles (the median is always reported), quantile
/// accuracy 0.5 %, chunks of [`DEFAULT_CHUNK_SIZE`].
#[derive(Clone)]
pub struct Options<'a> {
    /// Number of worker threads: `Some(t)` builds a local rayon pool of `t` threads for this
    /// call (`t = 0`: rayon's default). Ignored when [`Options::pool`] is set. `None`: the
    /// current (global) pool. The result does not depend on it, bit for bit.
    pub threads: Option<usize>,
    /// An existing pool to run in (avoids building one per call, e.g. inside an optimizer).
    pub pool: Option<&'a rayon::ThreadPool>,
    /// Cancellation flag, checked before each chunk: once set, the result is the reduction
    /// of the longest prefix of completed chunks and [`Stats::partial`](crate::Stats::partial) is `true`.
    pub cancel: Option<&'a AtomicBool>,
    /// Progress callback, called per finished chunk.
    pub progress: Option<ProgressFn<'a>>,
    /// Number of independent replicates for the error estimate, `K >= 1` (see
    /// [`ErrorMethod`](crate::ErrorMethod)): Sobol: `K` independent scrambles of `n` points each; Monte Carlo: `K`
    /// independent streams of `n` points each; the statistics pool all `K·n` points.
    /// Gauss-Legendre: `K >= 2` asks for one extra pass at order `n − 1`.
    pub replicates: usize,
    /// Extra weighted quantile levels in `[0, 1]` to report per metric (the median is always
    /// reported).
    pub quantiles: Vec<f64>,
    /// Relative accuracy `α` of the quantiles, in `(0, 0.5]` (default 0.005).
    pub quantile_accuracy: f64,
    /// Samples per chunk, `>= 1`. Part of the definition of the result: the bits of the
    /// result depend on it (not on the thread count).
    pub chunk_size: usize,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Self {
            threads: None,
            pool: None,
            cancel: None,
            progress: None,
            replicates: 1,
            quantiles: Vec::new(),
            quantile_accuracy: 0.005,
            chunk_size: DEFAULT_CHUNK_SIZE,
        }
    }
}

impl std::fmt::Debug for Options<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Options")
            .field("threads", &self.threads)
            .field("pool", &self.pool.map(|p| p.current_num_threads()))
            .field("cancel", &self.cancel)
            .field("progress", &self.progress.is_some())
            .field("replicates", &self.replicates)
            .field("quantiles", &self.quantiles)
            .field("quantile_accuracy", &self.quantile_accuracy)
            .field("chunk_size", &self.chunk_size)
            .finish()
    }
}

/// Checks the options before any evaluation.
pub(crate) fn validate_options(o: &Options<'_>) -> Result<()> {
    if o.replicates == 0 {
        return Err(Error::InvalidOptions("replicates must be >= 1".into()));
    }
    if o.chunk_size == 0 {
        return Err(Error::InvalidOptions("chunk_size must be >= 1".into()));
    }
    if !(o.quantile_accuracy > 0.0 && o.quantile_accuracy <= 0.5) {
        return Err(Error::InvalidOptions(format!(
            "quantile_accuracy {} is not in (0, 0.5]",
            o.quantile_accuracy
        )));
    }
    if let Some(p) = o.quantiles.iter().find(|p| !(0.0..=1.0).contains(*p)) {
        return Err(Error::InvalidOptions(format!(
            "quantile level {p} is not in [0, 1]"
        )));
    }
    Ok(())
}
