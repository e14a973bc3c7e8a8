//! The design study's kernels on the shipped ARTISAN-like design (robots/artisan4/design.toml)
//! at the optimizer's sample count: one cost evaluation (values of the cost and of every
//! constraint), one cost + gradient evaluation (every parameter free: by adjoints, and by
//! forward mode for comparison), the same with 16 parameters (the shipped 10 plus the three
//! tube walls and the three far-end fittings' masses), the same two with the task form of the
//! cost, and the whole `optimize` study.

use artisan_study::{calibrate, run_study, Design, Evaluator, IterationRow};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn design() -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/artisan4/design.toml");
    Design::from_file(&p).unwrap()
}

/// The shipped design with six more parameters (tube walls, far-end fitting masses), written
/// to a temporary file with its relative paths made absolute.
fn design_16() -> Design {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/artisan4");
    let text = std::fs::read_to_string(dir.join("design.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        match line.split_once("= \"") {
            Some((head, rest)) if ["urdf", "actuators", "family"].contains(&key) => {
                out += &format!("{head}= \"{}/{rest}\n", dir.display());
            }
            _ => out += &format!("{line}\n"),
        }
    }
    for link in ["link2", "link3", "link4"] {
        out += &format!(
            "[[parameter]]\nname = \"t_{link}\"\nkind = \"tube_wall\"\nlink = \"{link}\"\nbounds = [0.001, 0.008]\n"
        );
    }
    for fitting in ["fitting2b", "fitting3b", "fitting4b"] {
        out += &format!(
            "[[parameter]]\nname = \"m_{fitting}\"\nkind = \"mass\"\nmass = \"{fitting}\"\nbounds = [0.0, 1.0]\n"
        );
    }
    let path = std::env::temp_dir().join(format!("artisan4-16-{}.toml", std::process::id()));
    std::fs::write(&path, out).unwrap();
    let d = Design::from_file(&path).unwrap();
    std::fs::remove_file(&path).ok();
    d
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
    g.bench_function("cost_and_gradient_forward", |b| {
        b.iter(|| ev.forward_values_and_gradients(&eta, &free, [true; 3], false))
    });
    {
        let d16 = design_16();
        let cal = calibrate(&d16).unwrap();
        let ev = Evaluator::new(&d16, None, cal.cost_weights()).unwrap();
        let eta = d16.start();
        let free: Vec<usize> = (0..d16.dim()).collect();
        assert_eq!(free.len(), 16);
        g.bench_function("cost_16", |b| b.iter(|| ev.values(&eta, [true; 3], false)));
        g.bench_function("cost_and_gradient_16", |b| {
            b.iter(|| ev.values_and_gradients(&eta, &free, [true; 3], false))
        });
    }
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
