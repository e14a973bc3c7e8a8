//! Robot loading shared by the benchmarks.

use artisan_dynamics::{ActuatorTable, ChainOptions, Model, RobotDescription};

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
