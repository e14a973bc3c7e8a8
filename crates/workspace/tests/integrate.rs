//! Integration tests of the workspace integrator.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use artisan_workspace::{
    gauss_legendre, integrate, smoothstep, Domain, Error, ErrorMethod, FnIntegrand, Integrand,
    LimitMargin, Options, SampleInfo, Sampler, Sobol, Stats, Weight,
};

fn uniform_box(lo: &[f64], hi: &[f64]) -> Domain {
    Domain::new(lo.to_vec(), hi.to_vec()).unwrap()
}

fn run<I: Integrand>(d: &Domain, w: &Weight, s: Sampler, f: &I, o: &Options<'_>) -> Stats {
    integrate(d, w, &s, f, o).unwrap()
}

// ---------------------------------------------------------------- Gauss-Legendre

fn mono(a: f64, b: f64, p: i32) -> f64 {
    (b.powi(p + 1) - a.powi(p + 1)) / f64::from(p + 1)
}

#[test]
fn gauss_legendre_1d_exact_up_to_degree_2n_minus_1() {
    for n in 1..=64usize {
        let (x, w) = gauss_legendre(n);
        assert!(
            (w.iter().sum::<f64>() - 2.0).abs() < 1e-13,
            "n {n}: weights sum"
        );
        assert!(x.windows(2).all(|p| p[0] < p[1]), "n {n}: nodes ascending");
        for p in [2 * n - 2, 2 * n - 1] {
            // ∫_0^1 t^p dt with t = (x + 1) / 2.
            let q: f64 = x
                .iter()
                .zip(&w)
                .map(|(&x, &w)| 0.5 * w * (0.5 * (x + 1.0)).powi(p as i32))
                .sum();
            let exact = 1.0 / (p as f64 + 1.0);
            assert!(
                ((q - exact) / exact).abs() < 1e-13,
                "n {n} degree {p}: {q} vs {exact}"
            );
        }
        // Degree 2n is not integrated exactly (the test can fail); its error decays like
        // 16^-n, so it is only visible for small n.
        if n > 6 {
            continue;
        }
        let p = 2 * n as i32;
        let q: f64 = x
            .iter()
            .zip(&w)
            .map(|(&x, &w)| 0.5 * w * (0.5 * (x + 1.0)).powi(p))
            .sum();
        assert!(((q - 1.0 / f64::from(p + 1)) * f64::from(p + 1)).abs() > 1e-13);
    }
}

#[test]
fn gauss_legendre_3d_polynomial_exact() {
    let (lo, hi) = ([-0.7, 0.2, -2.0], [1.3, 1.5, 0.5]);
    let d = uniform_box(&lo, &hi);
    // Degree <= 7 in each variable: exact for order 4.
    let f = FnIntegrand::new(["p"], |q: &[f64], out: &mut [f64]| {
        let (x, y, z) = (q[0], q[1], q[2]);
        out[0] = x.powi(7) + 3.0 * x.powi(3) * y.powi(5) * z * z - y.powi(6) * z
            + 2.0 * z.powi(7) * x
            + 1.5;
        SampleInfo::default()
    });
    let m = |i: usize, p: i32| mono(lo[i], hi[i], p);
    let exact = m(0, 7) * m(1, 0) * m(2, 0) + 3.0 * m(0, 3) * m(1, 5) * m(2, 2)
        - m(0, 0) * m(1, 6) * m(2, 1)
        + 2.0 * m(0, 1) * m(1, 0) * m(2, 7)
        + 1.5 * m(0, 0) * m(1, 0) * m(2, 0);
    let o = Options::default();
    let s = run(&d, &Weight::uniform(), Sampler::gauss_legendre(4), &f, &o);
    assert_eq!(s.n_samples, 64);
    assert!(((s.total_weight - s.volume) / s.volume).abs() < 1e-14);
    let integral = s.metrics[0].mean * s.total_weight;
    assert!(
        ((integral - exact) / exact).abs() < 1e-13,
        "{integral} vs {exact}"
    );
    // One order lower is not exact: the test is sensitive.
    let s3 = run(&d, &Weight::uniform(), Sampler::gauss_legendre(3), &f, &o);
    assert!(((s3.metrics[0].mean * s3.total_weight - exact) / exact).abs() > 1e-6);
    // Error pass at order n - 1.
    let oe = Options {
        replicates: 2,
        ..Options::default()
    };
    let s5 = run(&d, &Weight::uniform(), Sampler::gauss_legendre(5), &f, &oe);
    assert_eq!(s5.error_method, ErrorMethod::LowerOrder { order: 4 });
    assert!(s5.metrics[0].error.unwrap() < 1e-12 * exact.abs());
    let s4 = run(&d, &Weight::uniform(), Sampler::gauss_legendre(4), &f, &oe);
    assert!(s4.metrics[0].error.unwrap() > 1e-6);
}

// ---------------------------------------------------------------- Sobol points

#[test]
fn unscrambled_sobol_matches_sobol_burley() {
    let s = Sobol::unscrambled(256).unwrap();
    let mut x = vec![0u32; 256];
    for i in (0u32..2048).chain((2048..65536).step_by(997)) {
        s.point_u32(i, &mut x);
        for (d, &xd) in x.iter().enumerate() {
            let b = sobol_burley::parts::sobol_rev(i.reverse_bits(), d as u32).reverse_bits();
            assert_eq!(xd, b, "index {i} dim {d}");
        }
    }
}

/// Stepping the Sobol state point by point (one XOR per dimension) gives exactly the points
/// computed directly, from any start index, scrambled or not.
#[test]
fn incremental_sobol_matches_direct_points() {
    for s in [
        Sobol::unscrambled(21).unwrap(),
        Sobol::scrambled(21, 7).unwrap(),
    ] {
        for start in [0u32, 1, 1023, 1024, 65_535, 4_000_000_001] {
            let mut state = vec![0u32; 21];
            let (mut inc, mut direct) = (vec![0.0; 21], vec![0.0; 21]);
            s.raw(start, &mut state);
            for i in start..start.saturating_add(3000) {
                if i > start {
                    s.advance(i, &mut state);
                }
                s.finish(&state, &mut inc);
                s.point(i, &mut direct);
                assert_eq!(inc, direct, "index {i} from {start}");
            }
        }
    }
}

/// The first 2^m points of dims (0, 1) of Sobol form a (0, m, 2)-net: every elementary
/// interval of area 2^-m holds exactly one point. Owen scrambling preserves this.
#[test]
fn sobol_net_property_survives_scrambling() {
    let m = 10u32;
    for sobol in [
        Sobol::unscrambled(2).unwrap(),
        Sobol::scrambled(2, 7).unwrap(),
        Sobol::scrambled(2, 12345).unwrap(),
    ] {
        let mut x = [0u32; 2];
        let pts: Vec<[u32; 2]> = (0..1u32 << m)
            .map(|i| {
                sobol.point_u32(i, &mut x);
                x
            })
            .collect();
        for a in 0..=m {
            let mut count = vec![0u32; 1 << m];
            for p in &pts {
                let cx = if a == 0 { 0 } else { p[0] >> (32 - a) };
                let cy = if a == m { 0 } else { p[1] >> (32 - (m - a)) };
                count[((cx << (m - a)) | cy) as usize] += 1;
            }
            assert!(count.iter().all(|&c| c == 1), "split {a}");
        }
    }
    // Different seeds give different points.
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    Sobol::scrambled(3, 1).unwrap().point(5, &mut a);
    Sobol::scrambled(3, 2).unwrap().point(5, &mut b);
    assert_ne!(a, b);
}

// ---------------------------------------------------------------- convergence rates

/// Smooth test function on [0, 1]^3 and its exact mean.
fn smooth() -> (impl Integrand, f64) {
    let c = [1.0, 0.5, -0.3];
    let exact: f64 = c.iter().map(|&c: &f64| (c.exp() - 1.0) / c).product();
    let f = FnIntegrand::new(["f"], move |q: &[f64], out: &mut [f64]| {
        out[0] = (c[0] * q[0] + c[1] * q[1] + c[2] * q[2]).exp();
        SampleInfo::default()
    });
    (f, exact)
}

/// Least-squares slope of log(rmse) against log(n).
fn slope(ns: &[u64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let (mx, my) = (
        xs.iter().sum::<f64>() / xs.len() as f64,
        ys.iter().sum::<f64>() / ys.len() as f64,
    );
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

fn rmse(make: impl Fn(u64, u64) -> Sampler, ns: &[u64], seeds: u64) -> Vec<f64> {
    let (f, exact) = smooth();
    let d = uniform_box(&[0.0; 3], &[1.0; 3]);
    ns.iter()
        .map(|&n| {
            let mse: f64 = (0..seeds)
                .map(|seed| {
                    let s = run(
                        &d,
                        &Weight::uniform(),
                        make(n, seed),
                        &f,
                        &Options::default(),
                    );
                    (s.metrics[0].mean - exact).powi(2)
                })
                .sum::<f64>()
                / seeds as f64;
            mse.sqrt()
        })
        .collect()
}

#[test]
fn sobol_error_shrinks_faster_than_one_over_n() {
    let ns: Vec<u64> = (8..=16).map(|k| 1u64 << k).collect();
    let e = rmse(|n, seed| Sampler::Sobol { n, seed }, &ns, 8);
    let k = slope(&ns, &e);
    eprintln!("Sobol rmse {e:?} slope {k}");
    assert!(k < -0.8, "slope {k}");
}

#[test]
fn monte_carlo_error_shrinks_like_one_over_sqrt_n() {
    let ns: Vec<u64> = (8..=16).map(|k| 1u64 << k).collect();
    let e = rmse(|n, seed| Sampler::MonteCarlo { n, seed }, &ns, 16);
    let k = slope(&ns, &e);
    eprintln!("MC rmse {e:?} slope {k}");
    assert!((-0.7..=-0.3).contains(&k), "slope {k}");
}

#[test]
fn error_estimates_match_true_error() {
    let (f, exact) = smooth();
    let d = uniform_box(&[0.0; 3], &[1.0; 3]);
    // MC, one replicate: delta-method standard error vs the true RMSE over seeds.
    let seeds = 32;
    let (mut mse, mut est) = (0.0, 0.0);
    for seed in 0..seeds {
        let s = run(
            &d,
            &Weight::uniform(),
            Sampler::monte_carlo(4096, seed),
            &f,
            &Options::default(),
        );
        assert_eq!(s.error_method, ErrorMethod::SampleVariance);
        mse += (s.metrics[0].mean - exact).powi(2) / seeds as f64;
        est += s.metrics[0].error.unwrap().powi(2) / seeds as f64;
    }
    let ratio = (est / mse).sqrt();
    assert!((0.7..1.4).contains(&ratio), "MC estimate / true {ratio}");
    // Sobol, K scrambles: error of the pooled mean.
    let o = Options {
        replicates: 8,
        ..Options::default()
    };
    let (mut mse, mut est) = (0.0, 0.0);
    for seed in 0..seeds {
        let s = run(
            &d,
            &Weight::uniform(),
            Sampler::Sobol { n: 1024, seed },
            &f,
            &o,
        );
        assert_eq!(s.error_method, ErrorMethod::Replicates { k: 8 });
        assert_eq!(s.n_samples, 8 * 1024);
        mse += (s.metrics[0].mean - exact).powi(2) / seeds as f64;
        est += s.metrics[0].error.unwrap().powi(2) / seeds as f64;
    }
    let ratio = (est / mse).sqrt();
    assert!((0.6..1.6).contains(&ratio), "Sobol estimate / true {ratio}");
    // Sobol with a single scramble: no estimate.
    let s = run(
        &d,
        &Weight::uniform(),
        Sampler::sobol(256),
        &f,
        &Options::default(),
    );
    assert_eq!(s.error_method, ErrorMethod::None);
    assert!(s.metrics[0].error.is_none());
}

// ---------------------------------------------------------------- determinism

/// A "robot-like" integrand: several metrics, a conditioning that vanishes on a surface,
/// invalid and non-finite regions, a task-space factor.
fn robot_like() -> impl Integrand {
    FnIntegrand::new(
        ["lambda", "kappa", "signed"],
        |q: &[f64], out: &mut [f64]| {
            let r = (q[1].sin() * q[2].cos()).abs();
            out[0] = 1.0 / (r * r + 1e-3) + q[0].cos();
            out[1] = 1.0 / (r + 1e-2);
            out[2] = (q[0] - q[2]).sin() * q[3];
            if q[3] > 0.95 {
                out[2] = f64::NAN;
            }
            SampleInfo {
                conditioning: r,
                task_factor: if q[0] > 2.5 { 0.5 } else { 1.0 },
                valid: q[3] > -0.9,
            }
        },
    )
}

fn robot_domain() -> Domain {
    uniform_box(&[-3.0, -2.0, -2.5, -1.0], &[3.0, 2.0, 2.5, 1.0])
}

#[test]
fn bit_identical_for_any_thread_count() {
    let d = robot_domain();
    let f = robot_like();
    for sampler in [
        Sampler::Sobol { n: 5000, seed: 3 },
        Sampler::MonteCarlo { n: 5000, seed: 3 },
        Sampler::gauss_legendre(9),
    ] {
        let results: Vec<Stats> = [1, 2, 4]
            .iter()
            .map(|&t| {
                let o = Options {
                    threads: Some(t),
                    replicates: 3,
                    chunk_size: 256,
                    quantiles: vec![0.1, 0.9],
                    ..Options::default()
                };
                run(&d, &Weight::default(), sampler, &f, &o)
            })
            .collect();
        let bits = |s: &Stats| -> Vec<u64> {
            let mut v = vec![s.total_weight.to_bits()];
            for m in &s.metrics {
                v.extend([m.mean, m.min, m.max, m.std, m.cv, m.median].map(f64::to_bits));
                v.extend(m.quantiles.iter().map(|q| q.value.to_bits()));
                v.extend(m.error.map(f64::to_bits));
            }
            v
        };
        for r in &results[1..] {
            assert_eq!(bits(r), bits(&results[0]), "{sampler:?}");
            assert_eq!(format!("{r:?}"), format!("{:?}", results[0]));
        }
        assert!(results[0].n_positive > 0 && results[0].n_excluded > 0);
        // Repeated calls see the same points: identical again in the global pool.
        let o = Options {
            replicates: 3,
            chunk_size: 256,
            quantiles: vec![0.1, 0.9],
            ..Options::default()
        };
        assert_eq!(
            bits(&run(&d, &Weight::default(), sampler, &f, &o)),
            bits(&results[0])
        );
    }
}

// ---------------------------------------------------------------- weight

#[test]
fn weight_zero_at_limits_one_inside() {
    let d = uniform_box(&[-1.0, 0.0], &[1.0, 4.0]);
    let w = Weight::default();
    let good = SampleInfo::with_conditioning(0.10);
    assert_eq!(w.eval(&d, &[0.0, 2.0], &good), 1.0);
    assert_eq!(
        w.eval(&d, &[0.0, 2.0], &SampleInfo::with_conditioning(0.7)),
        1.0
    );
    assert_eq!(w.eval(&d, &[-1.0, 2.0], &good), 0.0);
    assert_eq!(w.eval(&d, &[1.0, 2.0], &good), 0.0);
    assert_eq!(w.eval(&d, &[0.0, 4.0], &good), 0.0);
    assert_eq!(w.eval(&d, &[0.0, 0.0], &good), 0.0);
    // Exactly at the margin δ = 5 % of the range: factor 1.
    assert_eq!(w.eval(&d, &[-0.9, 3.8], &good), 1.0);
    // Half-way inside the margin: s(0.5) = 0.5 per factor.
    let v = w.eval(&d, &[-0.95, 2.0], &good);
    assert!((v - 0.5).abs() < 1e-12, "{v}");
    // Conditioning: 0 at and below r_lo, s(1/2) at the middle of the band.
    assert_eq!(
        w.eval(&d, &[0.0, 2.0], &SampleInfo::with_conditioning(0.02)),
        0.0
    );
    assert_eq!(
        w.eval(&d, &[0.0, 2.0], &SampleInfo::with_conditioning(0.0)),
        0.0
    );
    let v = w.eval(&d, &[0.0, 2.0], &SampleInfo::with_conditioning(0.06));
    assert!((v - 0.5).abs() < 1e-12);
    // Task-space factor multiplies.
    let info = SampleInfo {
        task_factor: 0.25,
        ..good
    };
    assert_eq!(w.eval(&d, &[0.0, 2.0], &info), 0.25);
    assert!(w.with_task_space(false).eval(&d, &[0.0, 2.0], &info) == 1.0);
    // A NaN conditioning at a joint limit still gives 0, elsewhere NaN.
    let nan = SampleInfo::with_conditioning(f64::NAN);
    assert_eq!(Weight::default().eval(&d, &[-1.0, 2.0], &nan), 0.0);
    assert!(Weight::default().eval(&d, &[0.0, 2.0], &nan).is_nan());
    // Uniform weight: 1 everywhere, even at limits and singularities.
    let u = Weight::uniform();
    assert_eq!(
        u.eval(&d, &[-1.0, 4.0], &SampleInfo::with_conditioning(0.0)),
        1.0
    );
    // Integrated-out dimensions get no joint-limit factor.
    let dfix = d.clone().fix(0, -1.0).unwrap();
    assert_eq!(Weight::default().eval(&dfix, &[-1.0, 2.0], &good), 1.0);
    // Per-dimension margins, 0 = no factor on that dimension.
    let wp = Weight {
        limit_margin: LimitMargin::PerDim(vec![0.0, 0.25]),
        ..Weight::default()
    };
    assert_eq!(wp.eval(&d, &[-1.0, 2.0], &good), 1.0);
    assert!((wp.eval(&d, &[-1.0, 0.5], &good) - smoothstep(0.5)).abs() < 1e-15);
    // Validation.
    assert!(Weight::default()
        .with_limit_fraction(0.7)
        .validate(&d)
        .is_err());
    assert!(Weight::default()
        .with_conditioning(0.2, 0.1)
        .validate(&d)
        .is_err());
    assert!(wp.validate(&d).is_ok());
    assert!(Weight {
        limit_margin: LimitMargin::PerDim(vec![0.1]),
        ..Weight::default()
    }
    .validate(&d)
    .is_err());
}

proptest::proptest! {
    #[test]
    fn weight_in_unit_interval(q0 in -1.0f64..=1.0, q1 in 0.0f64..=4.0, r in 0.0f64..=1.0, e in 0.0f64..=1.0) {
        let d = uniform_box(&[-1.0, 0.0], &[1.0, 4.0]);
        let info = SampleInfo { conditioning: r, task_factor: e, valid: true };
        let w = Weight::default().eval(&d, &[q0, q1], &info);
        proptest::prop_assert!((0.0..=1.0).contains(&w));
    }
}

// ---------------------------------------------------------------- integrating out

#[test]
fn integrating_out_an_irrelevant_dimension_gives_the_same_mean() {
    let d = uniform_box(&[-3.0, -1.5, -2.0], &[3.0, 1.5, 2.0]);
    // Does not depend on q[0].
    let f = FnIntegrand::new(["c"], |q: &[f64], out: &mut [f64]| {
        let r = (0.3 + 0.7 * q[1].cos() * q[2].cos()).abs();
        out[0] = 1.0 / (r + 0.05) + q[2] * q[2];
        SampleInfo::with_conditioning(r)
    });
    let o = Options {
        replicates: 8,
        ..Options::default()
    };
    let w = Weight::default();
    let full = run(&d, &w, Sampler::sobol(1 << 12), &f, &o);
    let dfix = d.clone().fix(0, 0.3).unwrap();
    let red = run(&dfix, &w, Sampler::sobol(1 << 12), &f, &o);
    assert_eq!(red.dropped.len(), 1);
    assert_eq!(red.dropped[0].index, 0);
    assert_eq!(red.dropped[0].value, 0.3);
    assert_eq!(red.free_dims, vec![1, 2]);
    assert!(full.dropped.is_empty());
    let (a, b) = (&full.metrics[0], &red.metrics[0]);
    let tol = 4.0 * (a.error.unwrap().powi(2) + b.error.unwrap().powi(2)).sqrt();
    assert!(
        (a.mean - b.mean).abs() < tol,
        "{} vs {} (tol {tol})",
        a.mean,
        b.mean
    );
    assert!(tol < 1e-2 * a.mean);
    // The reduced integral is over 2 dims: volume 3 x 4.
    assert!((red.volume - 12.0).abs() < 1e-12);
    // Every dimension fixed: error.
    let all = d
        .fix(0, 0.0)
        .unwrap()
        .fix(1, 0.0)
        .unwrap()
        .fix(2, 0.0)
        .unwrap();
    assert_eq!(
        integrate(&all, &w, &Sampler::default(), &f, &Options::default()).unwrap_err(),
        Error::NoFreeDimensions
    );
}

// ---------------------------------------------------------------- cancellation, progress

#[test]
fn cancellation_returns_a_partial_result() {
    let d = robot_domain();
    let f = robot_like();
    let cancel = AtomicBool::new(false);
    let calls = AtomicU64::new(0);
    let progress = |_done: u64, _total: u64| {
        if calls.fetch_add(1, Ordering::SeqCst) == 2 {
            cancel.store(true, Ordering::SeqCst);
        }
    };
    let o = Options {
        threads: Some(2),
        cancel: Some(&cancel),
        progress: Some(&progress),
        chunk_size: 128,
        ..Options::default()
    };
    let s = run(&d, &Weight::default(), Sampler::sobol(1 << 16), &f, &o);
    assert!(s.partial);
    assert!(s.n_samples > 0 && s.n_samples < s.n_requested);
    assert_eq!(s.n_samples % 128, 0);
    assert!(s.metrics[0].mean.is_finite());
    // Cancelled before the start: partial, nothing done, no error.
    let stop = AtomicBool::new(true);
    let o = Options {
        cancel: Some(&stop),
        ..Options::default()
    };
    let s = run(&d, &Weight::default(), Sampler::sobol(1 << 12), &f, &o);
    assert!(s.partial);
    assert_eq!(s.n_samples, 0);
    assert!(s.metrics[0].mean.is_nan());
    assert!(serde_json::to_string(&s).is_ok());
}

#[test]
fn progress_reaches_total() {
    let d = robot_domain();
    let f = robot_like();
    let last = AtomicU64::new(0);
    let calls = AtomicU64::new(0);
    let progress = |done: u64, total: u64| {
        assert_eq!(total, 3 * 3000);
        last.fetch_max(done, Ordering::SeqCst);
        calls.fetch_add(1, Ordering::SeqCst);
    };
    let o = Options {
        progress: Some(&progress),
        replicates: 3,
        chunk_size: 1000,
        ..Options::default()
    };
    let s = run(&d, &Weight::default(), Sampler::sobol(3000), &f, &o);
    assert!(!s.partial);
    assert_eq!(last.load(Ordering::SeqCst), 9000);
    assert_eq!(calls.load(Ordering::SeqCst), 9);
}

// ---------------------------------------------------------------- exclusions

#[test]
fn invalid_and_nonfinite_samples_are_counted_not_averaged() {
    let d = uniform_box(&[0.0, 0.0], &[1.0, 1.0]);
    let f = FnIntegrand::new(["one"], |q: &[f64], out: &mut [f64]| {
        if q[0] > 0.7 {
            out[0] = 1e300; // garbage that must not be averaged in
            return SampleInfo::invalid();
        }
        if q[1] < 0.1 {
            out[0] = f64::INFINITY;
        } else if q[1] < 0.2 {
            // leaves out[0] unwritten: detected as non-finite
        } else {
            out[0] = 1.0;
        }
        SampleInfo {
            task_factor: if q[1] > 0.9 { 2.0 } else { 1.0 },
            ..SampleInfo::default()
        }
    });
    let n = 1u64 << 14;
    let s = run(
        &d,
        &Weight::uniform().with_task_space(true),
        Sampler::sobol(n),
        &f,
        &Options::default(),
    );
    let frac = |c: u64| c as f64 / n as f64;
    assert!((frac(s.n_invalid) - 0.3).abs() < 2e-3, "{}", s.n_invalid);
    assert!(
        (frac(s.n_nonfinite) - 0.7 * 0.2).abs() < 2e-3,
        "{}",
        s.n_nonfinite
    );
    assert!(
        (frac(s.n_bad_weight) - 0.7 * 0.1).abs() < 2e-3,
        "{}",
        s.n_bad_weight
    );
    // Non-finite values leave the sample out of that metric only (here the only one).
    assert_eq!(s.n_excluded, s.n_invalid + s.n_bad_weight);
    assert_eq!(s.n_positive + s.n_excluded + s.n_zero_weight, s.n_samples);
    assert_eq!(s.metrics[0].n_nonfinite, s.n_nonfinite);
    // q1 < 0.2 of the weighted region q1 ≤ 0.9 (above it the weight is invalid).
    assert!((s.metrics[0].nonfinite_fraction - 0.2 / 0.9).abs() < 5e-3);
    assert_eq!(s.metrics[0].mean, 1.0);
    assert_eq!(s.metrics[0].max, 1.0);
    assert_eq!(s.metrics[0].std, 0.0);
    // Invalid samples with w = 0 are not counted as excluded.
    let g = FnIntegrand::new(["one"], |q: &[f64], out: &mut [f64]| {
        out[0] = 1.0;
        if q[0] > 0.5 {
            return SampleInfo {
                conditioning: 0.0,
                ..SampleInfo::invalid()
            };
        }
        SampleInfo::default()
    });
    let s = run(
        &d,
        &Weight::default(),
        Sampler::sobol(1024),
        &g,
        &Options::default(),
    );
    assert_eq!(s.n_invalid, 0);
    assert!(s.n_zero_weight >= 512);
    // Zero weight everywhere is an error.
    let z = FnIntegrand::new(["one"], |_: &[f64], out: &mut [f64]| {
        out[0] = 1.0;
        SampleInfo::with_conditioning(0.0)
    });
    assert!(matches!(
        integrate(
            &d,
            &Weight::default(),
            &Sampler::sobol(64),
            &z,
            &Options::default()
        ),
        Err(Error::ZeroWeight {
            n_samples: 64,
            n_excluded: 0
        })
    ));
}

// ---------------------------------------------------------------- statistics

#[test]
fn weighted_statistics_and_quantiles() {
    // Metric q0 on [0, 1] with weight from the task-space factor 2 q1 ∈ [0, 1] on q1 in
    // [0, 1/2]: the weight is independent of q0, so the weighted distribution of q0 is
    // uniform: mean 1/2, std 1/√12, p-quantile p.
    let d = uniform_box(&[0.0, 0.0], &[1.0, 0.5]);
    let f = FnIntegrand::new(["x", "neg"], |q: &[f64], out: &mut [f64]| {
        out[0] = q[0];
        out[1] = -3.0 * q[0];
        SampleInfo {
            task_factor: 2.0 * q[1],
            ..SampleInfo::default()
        }
    });
    let o = Options {
        quantiles: vec![0.1, 0.9],
        ..Options::default()
    };
    let w = Weight::uniform().with_task_space(true);
    let s = run(&d, &w, Sampler::sobol(1 << 14), &f, &o);
    let x = &s.metrics[0];
    assert!((x.mean - 0.5).abs() < 1e-4);
    assert!((x.std - 12f64.sqrt().recip()).abs() < 1e-4);
    assert!((x.cv - x.std / 0.5).abs() < 1e-3);
    assert!(x.min > 0.0 && x.min < 1e-3 && x.max < 1.0 && x.max > 0.999);
    assert!((x.median - 0.5).abs() < 0.005 * 0.5 + 1e-3, "{}", x.median);
    assert!((x.quantiles[0].value - 0.1).abs() < 0.005 * 0.1 + 1e-3);
    assert!((x.quantiles[1].value - 0.9).abs() < 0.005 * 0.9 + 1e-3);
    let n = &s.metrics[1];
    assert!((n.median + 1.5).abs() < 0.005 * 1.5 + 3e-3, "{}", n.median);
    assert!((n.quantiles[0].value + 2.7).abs() < 0.005 * 2.7 + 3e-3);
    // ∫ w dq = ∫_0^1 ∫_0^{1/2} 2 q1 = 1/4; mean weight 1/2.
    assert!((s.total_weight - 0.25).abs() < 1e-6);
    assert!((s.mean_weight - 0.5).abs() < 1e-5);
    assert_eq!(s.metric("neg").unwrap().name, "neg");
    let json = serde_json::to_string(&s).unwrap();
    assert!(json.contains("\"median\""));
}

// ---------------------------------------------------------------- validation

#[test]
fn domain_validation() {
    assert_eq!(Domain::new(vec![], vec![]).unwrap_err(), Error::EmptyDomain);
    assert!(matches!(
        Domain::new(vec![0.0], vec![1.0, 2.0]),
        Err(Error::LengthMismatch { lower: 1, upper: 2 })
    ));
    assert!(matches!(
        Domain::new(vec![0.0, f64::NAN], vec![1.0, 2.0]),
        Err(Error::NonFiniteBound { dim: 1, .. })
    ));
    assert!(matches!(
        Domain::new(vec![0.0, f64::NEG_INFINITY], vec![1.0, 2.0]),
        Err(Error::NonFiniteBound { dim: 1, .. })
    ));
    assert!(matches!(
        Domain::new(vec![0.0, 3.0], vec![1.0, 2.0]),
        Err(Error::InvertedBound { dim: 1, .. })
    ));
    assert!(matches!(
        Domain::new(vec![1.0], vec![1.0]),
        Err(Error::InvertedBound { dim: 0, .. })
    ));
    let d = uniform_box(&[0.0, 0.0], &[1.0, 1.0]);
    assert!(matches!(
        d.clone().fix(2, 0.0),
        Err(Error::NoSuchDimension { dim: 2, n: 2 })
    ));
    assert!(matches!(
        d.clone().fix(0, 1.5),
        Err(Error::FixedOutOfRange { dim: 0, .. })
    ));
    assert!(matches!(
        d.clone().fix(0, f64::NAN),
        Err(Error::FixedOutOfRange { .. })
    ));
    let f = d.clone().fix(1, 0.5).unwrap();
    assert_eq!(f.fixed_value(1), Some(0.5));
    assert_eq!(f.free_dims(), vec![0]);
    assert_eq!(f.clone().unfix(1).unwrap(), d);
    // Sampler and options validation.
    let g = FnIntegrand::new(["x"], |q: &[f64], out: &mut [f64]| {
        out[0] = q[0];
        SampleInfo::default()
    });
    let bad = |s: Sampler, o: Options<'_>| integrate(&d, &Weight::uniform(), &s, &g, &o).is_err();
    assert!(bad(Sampler::sobol(0), Options::default()));
    assert!(bad(Sampler::gauss_legendre(0), Options::default()));
    assert!(bad(Sampler::gauss_legendre(300), Options::default()));
    assert!(bad(
        Sampler::default(),
        Options {
            replicates: 0,
            ..Options::default()
        }
    ));
    assert!(bad(
        Sampler::default(),
        Options {
            chunk_size: 0,
            ..Options::default()
        }
    ));
    assert!(bad(
        Sampler::default(),
        Options {
            quantiles: vec![1.5],
            ..Options::default()
        }
    ));
    let none = FnIntegrand::new(Vec::<String>::new(), |_: &[f64], _: &mut [f64]| {
        SampleInfo::default()
    });
    assert_eq!(
        integrate(
            &d,
            &Weight::uniform(),
            &Sampler::default(),
            &none,
            &Options::default()
        )
        .unwrap_err(),
        Error::NoMetrics
    );
}

/// An integrand with real scratch, as a robot model would have.
struct WithScratch;

impl Integrand for WithScratch {
    type Scratch = Vec<f64>;
    fn scratch(&self) -> Vec<f64> {
        vec![0.0; 16]
    }
    fn metric_names(&self) -> Vec<String> {
        vec!["sumsq".into()]
    }
    fn eval(&self, q: &[f64], s: &mut Vec<f64>, out: &mut [f64]) -> SampleInfo {
        for (a, &b) in s.iter_mut().zip(q) {
            *a = b * b;
        }
        out[0] = s[..q.len()].iter().sum();
        SampleInfo::default()
    }
}

#[test]
fn scratch_integrand() {
    let d = uniform_box(&[-1.0; 3], &[1.0; 3]);
    let s = run(
        &d,
        &Weight::uniform(),
        Sampler::gauss_legendre(2),
        &WithScratch,
        &Options::default(),
    );
    assert!((s.metrics[0].mean - 1.0).abs() < 1e-14);
}

#[test]
fn a_nonfinite_metric_does_not_drop_the_sample_from_the_others() {
    let d = uniform_box(&[0.0], &[1.0]);
    let f = FnIntegrand::new(["x", "kappa"], |q: &[f64], out: &mut [f64]| {
        out[0] = q[0];
        out[1] = if q[0] > 0.75 { f64::INFINITY } else { 2.0 };
        SampleInfo::default()
    });
    let s = run(
        &d,
        &Weight::uniform(),
        Sampler::sobol(1 << 12),
        &f,
        &Options::default(),
    );
    assert!(
        (s.metrics[0].mean - 0.5).abs() < 1e-3,
        "x keeps every sample"
    );
    assert_eq!(s.metrics[0].n_nonfinite, 0);
    assert_eq!(s.metrics[1].mean, 2.0);
    assert!((s.metrics[1].nonfinite_fraction - 0.25).abs() < 1e-3);
}

#[test]
fn total_weight_is_the_integral_of_w_for_any_number_of_replicates() {
    let d = uniform_box(&[0.0, -1.0], &[2.0, 1.0]);
    let f = FnIntegrand::new(["one"], |_q: &[f64], out: &mut [f64]| {
        out[0] = 1.0;
        SampleInfo::default()
    });
    for k in [1, 4] {
        let opts = Options {
            replicates: k,
            ..Options::default()
        };
        let s = run(&d, &Weight::uniform(), Sampler::sobol(1024), &f, &opts);
        assert!(
            (s.total_weight - 4.0).abs() < 1e-12,
            "K = {k}: {}",
            s.total_weight
        );
        assert!((s.mean_weight - 1.0).abs() < 1e-12);
    }
}
