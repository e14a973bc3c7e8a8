//! A model rebuilt from its layout and edited parts equals the model of the correspondingly
//! edited URDF, in f64 and with dual numbers (whose derivatives match central differences).

use artisan_dynamics::*;
use nalgebra::{DMatrix, Vector3};
use num_dual::Dual64;

const URDF: &str = include_str!("../../../../robots/artisan4/artisan4.urdf");

fn opts() -> ChainOptions {
    ChainOptions {
        tip: Some("wrist".into()),
        ..ChainOptions::default()
    }
}

fn mass_matrix<T: Scalar>(model: &Model<T>, q: &[f64]) -> DMatrix<T> {
    let mut data = Data::new(model);
    let qt: Vec<T> = q.iter().map(|&x| lit(x)).collect();
    forward_kinematics(model, &mut data, &qt);
    crba(model, &mut data);
    data.mass_matrix.clone()
}

/// The edits: joint 3's origin (link 2's length) 0.35 → 0.40 m, and link 3's mass 2.0115 →
/// 2.5 kg (the same centre and inertia).
fn edited_urdf() -> String {
    URDF.replacen(
        "<origin xyz=\"0.35 0 0\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0.40 0 0\" rpy=\"0 0 0\"/>",
        1,
    )
    .replacen("<mass value=\"2.0115\"/>", "<mass value=\"2.5\"/>", 1)
}

fn edit<T: Scalar>(d: &RobotDescription, parts: &mut ChainParts<T>, length: T, mass: T) {
    let j3 = d.joint_index("joint3").unwrap();
    parts.joint_origins[j3] = Vector3::new(length, T::zero(), T::zero());
    let l3 = d.link_index("link3").unwrap();
    parts.link_inertias[l3].as_mut().unwrap().mass = mass;
}

#[test]
fn rebuilt_model_matches_the_edited_urdf() {
    let d = RobotDescription::from_urdf_str(URDF).unwrap();
    let layout = d.chain_layout(&opts()).unwrap();
    // Unchanged parts give the same model, bit for bit.
    assert_eq!(
        layout.model(&d.chain_parts(&layout, None)),
        d.build_model(&opts()).unwrap()
    );
    let mut parts = d.chain_parts(&layout, None);
    edit(&d, &mut parts, 0.40, 2.5);
    let rebuilt = layout.model(&parts);
    let reference = RobotDescription::from_urdf_str(&edited_urdf())
        .unwrap()
        .build_model(&opts())
        .unwrap();
    for q in [
        [0.0, 0.0, 0.0, 0.0],
        [0.3, -0.7, 0.9, 0.2],
        [-1.0, 0.4, -2.0, 1.1],
    ] {
        let diff = (mass_matrix(&rebuilt, &q) - mass_matrix(&reference, &q)).amax();
        assert!(diff < 1e-14, "A differs by {diff} at {q:?}");
    }
    assert!((rebuilt.moving_mass() - reference.moving_mass()).abs() < 1e-14);
}

#[test]
fn dual_parts_give_derivatives_that_match_central_differences() {
    let d = RobotDescription::from_urdf_str(URDF).unwrap();
    let layout = d.chain_layout(&opts()).unwrap();
    let base = d.chain_parts(&layout, None);
    let q = [0.3, -0.7, 0.9, 0.2];
    let at = |length: f64, mass: f64| {
        let mut p = base.clone();
        edit(&d, &mut p, length, mass);
        mass_matrix(&layout.model(&p), &q)
    };
    let h = 1e-6;
    for (k, name) in ["length", "mass"].iter().enumerate() {
        let mut p = base.cast::<Dual64>();
        let (l, m) = (
            Dual64::new(0.35, (k == 0) as u8 as f64),
            Dual64::new(2.0115, (k == 1) as u8 as f64),
        );
        edit(&d, &mut p, l, m);
        let exact = mass_matrix(&layout.model(&p), &q).map(|x| x.eps);
        let fd = if k == 0 {
            (at(0.35 + h, 2.0115) - at(0.35 - h, 2.0115)) / (2.0 * h)
        } else {
            (at(0.35, 2.0115 + h) - at(0.35, 2.0115 - h)) / (2.0 * h)
        };
        assert!(exact.amax() > 1e-3, "{name} must matter");
        let err = (&exact - &fd).amax();
        assert!(err < 1e-7 * exact.amax().max(1.0), "d A / d {name}: {err}");
    }
}
