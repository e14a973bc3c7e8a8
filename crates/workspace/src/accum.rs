//! Mergeable accumulators: weighted moments (West/Welford, Chan merge), compensated sums and
//! a weighted relative-error quantile sketch (DDSketch).

/// Neumaier-compensated sum.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    #[inline]
    pub(crate) fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    pub(crate) fn merge(&mut self, o: &Sum) {
        self.add(o.s);
        self.c += o.c;
    }

    pub(crate) fn value(&self) -> f64 {
        self.s + self.c
    }
}

/// Weighted mean and sum of squared deviations, updated one sample at a time (West 1979) and
/// merged pairwise (Chan, Golub, LeVeque 1979).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Moments {
    pub(crate) w: f64,
    pub(crate) mean: f64,
    /// `Σ a_j (x_j − mean)²`.
    pub(crate) m2: f64,
}

impl Moments {
    #[inline]
    pub(crate) fn push(&mut self, a: f64, x: f64) {
        self.w += a;
        let d = x - self.mean;
        self.mean += d * (a / self.w);
        self.m2 += a * d * (x - self.mean);
    }

    pub(crate) fn merge(&mut self, o: &Moments) {
        if o.w == 0.0 {
            return;
        }
        if self.w == 0.0 {
            *self = *o;
            return;
        }
        let w = self.w + o.w;
        let d = o.mean - self.mean;
        self.mean += d * (o.w / w);
        self.m2 += o.m2 + d * d * (self.w * (o.w / w));
        self.w = w;
    }
}

/// Dense store of bucket weights (integer, see [`Sketch`]), bucket `offset + k` at position
/// `k`.
#[derive(Debug, Clone, Default)]
struct Store {
    offset: i32,
    bins: Vec<u64>,
}

impl Store {
    fn ensure(&mut self, lo: i32, hi: i32) {
        if self.bins.is_empty() {
            self.offset = lo;
            self.bins.resize((hi - lo + 1) as usize, 0);
            return;
        }
        if lo < self.offset {
            let grow = (self.offset - lo) as usize;
            self.bins.splice(0..0, std::iter::repeat_n(0, grow));
            self.offset = lo;
        }
        let top = self.offset + self.bins.len() as i32 - 1;
        if hi > top {
            self.bins.resize(self.bins.len() + (hi - top) as usize, 0);
        }
    }

    #[inline]
    fn add(&mut self, idx: i32, c: u64, max_bins: usize) {
        if self.bins.is_empty() || idx < self.offset || idx >= self.offset + self.bins.len() as i32
        {
            self.ensure(idx, idx);
            self.collapse(max_bins);
        }
        let k = (idx.max(self.offset) - self.offset) as usize;
        self.bins[k] += c;
    }

    fn merge(&mut self, o: &Store, max_bins: usize) {
        if o.bins.is_empty() {
            return;
        }
        self.ensure(o.offset, o.offset + o.bins.len() as i32 - 1);
        let shift = (o.offset - self.offset) as usize;
        for (b, &c) in self.bins[shift..].iter_mut().zip(&o.bins) {
            *b += c;
        }
        self.collapse(max_bins);
    }

    /// Folds the lowest buckets into one so that at most `max_bins` remain (only the
    /// smallest magnitudes lose accuracy). The result depends only on the buckets' contents,
    /// not on when it ran: a bucket folded early lies below every later threshold too.
    fn collapse(&mut self, max_bins: usize) {
        if self.bins.len() <= max_bins {
            return;
        }
        let excess = self.bins.len() - max_bins;
        let folded: u64 = self.bins[..=excess].iter().sum();
        self.bins.drain(..excess);
        self.bins[0] = folded;
        self.offset += excess as i32;
    }

    fn total(&self) -> u128 {
        self.bins.iter().map(|&c| u128::from(c)).sum()
    }
}

/// Sample weights as the integers a quantile sketch adds: `round(a / a_max · 2^k)` with the
/// largest `k ≤ 52` at which `n` samples of weight up to `a_max` cannot overflow a `u64`
/// sum. Integer sums are exact, so sketches filled by different threads in any order merge
/// into the same sketch bit for bit; the rounding moves a quantile's rank by at most
/// `2^−k` of the largest sample weight per sample.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WeightScale {
    scale: f64,
}

impl WeightScale {
    /// The scale for `n` samples with weights in `(0, a_max]`.
    pub(crate) fn new(a_max: f64, n: u64) -> Self {
        let k = (62 - (64 - n.max(1).leading_zeros()) as i32).clamp(0, 52);
        let scale = 2f64.powi(k) / a_max;
        Self {
            scale: if scale.is_finite() { scale } else { 0.0 },
        }
    }

    /// The integer weight of a sample of weight `a` (≥ 0).
    #[inline]
    pub(crate) fn count(&self, a: f64) -> u64 {
        (a * self.scale + 0.5) as i64 as u64
    }
}

/// The bucket of the value with bits `bits` at k mantissa bits: the exponent and top k
/// mantissa bits of its magnitude (the sign bit shifted out), minus the bias 1023·2^k.
#[inline(always)]
fn bucket_index(bits: u64, k: u32) -> i32 {
    (((bits << 1) >> (53 - k)) as i64 - (1023i64 << k)) as i32
}

/// Weighted DDSketch (Masson, Rim, Lee 2019) with a bit-level logarithmic mapping: a value
/// `x > 0` goes to bucket `i = bits(x) >> (52 − k)`, i.e. `2^k·f(x)` rounded down with the
/// linearly interpolated logarithm f(x) = e + (μ − 1) for x = μ·2^e (the exponent and the top
/// k mantissa bits). A bucket then spans at most a factor γ' = 1 + 2^−k; k is the smallest with
/// (γ' − 1)/(γ' + 1) ≤ α. Negatives go likewise by `|x|`, exact zeros (and `|x| <`
/// [`f64::MIN_POSITIVE`]) to a zero bucket; each bucket sums the integer weights of its
/// samples ([`WeightScale`]). A quantile is answered by the representative `2·lo·hi/(lo+hi)`
/// of the bucket where the cumulative weight reaches `p · W`, which is within relative error
/// `α` of the weighted lower `p`-quantile of the samples (unless buckets were collapsed, see
/// [`Store::collapse`]). Merging adds buckets exactly, so the result does not depend on how
/// the samples were split between sketches or in which order they were added.
#[derive(Debug, Clone)]
pub(crate) struct Sketch {
    /// Mantissa bits kept in the bucket index.
    k: u32,
    max_bins: usize,
    pos: Store,
    neg: Store,
    zero: u64,
}

/// Bucket limit per sign: at α = 0.5 % (k = 7, 128 buckets per octave) it spans 128 octaves,
/// a factor of about 3e38.
pub(crate) const SKETCH_MAX_BINS: usize = 1 << 14;

impl Sketch {
    pub(crate) fn new(alpha: f64) -> Self {
        // Smallest k with 2^−k ≤ γ − 1 = 2α/(1 − α), i.e. (γ' − 1)/(γ' + 1) ≤ α.
        let k = (-(2.0 * alpha / (1.0 - alpha)).log2())
            .ceil()
            .clamp(0.0, 52.0) as u32;
        Self {
            k,
            max_bins: SKETCH_MAX_BINS,
            pos: Store::default(),
            neg: Store::default(),
            zero: 0,
        }
    }

    /// Bucket of |x| for a normal value x: its exponent and top k mantissa bits (unbiased),
    /// from the bits with the sign dropped. A zero, subnormal, infinite or NaN value maps
    /// below or above every bucket of a normal value.
    #[inline]
    fn index(&self, x: f64) -> i32 {
        bucket_index(x.to_bits(), self.k)
    }

    /// Adds the finite value `x` with integer weight `c`.
    #[inline]
    pub(crate) fn add(&mut self, x: f64, c: u64) {
        let m = x.abs();
        if m < f64::MIN_POSITIVE {
            self.zero += c;
        } else if x > 0.0 {
            let i = self.index(x);
            self.pos.add(i, c, self.max_bins);
        } else {
            let i = self.index(x);
            self.neg.add(i, c, self.max_bins);
        }
    }

    /// Adds the values `xs` with integer weights `cs` in order, skipping values that are not
    /// finite; the same as [`Sketch::add`] one by one, with a fast path for a nonzero value
    /// whose bucket exists.
    pub(crate) fn add_all(&mut self, xs: &[f64], cs: &[u64]) {
        let n = xs.len().min(cs.len());
        let mut i = 0;
        while i < n {
            // Fast path with the stores' state in locals (a store through the bins could
            // otherwise alias the fields and force reloads).
            let (k, pos_offset, neg_offset) = (self.k, self.pos.offset, self.neg.offset);
            let (pos, neg) = (&mut self.pos.bins[..], &mut self.neg.bins[..]);
            while i < n {
                // The sign bit picks the store. A zero, subnormal, infinite or NaN value has
                // no bucket a store can hold (stores only hold buckets of normal values), so
                // it leaves the fast path for `add`.
                let bits = xs[i].to_bits();
                let idx = bucket_index(bits, k);
                let (bins, offset) = if bits >> 63 == 0 {
                    (&mut *pos, pos_offset)
                } else {
                    (&mut *neg, neg_offset)
                };
                if let Some(b) = bins.get_mut(idx.wrapping_sub(offset) as u32 as usize) {
                    *b += cs[i];
                    i += 1;
                    continue;
                }
                break;
            }
            if i < n {
                if xs[i].is_finite() {
                    self.add(xs[i], cs[i]);
                }
                i += 1;
            }
        }
    }

    /// [`Sketch::add_all`] for values known to be finite, of one sign and within
    /// `[lo, hi]` (their extremes): the store is grown to their bucket range once, so the
    /// loop needs no sign test and no growth check. Falls back to `add_all` when `lo` and
    /// `hi` are not both normal numbers of one sign.
    pub(crate) fn add_all_within(&mut self, xs: &[f64], cs: &[u64], lo: f64, hi: f64) {
        let (store, first, last) = if lo >= f64::MIN_POSITIVE && hi.is_finite() {
            (&mut self.pos, lo, hi)
        } else if hi <= -f64::MIN_POSITIVE && lo.is_finite() {
            (&mut self.neg, -hi, -lo)
        } else {
            return self.add_all(xs, cs);
        };
        let (k, max_bins) = (self.k, self.max_bins);
        store.ensure(
            bucket_index(first.to_bits(), k),
            bucket_index(last.to_bits(), k),
        );
        store.collapse(max_bins);
        let offset = store.offset;
        let bins = &mut store.bins[..];
        for (&x, &c) in xs.iter().zip(cs) {
            debug_assert!(x.abs() >= first && x.abs() <= last);
            let idx = bucket_index(x.to_bits(), k);
            // Below `offset` only after a collapse: the lowest bucket holds those.
            bins[(idx.max(offset) - offset) as usize] += c;
        }
    }

    /// Adds the buckets of `o` (exactly: the order of merges does not matter).
    pub(crate) fn merge(&mut self, o: &Sketch) {
        self.pos.merge(&o.pos, self.max_bins);
        self.neg.merge(&o.neg, self.max_bins);
        self.zero += o.zero;
    }

    /// Representative of bucket i: the value 2·lo·hi/(lo + hi) between its bounds
    /// lo = (1 + r/2^k)·2^e, hi = the next bound (i = e·2^k + r), within a relative α of every
    /// value in the bucket.
    fn value(&self, i: i32) -> f64 {
        let bound = |j: i64| {
            let scale = 1i64 << self.k;
            let e = j.div_euclid(scale);
            let r = j.rem_euclid(scale);
            (1.0 + r as f64 / scale as f64) * 2f64.powi(e as i32)
        };
        let (lo, hi) = (bound(i64::from(i)), bound(i64::from(i) + 1));
        2.0 * lo * hi / (lo + hi)
    }

    /// Weighted lower `p`-quantile estimate, NaN when empty.
    pub(crate) fn quantile(&self, p: f64) -> f64 {
        let total = self.neg.total() + u128::from(self.zero) + self.pos.total();
        if total == 0 {
            return f64::NAN;
        }
        let rank = p * total as f64;
        let mut cum: u128 = 0;
        let mut last = f64::NAN;
        for (k, &b) in self.neg.bins.iter().enumerate().rev() {
            if b > 0 {
                cum += u128::from(b);
                last = -self.value(self.neg.offset + k as i32);
                if cum as f64 >= rank {
                    return last;
                }
            }
        }
        if self.zero > 0 {
            cum += u128::from(self.zero);
            last = 0.0;
            if cum as f64 >= rank {
                return last;
            }
        }
        for (k, &b) in self.pos.bins.iter().enumerate() {
            if b > 0 {
                cum += u128::from(b);
                last = self.value(self.pos.offset + k as i32);
                if cum as f64 >= rank {
                    return last;
                }
            }
        }
        last
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Weighted lower p-quantile: smallest x with cumulative weight >= p W.
    fn exact_quantile(v: &[(f64, f64)], p: f64) -> f64 {
        let mut s = v.to_vec();
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
        let total: f64 = s.iter().map(|x| x.1).sum();
        let mut cum = 0.0;
        for &(x, a) in &s {
            cum += a;
            if cum >= p * total {
                return x;
            }
        }
        s.last().unwrap().0
    }

    proptest! {
        #[test]
        fn sketch_relative_accuracy(
            vals in proptest::collection::vec((-1e6f64..1e6, 1e-3f64..10.0, 0u8..10), 1..400),
            p in 0.0f64..=1.0,
            split in 1usize..50,
        ) {
            // Mix of magnitudes, signs and exact zeros; weights as the sketch's integers.
            let scale = WeightScale::new(10.0, vals.len() as u64);
            let v: Vec<(f64, u64)> = vals
                .iter()
                .map(|&(x, a, z)| {
                    let x = if z == 0 { 0.0 } else { x * 10f64.powi(i32::from(z) - 5) };
                    (x, scale.count(a))
                })
                .collect();
            let alpha = 0.005;
            let mut total = Sketch::new(alpha);
            for part in v.chunks(split) {
                let mut s = Sketch::new(alpha);
                for &(x, c) in part {
                    s.add(x, c);
                }
                total.merge(&s);
            }
            let vf: Vec<(f64, f64)> = v.iter().map(|&(x, c)| (x, c as f64)).collect();
            let exact = exact_quantile(&vf, p);
            let est = total.quantile(p);
            // Ties at a bucket boundary are the only way to pick a neighbouring sample: skip
            // cases where the exact rank sits (to rounding) on a cumulative boundary.
            let mut s = vf.clone();
            s.sort_by(|a, b| a.0.total_cmp(&b.0));
            let tot: f64 = s.iter().map(|x| x.1).sum();
            let mut cum = 0.0;
            let near_tie = s.iter().any(|x| { cum += x.1; (cum - p * tot).abs() < 1e-9 * tot });
            if !near_tie {
                prop_assert!((est - exact).abs() <= alpha * exact.abs() * (1.0 + 1e-9),
                    "p {p}: est {est} exact {exact}");
            }
        }

        /// Sketches of any partition of the samples, filled and merged in any order, are the
        /// same sketch (integer bucket sums), bucket collapsing included.
        #[test]
        fn sketch_independent_of_partition_and_order(
            vals in proptest::collection::vec((-1e3f64..1e3, 0u8..40, 1e-3f64..5.0), 1..300),
            cuts in proptest::collection::vec(0usize..300, 0..6),
            max_bins in 4usize..64,
        ) {
            let scale = WeightScale::new(5.0, vals.len() as u64);
            let xs: Vec<(f64, u64)> = vals
                .iter()
                .map(|&(x, t, a)| {
                    let x = if t == 0 { 0.0 } else { x * 2f64.powi(i32::from(t) - 20) };
                    (x, scale.count(a))
                })
                .collect();
            let new = || Sketch { max_bins, ..Sketch::new(0.01) };
            let mut one = new();
            for &(x, c) in &xs {
                one.add(x, c);
            }
            let mut cuts: Vec<usize> = cuts.into_iter().map(|c| c.min(xs.len())).collect();
            cuts.extend([0, xs.len()]);
            cuts.sort_unstable();
            let mut merged = new();
            // Parts in reverse order, each filled back to front.
            for w in cuts.windows(2).rev() {
                let mut s = new();
                for &(x, c) in xs[w[0]..w[1]].iter().rev() {
                    s.add(x, c);
                }
                merged.merge(&s);
            }
            let nonzero = |st: &Store| -> Vec<(i32, u64)> {
                st.bins.iter().enumerate().filter(|b| *b.1 > 0)
                    .map(|(k, &b)| (st.offset + k as i32, b)).collect()
            };
            prop_assert_eq!(nonzero(&one.pos), nonzero(&merged.pos));
            prop_assert_eq!(nonzero(&one.neg), nonzero(&merged.neg));
            prop_assert_eq!(one.zero, merged.zero);
            for p in [0.0, 0.1, 0.5, 0.9, 1.0] {
                prop_assert_eq!(one.quantile(p).to_bits(), merged.quantile(p).to_bits());
            }
        }

        #[test]
        fn moments_merge_matches_two_pass(
            vals in proptest::collection::vec((-1e3f64..1e3, 1e-3f64..10.0), 2..200),
            split in 1usize..60,
        ) {
            let mut m = Moments::default();
            for part in vals.chunks(split) {
                let mut c = Moments::default();
                for &(x, a) in part {
                    c.push(a, x);
                }
                m.merge(&c);
            }
            let w: f64 = vals.iter().map(|v| v.1).sum();
            let mean = vals.iter().map(|v| v.0 * v.1).sum::<f64>() / w;
            let m2: f64 = vals.iter().map(|v| v.1 * (v.0 - mean).powi(2)).sum();
            prop_assert!((m.w - w).abs() <= 1e-12 * w);
            prop_assert!((m.mean - mean).abs() <= 1e-9 * (1.0 + mean.abs()));
            prop_assert!((m.m2 - m2).abs() <= 1e-8 * (1.0 + m2));
        }
    }

    proptest! {
        /// `add_all` (fast paths for existing buckets of either sign) fills the same buckets
        /// with the same sums as `add` one value at a time, NaN and infinities skipped, signed
        /// zeros, subnormals and growth of the stores included.
        #[test]
        fn add_all_equals_add_one_by_one(
            vals in proptest::collection::vec((-1e3f64..1e3, 0u8..12, 1e-3f64..5.0), 1..300),
        ) {
            let xs: Vec<f64> = vals
                .iter()
                .map(|&(x, tag, _)| match tag {
                    0 => 0.0 * x.signum(),
                    1 => f64::NAN,
                    2 => f64::INFINITY * x.signum(),
                    3 => f64::MIN_POSITIVE * x / 1e4,
                    t => x * 10f64.powi(i32::from(t) - 6),
                })
                .collect();
            let scale = WeightScale::new(5.0, vals.len() as u64);
            let ws: Vec<u64> = vals.iter().map(|v| scale.count(v.2)).collect();
            let (mut one, mut all) = (Sketch::new(0.005), Sketch::new(0.005));
            for (&x, &a) in xs.iter().zip(&ws) {
                if x.is_finite() {
                    one.add(x, a);
                }
            }
            // In two halves, so that the second call starts with existing buckets.
            let h = xs.len() / 2;
            all.add_all(&xs[..h], &ws[..h]);
            all.add_all(&xs[h..], &ws[h..]);
            prop_assert_eq!((one.pos.offset, &one.pos.bins), (all.pos.offset, &all.pos.bins));
            prop_assert_eq!((one.neg.offset, &one.neg.bins), (all.neg.offset, &all.neg.bins));
            prop_assert_eq!(one.zero, all.zero);
            // `add_all_within` on the halves, by sign (its fast loop) or mixed (fallback).
            let mut within = Sketch::new(0.005);
            for part in [&xs[..h], &xs[h..]] {
                let off = if part.as_ptr() == xs.as_ptr() { 0 } else { h };
                let finite: Vec<(f64, u64)> = part
                    .iter()
                    .zip(&ws[off..])
                    .filter(|(x, _)| x.is_finite())
                    .map(|(&x, &c)| (x, c))
                    .collect();
                let (fx, fc): (Vec<f64>, Vec<u64>) = finite.into_iter().unzip();
                // Positive normals, negative normals (the fast loop), the rest (fallback).
                let groups: [fn(f64) -> bool; 3] = [
                    |x| x >= f64::MIN_POSITIVE,
                    |x| x <= -f64::MIN_POSITIVE,
                    |x| x.abs() < f64::MIN_POSITIVE,
                ];
                for group in groups {
                    let (sx, sc): (Vec<f64>, Vec<u64>) = fx
                        .iter()
                        .zip(&fc)
                        .filter(|(x, _)| group(**x))
                        .map(|(&x, &c)| (x, c))
                        .unzip();
                    let lo = sx.iter().fold(f64::INFINITY, |m, &x| m.min(x));
                    let hi = sx.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
                    within.add_all_within(&sx, &sc, lo, hi);
                }
            }
            prop_assert_eq!((one.pos.offset, &one.pos.bins), (within.pos.offset, &within.pos.bins));
            prop_assert_eq!((one.neg.offset, &one.neg.bins), (within.neg.offset, &within.neg.bins));
            prop_assert_eq!(one.zero, within.zero);
        }
    }

    #[test]
    fn weight_scale_is_exact_at_the_top_and_cannot_overflow() {
        let s = WeightScale::new(0.25, 1000);
        assert_eq!(s.count(0.25), 1 << 52);
        assert_eq!(s.count(0.125), 1 << 51);
        assert_eq!(s.count(0.0), 0);
        // 2^40 samples: k = 62 − 41 = 21, so the sum of 2^40 full weights is 2^61.
        let s = WeightScale::new(1.0, 1 << 40);
        assert_eq!(s.count(1.0), 1 << 21);
        assert!((1u64 << 40).checked_mul(s.count(1.0)).is_some());
    }

    #[test]
    fn compensated_sum() {
        let mut s = Sum::default();
        s.add(1e16);
        for _ in 0..1000 {
            s.add(1.0);
        }
        s.add(-1e16);
        assert_eq!(s.value(), 1000.0);
    }

    #[test]
    fn store_collapse_keeps_weight() {
        let mut s = Sketch::new(0.01);
        s.max_bins = 16;
        for i in 0..100 {
            s.add(1.1f64.powi(i), 3);
        }
        let total: u64 = s.pos.bins.iter().sum();
        assert_eq!(total, 300);
        assert!(s.pos.bins.len() <= 16);
        // High quantiles stay accurate.
        let top = 1.1f64.powi(99);
        assert!((s.quantile(1.0) - top).abs() <= 0.01 * top);
    }
}
