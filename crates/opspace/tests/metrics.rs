//! Operational-space metrics against identities, closed forms and brute force (SPEC §2-§3).

use artisan_dynamics::*;
use artisan_opspace::*;
use nalgebra::{DMatrix, DVector, Matrix2, SMatrix, SVector};
use proptest::prelude::*;
use std::path::PathBuf;

fn load(urdf: &str, tip: &str, locks: &[(&str, f64)]) -> Model {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let path = root.join(urdf);
    let beside = path.parent().unwrap().join("actuators.toml");
    let actuators = beside
        .is_file()
        .then(|| ActuatorTable::from_file(&beside).unwrap());
    RobotDescription::from_file(&path)
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some(tip.into()),
            locks: locks.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            actuators,
        })
        .unwrap()
}

fn puma3() -> Model {
    load(
        "puma560/puma560.urdf",
        "link6",
        &[("joint4", 0.0), ("joint5", 0.0), ("joint6", 0.0)],
    )
}
fn artisan() -> Model {
    load("artisan4/artisan4.urdf", "wrist", &[])
}
fn skew() -> Model {
    load("test/skew4.urdf", "tip", &[])
}

fn mid_config(model: &Model, u: &[f64]) -> Vec<f64> {
    model
        .joints()
        .iter()
        .zip(u)
        .map(|(j, &u)| {
            let (lo, hi) = if j.lower.is_finite() {
                (j.lower, j.upper)
            } else {
                (-3.0, 3.0)
            };
            lo + u * (hi - lo)
        })
        .collect()
}

fn eval<const M: usize>(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    settings: &Settings,
) -> Metrics<f64, M> {
    eval_request(model, q, qd, settings, Request::all())
}

fn eval_request<const M: usize>(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    settings: &Settings,
    request: Request,
) -> Metrics<f64, M> {
    let mut data = Data::new(model);
    let mut m = Metrics::<f64, M>::new(model);
    evaluate(
        model,
        &mut data,
        &mut m,
        settings,
        &CostWeights::default(),
        q,
        qd,
        request,
    );
    m
}

/// `Request::lambda()` (cheap singularity test) against `Request::all()` (exact test) at q:
/// the same flag and, where Λ is computed, the same Λ and Λ⁻¹ bit for bit; where it is not,
/// the exact conditioning below the threshold.
fn lambda_request_agrees_with_all<const M: usize>(
    model: &Model,
    q: &[f64],
    s: &Settings,
) -> Result<(), TestCaseError> {
    let qd = vec![0.0; model.nq()];
    let full = eval::<M>(model, q, &qd, s);
    let m = eval_request::<M>(model, q, &qd, s, Request::lambda());
    prop_assert_eq!(
        m.flags.kinematic_singularity,
        full.flags.kinematic_singularity
    );
    prop_assert_eq!(m.computed.lambda, full.computed.lambda);
    if m.computed.lambda {
        prop_assert_eq!(m.lambda, full.lambda);
        prop_assert_eq!(m.lambda_inv, full.lambda_inv);
        prop_assert!(!m.computed.spectrum);
    } else {
        prop_assert!(m.computed.conditioning && m.conditioning < s.singular_ratio);
        prop_assert_eq!(m.conditioning, full.conditioning);
    }
    Ok(())
}

fn jac<const M: usize>(m: &Metrics<f64, M>) -> DMatrix<f64> {
    DMatrix::from_fn(M, m.jt.nrows(), |a, i| m.jt[(i, a)])
}

fn mass_matrix(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    crba(model, &mut data);
    data.mass_matrix.clone()
}

#[test]
fn non_redundant_arm_has_jbar_equal_to_inverse_and_gbar_equal_to_g() {
    let model = puma3();
    let q = [0.3, -0.7, 0.9];
    let m = eval::<3>(&model, &q, &[0.2, -0.1, 0.3], &Settings::default());
    assert!(!m.flags.is_singular());
    let jinv = jac(&m).try_inverse().unwrap();
    let jbar = DMatrix::from_fn(3, 3, |i, a| m.jbar[(i, a)]);
    assert!((&jbar - &jinv).amax() < 1e-12 * jinv.amax(), "J̄ = J⁻¹");
    assert!(
        (&m.gbar - &m.g).amax() < 1e-10,
        "ḡ = g: {} vs {}",
        m.gbar,
        m.g
    );
    // And for the full PUMA with the 6-D task.
    let full = load("puma560/puma560.urdf", "link6", &[]);
    let m6 = eval::<6>(
        &full,
        &[0.3, -0.7, 0.9, 0.2, -0.4, 0.6],
        &[0.0; 6],
        &Settings::default(),
    );
    let jinv = jac(&m6).try_inverse().unwrap();
    let jbar = DMatrix::from_fn(6, 6, |i, a| m6.jbar[(i, a)]);
    assert!((&jbar - &jinv).amax() < 1e-10 * jinv.amax());
    assert!((&m6.gbar - &m6.g).amax() < 1e-9);
}

fn check_redundant(model: &Model, q: &[f64], qd: &[f64]) {
    let n = model.nq();
    let m = eval::<3>(model, q, qd, &Settings::default());
    assert!(!m.flags.is_singular(), "{:?}", m.flags);
    let j = jac(&m);
    let jbar = DMatrix::from_fn(n, 3, |i, a| m.jbar[(i, a)]);
    assert!(
        (&j * &jbar - DMatrix::identity(3, 3)).amax() < 1e-10,
        "J J̄ = I"
    );
    let nt = &m.n_t;
    assert!((nt * nt - nt).amax() < 1e-10, "Nᵀ is a projector");
    assert!((jbar.transpose() * nt).amax() < 1e-10, "J̄ᵀ Nᵀ = 0");
    // J̄ minimizes kinetic energy: J̄ᵀ A J̄ = Λ, and any other generalized inverse G = J̄ + N Z
    // (in particular Moore-Penrose J⁺) gives Gᵀ A G − Λ positive semi-definite.
    let a = mass_matrix(model, q);
    let lambda = DMatrix::from_fn(3, 3, |r, c| m.lambda[(r, c)]);
    assert!((jbar.transpose() * &a * &jbar - &lambda).amax() < 1e-9 * lambda.amax());
    let pinv = j.clone().pseudo_inverse(1e-14).unwrap();
    assert!((&j * &pinv - DMatrix::identity(3, 3)).amax() < 1e-10);
    let extra = pinv.transpose() * &a * &pinv - &lambda;
    let eig = extra.clone().symmetric_eigen().eigenvalues;
    assert!(
        eig.min() > -1e-9 * lambda.amax(),
        "Moore-Penrose must not beat J̄: {eig}"
    );
    assert!(
        eig.max() > 1e-6,
        "for a redundant arm J⁺ is strictly worse than J̄"
    );
    // Eq. 16: ẍ = J A⁻¹ (Γ − b − g) + J̇q̇ = E (Γ − b̄ − ḡ) for any Γ.
    let gamma = DVector::from_fn(n, |i, _| 10.0 * (i as f64 + 1.0).sin());
    let e = DMatrix::from_fn(3, n, |a, i| m.et[(i, a)]);
    let ainv = a.clone().try_inverse().unwrap();
    let h = DVector::from_column_slice(m.h.as_slice());
    let lhs = &j * &ainv * (&gamma - &m.b - &m.g) + h;
    let rhs = &e * (&gamma - &m.bbar - &m.gbar);
    assert!(
        (&lhs - &rhs).amax() < 1e-9 * (1.0 + lhs.amax()),
        "eq. 16: {lhs} vs {rhs}"
    );
    // E ḡ = E g (the identity the polytope's centre uses).
    assert!((&e * &m.gbar - &e * &m.g).amax() < 1e-9);
}

#[test]
fn redundant_arm_identities() {
    let art = artisan();
    check_redundant(
        &art,
        &mid_config(&art, &[0.3, 0.6, 0.7, 0.35]),
        &[0.5, -1.0, 0.8, 1.2],
    );
    let sk = skew();
    check_redundant(
        &sk,
        &mid_config(&sk, &[0.2, 0.7, 0.4, 0.9]),
        &[0.8, -1.1, 0.3, 1.7],
    );
}

/// Λ of the planar 2R arm (task: x and z of the tip) against J⁻ᵀ A J⁻¹ from the textbook
/// J and A; the stretched arm (q2 = 0) is flagged singular, with no NaN.
#[test]
fn planar_2r_lambda_closed_form_and_singularity() {
    let model = load("planar2r/planar2r.urdf", "tip", &[]);
    let (l1, l2, m1, m2) = (1.0f64, 0.8f64, 2.0, 1.5);
    let (c2, i1, i2) = (l2 / 2.0, m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let mut data = Data::new(&model);
    let mut m = Metrics::<f64, 2>::with_rows(&model, [0, 2]);
    for &(q1, q2) in &[(0.3, 1.2), (-1.0, -2.0), (2.0, 0.4)] {
        evaluate(
            &model,
            &mut data,
            &mut m,
            &Settings::default(),
            &CostWeights::default(),
            &[q1, q2],
            &[0.0, 0.0],
            Request::all(),
        );
        let (s1, c1_, s12, c12) = (
            f64::sin(q1),
            f64::cos(q1),
            f64::sin(q1 + q2),
            f64::cos(q1 + q2),
        );
        let j = Matrix2::new(
            -l1 * s1 - l2 * s12,
            -l2 * s12,
            l1 * c1_ + l2 * c12,
            l2 * c12,
        );
        let a11 = i1 + i2 + m1 * 0.25 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * q2.cos());
        let a12 = i2 + m2 * (c2 * c2 + l1 * c2 * q2.cos());
        let a = Matrix2::new(a11, a12, a12, i2 + m2 * c2 * c2);
        let jinv = j.try_inverse().unwrap();
        let lambda = jinv.transpose() * a * jinv;
        assert!(
            (m.lambda - lambda).amax() < 1e-11 * lambda.amax(),
            "{} vs {}",
            m.lambda,
            lambda
        );
        assert!((m.mean_effective_inertia - lambda.trace() / 2.0).abs() < 1e-11 * lambda.amax());
    }
    evaluate(
        &model,
        &mut data,
        &mut m,
        &Settings::default(),
        &CostWeights::default(),
        &[0.4, 0.0],
        &[0.0, 0.0],
        Request::all(),
    );
    assert!(m.flags.kinematic_singularity && !m.computed.lambda);
    // r comes from the Gram matrix W J Jᵀ W, so its floor at an exact singularity is about √ε.
    assert!(
        m.conditioning.is_finite() && m.conditioning < 1e-7,
        "{}",
        m.conditioning
    );
}

/// Unit directions spread evenly on the sphere (Fibonacci lattice).
fn sphere(k: usize) -> impl Iterator<Item = SVector<f64, 3>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..k).map(move |i| {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / k as f64;
        let r = (1.0 - z * z).sqrt();
        let t = golden * i as f64;
        SVector::<f64, 3>::new(r * t.cos(), r * t.sin(), z)
    })
}

/// min over sampled directions of the support distance Σ|uᵀe_i| − |uᵀc| (an upper bound of
/// a_min that tends to it as the sampling gets dense).
fn brute_force_a_min(model: &Model, m: &Metrics<f64, 3>, k: usize) -> f64 {
    let n = model.nq();
    let dirs: Vec<SVector<f64, 3>> = (0..n)
        .map(|i| SVector::from_fn(|a, _| m.et[(i, a)]))
        .collect();
    let c: SVector<f64, 3> = dirs.iter().zip(m.g.iter()).map(|(d, &g)| d * g).sum();
    sphere(k)
        .map(|u| {
            let s: f64 = dirs
                .iter()
                .zip(model.joints())
                .map(|(d, j)| (u.dot(d) * j.actuator.peak_torque).abs())
                .sum();
            s - u.dot(&c).abs()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_min_matches_brute_force_over_sphere_directions() {
    for model in [artisan(), puma3()] {
        let n = model.nq();
        for u in [[0.3, 0.6, 0.7, 0.35], [0.55, 0.4, 0.2, 0.8]] {
            let q = mid_config(&model, &u[..n]);
            let m = eval::<3>(&model, &q, &vec![0.0; n], &Settings::default());
            let k = 200_000;
            let brute = brute_force_a_min(&model, &m, k);
            // The sampled minimum is an upper bound of the facet minimum (a missed facet would
            // show as brute < a_min), within the sampling error: the support distance is
            // Lipschitz with constant Σ‖e_i‖ + ‖c‖ and every direction is within ρ ≈ √(4π/k)
            // rad of a sample.
            let lip: f64 = (0..n)
                .map(|i| m.et.row(i).norm() * model.joints()[i].actuator.peak_torque)
                .sum::<f64>()
                + (0..n)
                    .map(|i| m.et.row(i).transpose() * m.g[i])
                    .sum::<SVector<f64, 3>>()
                    .norm();
            let rho = (4.0 * std::f64::consts::PI / k as f64).sqrt();
            assert!(
                brute >= m.a_min - 1e-9 * brute.abs(),
                "{brute} < {}",
                m.a_min
            );
            assert!(
                brute - m.a_min <= lip * rho,
                "{brute} vs {} (bound {})",
                m.a_min,
                lip * rho
            );
            assert!(m.a_min > 0.0);
        }
    }
}

#[test]
fn isotropic_bound_is_below_a_min_without_gravity_and_weak_arms_cannot_hold() {
    let mut model = artisan();
    let q = mid_config(&model, &[0.3, 0.6, 0.7, 0.35]);
    model.set_gravity(nalgebra::Vector3::zeros());
    let m = eval::<3>(&model, &q, &[0.0; 4], &Settings::default());
    let smin = m.sigma_e0[0];
    assert!(
        smin > 0.0 && smin <= m.a_min + 1e-12,
        "σ_min(E0) = {smin}, a_min = {}",
        m.a_min
    );
    let mut weak = artisan();
    for j in weak.joints_mut() {
        j.actuator.peak_torque *= 0.02;
    }
    let m = eval::<3>(&weak, &q, &[0.0; 4], &Settings::default());
    assert!(m.a_min <= 0.0 && m.flags.cannot_hold, "a_min = {}", m.a_min);
    assert!(m.flags.any() && !m.flags.is_singular());
}

#[test]
fn velocity_bounds_are_below_static_bounds() {
    for model in [artisan(), puma3(), skew()] {
        let n = model.nq();
        let q = mid_config(&model, &[0.45, 0.3, 0.6, 0.5][..n]);
        let m = eval::<3>(&model, &q, &vec![0.0; n], &Settings::default());
        for i in 0..n {
            assert!(
                m.nv[i] <= m.n0[i] && m.beta[i] > 0.0,
                "joint {i}: Nv {} N0 {}",
                m.nv[i],
                m.n0[i]
            );
        }
        assert!(m.a_min_v <= m.a_min);
        assert!(m.norm_ev <= m.norm_e0);
    }
}

#[test]
fn jacobi_eigen_matches_nalgebra() {
    let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| ((i * 7 + j * 3) as f64).sin());
    let spd = a * a.transpose() + SMatrix::<f64, 6, 6>::identity() * 1e-3;
    let mut v = SMatrix::<f64, 6, 6>::zeros();
    let w = symmetric_eigen(&spd, Some(&mut v));
    let mut reference: Vec<f64> = spd.symmetric_eigen().eigenvalues.iter().copied().collect();
    reference.sort_by(f64::total_cmp);
    for (x, y) in w.iter().zip(&reference) {
        assert!((x - y).abs() < 1e-12 * reference[5], "{x} vs {y}");
    }
    // A V = V diag(w), Vᵀ V = I.
    assert!((spd * v - v * SMatrix::from_diagonal(&w)).amax() < 1e-12 * reference[5]);
    assert!((v.transpose() * v - SMatrix::<f64, 6, 6>::identity()).amax() < 1e-13);
}

#[test]
fn a_request_computes_only_what_it_needs() {
    let model = artisan();
    let q = mid_config(&model, &[0.3, 0.6, 0.7, 0.35]);
    let mut data = Data::new(&model);
    let mut m = Metrics::<f64, 3>::new(&model);
    let w = CostWeights::default();
    evaluate(
        &model,
        &mut data,
        &mut m,
        &Settings::default(),
        &w,
        &q,
        &[0.0; 4],
        Request::lambda(),
    );
    assert!(m.computed.lambda && !m.computed.jbar && !m.computed.accel && !m.computed.velocity);
    let only_c1 = CostWeights {
        alpha: [1.0; 3],
        w: [1.0, 0.0, 0.0],
    };
    evaluate(
        &model,
        &mut data,
        &mut m,
        &Settings::default(),
        &only_c1,
        &q,
        &[0.0; 4],
        Request::cost(&only_c1),
    );
    assert!(m.computed.cost && m.computed.lambda && !m.computed.accel && !m.computed.velocity);
    assert!((m.cost - (m.norm_lambda + m.kappa_lambda)).abs() < 1e-12);
    evaluate(
        &model,
        &mut data,
        &mut m,
        &Settings::default(),
        &w,
        &q,
        &[0.0; 4],
        Request::polytope(),
    );
    assert!(m.computed.polytope && !m.computed.lambda && !m.computed.velocity);
}

/// The cost is differentiable in a design parameter by dual numbers through `evaluate`, at a
/// configuration where no torque bound sits at its kink max(·, 0).
#[test]
fn cost_derivative_by_dual_numbers_matches_finite_differences() {
    use num_dual::Dual64;
    let base = artisan();
    let q = mid_config(&base, &[0.5, 0.7, 0.45, 0.5]);
    // C3 is off: at full speed on every joint Nv saturates here (see velocity_bounds tests).
    let weights = CostWeights {
        alpha: [0.5, 2.0, 1.0],
        w: [1.0, 3.0, 0.0],
    };
    let run = |model: &Model| {
        let mut data = Data::new(model);
        let mut m = Metrics::<f64, 3>::new(model);
        evaluate(
            model,
            &mut data,
            &mut m,
            &Settings::default(),
            &weights,
            &q,
            &[0.0; 4],
            Request::all(),
        );
        m
    };
    let flags = run(&base).flags;
    assert!(
        !flags.cannot_hold && !flags.torque_saturated && !flags.is_singular(),
        "{flags:?}"
    );
    let cost = |model: &Model| run(model).cost;
    let mut dual = base.cast::<Dual64>();
    let x = dual.joints()[2].origin_translation.z.re;
    dual.joints_mut()[2].origin_translation.z = Dual64::new(x, 1.0);
    let mut data = Data::new(&dual);
    let mut m = Metrics::<Dual64, 3>::new(&dual);
    let qd: Vec<Dual64> = q.iter().map(|&v| Dual64::from(v)).collect();
    evaluate(
        &dual,
        &mut data,
        &mut m,
        &Settings::default(),
        &weights,
        &qd,
        &[Dual64::from(0.0); 4],
        Request::all(),
    );
    let h = 1e-6;
    let (mut p, mut mm) = (base.clone(), base.clone());
    p.joints_mut()[2].origin_translation.z += h;
    mm.joints_mut()[2].origin_translation.z -= h;
    let fd = (cost(&p) - cost(&mm)) / (2.0 * h);
    assert!(fd.abs() > 1e-3, "the link length must matter: {fd}");
    assert!(
        (m.cost.eps - fd).abs() < 1e-5 * fd.abs().max(1.0),
        "{} vs {fd}",
        m.cost.eps
    );
    // Same value as the f64 run (to rounding: Jacobi's exact-zero tests see the dual part).
    assert!((m.cost.re - cost(&base)).abs() < 1e-12 * cost(&base));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Nothing non-finite leaves `evaluate` unflagged.
    #[test]
    fn unflagged_results_are_finite(u in proptest::collection::vec(0.0f64..1.0, 4)) {
        let model = artisan();
        let q = mid_config(&model, &u);
        let m = eval::<3>(&model, &q, &[0.3, -0.2, 0.1, 0.4], &Settings::default());
        if !m.flags.is_singular() {
            let values = [m.norm_lambda, m.kappa_lambda, m.norm_e0, m.norm_ev, m.a_min, m.a_min_v, m.cost];
            if !m.flags.torque_saturated && !m.flags.torque_saturated_at_speed {
                prop_assert!(values.iter().all(|v| v.is_finite()), "{:?}", values);
            }
            prop_assert!(m.lambda.iter().chain(m.jbar.iter()).chain(m.n_t.iter()).all(|v| v.is_finite()));
        }
    }
}

proptest! {
    /// The closed-form 2×2 and 3×3 eigenvalues agree with nalgebra's QR-based solver to ε‖A‖.
    #[test]
    fn closed_form_eigenvalues_match_nalgebra(v in proptest::collection::vec(-3.0f64..3.0, 9), scale in -6i32..6) {
        let a = SMatrix::<f64, 3, 3>::from_fn(|i, j| v[i * 3 + j]) * 10f64.powi(scale);
        let sym = a + a.transpose();
        let w = symmetric_eigenvalues(&sym);
        let mut r: Vec<f64> = sym.symmetric_eigen().eigenvalues.iter().copied().collect();
        r.sort_by(f64::total_cmp);
        let tol = 1e-13 * sym.norm();
        for k in 0..3 {
            prop_assert!((w[k] - r[k]).abs() <= tol, "{} vs {}", w, r[k]);
        }
        let b = sym.fixed_view::<2, 2>(0, 0).into_owned();
        let w2 = symmetric_eigenvalues(&b);
        let mut r2: Vec<f64> = b.symmetric_eigen().eigenvalues.iter().copied().collect();
        r2.sort_by(f64::total_cmp);
        prop_assert!((w2[0] - r2[0]).abs() <= tol && (w2[1] - r2[1]).abs() <= tol);
    }
}

proptest! {
    /// The 3×3 closed form keeps an absolute error of O(ε‖A‖) near a double eigenvalue (a pair
    /// 10⁻¹⁶..1 apart, above or below the third, random rotation): the trigonometric formula
    /// alone reaches ~3e7 ε‖A‖ there, since acos amplifies the rounding by 1/√(1 − r²).
    #[test]
    fn closed_form_eigenvalues_accurate_near_a_double_one(
        v in proptest::collection::vec(-1.0f64..1.0, 9),
        pair in -3.0f64..3.0,
        third in -3.0f64..3.0,
        log_gap in -16.0f64..0.0,
    ) {
        let q = DMatrix::<f64>::from_fn(3, 3, |i, j| v[i * 3 + j]).qr().q();
        let q = SMatrix::<f64, 3, 3>::from_fn(|i, j| q[(i, j)]);
        let mut d = [pair, pair + 10f64.powf(log_gap) * pair.abs().max(1.0), third];
        let a = q * SMatrix::<f64, 3, 3>::from_diagonal(&SVector::from(d)) * q.transpose();
        d.sort_by(f64::total_cmp);
        let w = symmetric_eigenvalues(&a);
        let scale = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for k in 0..3 {
            prop_assert!((w[k] - d[k]).abs() <= 16.0 * f64::EPSILON * scale, "{w} vs {d:?}");
        }
    }
}

/// β (and so Nv) of the 6-joint PUMA, whose sign enumeration goes through the polarization of
/// the quadratic velocity term, against a direct enumeration of all 32 sign vectors with
/// b̄ = Jᵀ J̄ᵀ b − Jᵀ Λ h from RNEA and J̇q̇.
#[test]
fn polarized_velocity_bounds_match_direct_enumeration() {
    let model = load("puma560/puma560.urdf", "link6", &[]);
    let q = [0.3, -0.7, 0.9, 0.2, -0.4, 0.6];
    let m = eval::<6>(&model, &q, &[0.0; 6], &Settings::default());
    let n = 6;
    let jt = DMatrix::from_fn(n, 6, |i, a| m.jt[(i, a)]);
    let jbar = DMatrix::from_fn(n, 6, |i, a| m.jbar[(i, a)]);
    let lambda = DMatrix::from_fn(6, 6, |r, c| m.lambda[(r, c)]);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let mut beta = vec![0.0f64; n];
    for mask in 0..32usize {
        let qd: Vec<f64> = (0..n)
            .map(|i| {
                let s = if i > 0 && mask & (1 << (i - 1)) != 0 {
                    -1.0
                } else {
                    1.0
                };
                s * model.joints()[i].actuator.max_speed
            })
            .collect();
        coriolis_centrifugal(&model, &mut data, &qd);
        let b = data.coriolis.clone();
        let h = DVector::from_column_slice(
            jdot_qd(&model, &mut data, &qd, &nalgebra::Vector3::zeros()).as_slice(),
        );
        let bbar = &jt * (jbar.transpose() * &b) - &jt * (&lambda * &h);
        for (b, x) in beta.iter_mut().zip(bbar.iter()) {
            *b = b.max(x.abs());
        }
    }
    for (i, (&ours, &direct)) in m.beta.iter().zip(&beta).enumerate() {
        assert!(
            (ours - direct).abs() < 1e-9 * direct.max(1.0),
            "joint {i}: {ours} vs {direct}"
        );
    }
}

proptest! {
    /// The tridiagonal-QL eigenvalues (m = 6) match nalgebra's; the null vector of 5 vectors
    /// in R⁶ is a unit vector orthogonal to all of them.
    #[test]
    fn six_by_six_eigenvalues_and_null_vectors(v in proptest::collection::vec(-3.0f64..3.0, 36)) {
        let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| v[i * 6 + j]);
        let sym = a + a.transpose();
        let w = symmetric_eigenvalues(&sym);
        let mut r: Vec<f64> = sym.symmetric_eigen().eigenvalues.iter().copied().collect();
        r.sort_by(f64::total_cmp);
        for k in 0..6 {
            prop_assert!((w[k] - r[k]).abs() <= 1e-12 * sym.norm(), "{} vs {:?}", w, r);
        }
        let rows: Vec<SVector<f64, 6>> = (0..5).map(|i| a.row(i).transpose()).collect();
        let u = null_vector(&rows);
        prop_assert!((u.norm() - 1.0).abs() < 1e-12);
        for r in &rows {
            prop_assert!(u.dot(r).abs() < 1e-11 * r.norm());
        }
    }
}

proptest! {
    /// The cheap singularity certificate 1/(tr G tr G⁻¹) never passes a matrix whose exact eigenvalue
    /// ratio is below the threshold, and passes well-conditioned ones (eigenvalues chosen,
    /// random rotation). 3×3 and 6×6.
    #[test]
    fn conditioning_certificate_is_sound(
        logs in proptest::collection::vec(-9.0f64..0.0, 6),
        angles in proptest::collection::vec(-3.2f64..3.2, 6),
        ratio_exp in 1.0f64..8.0,
    ) {
        let ratio2 = 10f64.powf(-ratio_exp);
        let rot3 = nalgebra::Rotation3::from_euler_angles(angles[0], angles[1], angles[2]);
        let d3 = SMatrix::<f64, 3, 3>::from_diagonal(&SVector::from_fn(|i, _| 10f64.powf(logs[i])));
        let g3 = rot3.matrix() * d3 * rot3.matrix().transpose();
        let exact3 = 10f64.powf(logs[..3].iter().copied().fold(f64::INFINITY, f64::min)
            - logs[..3].iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let certain3 = certainly_well_conditioned(&g3, ratio2);
        prop_assert!(!certain3 || exact3 >= ratio2 * (1.0 - 1e-9), "{exact3} < {ratio2}");
        // tr G tr G⁻¹ ≤ m²/ratio: certified once the ratio clears the threshold by 2m².
        prop_assert!(exact3 <= 18.0 * ratio2 * (1.0 + 1e-9) || certain3, "{exact3} vs {ratio2}");
        // 6×6: a block rotation of two 3×3 blocks mixed by a Givens rotation.
        let mut q6 = SMatrix::<f64, 6, 6>::identity();
        q6.fixed_view_mut::<3, 3>(0, 0).copy_from(rot3.matrix());
        let rot_b = nalgebra::Rotation3::from_euler_angles(angles[3], angles[4], angles[5]);
        q6.fixed_view_mut::<3, 3>(3, 3).copy_from(rot_b.matrix());
        let (s, c) = angles[3].sin_cos();
        let mut giv = SMatrix::<f64, 6, 6>::identity();
        giv[(0, 0)] = c; giv[(0, 5)] = -s; giv[(5, 0)] = s; giv[(5, 5)] = c;
        let q6 = giv * q6;
        let d6 = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from_fn(|i, _| 10f64.powf(logs[i])));
        let g6 = q6 * d6 * q6.transpose();
        let lmin = logs.iter().copied().fold(f64::INFINITY, f64::min);
        let lmax = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let exact6 = 10f64.powf(lmin - lmax);
        let certain6 = certainly_well_conditioned(&g6, ratio2);
        prop_assert!(!certain6 || exact6 >= ratio2 * (1.0 - 1e-9));
        prop_assert!(exact6 <= 72.0 * ratio2 * (1.0 + 1e-9) || certain6, "{exact6} vs {ratio2}");
    }

    /// The SPD inverse agrees with nalgebra's LU inverse and refuses indefinite matrices.
    #[test]
    fn spd_inverse_matches_lu(v in proptest::collection::vec(-2.0f64..2.0, 36), shift in -1.0f64..3.0) {
        let a3 = SMatrix::<f64, 3, 3>::from_fn(|i, j| v[i * 3 + j]);
        let s3 = a3 * a3.transpose() + SMatrix::<f64, 3, 3>::identity() * shift;
        let a6 = SMatrix::<f64, 6, 6>::from_fn(|i, j| v[i * 6 + j]);
        let s6 = a6 * a6.transpose() + SMatrix::<f64, 6, 6>::identity() * shift;
        for (pd, inv, lu, norm) in [
            (s3.symmetric_eigen().eigenvalues.min() > 0.0, spd_inverse(&s3).map(|m| m.norm()),
             s3.try_inverse().map(|m| m.norm()), s3.norm()),
            (s6.symmetric_eigen().eigenvalues.min() > 0.0, spd_inverse(&s6).map(|m| m.norm()),
             s6.try_inverse().map(|m| m.norm()), s6.norm()),
        ] {
            prop_assert_eq!(inv.is_some(), pd);
            if let (Some(a), Some(b)) = (inv, lu) {
                // Condition-number-sized tolerance: ‖Δ(A⁻¹)‖ ≲ ε κ ‖A⁻¹‖.
                let kappa = a * norm;
                prop_assert!((a - b).abs() <= 1e-12 * kappa * b.max(1.0), "{a} vs {b}");
            }
        }
        if let Some(i3) = spd_inverse(&s3) {
            let e = (s3 * i3 - SMatrix::<f64, 3, 3>::identity()).norm();
            prop_assert!(e <= 1e-10 * i3.norm() * s3.norm(), "{e}");
        }
    }

    /// The SPD inverse is as accurate as a Cholesky inverse on ill-conditioned matrices
    /// (κ up to 1e12, the eigenvalues between the extremes spread at random, so often two of
    /// three are small), rows 3..6 scaled as in a 6-D Λ⁻¹ (linear and angular rows in other
    /// units): error ≤ 4 ε κ (measured ≤ 0.8 ε κ). The 3×3 determinant by cofactor expansion
    /// fails this by up to 1e8 (and then calls positive-definite matrices indefinite).
    #[test]
    fn spd_inverse_accurate_when_ill_conditioned(
        v in proptest::collection::vec(-1.0f64..1.0, 36),
        logs in proptest::collection::vec(0.0f64..1.0, 6),
        log_kappa in 0.0f64..12.0,
        log_scale in -3.0f64..3.0,
    ) {
        spd_inverse_error_within::<3>(&v, &logs, log_kappa, 0.0)?;
        spd_inverse_error_within::<6>(&v, &logs, log_kappa, log_scale)?;
    }

    /// The singularity flag of a request without the conditioning group (cheap certificate)
    /// equals the flag of the exact test, and the results it computes agree bit for bit,
    /// over configurations that include near-singular ones (threshold raised to 0.1).
    #[test]
    fn cheap_singularity_test_agrees_with_exact(u in proptest::collection::vec(0.0f64..1.0, 4)) {
        let model = artisan();
        let q = mid_config(&model, &u);
        lambda_request_agrees_with_all::<3>(&model, &q, &Settings::default().with_singular_ratio(0.1))?;
    }
}

proptest! {
    /// The same for the 6-D task of the PUMA 560 (all six joints), where the certificate is
    /// taken from Λ and the mass matrix after Λ is formed: the flag equals the exact test's
    /// and Λ agrees bit for bit, at thresholds that make a good share of the workspace
    /// singular and at the default, half of the cases close to the wrist singularity.
    #[test]
    fn lambda_certificate_agrees_with_exact_for_six_rows(
        u in proptest::collection::vec(0.0f64..1.0, 6),
        wrist in -5.0f64..0.0,
        near_wrist_singularity in proptest::bool::ANY,
        ratio in prop_oneof![Just(1e-4), Just(1e-3), Just(0.02), Just(0.05), Just(0.2)],
    ) {
        let model = load("puma560/puma560.urdf", "link6", &[]);
        let mut q = mid_config(&model, &u);
        if near_wrist_singularity {
            // θ5 = ±10^wrist: σ_min/σ_max sweeps decades across the thresholds.
            q[4] = 10f64.powf(wrist).copysign(u[4] - 0.5);
        }
        lambda_request_agrees_with_all::<6>(&model, &q, &Settings::default().with_singular_ratio(ratio))?;
    }
}

/// With two of the four joints saturated at full speed (Nv_i = 0), Ev (3×4) has rank 2: its
/// smallest singular value is exactly 0 and κ(Ev) = ∞, not the rounding noise the Gram
/// route leaves (~√ε σ_max, κ ~ 1e8); the other singular values stay those of the two
/// active columns.
#[test]
fn saturated_joints_make_ev_exactly_rank_deficient() {
    let model = artisan();
    let q = [0.0, -0.7, 0.9, 0.5];
    let m = eval::<3>(&model, &q, &[0.0; 4], &Settings::default());
    let active: Vec<usize> = (0..4).filter(|&i| m.nv[i] > 0.0).collect();
    assert_eq!(active.len(), 2, "Nv = {}", m.nv);
    assert!(m.flags.torque_saturated_at_speed);
    assert_eq!(m.sigma_ev[0], 0.0);
    assert!(m.kappa_ev.is_infinite() && m.cost_terms[2].is_infinite());
    // The nonzero singular values are those of the 3×2 matrix of the active columns.
    let cols = DMatrix::from_fn(3, 2, |a, c| m.evt[(active[c], a)]);
    let sv = cols.singular_values();
    let (hi, lo) = (sv.max(), sv.min());
    assert!((m.sigma_ev[2] - hi).abs() <= 1e-12 * hi);
    assert!(
        (m.sigma_ev[1] - lo).abs() <= 1e-13 * hi,
        "{} vs {lo}",
        m.sigma_ev[1]
    );
    assert!((m.norm_ev - hi).abs() <= 1e-12 * hi);
}

/// With its yaw joint saturated at speed (Nv₁ = 0) the ARTISAN-like arm's other three columns of
/// W E Nv are pitch joints, whose torques accelerate the point only in the arm's vertical plane
/// (A couples no pitch joint to the yaw joint): Ev has rank 2 although three joints are active.
/// σ_min(Ev) is then 0 and κ(Ev) ∞, not the rounding noise (~6e-8 σ_max, κ ≈ 1e8, or ∞,
/// depending on the last bits) of the Gram route; and no finite κ(E0) or κ(Ev) is beyond what
/// the Gram route resolves.
#[test]
fn structurally_rank_deficient_ev_reads_infinite() {
    let model = artisan();
    let mut yaw_saturated = 0;
    let resolvable = 1.0 / (32.0 * f64::EPSILON).sqrt();
    for q in random_configs(&model, 2000, 3) {
        let m = eval::<3>(&model, &q, &[0.0; 4], &Settings::default());
        if m.flags.is_singular() {
            continue;
        }
        if m.nv[0] == 0.0 && m.nv.iter().filter(|&&x| x > 0.0).count() == 3 {
            yaw_saturated += 1;
            assert_eq!(m.sigma_ev[0], 0.0, "q = {q:?}: σ(Ev) = {}", m.sigma_ev);
            assert!(m.kappa_ev.is_infinite() && m.flags.ev_rank_deficient);
        }
        for k in [m.kappa_e0, m.kappa_ev] {
            assert!(k.is_infinite() || k <= resolvable, "κ = {k:e} at q = {q:?}");
        }
    }
    assert!(
        yaw_saturated >= 20,
        "only {yaw_saturated} configurations with the yaw joint saturated"
    );
}

/// The PUMA 560's elbow stretched straight (wrist locked): σ_min(J) = 0 at q₃ = Q3_STRETCHED.
const Q3_STRETCHED: f64 = -1.523_959_421_313_520_6;

/// A singularity threshold below what the Gram route resolves is refused by `validate`; used
/// anyway (straight into `evaluate`), a numerically singular Λ⁻¹ near the stretched elbow is
/// flagged instead of giving Λ negative eigenvalues (inverting it there reads ‖Λ‖ = −1.4e17 and
/// a negative cost).
#[test]
fn numerically_singular_lambda_is_flagged() {
    for r in [0.0, 1e-8] {
        assert!(Settings::default()
            .with_singular_ratio(r)
            .validate()
            .is_err());
    }
    for r in [1e-7, 1e-4] {
        assert!(Settings::default()
            .with_singular_ratio(r)
            .validate()
            .is_ok());
    }
    let model = puma3();
    let s = Settings::default().with_singular_ratio(0.0);
    let w = CostWeights {
        alpha: [1.0; 3],
        w: [1.0, 0.0, 0.0],
    };
    for dq in [1e-6, -1e-7, 1e-8, 1e-9, 1e-10, 1e-12] {
        let q = [0.3, 0.4, Q3_STRETCHED + dq];
        let m = eval_cost::<3>(&model, &q, &s, &w);
        let sane = m.norm_lambda > 0.0 && m.norm_lambda.is_finite() && m.kappa_lambda >= 1.0;
        assert!(
            m.flags.kinematic_singularity || sane,
            "dq {dq:e}: ‖Λ‖ {:e}",
            m.norm_lambda
        );
        assert!(m.flags.kinematic_singularity || m.cost > 0.0);
    }
}

/// Near the stretched elbow at the lowest accepted threshold E0's smallest singular value is
/// below resolution while every N0_i > 0: κ(E0) = ∞ is flagged, and with α₂ = 0 the cost term
/// C2 = 1/‖E0‖ stays finite (α₂ κ(E0) taken as 0·∞ would be NaN).
#[test]
fn unresolved_e0_is_flagged_and_a_zero_alpha_ignores_it() {
    let model = puma3();
    let s = Settings::default().with_singular_ratio(1e-7);
    let q = [0.3, 0.4, Q3_STRETCHED + 1e-5];
    for alpha2 in [1.0, 0.0] {
        let w = CostWeights {
            alpha: [1.0, alpha2, 1.0],
            w: [0.0, 1.0, 0.0],
        };
        let m = eval_cost::<3>(&model, &q, &s, &w);
        assert!(
            !m.flags.is_singular() && !m.flags.torque_saturated,
            "{:?}",
            m.flags
        );
        assert!(
            m.kappa_e0.is_infinite() && m.flags.e0_rank_deficient,
            "κ(E0) {}",
            m.kappa_e0
        );
        if alpha2 == 0.0 {
            assert!((m.cost_terms[1] - 1.0 / m.norm_e0).abs() <= 1e-15 * m.cost_terms[1]);
        }
    }
}

/// A one-row task (M = 1): the zonotope is the interval c ± Σ τᵢ|E₁ᵢ|, so
/// a_min = Σ τᵢ|E₁ᵢ| − |E g| (no facet normals to enumerate; an empty minimum would read 0,
/// with cannot_hold).
#[test]
fn one_row_task_a_min_is_the_interval_radius() {
    let model = load("planar2r/planar2r_horizontal.urdf", "tip", &[]);
    let mut data = Data::new(&model);
    let mut m = Metrics::<f64, 1>::with_rows(&model, [0]);
    let (s, w) = (Settings::default(), CostWeights::default());
    evaluate(
        &model,
        &mut data,
        &mut m,
        &s,
        &w,
        &[0.3, 1.2],
        &[0.0; 2],
        Request::all(),
    );
    let c: f64 = (0..2).map(|i| m.et[(i, 0)] * m.g[i]).sum();
    let reach: f64 = (0..2)
        .map(|i| model.joints()[i].actuator.peak_torque * m.et[(i, 0)].abs())
        .sum();
    assert!(
        (m.a_min - (reach - c.abs())).abs() <= 1e-12 * reach,
        "a_min {}",
        m.a_min
    );
    assert!(m.a_min > 0.0 && !m.flags.cannot_hold);
}

/// Dual-number eigenvalues at an exact double eigenvalue have finite dual parts (√(h² + r²) at
/// 0 gave 0·∞ = NaN): for a 2×2 and for the 3×3 closed form, whose pair then carries the mean of
/// the two directional derivatives (0.3 and −0.2 here), and the trace is kept.
#[test]
fn dual_eigenvalues_are_finite_at_a_double_eigenvalue() {
    use num_dual::Dual64;
    let d = |re: f64, eps: f64| Dual64::new(re, eps);
    let two = SMatrix::<Dual64, 2, 2>::new(d(1.0, 0.3), d(0.0, 0.1), d(0.0, 0.1), d(1.0, -0.2));
    let w2 = symmetric_eigenvalues(&two);
    assert!(
        w2.iter().all(|x| x.re == 1.0 && x.eps.is_finite()),
        "{w2:?}"
    );
    let da = [[0.3, 0.1, 0.2], [0.1, -0.2, 0.05], [0.2, 0.05, 0.7]];
    let a = SMatrix::<Dual64, 3, 3>::from_fn(|i, j| {
        d(if i == j { [1.0, 1.0, 2.0][i] } else { 0.0 }, da[i][j])
    });
    let w3 = symmetric_eigenvalues(&a);
    assert!(w3.iter().all(|x| x.eps.is_finite()), "{w3:?}");
    assert!((w3[0].eps - 0.05).abs() < 1e-12 && (w3[1].eps - 0.05).abs() < 1e-12);
    assert!((w3.iter().map(|x| x.eps).sum::<f64>() - 0.8).abs() < 1e-12);
}

/// σ(E0) and σ(Ev) against nalgebra's SVD of the same matrices over random configurations of
/// the 6-D PUMA (κ(E0) up to ~1e4 there) and of the ARTISAN-like arm (where many configurations
/// have only two joints with torque left at speed, the two-column path): every nonzero σᵢ within
/// 64 ε σ_max of the SVD's, i.e. κ to 64 ε κ, as a backward-stable SVD gives. The Gram route
/// alone is off by O(ε κ²) (1.6e-8 relative at κ = 1.1e4) and fails it.
#[test]
fn acceleration_singular_values_match_an_svd() {
    let puma = load("puma560/puma560.urdf", "link6", &[]);
    assert!(singular_values_match_an_svd::<6>(&puma, 400, 11) >= 50);
    assert!(singular_values_match_an_svd::<3>(&artisan(), 2000, 5) >= 50);
}

/// How many matrices with κ ≥ 100 over their nonzero σ [`acceleration_singular_values_match_an_svd`] checked.
fn singular_values_match_an_svd<const M: usize>(model: &Model, count: usize, seed: u64) -> usize {
    let mut checked = 0;
    for q in random_configs(model, count, seed) {
        let m = eval::<M>(model, &q, &vec![0.0; model.nq()], &Settings::default());
        if m.flags.is_singular() || !m.computed.accel || !m.computed.velocity {
            continue;
        }
        for (sigma, et) in [(&m.sigma_e0, &m.e0t), (&m.sigma_ev, &m.evt)] {
            let b = DMatrix::from_fn(et.nrows(), M, |i, a| et[(i, a)]);
            let mut sv: Vec<f64> = b.singular_values().iter().copied().collect();
            sv.sort_by(f64::total_cmp);
            let top = sv[M - 1];
            // The SVD's rounding-level values are the structural zeros σ sets exactly.
            let Some(first) = sv.iter().position(|&x| x > 1e-12 * top) else {
                continue; // every joint saturated: a zero matrix
            };
            if top / sv[first] < 100.0 {
                continue;
            }
            for i in 0..M {
                let want = if i < first { 0.0 } else { sv[i] };
                let err = (sigma[i] - want).abs() / (f64::EPSILON * top);
                assert!(
                    err <= 64.0,
                    "q {q:?}: σ{i} {} against {want:e} ({err:.1} ε σ_max)",
                    sigma[i]
                );
            }
            checked += 1;
        }
    }
    checked
}

/// `spd_inverse` of Q D Qᵀ (Q from the QR of `v`, D from 1 down to 10^-log_kappa) with rows
/// and columns ≥ 3 scaled by 10^log_scale, against nalgebra's Cholesky inverse.
fn spd_inverse_error_within<const M: usize>(
    v: &[f64],
    logs: &[f64],
    log_kappa: f64,
    log_scale: f64,
) -> Result<(), TestCaseError> {
    let qd = DMatrix::<f64>::from_fn(M, M, |i, j| v[i * M + j]).qr().q();
    let q = SMatrix::<f64, M, M>::from_fn(|i, j| qd[(i, j)]);
    let mut d = SVector::<f64, M>::from_fn(|i, _| 10f64.powf(-log_kappa * logs[i]));
    d[0] = 1.0;
    d[M - 1] = 10f64.powf(-log_kappa);
    let s = SVector::<f64, M>::from_fn(|i, _| if i < 3 { 1.0 } else { 10f64.powf(log_scale) });
    let a0 = q * SMatrix::<f64, M, M>::from_diagonal(&d) * q.transpose();
    let a = SMatrix::<f64, M, M>::from_fn(|i, j| a0[(i, j)] * s[i] * s[j]);
    let reference = a.cholesky().expect("positive definite").inverse();
    let inv = spd_inverse(&a);
    prop_assert!(inv.is_some(), "a positive-definite {M}×{M} matrix refused");
    let inv = inv.unwrap();
    // κ of the scaled matrix (Frobenius norms).
    let kappa = a.norm() * reference.norm();
    let err = (inv - reference).norm() / reference.norm();
    prop_assert!(
        err <= 4.0 * f64::EPSILON * kappa,
        "{M}×{M}: error {err:e}, κ {kappa:e}"
    );
    prop_assert_eq!(inv, inv.transpose());
    Ok(())
}

/// `count` configurations spread over the joint box (xorshift from `seed`, deterministic).
fn random_configs(model: &Model, count: usize, mut seed: u64) -> Vec<Vec<f64>> {
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let u: Vec<f64> = (0..model.nq()).map(|_| rnd()).collect();
            mid_config(model, &u)
        })
        .collect()
}

/// The cost request of `weights` at rest (its own weights, not the default ones).
fn eval_cost<const M: usize>(
    model: &Model,
    q: &[f64],
    settings: &Settings,
    weights: &CostWeights,
) -> Metrics<f64, M> {
    let (mut data, mut m) = (Data::new(model), Metrics::<f64, M>::new(model));
    let qd = vec![0.0; model.nq()];
    evaluate(
        model,
        &mut data,
        &mut m,
        settings,
        weights,
        q,
        &qd,
        Request::cost(weights),
    );
    m
}

/// Past `MAX_EXACT_SIGN_JOINTS`, β is the triangle-inequality bound: never below the exact
/// maximum over the 2ⁿ⁻¹ sign vectors (enumerated here directly for a 17-joint chain), so Nv
/// and a_min_v are conservative; and not wildly above it.
#[test]
fn velocity_bound_past_the_exact_limit_is_conservative() {
    let n = MAX_EXACT_SIGN_JOINTS + 1;
    let mut urdf = String::from("<robot name=\"chain\"><link name=\"l0\"/>");
    for i in 1..=n {
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        urdf += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2\" upper=\"2\" effort=\"100000\" velocity=\"1\"/></joint>\
             <link name=\"l{i}\"><inertial><origin xyz=\"0.05 0 0.05\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\
             </inertial></link>",
            i - 1
        );
    }
    urdf += "</robot>";
    let model = RobotDescription::from_urdf_str(&urdf)
        .unwrap()
        .build_model(&ChainOptions::default())
        .unwrap();
    let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * (i % 5) as f64).collect();
    let m = eval::<3>(&model, &q, &vec![0.0; n], &Settings::default());
    assert!(!m.extremes_exact() && extremes_exact(n - 1, 3) && !extremes_exact(n, 3));
    let jt = DMatrix::from_fn(n, 3, |i, a| m.jt[(i, a)]);
    let jbar = DMatrix::from_fn(n, 3, |i, a| m.jbar[(i, a)]);
    let lambda = DMatrix::from_fn(3, 3, |r, c| m.lambda[(r, c)]);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let mut beta = vec![0.0f64; n];
    for mask in 0..1usize << (n - 1) {
        let qd: Vec<f64> = (0..n)
            .map(|i| {
                let s = if i > 0 && mask & (1 << (i - 1)) != 0 {
                    -1.0
                } else {
                    1.0
                };
                s * model.joints()[i].actuator.max_speed
            })
            .collect();
        coriolis_centrifugal(&model, &mut data, &qd);
        let b = data.coriolis.clone();
        let h6 = jdot_qd(&model, &mut data, &qd, &nalgebra::Vector3::zeros());
        let h = DVector::from_column_slice(&h6.as_slice()[..3]);
        let bbar = &jt * (jbar.transpose() * &b) - &jt * (&lambda * &h);
        for (b, x) in beta.iter_mut().zip(bbar.iter()) {
            *b = b.max(x.abs());
        }
    }
    for (i, (&bound, &exact)) in m.beta.iter().zip(&beta).enumerate() {
        assert!(
            bound >= exact * (1.0 - 1e-9) && bound <= 50.0 * exact.max(1e-9),
            "joint {i}: bound {bound} vs exact {exact}"
        );
    }
    assert!(m.a_min_v.is_finite() && m.nv.iter().all(|&x| x >= 0.0));
}

/// One joint's peak torque 10⁴..10¹⁰ times the others' (a column-scaled E0): σ_min(E0) stays
/// accurate and finite. Reference: as τ_k → ∞ the small singular values of E0 tend to those
/// of the other columns projected off the big one (relative correction O(τ_k⁻²)).
#[test]
fn small_singular_values_survive_a_huge_torque_ratio() {
    let base = artisan();
    let q = [0.3, -0.7, 0.9, 0.5];
    for k in 0..4 {
        for p in [4, 6, 8, 10] {
            let mut model = base.clone();
            model.joints_mut()[k].actuator.peak_torque *= 10f64.powi(p);
            let m = eval::<3>(&model, &q, &[0.0; 4], &Settings::default());
            assert!(m.computed.accel);
            let e0 = DMatrix::from_fn(3, 4, |a, i| m.e0t[(i, a)]);
            let big = e0.column(k).normalize();
            let projector = DMatrix::<f64>::identity(3, 3) - &big * big.transpose();
            let rest = DMatrix::from_fn(3, 3, |a, c| e0[(a, if c < k { c } else { c + 1 })]);
            let mut reference: Vec<f64> = (projector * rest)
                .singular_values()
                .iter()
                .copied()
                .collect();
            reference.sort_by(|a, b| b.total_cmp(a));
            // σ_1 and σ_0 of E0 are the two nonzero ones of the projection.
            for (got, want) in [(m.sigma_e0[1], reference[0]), (m.sigma_e0[0], reference[1])] {
                assert!(
                    (got - want).abs() <= 1e-6 * want,
                    "joint {k} × 1e{p}: σ {got} vs {want}"
                );
            }
            assert!(
                !m.flags.e0_rank_deficient && m.kappa_e0.is_finite(),
                "joint {k} × 1e{p}"
            );
        }
    }
}

/// uᵀ Λ u is twice the least kinetic energy with which the arm moves the point at the unit
/// velocity u (Khatib): min ½ q̇ᵀ A q̇ subject to J q̇ = u is reached at q̇ = A⁻¹Jᵀ(J A⁻¹ Jᵀ)⁻¹u.
/// That q̇ is solved here with nalgebra's LU from the dynamics' A and J, and its kinetic energy
/// taken from the bodies' velocities (`kinetic_energy`, independent of the CRBA), so the test
/// fails for any other quadratic form (1/(uᵀΛ⁻¹u), uᵀΛ⁻¹u, or Λ of another point).
#[test]
fn effective_inertia_is_twice_the_least_kinetic_energy_at_unit_point_velocity() {
    let s = Settings::default();
    let point = nalgebra::Vector3::from(s.point);
    for (model, u) in [
        (puma3(), &[0.3, 0.6, 0.45][..]),
        (artisan(), &[0.4, 0.7, 0.35, 0.6]),
        (skew(), &[0.2, 0.5, 0.8, 0.4]),
    ] {
        let q = mid_config(&model, u);
        let n = model.nq();
        let m = eval_request::<3>(&model, &q, &vec![0.0; n], &s, Request::lambda());
        assert!(m.computed.lambda);
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        jacobian(&model, &mut data, &point);
        let a = data.mass_matrix.clone();
        let j = data.jacobian.rows(0, 3).into_owned();
        let ainv_jt = a.lu().solve(&j.transpose()).expect("A is invertible");
        let lambda_inv = &j * &ainv_jt;
        for dir in sphere(40) {
            let f = lambda_inv
                .clone()
                .lu()
                .solve(&DVector::from_column_slice(dir.as_slice()))
                .expect("J has full rank");
            let qd = &ainv_jt * f;
            let moved = &j * &qd;
            assert!((moved - DVector::from_column_slice(dir.as_slice())).amax() < 1e-9);
            let energy = kinetic_energy(&model, &data, qd.as_slice());
            let inertia = m.effective_inertia(&dir);
            assert!(
                (inertia - 2.0 * energy).abs() <= 1e-9 * inertia,
                "u {dir:?}: uᵀΛu {inertia}, 2T {}",
                2.0 * energy
            );
        }
    }
}

/// The shape matrix S of the projected inertia ellipsoid against the ellipsoid itself: its
/// support in an in-plane direction d, max over ‖u‖ ≤ 1 of dᵀ P Λ u, is √(dᵀ S d), here from
/// 20 000 directions u spread over the sphere (within 1e-3 below, never above), and every
/// projected point P Λ u lies inside {x : xᵀ S⁻¹ x ≤ 1}.
#[test]
fn ellipsoid_projection_is_the_shadow_of_the_inertia_ellipsoid() {
    let s = Settings::default();
    let model = artisan();
    let q = mid_config(&model, &[0.4, 0.7, 0.35, 0.6]);
    let m = eval_request::<3>(&model, &q, &[0.0; 4], &s, Request::lambda());
    assert!(m.computed.lambda);
    // Two orthonormal planes: the x-z plane and a tilted one.
    let (c, t) = (0.6f64, 0.8f64);
    for p in [
        SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        SMatrix::<f64, 2, 3>::new(c, t, 0.0, -t * 0.28, c * 0.28, 0.96),
    ] {
        assert!((p * p.transpose() - Matrix2::identity()).amax() < 1e-12);
        let shape = m.ellipsoid_projection(&p);
        let inv = shape.try_inverse().expect("S is positive definite");
        let shadow: Vec<_> = sphere(20_000).map(|u| p * (m.lambda * u)).collect();
        for x in &shadow {
            assert!(x.dot(&(inv * x)) <= 1.0 + 1e-9);
        }
        for k in 0..16 {
            let a = std::f64::consts::PI * k as f64 / 16.0;
            let d = nalgebra::Vector2::new(a.cos(), a.sin());
            let support = shadow.iter().map(|x| d.dot(x)).fold(f64::MIN, f64::max);
            let exact = d.dot(&(shape * d)).sqrt();
            assert!(support <= exact * (1.0 + 1e-12), "d {d:?}");
            assert!(
                support >= exact * (1.0 - 1e-3),
                "d {d:?}: {support} < {exact}"
            );
        }
    }
}

/// At a near-double eigenvalue (pair 1e-9 apart relative) the dual part of every eigenvalue of
/// the 3×3 closed form is vᵢᵀ D vᵢ (first-order perturbation, D the direction), the separated
/// one included, which the trigonometric formula's acos cannot give there.
#[test]
fn eigenvalue_derivatives_at_a_near_double_pair_are_first_order_perturbation() {
    use nalgebra::{Matrix3, Rotation3, Vector3};
    use num_dual::Dual64;
    let v = Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
    let d = Matrix3::new(0.4, -0.2, 0.7, -0.2, 1.3, 0.1, 0.7, 0.1, -0.5);
    for (lam, sep) in [([2.0, 9.0, 9.0 + 9e-9], 0), ([2.0, 2.0 + 2e-9, 9.0], 2)] {
        let a = v * Matrix3::from_diagonal(&Vector3::from(lam)) * v.transpose();
        let at = SMatrix::<Dual64, 3, 3>::from_fn(|i, j| Dual64::new(a[(i, j)], d[(i, j)]));
        let w = symmetric_eigenvalues(&at);
        let exact = |k: usize| (v.column(k).transpose() * d * v.column(k))[0];
        // The separated eigenvalue: first order exactly (to rounding).
        assert!(
            (w[sep].eps - exact(sep)).abs() < 1e-9,
            "{lam:?}: {} vs {}",
            w[sep].eps,
            exact(sep)
        );
        // The pair: a basis of the pair's plane is only defined to ε/gap, so the split of
        // the pair's derivatives is not tested; their sum is (the trace of D on the plane).
        let pair: f64 = (0..3).filter(|&k| k != sep).map(|k| w[k].eps).sum();
        let pair_exact: f64 = (0..3).filter(|&k| k != sep).map(exact).sum();
        assert!((pair - pair_exact).abs() < 1e-7, "{pair} vs {pair_exact}");
        for k in 0..3 {
            assert!((w[k].re - lam[k]).abs() < 1e-13 * 9.0, "{:?}", w);
        }
    }
}

/// The eigenprojector of a symmetric 3×3 (and 2×2) with known eigenvectors is v vᵀ at each
/// eigenvalue, and 0 at a double one.
#[test]
fn eigenprojector_is_the_outer_product_of_the_eigenvector() {
    use nalgebra::{Matrix2, Matrix3, Rotation2, Rotation3, Vector2, Vector3};
    let v = Rotation3::from_euler_angles(0.4, 1.1, -0.3).into_inner();
    let lam = [0.5, 2.0, 7.0];
    let a = v * Matrix3::from_diagonal(&Vector3::from(lam)) * v.transpose();
    for (k, &l) in lam.iter().enumerate() {
        let p = eigenprojector(&a, l);
        let want = v.column(k) * v.column(k).transpose();
        assert!((p - want).norm() < 1e-13, "{k}: {p} vs {want}");
    }
    let r = Rotation2::new(0.7).into_inner();
    let b = r * Matrix2::from_diagonal(&Vector2::new(1.0, 4.0)) * r.transpose();
    let p = eigenprojector(&b, 4.0);
    assert!((p - r.column(1) * r.column(1).transpose()).norm() < 1e-14);
    let double = v * Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, 5.0)) * v.transpose();
    assert_eq!(eigenprojector(&double, 2.0), Matrix3::zeros());
}
