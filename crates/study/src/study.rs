//! The study: cost weights fixed at η0 (SPEC §6), then one SQP run per step, each from the
//! result of the one before (SPEC §6: the paper's three steps by default).

use crate::design::{Design, Sense};
use crate::eval::{violation, Evaluator, Values, WorkspaceValues, METRICS};
use crate::StudyError;
use artisan_opspace::CostWeights;
use artisan_sqp::{IterationRecord, Problem, Solver, SolverState, SqpSettings, SqpStatus};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Where the cost weights came from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Calibration {
    /// α1..α3 (kg, s²/m, s²/m).
    pub alpha: [f64; 3],
    /// w1..w3.
    pub w: [f64; 3],
    /// `design file` or `balanced at the preliminary design` (SPEC §4).
    pub source: String,
    /// Terms switched off because they are not finite at η0.
    pub off: Vec<String>,
}

impl Calibration {
    /// The α and w of the cost.
    pub fn cost_weights(&self) -> CostWeights {
        CostWeights {
            alpha: self.alpha,
            w: self.w,
        }
    }
}

/// One SQP iteration as reported.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationRow {
    /// Iteration (0 = start).
    pub iteration: usize,
    /// Cost of the step's terms.
    pub cost: f64,
    /// Largest constraint violation (scaled).
    pub violation: f64,
    /// KKT residual.
    pub kkt: f64,
    /// Seconds since the step began (shown, not written: results are deterministic).
    #[serde(skip, default)]
    pub elapsed: f64,
}

/// A parameter's value before and after a step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ParameterRow {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Bounds.
    pub bounds: [f64; 2],
    /// Value before.
    pub before: f64,
    /// Value after.
    pub after: f64,
    /// Free in this step.
    pub free: bool,
    /// `lower`, `upper` or empty: an active bound at the end.
    pub active: String,
}

/// A constraint's value at the end of a step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ConstraintRow {
    /// Label.
    pub label: String,
    /// Unit.
    pub unit: String,
    /// `equal`, `max` or `min` with its bound.
    pub sense: Sense,
    /// Value before the step.
    pub before: f64,
    /// Value after.
    pub after: f64,
    /// Lagrange multiplier (scaled problem).
    pub multiplier: f64,
    /// Whether it is active (|violation| ≤ 1e-6 relative).
    pub active: bool,
}

/// The outcome of one step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StepResult {
    /// Name.
    pub name: String,
    /// Cost terms that count.
    pub terms: [bool; 3],
    /// SQP status.
    pub status: String,
    /// Whether it converged.
    pub converged: bool,
    /// Iterations.
    pub iterations: usize,
    /// Cost evaluations (values) and gradient evaluations.
    pub evaluations: [usize; 2],
    /// Cost before and after.
    pub cost: [f64; 2],
    /// Parameters.
    pub parameters: Vec<ParameterRow>,
    /// Constraints.
    pub constraints: Vec<ConstraintRow>,
    /// History.
    pub history: Vec<IterationRow>,
    /// Wall time, s (not written: results are deterministic).
    #[serde(skip, default)]
    pub seconds: f64,
}

/// The whole study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyResult {
    /// Design name.
    pub name: String,
    /// Sample points of the optimizer's workspace integral, and the seed.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// The task form of the cost: its positions and configurations (`None`: the joint form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task_form: Option<(usize, usize)>,
    /// Weights used.
    pub calibration: Calibration,
    /// Parameter values at the start.
    pub start: Vec<f64>,
    /// Parameter values at the end.
    pub end: Vec<f64>,
    /// Steps.
    pub steps: Vec<StepResult>,
    /// Whether every step converged.
    pub converged: bool,
    /// Whether the study was interrupted.
    pub interrupted: bool,
}

/// Where an interrupted study stands: the steps done, and the solver state of the step in
/// progress with the parameters it started from. [`run_study`] from a checkpoint ends at the
/// same result, bit for bit, as an uninterrupted run.
#[derive(Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Index of the step in progress.
    pub step: usize,
    /// Parameters at the start of that step.
    pub eta: Vec<f64>,
    /// Its solver state.
    pub solver: SolverState,
    /// Its evaluation counts so far (values, gradients).
    pub counts: [usize; 2],
    /// Its history so far.
    pub history: Vec<IterationRow>,
    /// The steps already done.
    pub done: Vec<StepResult>,
}

/// What a caller sees of the run: one call per SQP iteration.
pub trait Progress {
    /// Step `step` (index and name) reached iteration `row`.
    fn iteration(&mut self, step: usize, name: &str, row: &IterationRow);
}

impl<F: FnMut(usize, &str, &IterationRow)> Progress for F {
    fn iteration(&mut self, step: usize, name: &str, row: &IterationRow) {
        self(step, name, row)
    }
}

/// The cost weights of the study: from the design file, or balanced at η0 (SPEC §4): αᵢ =
/// mean(first half)/mean(κ), wᵢ = 1/mean(Cᵢ) with that α, so each term is 1 at η0.
pub fn calibrate(design: &Design) -> Result<Calibration, StudyError> {
    let c = &design.file.cost;
    if let (Some(alpha), Some(w)) = (c.alpha, c.weights) {
        return Ok(Calibration {
            alpha,
            w,
            source: "design file".into(),
            off: vec![],
        });
    }
    let unit = CostWeights {
        alpha: [1.0; 3],
        w: [1.0; 3],
    };
    // Always over the joint workspace: the task form's pick of configurations depends on
    // the weights being calibrated.
    let ev = Evaluator::new(design, None, unit)?.joint_form();
    let ws = ev.workspace(&design.start());
    let idx = |n: &str| METRICS.iter().position(|d| d.name == n).unwrap_or(0);
    let kappa = [
        ws.mean[idx("kappa_Lambda")],
        ws.mean[idx("kappa_E0")],
        ws.mean[idx("kappa_Ev")],
    ];
    let mut alpha = [0.0; 3];
    let mut w = [0.0; 3];
    let mut off = Vec::new();
    for i in 0..3 {
        let first = ws.terms[i] - kappa[i];
        if first.is_finite() && kappa[i].is_finite() && first > 0.0 && kappa[i] > 0.0 {
            alpha[i] = first / kappa[i];
            w[i] = 1.0 / (2.0 * first);
        } else {
            off.push(format!("C{}", i + 1));
        }
    }
    Ok(Calibration {
        alpha: c.alpha.unwrap_or(alpha),
        w: c.weights.unwrap_or(w),
        source: "balanced at the preliminary design (SPEC §4)".into(),
        off,
    })
}

/// One step as an SQP problem over the scaled free parameters x = (η − lower)/(upper − lower).
struct StepProblem<'e, 'd> {
    ev: &'e Evaluator<'d>,
    eta0: Vec<f64>,
    free: Vec<usize>,
    terms: [bool; 3],
    uniformity: bool,
    scale: Vec<f64>,
    /// Constraints that depend on the free parameters (the others are constant in this step),
    /// equalities and inequalities.
    eq_rows: Vec<usize>,
    ineq_rows: Vec<usize>,
    cache: Mutex<Cache>,
    counts: Mutex<[usize; 2]>,
}

#[derive(Default)]
struct Cache {
    x: Vec<f64>,
    /// Whether the design at `x` can be computed ([`Design::check_physical`]).
    physical: Option<bool>,
    values: Option<Values<f64>>,
    grad: Option<(Vec<f64>, Vec<Vec<f64>>)>,
}

impl StepProblem<'_, '_> {
    fn eta(&self, x: &[f64]) -> Vec<f64> {
        let mut eta = self.eta0.clone();
        for (k, &i) in self.free.iter().enumerate() {
            let p = &self.ev.design.parameters[i];
            eta[i] = (p.lower + x[k] * (p.upper - p.lower)).clamp(p.lower, p.upper);
        }
        eta
    }

    fn with<R>(&self, x: &[f64], grad: bool, f: impl FnOnce(&Cache) -> R) -> R {
        let mut c = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if c.x != x {
            *c = Cache {
                x: x.to_vec(),
                ..Default::default()
            };
        }
        let eta = self.eta(x);
        let physical = *c
            .physical
            .get_or_insert_with(|| self.ev.design.check_physical(&eta).is_ok());
        if grad && c.grad.is_none() && physical {
            let (v, g, j) =
                self.ev
                    .values_and_gradients(&eta, &self.free, self.terms, self.uniformity);
            let w: Vec<f64> = self
                .free
                .iter()
                .map(|&i| {
                    let p = &self.ev.design.parameters[i];
                    p.upper - p.lower
                })
                .collect();
            let g = g.iter().zip(&w).map(|(a, b)| a * b).collect();
            let j = j
                .iter()
                .map(|r| r.iter().zip(&w).map(|(a, b)| a * b).collect())
                .collect();
            if c.values.is_none() {
                c.values = Some(v);
            }
            c.grad = Some((g, j));
            self.counts.lock().unwrap_or_else(|e| e.into_inner())[1] += 1;
        }
        if c.values.is_none() {
            c.values = Some(if physical {
                self.counts.lock().unwrap_or_else(|e| e.into_inner())[0] += 1;
                self.ev.values(&eta, self.terms, self.uniformity)
            } else {
                nan_values(self.ev)
            });
        }
        f(&c)
    }

    fn rows(&self, equal: bool) -> impl Iterator<Item = usize> + '_ {
        if equal {
            &self.eq_rows
        } else {
            &self.ineq_rows
        }
        .iter()
        .copied()
    }

    fn fill(&self, x: &[f64], equal: bool, out: &mut [f64]) {
        self.with(x, false, |c| {
            let v = c.values.as_ref().expect("values");
            for (o, i) in out.iter_mut().zip(self.rows(equal)) {
                let con = &self.ev.design.constraints[i];
                *o = violation(con.sense, v.constraints[i]) / self.scale[i];
            }
        })
    }

    fn fill_jac(&self, x: &[f64], equal: bool, out: &mut [f64]) {
        let n = self.free.len();
        self.with(x, true, |c| {
            let Some((_, j)) = &c.grad else {
                out.fill(f64::NAN);
                return;
            };
            for (r, i) in self.rows(equal).enumerate() {
                let sign = match self.ev.design.constraints[i].sense {
                    Sense::Min(_) => -1.0,
                    _ => 1.0,
                };
                for k in 0..n {
                    out[r * n + k] = sign * j[i][k] / self.scale[i];
                }
            }
        })
    }
}

/// The values of a design that cannot be computed: every one NaN (a rejected trial point).
fn nan_values(ev: &Evaluator) -> Values<f64> {
    let nan = f64::NAN;
    Values {
        workspace: WorkspaceValues {
            terms: [nan; 3],
            mean: vec![nan; METRICS.len()],
            std_over_mean: vec![nan; METRICS.len()],
            gravity_max: vec![nan; ev.design.nq()],
            weight: nan,
            infinite_share: [nan; 3],
        },
        cost: nan,
        constraints: vec![nan; ev.design.constraints.len()],
    }
}

impl Problem for StepProblem<'_, '_> {
    fn dim(&self) -> usize {
        self.free.len()
    }
    fn num_eq(&self) -> usize {
        self.rows(true).count()
    }
    fn num_ineq(&self) -> usize {
        self.rows(false).count()
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(1.0);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.with(x, false, |c| c.values.as_ref().map_or(f64::NAN, |v| v.cost))
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        self.with(x, true, |c| match &c.grad {
            Some((g, _)) => grad.copy_from_slice(g),
            None => grad.fill(f64::NAN),
        })
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.fill(x, true, c)
    }
    fn eq_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        self.fill_jac(x, true, jac)
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        self.fill(x, false, c)
    }
    fn ineq_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        self.fill_jac(x, false, jac)
    }
}

/// Runs every step of the study (SPEC §6). `stop` set (Ctrl-C) ends the current iteration and
/// the study; the result is then the last iterate of the interrupted step.
/// With `resume`, the study continues from a [`Checkpoint`] of the same design and
/// calibration. Returns the result and, when interrupted, the checkpoint to resume from.
pub fn run_study(
    design: &Design,
    calibration: &Calibration,
    progress: &mut dyn Progress,
    stop: &AtomicBool,
    resume: Option<Checkpoint>,
) -> Result<(StudyResult, Option<Checkpoint>), StudyError> {
    let weights = calibration.cost_weights();
    let ev = Evaluator::new(design, None, weights)?;
    let mut eta = design.start();
    let start_values = ev.values(&eta, [true; 3], false);
    for (i, t) in start_values.workspace.terms.iter().enumerate() {
        let used = design.steps.iter().any(|s| s.terms[i]) && weights.w[i] != 0.0;
        if used && !t.is_finite() {
            let why = match i {
                0 => "Λ is unbounded where the arm is singular: narrow the workspace or raise its conditioning band",
                1 => "κ(E0) = ∞ where gravity uses up a joint's peak torque (N0 = 0): raise the peak torques or narrow the workspace",
                _ => "κ(Ev) = ∞ where gravity and the speed terms use up a joint's peak torque (Nv = 0): lower cost.speed_fraction or raise the peak torques",
            };
            return Err(StudyError::input(
                design.path.as_deref(),
                None,
                format!(
                    "cost term C{} is infinite on {:.1} % of the weighted workspace at the start design: {why}; or switch the term off (cost.weights)",
                    i + 1,
                    100.0 * start_values.workspace.infinite_share[i]
                ),
            ));
        }
    }
    let scale: Vec<f64> = design
        .constraints
        .iter()
        .zip(&start_values.constraints)
        .map(|(c, &v)| {
            let b = match c.sense {
                Sense::Equal(t) | Sense::Max(t) | Sense::Min(t) => t,
            };
            b.abs().max(v.abs()).max(1e-12)
        })
        .collect();
    let (first, mut steps, mut resume) = match resume {
        Some(c) => {
            eta = c.eta.clone();
            (c.step, c.done.clone(), Some(c))
        }
        None => (0, Vec::new(), None),
    };
    let mut checkpoint = None;
    for (si, step) in design.steps.iter().enumerate().skip(first) {
        let t0 = std::time::Instant::now();
        let free: Vec<usize> = step
            .free
            .iter()
            .copied()
            .filter(|&i| design.parameters[i].upper > design.parameters[i].lower)
            .collect();
        let before = eta.clone();
        // A constraint whose gradient with respect to every free parameter is exactly zero
        // (no dependence: both gradient routes give exact zeros) is a constant of the step and
        // left out of it.
        let (_, _, jac) = ev.values_and_gradients(&eta, &free, step.terms, step.uniformity);
        let depends = |i: usize| jac[i].iter().any(|&g| g != 0.0);
        let (eq_rows, ineq_rows): (Vec<usize>, Vec<usize>) = (0..design.constraints.len())
            .filter(|&i| depends(i))
            .partition(|&i| matches!(design.constraints[i].sense, Sense::Equal(_)));
        let problem = StepProblem {
            ev: &ev,
            eta0: eta.clone(),
            free: free.clone(),
            terms: step.terms,
            uniformity: step.uniformity,
            scale: scale.clone(),
            eq_rows,
            ineq_rows,
            cache: Mutex::new(Cache::default()),
            counts: Mutex::new(resume.as_ref().map_or([0, 0], |c| c.counts)),
        };
        let v0 = ev.values(&eta, step.terms, step.uniformity);
        let x0: Vec<f64> = free
            .iter()
            .map(|&i| {
                let p = &design.parameters[i];
                (eta[i] - p.lower) / (p.upper - p.lower)
            })
            .collect();
        let settings = SqpSettings::builder()
            .max_iter(design.file.solver.max_iterations)
            .tolerance(design.file.solver.tolerance)
            .build()
            .map_err(|e| StudyError::input(design.path.as_deref(), None, format!("solver: {e}")))?;
        let mut history = resume.as_ref().map_or_else(Vec::new, |c| c.history.clone());
        let name = step.name.clone();
        let mut problem = problem;
        let solve_err =
            |e: artisan_sqp::SqpError| StudyError::Workspace(format!("step `{}`: {e}", step.name));
        let sol = if free.is_empty() {
            None
        } else {
            let mut solver = match resume.take() {
                Some(c) => Solver::resume(&mut problem, &settings, c.solver).map_err(solve_err)?,
                None => Solver::new(&mut problem, &settings, &x0).map_err(solve_err)?,
            };
            let mut observer = |r: &IterationRecord| {
                let row = IterationRow {
                    iteration: r.iteration,
                    cost: r.objective,
                    violation: r.constraint_violation,
                    kkt: r.kkt_residual,
                    elapsed: t0.elapsed().as_secs_f64(),
                };
                progress.iteration(si, &name, &row);
                history.push(row);
                ControlFlow::Continue(())
            };
            let mut interrupted = false;
            loop {
                if stop.load(Ordering::Relaxed) {
                    interrupted = true;
                    break;
                }
                if solver.step_with(&mut observer).is_some() {
                    break;
                }
            }
            if interrupted {
                let state = solver.state();
                let x = solver.x().to_vec();
                checkpoint = Some((state, x));
                None
            } else {
                Some(solver.into_solution())
            }
        };
        if let Some((state, x)) = checkpoint.take() {
            let counts = *problem.counts.lock().unwrap_or_else(|e| e.into_inner());
            let here = problem.eta(&x);
            let c = Checkpoint {
                step: si,
                eta: before.clone(),
                solver: state,
                counts,
                history: history.clone(),
                done: steps.clone(),
            };
            return Ok((
                study_result(design, calibration, &ev, here, steps, true),
                Some(c),
            ));
        }
        if let Some(s) = &sol {
            eta = problem.eta(&s.x);
        }
        let v1 = ev.values(&eta, step.terms, step.uniformity);
        let (status, converged, iterations, lam) = match &sol {
            Some(s) => (
                format!("{:?}", s.status),
                matches!(s.status, SqpStatus::Converged | SqpStatus::Acceptable),
                s.iterations,
                Some(s),
            ),
            None => ("NoFreeParameter".into(), true, 0, None),
        };
        let parameters = design
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let tol = 1e-6 * (p.upper - p.lower).max(1e-300);
                ParameterRow {
                    name: p.name.clone(),
                    unit: p.unit.into(),
                    bounds: [p.lower, p.upper],
                    before: before[i],
                    after: eta[i],
                    free: free.contains(&i),
                    active: if eta[i] - p.lower <= tol {
                        "lower".into()
                    } else if p.upper - eta[i] <= tol {
                        "upper".into()
                    } else {
                        String::new()
                    },
                }
            })
            .collect();
        let constraints = design
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let multiplier = lam.map_or(0.0, |s| {
                    let eq = problem.eq_rows.iter().position(|&r| r == i);
                    let ineq = problem.ineq_rows.iter().position(|&r| r == i);
                    match (c.sense, eq, ineq) {
                        (Sense::Equal(_), Some(k), _) => s.lambda_eq[k],
                        (_, _, Some(k)) => s.lambda_ineq[k],
                        _ => 0.0,
                    }
                });
                let viol = violation(c.sense, v1.constraints[i]) / scale[i];
                ConstraintRow {
                    label: c.label.clone(),
                    unit: c.unit.into(),
                    sense: c.sense,
                    before: v0.constraints[i],
                    after: v1.constraints[i],
                    multiplier,
                    active: viol.abs() <= 1e-6,
                }
            })
            .collect();
        let counts = *problem.counts.lock().unwrap_or_else(|e| e.into_inner());
        steps.push(StepResult {
            name: step.name.clone(),
            terms: step.terms,
            status,
            converged,
            iterations,
            evaluations: counts,
            cost: [v0.cost, v1.cost],
            parameters,
            constraints,
            history,
            seconds: t0.elapsed().as_secs_f64(),
        });
    }
    Ok((
        study_result(design, calibration, &ev, eta, steps, false),
        None,
    ))
}

/// The result of a study that ended at `end` after `steps` (interrupted or not).
fn study_result(
    design: &Design,
    calibration: &Calibration,
    ev: &Evaluator,
    end: Vec<f64>,
    steps: Vec<StepResult>,
    interrupted: bool,
) -> StudyResult {
    StudyResult {
        name: design.file.name.clone(),
        samples: ev.samples(),
        task_form: ev.task_form_size(),
        seed: design.file.workspace.seed,
        calibration: calibration.clone(),
        start: design.start(),
        converged: !interrupted && steps.iter().all(|s| s.converged),
        end,
        steps,
        interrupted,
    }
}
