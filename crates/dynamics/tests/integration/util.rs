//! Shared helpers of the dynamics tests.
#![allow(dead_code)]

use artisan_dynamics::*;
use std::path::{Path, PathBuf};

pub fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}

/// The model of `urdf` (with the actuator file `actuators`) up to `tip`, `locks` locked.
pub fn try_load(
    urdf: &Path,
    actuators: Option<&Path>,
    tip: &str,
    locks: &[(&str, f64)],
) -> Result<Model, ModelError> {
    let desc = RobotDescription::from_file(urdf)?;
    let actuators = match actuators {
        Some(a) => Some(ActuatorTable::from_file(a)?),
        None => None,
    };
    desc.build_model(&ChainOptions {
        tip: Some(tip.to_string()),
        locks: locks.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        actuators,
    })
}

/// [`try_load`] of files under `robots/`, which must load.
pub fn load(urdf: &str, actuators: Option<&str>, tip: &str, locks: &[(&str, f64)]) -> Model {
    let a = actuators.map(|a| robots().join(a));
    try_load(&robots().join(urdf), a.as_deref(), tip, locks).expect("model loads")
}

pub fn puma() -> Model {
    load(
        "puma560/puma560.urdf",
        Some("puma560/actuators.toml"),
        "link6",
        &[],
    )
}

pub fn skew() -> Model {
    let mut m = load("test/skew4.urdf", None, "tip", &[]);
    // Give the prismatic and last joints rotor inertia so the armature path is exercised.
    m.joints_mut()[2].actuator.rotor_inertia = 1e-4;
    m.joints_mut()[2].actuator.gear_ratio = 20.0;
    m.joints_mut()[3].actuator.rotor_inertia = 2e-5;
    m.joints_mut()[3].actuator.gear_ratio = -50.0;
    m
}

/// A configuration inside the limits from numbers in [0, 1) (infinite ranges use ±π).
pub fn config(model: &Model, u: &[f64]) -> Vec<f64> {
    model
        .joints()
        .iter()
        .zip(u)
        .map(|(j, &u)| {
            let (lo, hi) = if j.lower.is_finite() {
                (j.lower, j.upper)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            lo + u * (hi - lo)
        })
        .collect()
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
