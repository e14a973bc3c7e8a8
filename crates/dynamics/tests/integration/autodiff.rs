//! Exact design derivatives by forward-mode dual numbers through the generic kernels.

use crate::util::*;
use artisan_dynamics::*;
use num_dual::Dual64;

fn mass_matrix_f64(model: &Model, q: &[f64]) -> nalgebra::DMatrix<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    crba(model, &mut data);
    data.mass_matrix.clone()
}

fn dual_mass_matrix(model: &Model<Dual64>, q: &[f64]) -> nalgebra::DMatrix<f64> {
    let mut data = Data::new(model);
    let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from(x)).collect();
    forward_kinematics(model, &mut data, &qd);
    crba(model, &mut data);
    data.mass_matrix.map(|x| x.eps)
}

/// dA/dℓ for the PUMA's upper-arm length a2 (joint 3's origin x) and dA/dm for link 3's mass,
/// by dual numbers, against central finite differences of the f64 kernels.
#[test]
fn dual_numbers_match_central_differences() {
    let base = puma();
    let q = [0.3, -0.7, 0.9, 0.2, -0.4, 0.6];
    let h = 1e-6;

    // Link length: a2 = joint3.origin_translation.x.
    let mut dual = base.cast::<Dual64>();
    let x = dual.joints()[2].origin_translation.x.re;
    dual.joints_mut()[2].origin_translation.x = Dual64::new(x, 1.0);
    let d_exact = dual_mass_matrix(&dual, &q);
    let (mut plus, mut minus) = (base.clone(), base.clone());
    plus.joints_mut()[2].origin_translation.x += h;
    minus.joints_mut()[2].origin_translation.x -= h;
    let d_fd = (mass_matrix_f64(&plus, &q) - mass_matrix_f64(&minus, &q)) / (2.0 * h);
    assert!(d_exact.amax() > 0.1, "the length must matter");
    assert!(
        (&d_exact - &d_fd).amax() < 1e-7,
        "dA/dl:\n{d_exact}\n{d_fd}"
    );

    // Link mass.
    let mut dual = base.cast::<Dual64>();
    let m = dual.bodies()[2].inertia.mass.re;
    dual.bodies_mut()[2].inertia.mass = Dual64::new(m, 1.0);
    let d_exact = dual_mass_matrix(&dual, &q);
    let (mut plus, mut minus) = (base.clone(), base.clone());
    plus.bodies_mut()[2].inertia.mass += h;
    minus.bodies_mut()[2].inertia.mass -= h;
    let d_fd = (mass_matrix_f64(&plus, &q) - mass_matrix_f64(&minus, &q)) / (2.0 * h);
    assert!(d_exact.amax() > 0.01, "the mass must matter");
    assert!(
        (&d_exact - &d_fd).amax() < 1e-7,
        "dA/dm:\n{d_exact}\n{d_fd}"
    );

    // The real part of the dual computation is the f64 result to the last bit.
    let mut data = Data::new(&dual);
    let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from(x)).collect();
    forward_kinematics(&dual, &mut data, &qd);
    crba(&dual, &mut data);
    assert_eq!(data.mass_matrix.map(|x| x.re), mass_matrix_f64(&base, &q));
}
