//! Infeasible, far-start, degenerate, unbounded, large, badly scaled and misuse cases.
#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;
use std::ops::ControlFlow;

use artisan_sqp::testproblems::{self, TestProblem};
use artisan_sqp::{
    solve, solve_with_observer, FiniteDifference, Problem, SettingsError, SqpError, SqpSettings,
    SqpStatus, ValueProblem,
};

fn defaults() -> SqpSettings {
    SqpSettings::default()
}

/// min x1² + x2² s.t. x1² + x2² ≤ 1 and x1 + x2 ≥ 3: infeasible; the least
/// l1 violation 3 − √2 is attained at (1/√2, 1/√2).
struct Infeasible;
impl Problem for Infeasible {
    fn dim(&self) -> usize {
        2
    }
    fn num_ineq(&self) -> usize {
        2
    }
    fn objective(&self, x: &[f64]) -> f64 {
        x[0] * x[0] + x[1] * x[1]
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = 2.0 * x[0];
        g[1] = 2.0 * x[1];
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
        c[1] = 3.0 - x[0] - x[1];
    }
    fn ineq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[2.0 * x[0], 2.0 * x[1], -1.0, -1.0]);
    }
}

#[test]
fn infeasible_constraints_give_infeasible_status_at_least_violation_point() {
    let sol = solve(&Infeasible, &[0.0, 2.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Infeasible, "{sol:?}");
    let r = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (sol.x[0] - r).abs() < 1e-4 && (sol.x[1] - r).abs() < 1e-4,
        "x = {:?}",
        sol.x
    );
    let mut c = [0.0; 2];
    Infeasible.ineq_constraints(&sol.x, &mut c);
    let l1 = c[0].max(0.0) + c[1].max(0.0);
    assert!((l1 - (3.0 - 2f64.sqrt())).abs() < 1e-4, "l1 violation {l1}");
}

/// Inconsistent equalities x1 + x2 = 1 and x1 + x2 = 3 (linear): least
/// violation is any point with x1 + x2 ∈ [1, 3].
struct InconsistentLinear;
impl Problem for InconsistentLinear {
    fn dim(&self) -> usize {
        2
    }
    fn num_eq(&self) -> usize {
        2
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (x[0] - x[1]).powi(2)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = 2.0 * (x[0] - x[1]);
        g[1] = -2.0 * (x[0] - x[1]);
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = x[0] + x[1] - 1.0;
        c[1] = x[0] + x[1] - 3.0;
    }
    fn eq_jacobian(&self, _: &[f64], j: &mut [f64]) {
        j.fill(1.0);
    }
}

#[test]
fn inconsistent_linear_equalities_are_infeasible() {
    let sol = solve(&InconsistentLinear, &[10.0, -4.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Infeasible, "{sol:?}");
    let s = sol.x[0] + sol.x[1];
    assert!((1.0 - 1e-6..=3.0 + 1e-6).contains(&s), "x1 + x2 = {s}");
}

fn with_start(mut p: TestProblem, x0: &[f64]) -> TestProblem {
    p.x0 = x0.to_vec();
    p
}

fn assert_solved(p: &TestProblem, settings: &SqpSettings) {
    let sol = solve(p, &p.x0, settings).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::Converged,
        "{}: {:?}",
        p.name,
        sol.status
    );
    assert!(sol.constraint_violation <= 1e-6);
    assert!(
        (sol.f - p.f_opt).abs() <= 1e-6 * p.f_opt.abs().max(1.0),
        "{}: f = {}",
        p.name,
        sol.f
    );
}

#[test]
fn far_infeasible_start_points() {
    assert_solved(
        &with_start(testproblems::hs007(), &[30.0, -30.0]),
        &defaults(),
    );
    assert_solved(
        &with_start(testproblems::hs040(), &[10.0, 10.0, 10.0, 10.0]),
        &defaults(),
    );
    assert_solved(
        &with_start(testproblems::hs043(), &[50.0, -50.0, 50.0, -50.0]),
        &defaults(),
    );
    assert_solved(
        &with_start(testproblems::hs028(), &[1e3, -1e3, 1e3]),
        &defaults(),
    );
}

/// HS028 with its equality repeated (rank-deficient Jacobian), and a
/// problem with three active, linearly dependent inequalities at the optimum.
struct Degenerate;
impl Problem for Degenerate {
    fn dim(&self) -> usize {
        2
    }
    fn num_eq(&self) -> usize {
        0
    }
    fn num_ineq(&self) -> usize {
        3
    }
    fn objective(&self, x: &[f64]) -> f64 {
        x[0] * x[0] + x[1] * x[1]
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = 2.0 * x[0];
        g[1] = 2.0 * x[1];
    }
    // 1 − x1 − x2 ≤ 0, 2 − 2x1 − 2x2 ≤ 0, 0.5 − x1 ≤ 0; optimum (0.5, 0.5), f = 0.5.
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = 1.0 - x[0] - x[1];
        c[1] = 2.0 - 2.0 * x[0] - 2.0 * x[1];
        c[2] = 0.5 - x[0];
    }
    fn ineq_jacobian(&self, _: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[-1.0, -1.0, -2.0, -2.0, -1.0, 0.0]);
    }
}

struct Duplicated(TestProblem);
impl Problem for Duplicated {
    fn dim(&self) -> usize {
        3
    }
    fn num_eq(&self) -> usize {
        2
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.0.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.0.gradient(x, g)
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.0.eq_constraints(x, &mut c[..1]);
        c[1] = 2.0 * c[0];
    }
    fn eq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        self.0.eq_jacobian(x, &mut j[..3]);
        for k in 0..3 {
            j[3 + k] = 2.0 * j[k];
        }
    }
}

#[test]
fn degenerate_dependent_active_constraints() {
    let sol = solve(&Degenerate, &[3.0, -1.0], &defaults()).unwrap();
    // Clarabel's multipliers for dependent constraints are accurate to ~1e-6 only.
    assert!(
        matches!(sol.status, SqpStatus::Converged | SqpStatus::Acceptable),
        "{sol:?}"
    );
    assert!(sol.kkt_residual <= 1e-4);
    assert!(
        (sol.f - 0.5).abs() < 1e-6
            && (sol.x[0] - 0.5).abs() < 1e-5
            && (sol.x[1] - 0.5).abs() < 1e-5
    );

    let p = Duplicated(testproblems::hs028());
    let sol = solve(&p, &[-4.0, 1.0, 1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged, "{sol:?}");
    assert!(sol.f.abs() < 1e-6 && sol.constraint_violation < 1e-6);
}

/// min −x1 − x2 s.t. x1 − x2 = 0, no bounds: unbounded below.
struct Unbounded;
impl Problem for Unbounded {
    fn dim(&self) -> usize {
        2
    }
    fn num_eq(&self) -> usize {
        1
    }
    fn objective(&self, x: &[f64]) -> f64 {
        -x[0] - x[1]
    }
    fn gradient(&self, _: &[f64], g: &mut [f64]) {
        g.fill(-1.0);
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = x[0] - x[1];
    }
    fn eq_jacobian(&self, _: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[1.0, -1.0]);
    }
}

#[test]
fn unbounded_objective_is_reported() {
    let sol = solve(&Unbounded, &[0.0, 1.0], &defaults()).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::Unbounded,
        "{:?} after {} its",
        sol.status,
        sol.iterations
    );
    assert!(sol.iterations < 100);
}

/// n = 200: min Σ (x_i − a_i)² + ¼ Σ (x_i − a_i)⁴ + Σ x_i x_{i+1} / 4
/// s.t. Σ x_i = 0, Σ x_i² ≤ n/2, −1 ≤ x_i ≤ 1, a_i = 1.5 sin(i).
struct Large {
    n: usize,
}
impl Large {
    fn a(i: usize) -> f64 {
        1.5 * (i as f64).sin()
    }
}
impl Problem for Large {
    fn dim(&self) -> usize {
        self.n
    }
    fn num_eq(&self) -> usize {
        1
    }
    fn num_ineq(&self) -> usize {
        1
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        l.fill(-1.0);
        u.fill(1.0);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let mut f = 0.0;
        for (i, xi) in x.iter().enumerate() {
            let r = xi - Self::a(i);
            f += r * r + 0.25 * r.powi(4);
        }
        for w in x.windows(2) {
            f += 0.25 * w[0] * w[1];
        }
        f
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        for (i, xi) in x.iter().enumerate() {
            let r = xi - Self::a(i);
            g[i] = 2.0 * r + r.powi(3);
        }
        for i in 0..self.n - 1 {
            g[i] += 0.25 * x[i + 1];
            g[i + 1] += 0.25 * x[i];
        }
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = x.iter().sum();
    }
    fn eq_jacobian(&self, _: &[f64], j: &mut [f64]) {
        j.fill(1.0);
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        c[0] = x.iter().map(|v| v * v).sum::<f64>() - self.n as f64 / 2.0;
    }
    fn ineq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        for (jj, xi) in j.iter_mut().zip(x) {
            *jj = 2.0 * xi;
        }
    }
}

#[test]
fn two_hundred_variables() {
    let p = Large { n: 200 };
    let x0 = vec![0.0; 200];
    let sol = solve(&p, &x0, &defaults()).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::Converged,
        "{:?} after {}",
        sol.status,
        sol.iterations
    );
    assert!(sol.constraint_violation <= 1e-8);
    assert!(sol.x.iter().all(|v| (-1.0..=1.0).contains(v)));
    // The problem is convex, so a KKT point is the global minimizer: check
    // stationarity and complementarity with the returned multipliers.
    let n = 200;
    let mut r = vec![0.0; n];
    p.gradient(&sol.x, &mut r);
    let mut ci = [0.0];
    p.ineq_constraints(&sol.x, &mut ci);
    assert!(sol.lambda_ineq[0] >= 0.0 && (sol.lambda_ineq[0] * ci[0]).abs() < 1e-6);
    for j in 0..n {
        r[j] += sol.lambda_eq[0] + sol.lambda_ineq[0] * 2.0 * sol.x[j] + sol.lambda_upper[j]
            - sol.lambda_lower[j];
        assert!(
            sol.lambda_upper[j] * (1.0 - sol.x[j]) < 1e-6
                && sol.lambda_lower[j] * (sol.x[j] + 1.0) < 1e-6
        );
    }
    let rn = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(rn < 1e-5, "stationarity {rn}");
    assert!(
        sol.x.iter().any(|v| *v >= 1.0 - 1e-9),
        "some upper bounds should be active"
    );
    println!(
        "n=200: {} iterations, {} f-evals, f = {}",
        sol.iterations, sol.evaluations.objective, sol.f
    );
}

/// HS071 with objective ×1e4 and constraints ×1e-3 and ×1e3.
struct BadlyScaled(TestProblem);
impl Problem for BadlyScaled {
    fn dim(&self) -> usize {
        4
    }
    fn num_eq(&self) -> usize {
        1
    }
    fn num_ineq(&self) -> usize {
        1
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.0.bounds(l, u)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        1e4 * self.0.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.0.gradient(x, g);
        g.iter_mut().for_each(|v| *v *= 1e4);
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.0.eq_constraints(x, c);
        c[0] *= 1e-3;
    }
    fn eq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        self.0.eq_jacobian(x, j);
        j.iter_mut().for_each(|v| *v *= 1e-3);
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.0.ineq_constraints(x, c);
        c[0] *= 1e3;
    }
    fn ineq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        self.0.ineq_jacobian(x, j);
        j.iter_mut().for_each(|v| *v *= 1e3);
    }
}

#[test]
fn badly_scaled_problem() {
    let p = BadlyScaled(testproblems::hs071());
    let settings = SqpSettings::builder()
        .tol_feasibility(1e-11)
        .build()
        .unwrap();
    let sol = solve(&p, &[1.0, 5.0, 5.0, 1.0], &settings).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged, "{sol:?}");
    assert!(
        (sol.f / 1e4 - 17.014017289).abs() < 1e-6 * 17.0,
        "f = {}",
        sol.f
    );
}

/// Records every point the user's functions see.
struct Spy<'a> {
    inner: &'a TestProblem,
    seen: RefCell<Vec<Vec<f64>>>,
}
impl Problem for Spy<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn num_eq(&self) -> usize {
        self.inner.num_eq()
    }
    fn num_ineq(&self) -> usize {
        self.inner.num_ineq()
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.bounds(l, u)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.seen.borrow_mut().push(x.to_vec());
        self.inner.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.seen.borrow_mut().push(x.to_vec());
        self.inner.gradient(x, g)
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.inner.eq_constraints(x, c)
    }
    fn eq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        self.inner.eq_jacobian(x, j)
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.inner.ineq_constraints(x, c)
    }
    fn ineq_jacobian(&self, x: &[f64], j: &mut [f64]) {
        self.inner.ineq_jacobian(x, j)
    }
}

#[test]
fn every_evaluated_point_is_within_bounds() {
    for p in [
        testproblems::hs021(),
        testproblems::hs071(),
        testproblems::hs035(),
        testproblems::hs076(),
    ] {
        let spy = Spy {
            inner: &p,
            seen: RefCell::new(Vec::new()),
        };
        let sol = solve(&spy, &p.x0, &defaults()).unwrap();
        assert_eq!(sol.status, SqpStatus::Converged);
        let seen = spy.seen.borrow();
        // One objective call per evaluation, one gradient call per evaluation
        // with derivatives; an accepted point is evaluated twice.
        let e = sol.evaluations;
        assert_eq!(e.calls, e.objective + e.gradient - 1);
        assert_eq!(seen.len(), e.calls + e.gradient);
        for x in seen.iter() {
            for j in 0..p.n {
                assert!(
                    x[j] >= p.lower[j] && x[j] <= p.upper[j],
                    "{}: {x:?}",
                    p.name
                );
            }
        }
    }
}

#[test]
fn observer_sees_history_and_can_stop() {
    let p = testproblems::hs100();
    let mut records = Vec::new();
    let sol = solve_with_observer(&p, &p.x0, &defaults(), |r| {
        records.push(r.clone());
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(records, sol.history);
    assert!(records
        .iter()
        .all(|r| r.objective.is_finite() && r.penalty >= 0.0));
    let sol = solve_with_observer(&p, &p.x0, &defaults(), |r| {
        if r.iteration == 2 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert_eq!(sol.status, SqpStatus::UserStopped);
    assert_eq!(sol.iterations, 3);
}

/// HS071 through finite differences.
struct Hs071Values(TestProblem);
impl ValueProblem for Hs071Values {
    fn dim(&self) -> usize {
        4
    }
    fn num_eq(&self) -> usize {
        1
    }
    fn num_ineq(&self) -> usize {
        1
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.0.bounds(l, u)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.0.objective(x)
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.0.eq_constraints(x, c)
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.0.ineq_constraints(x, c)
    }
}

#[test]
fn finite_difference_wrapper_solves_hs071() {
    let p = FiniteDifference::new(Hs071Values(testproblems::hs071()));
    let sol = solve(&p, &[1.0, 5.0, 5.0, 1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged);
    assert!((sol.f - 17.014017289).abs() < 1e-6 * 17.0);
}

#[test]
fn misuse_is_an_error() {
    let p = testproblems::hs071();
    assert!(matches!(
        solve(&p, &[1.0, 2.0], &defaults()),
        Err(SqpError::DimensionMismatch {
            expected: 4,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        solve(&p, &[1.0, f64::NAN, 1.0, 1.0], &defaults()),
        Err(SqpError::NonFiniteStart { index: 1 })
    ));
    let mut bad = testproblems::hs071();
    bad.lower[2] = 6.0;
    assert!(matches!(
        solve(&bad, &bad.x0.clone(), &defaults()),
        Err(SqpError::InvalidBounds { index: 2, .. })
    ));
    assert!(matches!(
        SqpSettings::builder().armijo(0.7).build(),
        Err(SettingsError::InvalidValue { name: "armijo", .. })
    ));
    let mut s = defaults();
    s.tol_feasibility = -1.0;
    assert!(matches!(solve(&p, &p.x0, &s), Err(SqpError::Settings(_))));
}

/// An objective that is NaN at the start is a status, not an error.
struct NanStart;
impl Problem for NanStart {
    fn dim(&self) -> usize {
        1
    }
    fn objective(&self, x: &[f64]) -> f64 {
        x[0].ln()
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = 1.0 / x[0];
    }
}

#[test]
fn non_finite_start_values_are_a_status() {
    let sol = solve(&NanStart, &[-1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::EvaluationFailure);
}

#[test]
fn iteration_limit_is_a_status() {
    let p = testproblems::hs100();
    let s = SqpSettings::builder().max_iter(3).build().unwrap();
    let sol = solve(&p, &p.x0, &s).unwrap();
    assert_eq!(sol.status, SqpStatus::MaxIterations);
    assert_eq!(sol.iterations, 3);
}

/// Rosenbrock, unconstrained and unbounded; then with x2 fixed by bounds
/// (l = u) and x1 bounded above.
struct Rosenbrock {
    bounded: bool,
}
impl Problem for Rosenbrock {
    fn dim(&self) -> usize {
        2
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        if self.bounded {
            u[0] = 0.5;
            l[1] = 0.64;
            u[1] = 0.64;
        }
    }
    fn objective(&self, x: &[f64]) -> f64 {
        100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
        g[1] = 200.0 * (x[1] - x[0] * x[0]);
    }
}

#[test]
fn unconstrained_and_fixed_variables() {
    let sol = solve(&Rosenbrock { bounded: false }, &[-1.2, 1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged);
    assert!(
        (sol.x[0] - 1.0).abs() < 1e-5 && (sol.x[1] - 1.0).abs() < 1e-5,
        "{:?}",
        sol.x
    );
    // With x2 = 0.64 fixed: min over x1 ≤ 0.5 of 100(0.64 − x1²)² + (1 − x1)².
    let sol = solve(&Rosenbrock { bounded: true }, &[-1.2, 1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged, "{sol:?}");
    assert_eq!(sol.x[1], 0.64);
    assert_eq!(sol.x[0], 0.5);
    assert!(sol.lambda_upper[0] > 0.0);
}

/// min (x1 − 1)² + x2² + δ |x1 − 1| with δ = 2e-5: the minimum (1, 0) sits on a kink whose
/// slopes differ by 2δ (as a largest singular value shared by two branches), so the KKT
/// residual of the iterates around it stays near δ, between the tolerance 1e-6 and 100 × it.
struct Kink;
impl Problem for Kink {
    fn dim(&self) -> usize {
        2
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let d = x[0] - 1.0;
        d * d + x[1] * x[1] + 2e-5 * d.abs()
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        let d = x[0] - 1.0;
        g[0] = 2.0 * d + 2e-5 * d.signum();
        g[1] = 2.0 * x[1];
    }
}

#[test]
fn a_kink_at_the_minimum_ends_acceptable_after_the_streak() {
    let sol = solve(&Kink, &[3.0, 1.0], &defaults()).unwrap();
    assert_eq!(sol.status, SqpStatus::Acceptable, "{sol:?}");
    assert!(sol.iterations < 60, "{} iterations", sol.iterations);
    assert!(
        (sol.x[0] - 1.0).abs() < 1e-4 && sol.x[1].abs() < 1e-4,
        "{:?}",
        sol.x
    );
    // Without the streak test the same run goes on to the iteration limit or ends on a
    // failed line search, later.
    let off = SqpSettings::builder()
        .acceptable_iterations(0)
        .build()
        .unwrap();
    let long = solve(&Kink, &[3.0, 1.0], &off).unwrap();
    assert!(long.iterations > sol.iterations, "{long:?}");
}
