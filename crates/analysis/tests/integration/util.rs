//! Robot loading shared by the tests.

use artisan_dynamics::{ActuatorTable, ChainOptions, Model, RobotDescription};
use std::path::PathBuf;

/// `robots/<rel>`.
pub fn robot_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(rel)
}

/// `robots/<urdf>`, the chain to `tip` with `locks` held, and the actuator file
/// `robots/<actuators>` if given.
pub fn load(urdf: &str, tip: &str, locks: &[(&str, f64)], actuators: Option<&str>) -> Model {
    let d = RobotDescription::from_file(robot_file(urdf)).unwrap();
    let opts = ChainOptions {
        tip: Some(tip.into()),
        locks: locks.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        actuators: actuators.map(|a| ActuatorTable::from_file(robot_file(a)).unwrap()),
    };
    d.build_model(&opts).unwrap()
}

/// `robots/<urdf>`, the chain to `tip`, with the `actuators.toml` beside it if there is one.
pub fn load_beside(urdf: &str, tip: &str) -> Model {
    let beside = robot_file(urdf).with_file_name("actuators.toml");
    let d = RobotDescription::from_file(robot_file(urdf)).unwrap();
    d.build_model(&ChainOptions {
        tip: Some(tip.into()),
        locks: vec![],
        actuators: ActuatorTable::from_file(beside).ok(),
    })
    .unwrap()
}
