//! The parallel, deterministic integrator.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use crate::accum::{Moments, Sketch, Sum, WeightScale};
use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::integrand::Integrand;
use crate::options::{validate_options, Options};
use crate::sampler::{PointGen, Sampler};
use crate::stats::{ErrorMethod, MetricStats, Quantile, Stats};
use crate::weight::{PreparedWeight, Weight};

/// Interleaved partial sums of [`MetricAcc::summarize_chunk`].
const LANES: usize = 4;

/// Per-lane sums of a chunk's records: weight, Σ a x, the same with weights a², and the
/// weight of non-finite records (NaN), which contribute nothing else (branch-free).
#[derive(Default)]
struct LaneSums {
    w: [f64; LANES],
    s: [f64; LANES],
    w2: [f64; LANES],
    s2: [f64; LANES],
    bad: [f64; LANES],
}

impl LaneSums {
    #[inline(always)]
    fn add(&mut self, l: usize, x: f64, a: f64, squared: bool) {
        let ok = !x.is_nan();
        let (aa, xx) = if ok { (a, x) } else { (0.0, 0.0) };
        self.w[l] += aa;
        self.s[l] += aa * xx;
        self.bad[l] += a - aa;
        if squared {
            self.w2[l] += aa * aa;
            self.s2[l] += aa * aa * xx;
        }
    }
}

/// The lanes summed in a fixed order.
fn lane_total(v: &[f64; LANES]) -> f64 {
    (v[0] + v[1]) + (v[2] + v[3])
}

#[derive(Debug, Clone)]
struct MetricAcc {
    mom: Moments,
    /// Moments with weights `a²`, for the delta-method variance.
    mom_sq: Moments,
    min: f64,
    max: f64,
    n_nonfinite: u64,
    w_nonfinite: f64,
}

/// A chunk's sample weights in lanes of [`LANES`]: `Σ a` and `Σ a²` over its
/// positive-weight samples, shared by every metric without a non-finite record.
struct ChunkWeights {
    w: f64,
    w2: f64,
}

impl ChunkWeights {
    fn new(weights: &[f64]) -> Self {
        let (mut w, mut w2) = ([0.0f64; LANES], [0.0f64; LANES]);
        let split = weights.len() / LANES * LANES;
        for ws in weights[..split].chunks_exact(LANES) {
            for l in 0..LANES {
                w[l] += ws[l];
                w2[l] += ws[l] * ws[l];
            }
        }
        for (l, &a) in weights[split..].iter().enumerate() {
            w[l] += a;
            w2[l] += a * a;
        }
        Self {
            w: lane_total(&w),
            w2: lane_total(&w2),
        }
    }
}

impl MetricAcc {
    fn new() -> Self {
        Self {
            mom: Moments::default(),
            mom_sq: Moments::default(),
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            n_nonfinite: 0,
            w_nonfinite: 0.0,
        }
    }

    /// The chunk's moments, extremes and non-finite counts from its records `raw` (one per
    /// positive-weight sample, as the integrand returned them; a non-finite one is set to NaN
    /// and its sample marked in `bad`) and their sample weights:
    /// two passes (weighted mean, then Σ a (x − mean)²), the most accurate way and free of
    /// per-sample divisions; `squared` also forms the moments with weights a². Sums run in
    /// [`LANES`] interleaved partial sums (a fixed order, so still deterministic) to break
    /// the floating-point dependency chain. Without NaN records the weight sums are the
    /// chunk's (`tot`) and the loops need no masking.
    fn summarize_chunk(
        &mut self,
        raw: &mut [f64],
        bad: &mut [bool],
        weights: &[f64],
        tot: &ChunkWeights,
        squared: bool,
    ) {
        let n = raw.len().min(weights.len()).min(bad.len());
        let n_bad = raw[..n].iter().filter(|x| !x.is_finite()).count() as u64;
        if n_bad > 0 {
            // Non-finite records become NaN (which the loops below mask) and mark their sample.
            for (x, b) in raw[..n].iter_mut().zip(bad.iter_mut()) {
                if !x.is_finite() {
                    *x = f64::NAN;
                    *b = true;
                }
            }
        }
        let (raw, weights) = (&raw[..n], &weights[..n]);
        let split = n / LANES * LANES;
        // Extremes in lanes; a comparison with NaN is false, so NaN records are skipped.
        let (mut lo, mut hi) = ([f64::INFINITY; LANES], [f64::NEG_INFINITY; LANES]);
        let (w, w2, w_bad, s, s2) = if n_bad == 0 {
            let (mut s, mut s2) = ([0.0f64; LANES], [0.0f64; LANES]);
            for (xs, ws) in raw[..split]
                .chunks_exact(LANES)
                .zip(weights[..split].chunks_exact(LANES))
            {
                for l in 0..LANES {
                    let (x, a) = (xs[l], ws[l]);
                    s[l] += a * x;
                    if squared {
                        s2[l] += a * a * x;
                    }
                    lo[l] = if x < lo[l] { x } else { lo[l] };
                    hi[l] = if x > hi[l] { x } else { hi[l] };
                }
            }
            for (l, (&x, &a)) in raw[split..].iter().zip(&weights[split..]).enumerate() {
                s[l] += a * x;
                if squared {
                    s2[l] += a * a * x;
                }
                lo[l] = if x < lo[l] { x } else { lo[l] };
                hi[l] = if x > hi[l] { x } else { hi[l] };
            }
            (tot.w, tot.w2, 0.0, lane_total(&s), lane_total(&s2))
        } else {
            let mut sums = LaneSums::default();
            for (xs, ws) in raw[..split]
                .chunks_exact(LANES)
                .zip(weights[..split].chunks_exact(LANES))
            {
                for l in 0..LANES {
                    sums.add(l, xs[l], ws[l], squared);
                    lo[l] = if xs[l] < lo[l] { xs[l] } else { lo[l] };
                    hi[l] = if xs[l] > hi[l] { xs[l] } else { hi[l] };
                }
            }
            for (l, (&x, &a)) in raw[split..].iter().zip(&weights[split..]).enumerate() {
                sums.add(l, x, a, squared);
                lo[l] = if x < lo[l] { x } else { lo[l] };
                hi[l] = if x > hi[l] { x } else { hi[l] };
            }
            (
                lane_total(&sums.w),
                lane_total(&sums.w2),
                lane_total(&sums.bad),
                lane_total(&sums.s),
                lane_total(&sums.s2),
            )
        };
        let lo = lo
            .iter()
            .fold(f64::INFINITY, |m, &v| if v < m { v } else { m });
        let hi = hi
            .iter()
            .fold(f64::NEG_INFINITY, |m, &v| if v > m { v } else { m });
        let two_pass = |w: f64, s: f64, squared_weights: bool| {
            if w <= 0.0 {
                return Moments::default();
            }
            let mean = s / w;
            let term = |x: f64, a: f64| {
                let d = if n_bad > 0 && x.is_nan() {
                    0.0
                } else {
                    x - mean
                };
                let aw = if squared_weights { a * a } else { a };
                aw * d * d
            };
            let mut m2 = [0.0f64; LANES];
            for (xs, ws) in raw[..split]
                .chunks_exact(LANES)
                .zip(weights[..split].chunks_exact(LANES))
            {
                for l in 0..LANES {
                    m2[l] += term(xs[l], ws[l]);
                }
            }
            for (l, (&x, &a)) in raw[split..].iter().zip(&weights[split..]).enumerate() {
                m2[l] += term(x, a);
            }
            Moments {
                w,
                mean,
                m2: lane_total(&m2),
            }
        };
        self.mom = two_pass(w, s, false);
        if squared {
            self.mom_sq = two_pass(w2, s2, true);
        }
        self.min = lo;
        self.max = hi;
        self.n_nonfinite = n_bad;
        self.w_nonfinite = w_bad;
    }

    /// Folds the statistics of chunk accumulator `o` in.
    fn merge(&mut self, o: &Self) {
        self.mom.merge(&o.mom);
        self.mom_sq.merge(&o.mom_sq);
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
        self.n_nonfinite += o.n_nonfinite;
        self.w_nonfinite += o.w_nonfinite;
    }
}

#[derive(Debug, Clone)]
struct Acc {
    n: u64,
    n_zero: u64,
    n_invalid: u64,
    n_nonfinite: u64,
    n_bad_weight: u64,
    n_positive: u64,
    weight: Sum,
    metrics: Vec<MetricAcc>,
}

impl Acc {
    /// An empty accumulator of `m` metrics.
    fn new(m: usize) -> Self {
        Self {
            n: 0,
            n_zero: 0,
            n_invalid: 0,
            n_nonfinite: 0,
            n_bad_weight: 0,
            n_positive: 0,
            weight: Sum::default(),
            metrics: (0..m).map(|_| MetricAcc::new()).collect(),
        }
    }

    fn merge(&mut self, o: &Self) {
        self.n += o.n;
        self.n_zero += o.n_zero;
        self.n_invalid += o.n_invalid;
        self.n_nonfinite += o.n_nonfinite;
        self.n_bad_weight += o.n_bad_weight;
        self.n_positive += o.n_positive;
        self.weight.merge(&o.weight);
        for (a, b) in self.metrics.iter_mut().zip(&o.metrics) {
            a.merge(b);
        }
    }
}

struct Worker<S> {
    scratch: S,
    q: Vec<f64>,
    u: Vec<f64>,
    /// Sampler state carried between consecutive points of a chunk.
    state: Vec<u32>,
    out: Vec<f64>,
    /// A chunk's records, metric-major: metric k's value of the j-th positive-weight sample
    /// at `k · column_stride(chunk_size) + j` (set to NaN by the summary where not finite).
    raw: Vec<f64>,
    /// The chunk's positive sample weights in sample order.
    weights: Vec<f64>,
    /// The same weights as the quantile sketches' integers ([`WeightScale`]).
    counts: Vec<u64>,
    /// Per positive-weight sample of a chunk: whether some metric value was not finite.
    bad: Vec<bool>,
}

/// Distance between two metrics' columns of [`Worker::raw`]: the chunk size plus one cache
/// line, so that the 16 or so columns, written one value each per sample, do not all map to
/// the same cache set (a power-of-two stride of 8 KiB would, and evict each other).
fn column_stride(chunk_size: usize) -> usize {
    chunk_size + 8
}

/// Everything one pass (one point set, possibly several replicates) needs.
struct Pass<'p, I> {
    domain: &'p Domain,
    /// The weight with its per-dimension constants (validated before).
    prepared: PreparedWeight<'p>,
    integrand: &'p I,
    opts: &'p Options<'p>,
    gens: Vec<PointGen>,
    n: u64,
    chunks_per_rep: u64,
    free: Vec<usize>,
    lo: Vec<f64>,
    width: Vec<f64>,
    volume: f64,
    m: usize,
    /// Whether to accumulate the `a²`-weighted moments (Monte Carlo, one replicate).
    need_sq: bool,
    /// Sample weights as the sketches' integers.
    scale: WeightScale,
    /// One set of quantile sketches (one per metric) per thread of the pool, filled by the
    /// chunks that thread computes and merged at the end of the pass: integer bucket sums
    /// make the merged sketch independent of which thread took which chunk.
    sketches: Vec<Mutex<Vec<Sketch>>>,
    done: &'p AtomicU64,
    progress_total: u64,
}

struct PassResult {
    acc: Acc,
    /// One quantile sketch per metric over the pass's samples.
    sketches: Vec<Sketch>,
    reps: Vec<Vec<Moments>>,
    partial: bool,
}

impl<I: Integrand> Pass<'_, I> {
    fn worker(&self) -> Worker<I::Scratch> {
        let mut q = self.domain.lower().to_vec();
        for d in self.domain.dropped() {
            q[d.index] = d.value;
        }
        Worker {
            scratch: self.integrand.scratch(),
            q,
            u: vec![0.0; self.free.len()],
            state: vec![0; self.free.len()],
            out: vec![f64::NAN; self.m],
            raw: vec![f64::NAN; self.m * column_stride(self.opts.chunk_size)],
            weights: Vec::with_capacity(self.opts.chunk_size),
            counts: Vec::with_capacity(self.opts.chunk_size),
            bad: vec![false; self.opts.chunk_size],
        }
    }

    fn chunk(&self, st: &mut Worker<I::Scratch>, ci: u64) -> Option<(usize, Acc)> {
        if self.opts.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return None;
        }
        let k = (ci / self.chunks_per_rep) as usize;
        let c = ci % self.chunks_per_rep;
        let cs = self.opts.chunk_size as u64;
        let start = c * cs;
        let end = (start + cs).min(self.n);
        let gen = &self.gens[k];
        let mut acc = Acc::new(self.m);
        let Worker {
            scratch,
            q,
            u,
            state,
            out,
            raw,
            weights,
            counts,
            bad,
        } = st;
        let cap = column_stride(self.opts.chunk_size);
        weights.clear();
        counts.clear();
        for i in start..end {
            let rho = gen.next_point(i, i == start, state, u);
            for (j, &d) in self.free.iter().enumerate() {
                q[d] = self.lo[j] + self.width[j] * u[j];
            }
            out.fill(f64::NAN);
            let info = self.integrand.eval(q, scratch, out);
            acc.n += 1;
            let w = self.prepared.eval(q, &info);
            if w == 0.0 {
                acc.n_zero += 1;
                continue;
            }
            if !(w.is_finite() && w > 0.0) {
                acc.n_bad_weight += 1;
                continue;
            }
            if !info.valid {
                acc.n_invalid += 1;
                continue;
            }
            let a = self.volume * rho * w;
            let j = weights.len();
            acc.n_positive += 1;
            acc.weight.add(a);
            weights.push(a);
            counts.push(self.scale.count(a));
            for (column, &x) in raw.chunks_exact_mut(cap).zip(out.iter()) {
                column[j] = x;
            }
        }
        let np = weights.len();
        let tot = ChunkWeights::new(weights);
        bad[..np].fill(false);
        for (ma, column) in acc.metrics.iter_mut().zip(raw.chunks_exact_mut(cap)) {
            ma.summarize_chunk(&mut column[..np], bad, weights, &tot, self.need_sq);
        }
        if acc.metrics.iter().any(|m| m.n_nonfinite > 0) {
            acc.n_nonfinite = bad[..np].iter().filter(|&&b| b).count() as u64;
        }
        let slot = rayon::current_thread_index().unwrap_or(0) % self.sketches.len();
        // Only this thread takes this lock while the pass runs (`Err` would mean a panic of
        // this same thread, which unwinds the pass anyway).
        if let Ok(mut sketches) = self.sketches[slot].lock() {
            for ((sk, column), ma) in sketches
                .iter_mut()
                .zip(raw.chunks_exact(cap))
                .zip(&acc.metrics)
            {
                if ma.n_nonfinite == 0 {
                    sk.add_all_within(&column[..np], counts, ma.min, ma.max);
                } else {
                    sk.add_all(&column[..np], counts);
                }
            }
        }
        if let Some(p) = self.opts.progress {
            let d = self.done.fetch_add(end - start, Ordering::Relaxed) + (end - start);
            p(d, self.progress_total);
        }
        Some((k, acc))
    }

    fn run(&self) -> PassResult {
        let mut acc = Acc::new(self.m);
        let mut reps = vec![vec![Moments::default(); self.m]; self.gens.len()];
        let total = self.chunks_per_rep * self.gens.len() as u64;
        // Chunks are computed in parallel waves and their statistics folded in chunk order, so
        // the result is independent of the thread count; memory holds one wave. A cancelled
        // chunk makes the run partial: the chunks of its wave that were computed are still
        // folded (their values are in the threads' sketches too), no further wave starts.
        let wave = (rayon::current_num_threads() as u64 * 16).max(16);
        let mut partial = false;
        let mut start = 0;
        while start < total && !partial {
            let end = (start + wave).min(total);
            let results: Vec<Option<(usize, Acc)>> = (start..end)
                .into_par_iter()
                .map_init(|| self.worker(), |st, ci| self.chunk(st, ci))
                .collect();
            for r in results {
                let Some((k, a)) = r else {
                    partial = true;
                    continue;
                };
                for (rm, am) in reps[k].iter_mut().zip(&a.metrics) {
                    rm.merge(&am.mom);
                }
                acc.merge(&a);
            }
            start = end;
        }
        let mut sketches = vec![Sketch::new(self.opts.quantile_accuracy); self.m];
        for slot in &self.sketches {
            if let Ok(worker) = slot.lock() {
                for (s, w) in sketches.iter_mut().zip(worker.iter()) {
                    s.merge(w);
                }
            }
        }
        PassResult {
            acc,
            sketches,
            reps,
            partial,
        }
    }
}

/// Integrates the metrics of `integrand` over `domain` with weight `weight`, sampled by
/// `sampler`: for each metric `C`, the weighted mean `∫ C w dq / ∫ w dq` and its spread,
/// extremes, quantiles and error estimate (see [`Stats`]).
///
/// Integrated-out dimensions of `domain` are not sampled (the integrand sees their fixed
/// value). Samples are generated and evaluated in chunks of [`Options::chunk_size`] in
/// parallel (one integrand scratch per worker task), each chunk reduced into its own
/// accumulator, and the accumulators folded in chunk order; each thread adds its chunks to
/// its own quantile sketches, whose integer bucket sums merge exactly. The result is
/// bit-for-bit the same for any number of threads, and memory does not grow with the number
/// of samples. A cancelled (partial) run reports the chunks it completed.
/// The points are a pure function of (sampler, domain, replicates), so repeated calls use
/// the same points.
///
/// # Errors
/// Setup errors (see [`Error`]) before any evaluation; [`Error::ZeroWeight`] when a complete
/// run has no sample with `w > 0` that entered the statistics.
pub fn integrate<I: Integrand>(
    domain: &Domain,
    weight: &Weight,
    sampler: &Sampler,
    integrand: &I,
    options: &Options<'_>,
) -> Result<Stats> {
    validate_options(options)?;
    weight.validate(domain)?;
    let free = domain.free_dims();
    if free.is_empty() {
        return Err(Error::NoFreeDimensions);
    }
    let n = sampler.points(free.len())?;
    let names = integrand.metric_names();
    if names.is_empty() {
        return Err(Error::NoMetrics);
    }
    let run = || integrate_in_pool(domain, weight, sampler, integrand, options, &free, n, names);
    if let Some(pool) = options.pool {
        pool.install(run)
    } else if let Some(t) = options.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Error::ThreadPool(e.to_string()))?
            .install(run)
    } else {
        run()
    }
}

#[allow(clippy::too_many_arguments)]
fn integrate_in_pool<I: Integrand>(
    domain: &Domain,
    weight: &Weight,
    sampler: &Sampler,
    integrand: &I,
    opts: &Options<'_>,
    free: &[usize],
    n: u64,
    names: Vec<String>,
) -> Result<Stats> {
    let d = free.len();
    let is_gauss = matches!(sampler, Sampler::GaussLegendre { .. });
    let k_main = if is_gauss { 1 } else { opts.replicates };
    // Gauss-Legendre error pass at order n − 1.
    let lower_order = match *sampler {
        Sampler::GaussLegendre { order } if opts.replicates >= 2 && order >= 2 => Some(order - 1),
        _ => None,
    };
    let n_lower = match lower_order {
        Some(o) => Sampler::gauss_legendre(o).points(d)?,
        None => 0,
    };
    let n_requested = n * k_main as u64;
    let done = AtomicU64::new(0);
    let progress_total = n_requested + n_lower;
    let lo: Vec<f64> = free.iter().map(|&i| domain.lower()[i]).collect();
    let width: Vec<f64> = free
        .iter()
        .map(|&i| domain.upper()[i] - domain.lower()[i])
        .collect();
    let volume = domain.free_volume();
    let cs = opts.chunk_size as u64;
    let threads = rayon::current_num_threads().max(1);
    let make_pass = |s: &Sampler, k: usize, n: u64| -> Result<Pass<'_, I>> {
        let gens: Vec<PointGen> = (0..k as u64)
            .map(|r| PointGen::new(s, d, n, r))
            .collect::<Result<_>>()?;
        let max_rho = gens.iter().fold(0.0f64, |m, g| m.max(g.max_weight(d)));
        let sketch = Sketch::new(opts.quantile_accuracy);
        Ok(Pass {
            domain,
            prepared: weight.prepare(domain),
            integrand,
            opts,
            gens,
            n,
            chunks_per_rep: n.div_ceil(cs),
            free: free.to_vec(),
            lo: lo.clone(),
            width: width.clone(),
            volume,
            m: names.len(),
            need_sq: matches!(s, Sampler::MonteCarlo { .. }) && k == 1,
            scale: WeightScale::new(volume * max_rho, n.saturating_mul(k as u64)),
            sketches: (0..threads)
                .map(|_| Mutex::new(vec![sketch.clone(); names.len()]))
                .collect(),
            done: &done,
            progress_total,
        })
    };

    let main = make_pass(sampler, k_main, n)?.run();
    let mut partial = main.partial;
    let acc = &main.acc;

    let mut error_method = ErrorMethod::None;
    let mut errors: Vec<Option<f64>> = vec![None; names.len()];
    if let Some(order) = lower_order {
        if !partial {
            let low = make_pass(&Sampler::gauss_legendre(order), 1, n_lower)?.run();
            if low.partial {
                partial = true;
            } else if low.acc.n_positive > 0 {
                error_method = ErrorMethod::LowerOrder { order };
                for (e, (a, b)) in errors
                    .iter_mut()
                    .zip(acc.metrics.iter().zip(&low.acc.metrics))
                {
                    *e = Some((a.mom.mean - b.mom.mean).abs());
                }
            }
        }
    } else if !is_gauss && k_main >= 2 {
        let used: Vec<&Vec<Moments>> = main
            .reps
            .iter()
            .filter(|r| r.first().is_some_and(|m| m.w > 0.0))
            .collect();
        let k = used.len();
        if k >= 2 {
            error_method = ErrorMethod::Replicates { k };
            for (j, e) in errors.iter_mut().enumerate() {
                let mut s = Moments::default();
                for r in &used {
                    s.push(1.0, r[j].mean);
                }
                *e = Some((s.m2 / (k as f64 - 1.0)).sqrt() / (k as f64).sqrt());
            }
        }
    } else if matches!(sampler, Sampler::MonteCarlo { .. }) && acc.n_positive >= 2 {
        error_method = ErrorMethod::SampleVariance;
        for (e, m) in errors.iter_mut().zip(&acc.metrics) {
            let dm = m.mom_sq.mean - m.mom.mean;
            let s2 = m.mom_sq.m2 + m.mom_sq.w * dm * dm;
            *e = Some(s2.max(0.0).sqrt() / m.mom.w);
        }
    }

    let n_excluded = acc.n_invalid + acc.n_bad_weight;
    if !partial && acc.n_positive == 0 {
        return Err(Error::ZeroWeight {
            n_samples: acc.n,
            n_excluded,
        });
    }
    // Each replicate's point weights sum to 1, so the pooled sum counts ∫w once per replicate;
    // scaling by the points requested over the points done also covers a partial run.
    let total_weight = if acc.n > 0 {
        acc.weight.value() * (n as f64 / acc.n as f64)
    } else {
        0.0
    };
    let metrics = names
        .into_iter()
        .zip(acc.metrics.iter().zip(&main.sketches))
        .zip(errors)
        .map(|((name, (m, sketch)), error)| {
            let empty = m.mom.w <= 0.0;
            let nan_if = |x: f64| if empty { f64::NAN } else { x };
            let q = |p: f64| {
                if empty {
                    f64::NAN
                } else {
                    sketch.quantile(p).clamp(m.min, m.max)
                }
            };
            let std = nan_if((m.mom.m2 / m.mom.w).max(0.0).sqrt());
            let mean = nan_if(m.mom.mean);
            MetricStats {
                name,
                mean,
                min: nan_if(m.min),
                max: nan_if(m.max),
                std,
                cv: std / mean.abs(),
                median: q(0.5),
                quantiles: opts
                    .quantiles
                    .iter()
                    .map(|&p| Quantile { p, value: q(p) })
                    .collect(),
                error: if empty { None } else { error },
                n_nonfinite: m.n_nonfinite,
                nonfinite_fraction: if m.w_nonfinite > 0.0 {
                    m.w_nonfinite / (m.w_nonfinite + m.mom.w)
                } else {
                    0.0
                },
            }
        })
        .collect();
    Ok(Stats {
        metrics,
        total_weight,
        volume,
        mean_weight: total_weight / volume,
        n_requested,
        n_samples: acc.n,
        n_positive: acc.n_positive,
        n_zero_weight: acc.n_zero,
        n_invalid: acc.n_invalid,
        n_nonfinite: acc.n_nonfinite,
        n_bad_weight: acc.n_bad_weight,
        n_excluded,
        dropped: domain.dropped(),
        free_dims: free.to_vec(),
        partial,
        sampler: *sampler,
        replicates: k_main,
        error_method,
        quantile_accuracy: opts.quantile_accuracy,
    })
}
