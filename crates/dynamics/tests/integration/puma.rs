//! PUMA 560 against published values (shared/reference/puma560-values.md) and a hand computation.

use crate::util::*;
use artisan_dynamics::*;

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

/// `set_tip_frame` against a tool frame given in the URDF: a massless link fixed to link6 at
/// an origin (xyz, rpy) is merged by the parser into the tip frame of a chain ending at it;
/// setting the composed frame on the chain that ends at link6 gives the same tip frame, the
/// same operational point and orientation, and the same Jacobian.
#[test]
fn set_tip_frame_matches_a_tool_link_fixed_in_the_urdf() {
    let (xyz, rpy) = ([0.01, -0.02, 0.11], [0.3, -0.2, 0.5]);
    let text = std::fs::read_to_string(robots().join("puma560/puma560.urdf")).unwrap();
    let tool = format!(
        r#"<link name="tool"/>
  <joint name="tool_mount" type="fixed"><parent link="link6"/><child link="tool"/>
    <origin xyz="{} {} {}" rpy="{} {} {}"/></joint>
</robot>"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    );
    let with_tool = RobotDescription::from_urdf_str(&text.replace("</robot>", &tool)).unwrap();
    let chain = |tip: &str| ChainOptions {
        tip: Some(tip.into()),
        ..Default::default()
    };
    let reference = with_tool.build_model(&chain("tool")).unwrap();
    let mut model = with_tool.build_model(&chain("link6")).unwrap();
    let (r6, t6) = model.tip_frame();
    let r_tool = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
    let (r, t) = (r6 * r_tool, r6 * nalgebra::Vector3::from(xyz) + t6);
    model.set_tip_frame(r, t);
    let (rr, tr) = reference.tip_frame();
    assert!((model.tip_frame().0 - rr).amax() < 1e-15);
    assert!((model.tip_frame().1 - tr).amax() < 1e-15);
    let q = [0.3, -0.7, 0.9, 0.2, -0.4, 0.6];
    let offset = nalgebra::Vector3::new(0.02, 0.03, -0.05);
    let (mut data, mut data_ref) = (Data::new(&model), Data::new(&reference));
    forward_kinematics(&model, &mut data, &q);
    forward_kinematics(&reference, &mut data_ref, &q);
    let (p, rot) = operational_frame(&model, &data, &offset);
    let (p_ref, rot_ref) = operational_frame(&reference, &data_ref, &offset);
    assert!((p - p_ref).amax() < 1e-14 && (rot - rot_ref).amax() < 1e-14);
    jacobian(&model, &mut data, &offset);
    jacobian(&reference, &mut data_ref, &offset);
    assert!((&data.jacobian - &data_ref.jacobian).amax() < 1e-14);
    // The tool frame is not the identity: without it the point moves.
    let (p6, _) = operational_frame(
        &with_tool.build_model(&chain("link6")).unwrap(),
        &data,
        &offset,
    );
    assert!((p6 - p_ref).norm() > 0.05);
}
