//! Dynamics kernels on the PUMA 560 (n = 6) and the 4-joint ARTISAN-like arm (n = 4).
//! Every figure includes the forward kinematics the kernel needs (FK is benchmarked alone too).

use artisan_dynamics::*;
mod common;
use common::load;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Cholesky, DMatrix, Vector3};
use std::hint::black_box;

fn bench_arm(c: &mut Criterion, label: &str, model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    let qd: Vec<f64> = q.iter().map(|x| 0.5 - x).collect();
    let qdd: Vec<f64> = q.iter().map(|x| 0.3 * x).collect();
    let point = Vector3::zeros();
    let n = model.nq();
    let mut chol_buf = DMatrix::<f64>::zeros(n, n);
    let mut g = c.benchmark_group(label);
    g.bench_function("fk", |b| {
        b.iter(|| forward_kinematics(model, &mut data, black_box(q)))
    });
    g.bench_function("fk+crba", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            crba(model, &mut data);
        })
    });
    g.bench_function("fk+rnea", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            rnea(model, &mut data, &qd, &qdd);
        })
    });
    g.bench_function("fk+jacobian", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            jacobian(model, &mut data, &point);
        })
    });
    g.bench_function("fk+crba+jacobian", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            crba(model, &mut data);
            jacobian(model, &mut data, &point);
        })
    });
    g.bench_function("fk+crba+jacobian+cholesky", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            crba(model, &mut data);
            jacobian(model, &mut data, &point);
            cholesky(&mut data).expect("A is positive definite");
        })
    });
    // The same with nalgebra's dense Cholesky, for comparison.
    g.bench_function("fk+crba+jacobian+nalgebra_cholesky", |b| {
        b.iter(|| {
            forward_kinematics(model, &mut data, black_box(q));
            crba(model, &mut data);
            jacobian(model, &mut data, &point);
            chol_buf.copy_from(&data.mass_matrix);
            let taken = std::mem::replace(&mut chol_buf, DMatrix::zeros(0, 0));
            let chol = Cholesky::new(taken).expect("A is positive definite");
            chol_buf = chol.unpack();
        })
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    let puma = load("puma560/puma560.urdf", "link6", &[]);
    bench_arm(c, "puma560", &puma, &[0.3, -0.7, 0.9, 0.2, -0.4, 0.6]);
    let puma3 = load(
        "puma560/puma560.urdf",
        "link6",
        &["joint4", "joint5", "joint6"],
    );
    bench_arm(c, "puma560_wrist_locked", &puma3, &[0.3, -0.7, 0.9]);
    let artisan = load("artisan4/artisan4.urdf", "wrist", &[]);
    bench_arm(c, "artisan4", &artisan, &[0.3, -0.7, 0.9, 0.5]);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = kernels
}
criterion_main!(benches);
