//! The integrator on one thread (MODE=integrate) or the kernel alone over the same number of
//! points (MODE=kernel), for instruction counts with callgrind; MODE=trivial, the integrator
//! with an integrand that costs nothing; MODE=compare, in-process timing of both (minima of
//! REPS alternating runs); MODE=speedup, `integrate` on 1 and 2 threads alike. ROBOT=puma for the PUMA 560 with its wrist locked.
use artisan_analysis::robot::{joint_domain, robot_request, RobotIntegrand};
use artisan_dynamics::*;
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::{integrate, replicate_seed, Options, Sampler, Sobol, Weight};

#[path = "../benches/common/mod.rs"]
mod common;

fn main() {
    // ROBOT=puma: the PUMA 560 with its wrist locked (as in benches/workspace.rs).
    let model = if std::env::var("ROBOT").as_deref() == Ok("puma") {
        common::load(
            "puma560/puma560.urdf",
            "link6",
            &["joint4", "joint5", "joint6"],
        )
    } else {
        common::load("artisan4/artisan4.urdf", "wrist", &[])
    };
    let n: u64 = std::env::var("N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1 << 14);
    let domain = joint_domain(&model, true).unwrap();
    let (s, w) = (Settings::default(), CostWeights::default());
    if std::env::var("MODE").as_deref() == Ok("kernel") {
        let free = domain.free_dims();
        let sobol = Sobol::scrambled(free.len(), replicate_seed(0, 0)).unwrap();
        let mut u = vec![0.0; free.len()];
        let mut q = vec![0.0; model.nq()];
        let mut data = Data::new(&model);
        let mut m = Metrics::<f64, 3>::new(&model);
        let qd = vec![0.0; model.nq()];
        let mut acc = 0.0;
        for i in 0..n as u32 {
            sobol.point(i, &mut u);
            for (j, &d) in free.iter().enumerate() {
                q[d] = domain.lower()[d] + (domain.upper()[d] - domain.lower()[d]) * u[j];
            }
            evaluate(&model, &mut data, &mut m, &s, &w, &q, &qd, robot_request());
            acc += m.cost;
        }
        println!("{acc}");
    } else if std::env::var("MODE").as_deref() == Ok("compare") {
        // In-process timing, as benches/workspace.rs: the kernel over precomputed points (the
        // integrator's side then includes generating them) against `integrate` on one
        // thread, alternated REPS times; the minima and their ratio.
        let reps: usize = std::env::var("REPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(10);
        let points = common::sobol_points(&domain, n);
        let mut data = Data::new(&model);
        let mut m = Metrics::<f64, 3>::new(&model);
        let qd = vec![0.0; model.nq()];
        let f = RobotIntegrand::<3>::new(&model, s.clone(), w);
        let opts = Options {
            threads: Some(1),
            chunk_size: std::env::var("CHUNK")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(artisan_workspace::DEFAULT_CHUNK_SIZE),
            ..Options::default()
        };
        let (mut best_k, mut best_i) = (f64::INFINITY, f64::INFINITY);
        let mut acc = 0.0;
        for _ in 0..reps {
            let t = std::time::Instant::now();
            for q in &points {
                evaluate(&model, &mut data, &mut m, &s, &w, q, &qd, robot_request());
                acc += m.cost;
            }
            best_k = best_k.min(t.elapsed().as_secs_f64());
            let t = std::time::Instant::now();
            let st = integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
            best_i = best_i.min(t.elapsed().as_secs_f64());
            acc += st.total_weight;
        }
        println!(
            "kernel {:.3} ms, integrate {:.3} ms, overhead {:.1} % ({acc:e})",
            best_k * 1e3,
            best_i * 1e3,
            (best_i / best_k - 1.0) * 100.0
        );
    } else if std::env::var("MODE").as_deref() == Ok("speedup") {
        // In-process 2-thread speed-up: `integrate` on pools of 1 and 2 threads (built once),
        // alternated REPS times; the minima and their ratio.
        let reps: usize = std::env::var("REPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(10);
        let f = RobotIntegrand::<3>::new(&model, s.clone(), w);
        let pools: Vec<rayon::ThreadPool> = [1, 2]
            .iter()
            .map(|&t| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
            })
            .collect();
        let mut best = [f64::INFINITY; 2];
        let mut acc = 0.0;
        for _ in 0..reps {
            for (b, pool) in best.iter_mut().zip(&pools) {
                let opts = Options {
                    pool: Some(pool),
                    chunk_size: std::env::var("CHUNK")
                        .ok()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(artisan_workspace::DEFAULT_CHUNK_SIZE),
                    ..Options::default()
                };
                let t = std::time::Instant::now();
                let st =
                    integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
                *b = b.min(t.elapsed().as_secs_f64());
                acc += st.total_weight;
            }
        }
        println!(
            "1 thread {:.3} ms, 2 threads {:.3} ms, speed-up {:.3} ({acc:e})",
            best[0] * 1e3,
            best[1] * 1e3,
            best[0] / best[1]
        );
    } else if std::env::var("MODE").as_deref() == Ok("trivial") {
        // The integrator's own cost: 16 metrics that cost nothing, a realistic conditioning.
        let f = artisan_workspace::FnIntegrand::new(
            artisan_opspace::METRICS.iter().map(|d| d.name),
            |q: &[f64], out: &mut [f64]| {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = 1.0 + q[1] * k as f64;
                }
                artisan_workspace::SampleInfo::with_conditioning(0.5)
            },
        );
        let opts = Options {
            threads: Some(1),
            ..Options::default()
        };
        let st = integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
        println!("{}", st.total_weight);
    } else {
        let f = RobotIntegrand::<3>::new(&model, s, w);
        let opts = Options {
            threads: Some(1),
            ..Options::default()
        };
        let st = integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
        println!("{}", st.total_weight);
    }
}
