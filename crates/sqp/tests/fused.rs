//! The fused evaluation interface, the step-wise solver and its resumable state.

use std::ops::ControlFlow;

use artisan_sqp::testproblems::{self, TestProblem};
use artisan_sqp::{
    solve, solve_fused, EvalError, Evaluation, FusedProblem, Problem, Solver, SolverState,
    SqpSettings, SqpStatus,
};

/// A test problem through `FusedProblem`, logging every call and failing
/// the calls for which `fail` says so.
struct Logged {
    inner: TestProblem,
    calls: Vec<(Vec<f64>, bool)>,
    fail: fn(usize, &[f64]) -> bool,
}

impl Logged {
    fn new(inner: TestProblem, fail: fn(usize, &[f64]) -> bool) -> Self {
        Self {
            inner,
            calls: Vec::new(),
            fail,
        }
    }
}

impl FusedProblem for Logged {
    fn dim(&self) -> usize {
        self.inner.n
    }
    fn num_eq(&self) -> usize {
        self.inner.m_eq
    }
    fn num_ineq(&self) -> usize {
        self.inner.m_ineq
    }
    fn bounds(&self, l: &mut [f64], u: &mut [f64]) {
        Problem::bounds(&self.inner, l, u)
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        need_derivatives: bool,
        out: &mut Evaluation,
    ) -> Result<(), EvalError> {
        let k = self.calls.len();
        self.calls.push((x.to_vec(), need_derivatives));
        if (self.fail)(k, x) {
            return Err(EvalError::new(format!("simulation failed at call {k}")));
        }
        let p = &mut &self.inner;
        p.evaluate(x, need_derivatives, out)
    }
}

fn never(_: usize, _: &[f64]) -> bool {
    false
}

#[test]
fn fused_run_matches_problem_run_and_asks_derivatives_only_at_accepted_points() {
    for p in testproblems::all() {
        let reference = solve(&p, &p.x0, &SqpSettings::default()).unwrap();
        let mut fused = Logged::new(p.clone(), never);
        let sol = solve_fused(&mut fused, &p.x0, &SqpSettings::default(), |_| {
            ControlFlow::Continue(())
        })
        .unwrap();
        assert_eq!(sol, reference, "{}", p.name);
        let calls = &fused.calls;
        assert_eq!(calls.len(), sol.evaluations.calls);
        assert!(calls[0].1, "{}: start point without derivatives", p.name);
        let derivative_calls: Vec<usize> = (0..calls.len()).filter(|&k| calls[k].1).collect();
        assert_eq!(derivative_calls.len(), sol.iterations + 1, "{}", p.name);
        for &k in &derivative_calls[1..] {
            // The accepted trial point, just evaluated for values.
            assert!(
                !calls[k - 1].1 && calls[k - 1].0 == calls[k].0,
                "{}",
                p.name
            );
        }
        assert_eq!(calls.last().unwrap().0, sol.x, "{}", p.name);
    }
}

#[test]
fn failed_evaluations_are_rejected_trial_points() {
    // Every third call fails (values or derivatives), except at the start.
    for p in [
        testproblems::hs071(),
        testproblems::hs100(),
        testproblems::hs043(),
    ] {
        let mut fused = Logged::new(p.clone(), |k, _| k % 3 == 2);
        let sol = solve_fused(&mut fused, &p.x0, &SqpSettings::default(), |_| {
            ControlFlow::Continue(())
        })
        .unwrap();
        // Failed trial points slow the last iterations down: HS100 ends on the acceptable
        // streak (15 iterates within 100 × the tolerances) at its optimum.
        assert!(
            matches!(sol.status, SqpStatus::Converged | SqpStatus::Acceptable),
            "{}: {:?}",
            p.name,
            sol.status
        );
        assert!(
            (sol.f - p.f_opt).abs() <= 1e-6 * p.f_opt.abs().max(1.0),
            "{}: {}",
            p.name,
            sol.f
        );
    }
}

#[test]
fn failed_start_evaluation_is_a_status_with_its_message() {
    let p = testproblems::hs071();
    let mut fused = Logged::new(p.clone(), |k, _| k == 0);
    let sol = solve_fused(&mut fused, &p.x0, &SqpSettings::default(), |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(sol.status, SqpStatus::EvaluationFailure);
    assert_eq!(sol.iterations, 0);
    assert_eq!(
        sol.eval_error.as_deref(),
        Some("simulation failed at call 0")
    );
    assert_eq!(fused.calls.len(), 1);
}

#[test]
fn interrupt_ends_with_user_stopped_at_the_current_iterate() {
    let mut p = testproblems::hs100();
    let x0 = p.x0.clone();
    let settings = SqpSettings::default();
    let mut solver = Solver::new(&mut p, &settings, &x0).unwrap();
    for _ in 0..3 {
        assert_eq!(solver.step(), None);
    }
    let x = solver.x().to_vec();
    solver.interrupt();
    assert_eq!(solver.step(), Some(SqpStatus::UserStopped));
    let sol = solver.into_solution();
    assert_eq!(sol.status, SqpStatus::UserStopped);
    assert_eq!(sol.iterations, 3);
    assert_eq!(sol.x, x);
    assert!(sol.f.is_finite());
}

/// Runs `k` steps, round-trips the state through JSON, resumes.
fn resumed(p: &TestProblem, settings: &SqpSettings, k: usize) -> artisan_sqp::SqpSolution {
    let mut prob = p.clone();
    let mut solver = Solver::new(&mut prob, settings, &p.x0).unwrap();
    for _ in 0..k {
        if solver.step().is_some() {
            break;
        }
    }
    let json = serde_json::to_string(&solver.state()).unwrap();
    drop(solver);
    let state: SolverState = serde_json::from_str(&json).unwrap();
    let mut prob = p.clone();
    let mut solver = Solver::resume(&mut prob, settings, state).unwrap();
    solver.run()
}

fn assert_bitwise_equal(a: &artisan_sqp::SqpSolution, b: &artisan_sqp::SqpSolution, what: &str) {
    assert_eq!(a.status, b.status, "{what}");
    assert_eq!(a.iterations, b.iterations, "{what}");
    assert_eq!(a.f.to_bits(), b.f.to_bits(), "{what}");
    assert!(
        a.x.iter()
            .zip(&b.x)
            .all(|(u, v)| u.to_bits() == v.to_bits()),
        "{what}: {:?} vs {:?}",
        a.x,
        b.x
    );
    assert_eq!(a.evaluations, b.evaluations, "{what}");
    assert_eq!(a.history.len(), b.history.len(), "{what}");
}

#[test]
fn resumed_runs_are_bit_for_bit_the_uninterrupted_ones() {
    let settings = SqpSettings::default();
    for p in [
        testproblems::hs007(),
        testproblems::hs043(),
        testproblems::hs071(),
        testproblems::hs100(),
        testproblems::hs113(),
    ] {
        let full = solve(&p, &p.x0, &settings).unwrap();
        for k in [0, 1, 2, full.iterations / 2, full.iterations] {
            let sol = resumed(&p, &settings, k);
            assert_bitwise_equal(&sol, &full, &format!("{} resumed after {k}", p.name));
            assert_eq!(sol.lambda_eq, full.lambda_eq);
            assert_eq!(sol.lambda_ineq, full.lambda_ineq);
        }
    }
}

#[test]
fn state_reports_progress() {
    let mut p = testproblems::hs071();
    let x0 = p.x0.clone();
    let settings = SqpSettings::default();
    let mut solver = Solver::new(&mut p, &settings, &x0).unwrap();
    solver.step();
    let state = solver.state();
    assert_eq!(state.iteration(), 1);
    assert_eq!(state.x(), solver.x());
    assert_eq!(state.history().len(), 1);
    assert_eq!(state.status(), None);
    assert!(state.objective().is_finite());
    assert_eq!(state.evaluations().gradient, 2);
    let sol = solver.run();
    assert_eq!(sol.status, SqpStatus::Converged);
    // A finished state (with non-finite fields) round-trips too.
    let json = serde_json::to_string(&solver.state()).unwrap();
    let state: SolverState = serde_json::from_str(&json).unwrap();
    assert_eq!(state.status(), Some(SqpStatus::Converged));
}

#[test]
fn settings_round_trip_through_json() {
    let settings = SqpSettings::builder()
        .max_iter(17)
        .tol_feasibility(1e-7)
        .build()
        .unwrap();
    let json = serde_json::to_string(&settings).unwrap();
    let back: SqpSettings = serde_json::from_str(&json).unwrap();
    assert_eq!(back, settings);
}
