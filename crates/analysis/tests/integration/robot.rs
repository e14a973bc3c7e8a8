//! The robot integrand over real arms: integrating out a vertical first joint, determinism.

use crate::util::load_beside;
use artisan_analysis::robot::*;
use artisan_opspace::{CostWeights, Settings};
use artisan_workspace::*;

#[test]
fn vertical_first_joints_are_detected() {
    assert!(first_joint_is_vertical(&load_beside(
        "artisan4/artisan4.urdf",
        "wrist"
    )));
    assert!(first_joint_is_vertical(&load_beside(
        "puma560/puma560.urdf",
        "link6"
    )));
    assert!(!first_joint_is_vertical(&load_beside(
        "planar2r/planar2r.urdf",
        "tip"
    )));
    let mut tilted = load_beside("artisan4/artisan4.urdf", "wrist");
    tilted.set_gravity(nalgebra::Vector3::new(0.0, -9.81, 0.0));
    assert!(!first_joint_is_vertical(&tilted));
}

/// Dropping the vertical joint gives the same weighted means as integrating over it, within
/// the error estimates (8 independent scrambles each).
#[test]
fn integrating_out_the_vertical_joint_keeps_the_means() {
    let model = load_beside("artisan4/artisan4.urdf", "wrist");
    let f = RobotIntegrand::<3>::new(&model, Settings::default(), CostWeights::default());
    let opts = Options {
        replicates: 8,
        ..Options::default()
    };
    let sampler = Sampler::sobol(1 << 11);
    let full = integrate(
        &joint_domain(&model, false).unwrap(),
        &Weight::default(),
        &sampler,
        &f,
        &opts,
    )
    .unwrap();
    let dropped = integrate(
        &joint_domain(&model, true).unwrap(),
        &Weight::default(),
        &sampler,
        &f,
        &opts,
    )
    .unwrap();
    assert_eq!(dropped.dropped.len(), 1);
    assert_eq!(dropped.free_dims, vec![1, 2, 3]);
    for name in ["norm_Lambda", "mean_effective_inertia", "a_min", "norm_E0"] {
        let (a, b) = (full.metric(name).unwrap(), dropped.metric(name).unwrap());
        let err = (a.error.unwrap().powi(2) + b.error.unwrap().powi(2)).sqrt();
        assert!(
            (a.mean - b.mean).abs() < 4.0 * err,
            "{name}: {} vs {} (error {err})",
            a.mean,
            b.mean
        );
        assert!(
            err < 0.05 * a.mean.abs(),
            "{name}: the error estimate must be informative"
        );
    }
}

#[test]
fn robot_integral_is_bit_identical_for_any_thread_count() {
    // The PUMA's wrist point in link3's frame (its wrist links off the chain, merged).
    let model = load_beside("puma560/puma560.urdf", "link3");
    let settings = Settings::default().with_point([-0.0203, -0.4331, 0.0]);
    let f = RobotIntegrand::<3>::new(&model, settings, CostWeights::default());
    let d = joint_domain(&model, true).unwrap();
    let run = |t| {
        let opts = Options {
            threads: Some(t),
            chunk_size: 256,
            ..Options::default()
        };
        serde_json::to_string(
            &integrate(&d, &Weight::default(), &Sampler::sobol(4096), &f, &opts).unwrap(),
        )
        .unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
}

#[test]
fn task_region_factor_blends_from_zero_to_one() {
    let r = TaskRegion {
        centre: [0.0; 3],
        min_radius: 0.2,
        blend: 0.1,
    };
    assert_eq!(r.factor(&[0.1, 0.0, 0.0]), 0.0);
    assert_eq!(r.factor(&[0.0, 0.35, 0.0]), 1.0);
    assert!((r.factor(&[0.0, 0.0, 0.25]) - 0.5).abs() < 1e-12);
}
