//! Robot loading and sample points shared by the benchmarks (and examples/profile_integrate.rs).

use artisan_dynamics::{ActuatorTable, ChainOptions, Model, RobotDescription};
use artisan_workspace::{replicate_seed, Domain, Sobol};

/// Loads `robots/<urdf>` with the `actuators.toml` beside it, the chain to `tip`, `locks` held
/// at 0.
pub fn load(urdf: &str, tip: &str, locks: &[&str]) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("robots")
        .join(urdf);
    let actuators =
        ActuatorTable::from_file(path.parent().unwrap().join("actuators.toml")).unwrap();
    RobotDescription::from_file(&path)
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some(tip.into()),
            locks: locks.iter().map(|n| (n.to_string(), 0.0)).collect(),
            actuators: Some(actuators),
        })
        .unwrap()
}

/// The configurations `integrate` evaluates with `Sampler::sobol(n)` and one replicate
/// (replicate 0 of seed 0) over `domain`, so that a kernel alone can run over the very same.
#[allow(dead_code)] // not every benchmark uses it
pub fn sobol_points(domain: &Domain, n: u64) -> Vec<Vec<f64>> {
    let free = domain.free_dims();
    let sobol = Sobol::scrambled(free.len(), replicate_seed(0, 0)).unwrap();
    let mut u = vec![0.0; free.len()];
    let mut q = domain.lower().to_vec();
    for d in domain.dropped() {
        q[d.index] = d.value;
    }
    (0..n as u32)
        .map(|i| {
            sobol.point(i, &mut u);
            for (j, &d) in free.iter().enumerate() {
                q[d] = domain.lower()[d] + (domain.upper()[d] - domain.lower()[d]) * u[j];
            }
            q.clone()
        })
        .collect()
}
