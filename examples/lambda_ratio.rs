//! Λ alone (`Request::lambda()`) against FK + CRBA + Jacobian + Cholesky of the same arm and
//! configuration, timed in one process: each of REPS rounds (default 200) times BATCH calls
//! (default 2000) of one and then of the other; the minima over the rounds are printed, and
//! their ratio (the goal is ≤ 1.3). Minima discount what this shared VM adds to a run.
use artisan_dynamics::*;
use artisan_opspace::*;
use std::hint::black_box;
use std::time::Instant;

#[path = "../benches/common/mod.rs"]
mod common;

fn ratio<const M: usize>(label: &str, model: &Model, q: &[f64], reps: usize, batch: usize) {
    let mut data = Data::new(model);
    let mut m = Metrics::<f64, M>::new(model);
    let (s, w) = (Settings::default(), CostWeights::default());
    let qd = vec![0.0; model.nq()];
    let n = model.nq();
    let (mut best_l, mut best_b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..batch {
            evaluate(
                model,
                &mut data,
                &mut m,
                &s,
                &w,
                black_box(q),
                &qd,
                Request::lambda(),
            );
            black_box(m.lambda[(0, 0)]);
        }
        best_l = best_l.min(t.elapsed().as_secs_f64() / batch as f64);
        let t = Instant::now();
        for _ in 0..batch {
            forward_kinematics(model, &mut data, black_box(q));
            crba(model, &mut data);
            jacobian(model, &mut data, &nalgebra::Vector3::zeros());
            cholesky(&mut data).unwrap();
            black_box(data.mass_cholesky[(n - 1, n - 1)]);
        }
        best_b = best_b.min(t.elapsed().as_secs_f64() / batch as f64);
    }
    println!(
        "{label:28} Λ alone {:7.1} ns   FK+CRBA+J+Cholesky {:7.1} ns   ratio {:.3}",
        best_l * 1e9,
        best_b * 1e9,
        best_l / best_b
    );
}

fn main() {
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let (reps, batch) = (env("REPS", 200), env("BATCH", 2000));
    let art = common::load("artisan4/artisan4.urdf", "wrist", &[]);
    ratio::<3>(
        "ARTISAN-like, m = 3",
        &art,
        &[0.3, -0.7, 0.9, 0.5],
        reps,
        batch,
    );
    let puma3 = common::load(
        "puma560/puma560.urdf",
        "link6",
        &["joint4", "joint5", "joint6"],
    );
    ratio::<3>(
        "PUMA wrist locked, m = 3",
        &puma3,
        &[0.3, -0.7, 0.9],
        reps,
        batch,
    );
    let puma = common::load("puma560/puma560.urdf", "link6", &[]);
    ratio::<6>(
        "PUMA, m = 6",
        &puma,
        &[0.3, -0.7, 0.9, 0.2, -0.4, 0.6],
        reps,
        batch,
    );
}
