//! Workspace integrator throughput: configurations per second of the whole metric bundle,
//! on 1 and 2 threads, and the kernel alone over the same points (integration overhead).

use artisan_analysis::robot::{joint_domain, robot_request, RobotIntegrand};
use artisan_dynamics::*;
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::{integrate, Options, Sampler, Weight};
mod common;
use common::{load, sobol_points};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

const N: u64 = 1 << 15;

fn bench_arm(c: &mut Criterion, label: &str, model: &Model, settings: Settings) {
    let w = CostWeights::default();
    let f = RobotIntegrand::<3>::new(model, settings.clone(), w);
    let domain = joint_domain(model, true).unwrap();
    let mut g = c.benchmark_group(label);
    g.throughput(Throughput::Elements(N));
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let opts = Options {
            pool: Some(&pool),
            ..Options::default()
        };
        g.bench_function(format!("integrate_{threads}_threads"), |b| {
            b.iter(|| {
                integrate(&domain, &Weight::default(), &Sampler::sobol(N), &f, &opts)
                    .unwrap()
                    .total_weight
            })
        });
    }
    // The kernel alone over the very points the integrator uses.
    let points = sobol_points(&domain, N);
    let mut data = Data::new(model);
    let mut m = Metrics::<f64, 3>::new(model);
    let qd = vec![0.0; model.nq()];
    g.bench_function("kernel_only_1_thread", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for q in &points {
                evaluate(
                    model,
                    &mut data,
                    &mut m,
                    &settings,
                    &w,
                    q,
                    &qd,
                    robot_request(),
                );
                acc += m.cost;
            }
            black_box(acc)
        })
    });
    g.finish();
}

fn throughput(c: &mut Criterion) {
    let art = load("artisan4/artisan4.urdf", "wrist", &[]);
    bench_arm(c, "artisan4_m3", &art, Settings::default());
    let puma = load("puma560/puma560.urdf", "link3", &[]);
    bench_arm(
        c,
        "puma560_wrist_locked_m3",
        &puma,
        Settings::default().with_point([-0.0203, -0.4331, 0.0]),
    );
}

criterion_group!(benches, throughput);
criterion_main!(benches);
