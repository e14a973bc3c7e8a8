//! Operational-space metric kernels: the whole bundle, Λ alone, a_min alone (one core).

use artisan_dynamics::*;
use artisan_opspace::*;
mod common;
use common::load;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench<const M: usize>(c: &mut Criterion, label: &str, model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    let mut m = Metrics::<f64, M>::new(model);
    let s = Settings::default();
    let w = CostWeights::default();
    let qd = vec![0.0; model.nq()];
    let mut g = c.benchmark_group(label);
    for (name, req) in [
        ("bundle", Request::all()),
        ("lambda", Request::lambda()),
        ("a_min", Request::polytope()),
        ("cost", Request::cost(&w)),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                evaluate(model, &mut data, &mut m, &s, &w, black_box(q), &qd, req);
                black_box(m.cost)
            })
        });
    }
    g.finish();
}

fn kernels(c: &mut Criterion) {
    let art = load("artisan4/artisan4.urdf", "wrist", &[]);
    bench::<3>(c, "artisan4_m3", &art, &[0.3, -0.7, 0.9, 0.5]);
    let puma3 = load(
        "puma560/puma560.urdf",
        "link6",
        &["joint4", "joint5", "joint6"],
    );
    bench::<3>(c, "puma560_wrist_locked_m3", &puma3, &[0.3, -0.7, 0.9]);
    let puma = load("puma560/puma560.urdf", "link6", &[]);
    bench::<6>(c, "puma560_m6", &puma, &[0.3, -0.7, 0.9, 0.2, -0.4, 0.6]);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = kernels
}
criterion_main!(benches);
