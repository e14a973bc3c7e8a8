//! Kernels against closed forms and against each other (SPEC §1-§2).

use crate::util::*;
use artisan_dynamics::*;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use proptest::prelude::*;

const POINT: Vector3<f64> = Vector3::new(0.03, -0.02, 0.05);

/// A(q), g(q), b(q, q̇) of the planar 2R arm against the textbook expressions
/// (robots/planar2r/planar2r.urdf: l1 = 1, l2 = 0.8, m1 = 2, m2 = 1.5, rods, g0 = 9.81).
#[test]
fn planar_2r_closed_form() {
    let model = load("planar2r/planar2r.urdf", None, "tip", &[]);
    let mut data = Data::new(&model);
    let (l1, m1, m2, l2) = (1.0, 2.0, 1.5, 0.8);
    let (c1, c2) = (l1 / 2.0, l2 / 2.0);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    for &(q1, q2, qd1, qd2) in &[
        (0.0, 0.0, 1.0, -0.5),
        (0.7, -1.3, 0.4, 2.0),
        (-2.5, 2.9, -1.5, 0.3),
    ] {
        let q = [q1, q2];
        forward_kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        gravity(&model, &mut data);
        coriolis_centrifugal(&model, &mut data, &[qd1, qd2]);
        let cq2 = f64::cos(q2);
        let a11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cq2);
        let a12 = i2 + m2 * (c2 * c2 + l1 * c2 * cq2);
        let a22 = i2 + m2 * c2 * c2;
        let a = &data.mass_matrix;
        assert!((a[(0, 0)] - a11).abs() < 1e-13 && (a[(0, 1)] - a12).abs() < 1e-13);
        assert!((a[(1, 0)] - a12).abs() < 1e-13 && (a[(1, 1)] - a22).abs() < 1e-13);
        let g0 = 9.81;
        let g2 = m2 * c2 * g0 * f64::cos(q1 + q2);
        let g1 = (m1 * c1 + m2 * l1) * g0 * f64::cos(q1) + g2;
        assert!((data.gravity[0] - g1).abs() < 1e-12 && (data.gravity[1] - g2).abs() < 1e-12);
        // b = (−h(2 q̇1 q̇2 + q̇2²), h q̇1²) with h = m2 l1 c2 sin q2.
        let h = m2 * l1 * c2 * f64::sin(q2);
        let b1 = -h * (2.0 * qd1 * qd2 + qd2 * qd2);
        let b2 = h * qd1 * qd1;
        assert!((data.coriolis[0] - b1).abs() < 1e-12 && (data.coriolis[1] - b2).abs() < 1e-12);
        jacobian(&model, &mut data, &Vector3::zeros());
        let x = l1 * f64::cos(q1) + l2 * f64::cos(q1 + q2);
        let z = l1 * f64::sin(q1) + l2 * f64::sin(q1 + q2);
        assert!((data.op_position - Vector3::new(x, 0.0, z)).norm() < 1e-13);
    }
}

fn check_rnea_identities(model: &Model, q: &[f64], qd: &[f64]) {
    let n = model.nq();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    crba(model, &mut data);
    gravity(model, &mut data);
    let a = data.mass_matrix.clone();
    let g = data.gravity.clone();
    let scale = 1.0 + a.amax();
    // g(q) = RNEA(q, 0, 0) (two independent algorithms).
    rnea(model, &mut data, &vec![0.0; n], &vec![0.0; n]);
    assert!(
        (&data.tau - &g).amax() < 1e-12 * (1.0 + g.amax()),
        "g vs RNEA"
    );
    // Column j of A = RNEA(q, 0, e_j) − g(q).
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        rnea(model, &mut data, &vec![0.0; n], &e);
        let col = &data.tau - &g;
        assert!((col - a.column(j)).amax() < 1e-12 * scale, "column {j}");
    }
    // b = RNEA(q, q̇, 0) − g(q).
    rnea(model, &mut data, qd, &vec![0.0; n]);
    let b_rnea = &data.tau - &g;
    coriolis_centrifugal(model, &mut data, qd);
    assert!((&data.coriolis - &b_rnea).amax() < 1e-11 * (1.0 + b_rnea.amax()));
    // ½ q̇ᵀ A q̇ = kinetic energy from the bodies' centre-of-mass velocities.
    let qdv = DVector::from_column_slice(qd);
    let e_a = 0.5 * qdv.dot(&(&a * &qdv));
    let e_b = kinetic_energy(model, &data, qd);
    assert!(
        (e_a - e_b).abs() < 1e-12 * (1.0 + e_a),
        "energy {e_a} vs {e_b}"
    );
    // q̇ᵀ (Ȧ − 2C) q̇ = 0, i.e. q̇ᵀ Ȧ q̇ = 2 q̇ᵀ b, with Ȧ by central differences along q̇.
    let eps = 1e-6;
    let a_at = |t: f64, data: &mut Data| -> DMatrix<f64> {
        let qt: Vec<f64> = q.iter().zip(qd).map(|(x, v)| x + t * v).collect();
        forward_kinematics(model, data, &qt);
        crba(model, data);
        data.mass_matrix.clone()
    };
    let a_dot = (a_at(eps, &mut data) - a_at(-eps, &mut data)) / (2.0 * eps);
    let lhs = qdv.dot(&(&a_dot * &qdv));
    let rhs = 2.0 * qdv.dot(&b_rnea);
    assert!(
        (lhs - rhs).abs() < 1e-6 * (1.0 + rhs.abs()),
        "skew symmetry {lhs} vs {rhs}"
    );
}

/// Rotation vector of a small rotation R ≈ I + [w]×: w = vee((R − Rᵀ)/2), exact to O(|w|³).
fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5
}

fn check_jacobians(model: &Model, q: &[f64], qd: &[f64]) {
    let n = model.nq();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    jacobian(model, &mut data, &POINT);
    let j0 = data.jacobian.clone();
    let eps = 1e-6;
    for k in 0..n {
        // Linear part: central difference of the position.
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[k] += eps;
        qm[k] -= eps;
        forward_kinematics(model, &mut data, &qp);
        let (pp, rp) = operational_frame(model, &data, &POINT);
        forward_kinematics(model, &mut data, &qm);
        let (pm, rm) = operational_frame(model, &data, &POINT);
        let lin = (pp - pm) / (2.0 * eps);
        let ang = log_so3(&(rp * rm.transpose())) / (2.0 * eps);
        let jl = j0.fixed_view::<3, 1>(0, k).into_owned();
        let ja = j0.fixed_view::<3, 1>(3, k).into_owned();
        assert!(
            (lin - jl).norm() < 1e-8,
            "J linear column {k}: {lin} vs {jl}"
        );
        assert!(
            (ang - ja).norm() < 1e-8,
            "J angular column {k}: {ang} vs {ja}"
        );
    }
    // J̇ q̇ = d/dt (J(q) q̇) along q(t) = q + t q̇, by central differences.
    forward_kinematics(model, &mut data, q);
    let jdqd = jdot_qd(model, &mut data, qd, &POINT);
    let qdv = DVector::from_column_slice(qd);
    let jq = |t: f64, data: &mut Data| {
        let qt: Vec<f64> = q.iter().zip(qd).map(|(x, v)| x + t * v).collect();
        forward_kinematics(model, data, &qt);
        jacobian(model, data, &POINT);
        &data.jacobian * &qdv
    };
    let fd = (jq(eps, &mut data) - jq(-eps, &mut data)) / (2.0 * eps);
    assert!(
        (fd - jdqd).amax() < 1e-7 * (1.0 + jdqd.amax()),
        "Jdot qd: {fd} vs {jdqd}"
    );
}

#[test]
fn identities_on_the_skew_arm_and_the_puma() {
    let skew = skew();
    check_rnea_identities(
        &skew,
        &config(&skew, &[0.2, 0.7, 0.4, 0.9]),
        &[0.8, -1.1, 0.3, 1.7],
    );
    check_jacobians(
        &skew,
        &config(&skew, &[0.2, 0.7, 0.4, 0.9]),
        &[0.8, -1.1, 0.3, 1.7],
    );
    let puma = puma();
    let q = [0.3, -0.7, 0.9, 0.2, -0.4, 0.6];
    let qd = [1.0, -0.5, 0.7, 2.0, -1.5, 0.9];
    check_rnea_identities(&puma, &q, &qd);
    check_jacobians(&puma, &q, &qd);
}

#[test]
fn branched_arm_merges_every_mass() {
    let desc = RobotDescription::from_file(robots().join("test/branched.urdf")).unwrap();
    let mut built = 0;
    for tip in desc.leaves() {
        let model = match desc.build_model(&ChainOptions {
            tip: Some(tip.into()),
            ..Default::default()
        }) {
            Ok(m) => m,
            Err(e) if matches!(e.kind, ErrorKind::NoActiveJoint(_)) => continue,
            Err(e) => panic!("{e}"),
        };
        assert!(
            (model.total_mass() - desc.total_mass()).abs() < 1e-12,
            "tip {tip}"
        );
        let u: Vec<f64> = (0..model.nq()).map(|i| 0.2 + 0.15 * i as f64).collect();
        check_rnea_identities(&model, &config(&model, &u), &vec![0.7; model.nq()]);
        built += 1;
    }
    assert!(
        built >= 2,
        "the branched arm has at least two chains with joints"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn identities_hold_over_random_configurations(
        u in proptest::collection::vec(0.0f64..1.0, 6),
        qd in proptest::collection::vec(-2.0f64..2.0, 6),
    ) {
        let skew = skew();
        check_rnea_identities(&skew, &config(&skew, &u[..4]), &qd[..4]);
        check_jacobians(&skew, &config(&skew, &u[..4]), &qd[..4]);
        let puma = puma();
        check_rnea_identities(&puma, &config(&puma, &u), &qd);
    }
}

proptest! {
    /// The mass-matrix Cholesky factor reproduces A = L Lᵀ and agrees with nalgebra's.
    #[test]
    fn mass_matrix_cholesky_reproduces_a(u in proptest::collection::vec(-3.0f64..3.0, 6)) {
        let model = load("puma560/puma560.urdf", Some("puma560/actuators.toml"), "link6", &[]);
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &u);
        crba(&model, &mut data);
        prop_assert!(cholesky(&mut data).is_ok());
        let l = &data.mass_cholesky;
        let a = &data.mass_matrix;
        prop_assert!((l * l.transpose() - a).norm() <= 1e-13 * a.norm());
        let reference = a.clone().cholesky().unwrap().l();
        prop_assert!((l - &reference).norm() <= 1e-12 * reference.norm());
        for i in 0..6 {
            prop_assert!((data.mass_cholesky_inv_diag[i] * l[(i, i)] - 1.0).abs() < 1e-15);
        }
    }
}

/// A matrix that is not positive definite is refused, naming the first bad pivot.
#[test]
fn cholesky_names_the_first_non_positive_pivot() {
    let model = load("planar2r/planar2r.urdf", None, "tip", &[]);
    let mut data = Data::new(&model);
    data.mass_matrix = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    assert_eq!(cholesky(&mut data), Err(1));
    data.mass_matrix = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(cholesky(&mut data), Err(0));
    data.mass_matrix = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
    assert_eq!(cholesky(&mut data), Err(0));
}
