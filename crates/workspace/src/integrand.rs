//! What the user supplies: the per-configuration work.

/// What the integrand reports about a sample besides its metric values; the weight is
/// computed from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleInfo {
    /// Conditioning `r(q) = σ_min(J)/σ_max(J)` (dimensionless, in `[0, 1]`), used by the
    /// conditioning factor of the weight. Ignored when that factor is off.
    pub conditioning: f64,
    /// Task-space factor in `[0, 1]` (1 by default), multiplied into the weight when
    /// [`crate::Weight::task_space`] is on; a value outside `[0, 1]` excludes the sample.
    pub task_factor: f64,
    /// `false` when the metrics could not be computed at this configuration (e.g. a singular
    /// matrix). A sample with `valid == false` and `w > 0` is excluded and counted.
    pub valid: bool,
}

impl Default for SampleInfo {
    /// Perfect conditioning (`r = 1`), `task_factor = 1`, valid.
    fn default() -> Self {
        Self {
            conditioning: 1.0,
            task_factor: 1.0,
            valid: true,
        }
    }
}

impl SampleInfo {
    /// A valid sample with conditioning `r` and `task_factor = 1`.
    pub fn with_conditioning(conditioning: f64) -> Self {
        Self {
            conditioning,
            ..Self::default()
        }
    }

    /// An invalid sample (metrics not computable).
    pub fn invalid() -> Self {
        Self {
            valid: false,
            ..Self::default()
        }
    }
}

/// The per-configuration work: evaluates the metrics `C_k(q)` at a configuration.
///
/// Generic (monomorphized) in [`crate::integrate`]: no dynamic dispatch per sample. One
/// [`Integrand::Scratch`] is made per worker and reused for many samples; the result of
/// [`Integrand::eval`] must not depend on what a previous call left in it, otherwise
/// bit-for-bit reproducibility across thread counts is lost.
pub trait Integrand: Sync {
    /// Per-worker scratch memory (preallocated matrices, caches).
    type Scratch: Send;

    /// Makes a fresh scratch (called once per worker task, not per sample).
    fn scratch(&self) -> Self::Scratch;

    /// Names of the metrics, in the order in which [`Integrand::eval`] writes them (called
    /// once per integral). Its length fixes the length of `out`.
    fn metric_names(&self) -> Vec<String>;

    /// Evaluates the metrics at `q` (full configuration, length [`crate::Domain::dim`],
    /// integrated-out dimensions at their fixed value) into `out` (length
    /// `metric_names().len()`; prefilled with NaN, so a metric left unwritten is detected as
    /// non-finite), and returns the information the weight needs.
    fn eval(&self, q: &[f64], scratch: &mut Self::Scratch, out: &mut [f64]) -> SampleInfo;
}

/// An [`Integrand`] from a closure `f(q, out) -> SampleInfo` (no scratch). Handy for tests
/// and simple integrands.
#[derive(Debug, Clone)]
pub struct FnIntegrand<F> {
    names: Vec<String>,
    f: F,
}

impl<F> FnIntegrand<F>
where
    F: Fn(&[f64], &mut [f64]) -> SampleInfo + Sync,
{
    /// Wraps `f`, which writes the metrics named `names` in this order.
    pub fn new<S: Into<String>>(names: impl IntoIterator<Item = S>, f: F) -> Self {
        Self {
            names: names.into_iter().map(Into::into).collect(),
            f,
        }
    }
}

impl<F> Integrand for FnIntegrand<F>
where
    F: Fn(&[f64], &mut [f64]) -> SampleInfo + Sync,
{
    type Scratch = ();

    fn scratch(&self) {}

    fn metric_names(&self) -> Vec<String> {
        self.names.clone()
    }

    #[inline]
    fn eval(&self, q: &[f64], _: &mut (), out: &mut [f64]) -> SampleInfo {
        (self.f)(q, out)
    }
}
