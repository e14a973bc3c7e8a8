//! SQP benchmark on the Hock–Schittkowski set: prints evaluation counts per
//! problem (against SciPy SLSQP's) and times each solve with criterion.

use std::time::Duration;

use artisan_sqp::{solve, testproblems, SqpSettings};
use criterion::{criterion_group, criterion_main, Criterion};

fn median(v: &mut [usize]) -> f64 {
    v.sort_unstable();
    let k = v.len();
    if k % 2 == 1 {
        v[k / 2] as f64
    } else {
        (v[k / 2 - 1] + v[k / 2]) as f64 / 2.0
    }
}

fn print_table() {
    let settings = SqpSettings::default();
    println!(
        "| problem | status | f-evals | grad-evals | iterations | SLSQP f-evals | final f | f* |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut ours, mut slsqp) = (Vec::new(), Vec::new());
    for p in testproblems::all() {
        match solve(&p, &p.x0, &settings) {
            Ok(sol) => {
                println!(
                    "| {} | {:?} | {} | {} | {} | {} | {:.9} | {:.9} |",
                    p.name,
                    sol.status,
                    sol.evaluations.objective,
                    sol.evaluations.gradient,
                    sol.iterations,
                    p.slsqp_nfev,
                    sol.f,
                    p.f_opt
                );
                ours.push(sol.evaluations.objective);
                slsqp.push(p.slsqp_nfev);
            }
            Err(e) => println!("| {} | error: {e} | | | | | | |", p.name),
        }
    }
    println!(
        "median f-evals: artisan-sqp {}, SLSQP {}; total: artisan-sqp {}, SLSQP {}",
        median(&mut ours.clone()),
        median(&mut slsqp.clone()),
        ours.iter().sum::<usize>(),
        slsqp.iter().sum::<usize>()
    );
}

fn bench_hs(c: &mut Criterion) {
    print_table();
    let settings = SqpSettings::builder()
        .record_history(false)
        .build()
        .expect("valid settings");
    let mut group = c.benchmark_group("sqp_hs");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(1));
    for p in testproblems::all() {
        group.bench_function(p.name, |b| b.iter(|| solve(&p, &p.x0, &settings)));
    }
    group.finish();
}

criterion_group!(benches, bench_hs);
criterion_main!(benches);
