//! Task-space map: a default 41×41 map of the ARTISAN-like arm in its vertical plane (every
//! configuration of the self-motion at each reachable position), on all threads.

use artisan_analysis::taskmap::{task_map, PlaneGrid, TaskMapOptions};
use artisan_opspace::{CostWeights, Settings};
mod common;
use common::load;
use criterion::{criterion_group, criterion_main, Criterion};

fn default_map(c: &mut Criterion) {
    let model = load("artisan4/artisan4.urdf", "wrist", &[]);
    let settings = Settings::default();
    let grid = PlaneGrid::covering_reach(&model, &settings, 0.0, 41);
    let options = TaskMapOptions::default();
    let mut g = c.benchmark_group("artisan4_map");
    // Ten maps of several seconds each.
    g.sample_size(10)
        .measurement_time(std::time::Duration::from_secs(120));
    g.bench_function("default_41x41", |b| {
        b.iter(|| {
            task_map::<3>(
                &model,
                &settings,
                &CostWeights::default(),
                [0, 1, 2],
                &grid,
                &options,
            )
            .unwrap()
            .n_reachable
        })
    });
    g.finish();
}

criterion_group!(benches, default_map);
criterion_main!(benches);
