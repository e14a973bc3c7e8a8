//! The design study's kernels on the shipped ARTISAN-like design (robots/artisan4/design.toml)
//! at the optimizer's sample count: one cost evaluation (values of the cost and of every
//! constraint), one cost + gradient evaluation (forward mode, every parameter free), the same
//! two with the task form of the cost, and the whole `optimize` study.

use artisan_study::{calibrate, run_study, Design, Evaluator, IterationRow};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn design() -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/artisan4/design.toml");
    Design::from_file(&p).unwrap()
}

fn bench_eval(c: &mut Criterion) {
    let d = design();
    let cal = calibrate(&d).unwrap();
    let ev = Evaluator::new(&d, None, cal.cost_weights()).unwrap();
    let eta = d.start();
    let free: Vec<usize> = (0..d.dim()).collect();
    let mut g = c.benchmark_group("study");
    g.sample_size(20);
    g.bench_function("cost", |b| b.iter(|| ev.values(&eta, [true; 3], false)));
    g.bench_function("cost_and_gradient", |b| {
        b.iter(|| ev.values_and_gradients(&eta, &free, [true; 3], false))
    });
    // The same design with the task form of the cost (its default grid and configurations).
    let mut task = d.clone();
    task.file.cost.form = artisan_study::CostForm::Task;
    let ev = Evaluator::new(&task, None, cal.cost_weights()).unwrap();
    g.bench_function("task_form_cost", |b| {
        b.iter(|| ev.values(&eta, [true; 3], false))
    });
    g.bench_function("task_form_cost_and_gradient", |b| {
        b.iter(|| ev.values_and_gradients(&eta, &free, [true; 3], false))
    });
    g.finish();
}

fn bench_optimize(c: &mut Criterion) {
    let d = design();
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.bench_function("optimize_artisan4", |b| {
        b.iter(|| {
            let cal = calibrate(&d).unwrap();
            let stop = AtomicBool::new(false);
            run_study(
                &d,
                &cal,
                &mut |_: usize, _: &str, _: &IterationRow| {},
                &stop,
                None,
            )
            .unwrap()
            .0
        })
    });
    g.finish();
}

criterion_group!(benches, bench_eval, bench_optimize);
criterion_main!(benches);
