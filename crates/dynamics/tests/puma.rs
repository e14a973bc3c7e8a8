//! PUMA 560 against published values (shared/reference/puma560-values.md) and a hand computation.

mod common;
use artisan_dynamics::*;
use common::*;

/// Reference A(q), g(q) and wrist point (tests/fixtures/puma560-reference.toml).
#[derive(serde::Deserialize)]
struct Case {
    q: [f64; 6],
    a: [[f64; 6]; 6],
    g: [f64; 6],
    wrist: [f64; 3],
}

#[derive(serde::Deserialize)]
struct Reference {
    tolerance: f64,
    case: Vec<Case>,
}

fn reference() -> Reference {
    let path = robots().join("../tests/fixtures/puma560-reference.toml");
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn puma_matches_published_mass_matrix_gravity_and_wrist_point() {
    let model = puma();
    let mut data = Data::new(&model);
    // The wrist point is the origin of link4's frame: link3 frame at (a3, -d4 sin α3, d4 cos α3).
    let wrist_model = load(
        "puma560/puma560.urdf",
        Some("puma560/actuators.toml"),
        "link4",
        &[],
    );
    let mut wdata = Data::new(&wrist_model);
    let reference = reference();
    let tol = reference.tolerance;
    assert_eq!(reference.case.len(), 3);
    for c in &reference.case {
        forward_kinematics(&model, &mut data, &c.q);
        crba(&model, &mut data);
        gravity(&model, &mut data);
        for i in 0..6 {
            for j in 0..6 {
                let d = (data.mass_matrix[(i, j)] - c.a[i][j]).abs();
                assert!(
                    d < tol,
                    "A[{i}][{j}] at {:?}: {} vs {}",
                    c.q,
                    data.mass_matrix[(i, j)],
                    c.a[i][j]
                );
            }
        }
        assert!(
            max_abs_diff(data.gravity.as_slice(), &c.g) < tol,
            "g at {:?}: {}",
            c.q,
            data.gravity
        );
        forward_kinematics(&wrist_model, &mut wdata, &c.q[..4]);
        jacobian(&wrist_model, &mut wdata, &nalgebra::Vector3::zeros());
        assert!(
            max_abs_diff(wdata.op_position.as_slice(), &c.wrist) < tol,
            "wrist at {:?}",
            c.q
        );
    }
}

/// The hand computation, at q = 0 (upper arm along +x, forearm up, see the URDF's comment):
/// - total mass = 0 + 17.4 + 4.8 + 0.82 + 0.34 + 0.09 = 23.45 kg;
/// - A66 = Izz6 + G6²Jm6 = 0.04e-3 + 76.686²·35e-6 = 0.20586... (link 6's COM is on its axis);
/// - A55 = Iyy-like moment of links 5 and 6 about joint 5 plus G5²Jm5: link 5's COM is on the
///   axis (0.4e-3 about its z), link 6's COM sits 0.032 m from it along z6 ⟂ z5:
///   0.4e-3 + 0.15e-3 + 0.09·0.032² + 71.923²·35e-6.
#[test]
fn puma_hand_computation_at_zero() {
    let model = puma();
    assert!((model.total_mass() - 23.45).abs() < 1e-12);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0; 6]);
    crba(&model, &mut data);
    let a66 = 0.04e-3 + 76.686f64.powi(2) * 35e-6;
    let a55 = 0.4e-3 + 0.15e-3 + 0.09 * 0.032f64.powi(2) + 71.923f64.powi(2) * 35e-6;
    assert!(
        (data.mass_matrix[(5, 5)] - a66).abs() < 1e-12,
        "{}",
        data.mass_matrix[(5, 5)]
    );
    assert!(
        (data.mass_matrix[(4, 4)] - a55).abs() < 1e-12,
        "{}",
        data.mass_matrix[(4, 4)]
    );
}

#[test]
fn locking_the_wrist_carries_its_mass() {
    let locked = load(
        "puma560/puma560.urdf",
        Some("puma560/actuators.toml"),
        "link6",
        &[("joint4", 0.0), ("joint5", 0.0), ("joint6", 0.0)],
    );
    assert_eq!(locked.nq(), 3);
    assert!((locked.total_mass() - 23.45).abs() < 1e-12);
    // With the wrist locked at zero, A's upper 3×3 block equals the full model's minus nothing:
    // the locked bodies move rigidly with link 3, exactly as in the 6-joint model at q4..6 = 0.
    let full = puma();
    let q = [0.3, -0.7, 0.9];
    let (mut d3, mut d6) = (Data::new(&locked), Data::new(&full));
    forward_kinematics(&locked, &mut d3, &q);
    forward_kinematics(&full, &mut d6, &[0.3, -0.7, 0.9, 0.0, 0.0, 0.0]);
    crba(&locked, &mut d3);
    crba(&full, &mut d6);
    for i in 0..3 {
        for j in 0..3 {
            assert!((d3.mass_matrix[(i, j)] - d6.mass_matrix[(i, j)]).abs() < 1e-12);
        }
    }
}
