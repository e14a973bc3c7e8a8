//! Task-space maps: the metrics over a plane of operational-point positions, with, at each
//! position, every configuration that reaches it (SPEC §4 "Redundancy", §7).
//!
//! For each point x* of a [`PlaneGrid`] (world coordinates, m) [`task_map`] finds the
//! configurations q with x(q) = x* on the task rows (position rows 0-2 of the Jacobian only):
//!
//! * **Inverse kinematics**: damped least squares (Levenberg-Marquardt on ½‖x* − x(q)‖², the
//!   Jacobian from [`artisan_dynamics::jacobian`]) from a deterministic set of seeds
//!   (Owen-scrambled Sobol points over the joint box). Joint limits are respected: a joint at
//!   a limit whose step points outward is locked for that step (active set), every step is
//!   clamped into the box. A revolute joint whose range is exactly 2π (or unbounded) is
//!   periodic: it wraps instead of clamping, and distances use the shorter way round.
//!   Converged when ‖x* − x(q)‖ < [`TaskMapOptions::position_tolerance`] (default 1e-10 m).
//! * **Non-redundant arm** (n = m): the family is the finite set of IK branches found from the
//!   seeds (e.g. elbow up and elbow down), deduplicated with
//!   [`TaskMapOptions::dedup_tolerance`] (rad, joint space).
//! * **Redundant arm** (n > m, redundancy r = n − m): the self-motion through each converged
//!   seed solution is traced by null-space continuation: predictor step of
//!   [`TaskMapOptions::self_motion_step`] (rad, Euclidean norm in joint space) along the unit
//!   null-space direction of J, then Gauss-Newton (minimum-norm) re-projection onto x*, until
//!   the walk reaches a joint limit (it lands on the limit), returns to a part of the family
//!   already traced (closed loop or another walk), passes a singularity, or takes
//!   [`TaskMapOptions::max_self_motion_steps`] steps (reported as truncated). Each walk starts
//!   in both directions of every null-space basis vector at its seed; later seeds that lie
//!   within one step of the traced family start no new walk. For r = 1 this samples the whole
//!   connected component of the self-motion through every seed at spacing ≈ one step; for
//!   r ≥ 2 it samples curves through the seeds (the null-space direction is transported by
//!   projecting the previous one), not the whole r-dimensional manifold.
//!
//! At each configuration the [`METRICS`] are evaluated (zero velocity); a
//! configuration flagged singular ([`artisan_opspace::Flags::is_singular`]) is counted and left
//! out of the statistics. Per point and metric the map reports min, max and mean over the
//! non-singular configurations (the mean is the plain mean of the samples: for r = 1
//! approximately the joint-space arc-length mean over the self-motion). The extreme values of
//! one chosen metric come with their configurations, so that a report can draw e.g. the
//! configuration with the largest eigenvalues of Λ, as the paper's inertia figure does.
//!
//! The grid points are computed in parallel with rayon, one scratch per worker, and collected
//! in grid order: every point is a pure function of its position, so the map is bit-for-bit
//! the same for any thread count.

#![allow(clippy::needless_range_loop)] // dense linear algebra reads clearer with indices

use crate::robot::{is_continuous, joint_ranges, robot_request, write_metrics};
use artisan_dynamics::{
    cholesky_factor, cholesky_solve, forward_kinematics, jacobian, Data, JointKind, Model,
};
use artisan_opspace::METRICS;
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::{Error, Result, Sobol};
use rayon::prelude::*;
use std::f64::consts::PI;

const NM: usize = METRICS.len();

mod figures;
mod grid;
mod options;
mod output;

pub use figures::{figure_points, plane_coords, plane_posture, sample_postures, FigurePoint};
pub use grid::{reach_bound, PlaneGrid};
pub use options::{metric_index, TaskMapOptions};
pub use output::{
    Accuracy, Configuration, Extremes, Family, MetricInfo, MetricSummary, Pick, PointResult,
    TaskMap,
};

// ------------------------------------------------------------------------------- solver

/// Solves the symmetric positive definite M×M system `g y = b` in place (`b` becomes `y`) by
/// the Cholesky factorization of the dynamics crate. False when a pivot is not above 1e-14 of
/// the diagonal's scale (a singular configuration).
fn chol_solve<const M: usize>(g: &[[f64; M]; M], b: &mut [f64; M]) -> bool {
    let scale = (0..M).fold(0.0f64, |s, a| s.max(g[a][a].abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return false;
    }
    let (mut l, mut inv_diag) = ([[0.0; M]; M], [0.0; M]);
    let l = l.as_flattened_mut();
    if cholesky_factor(g.as_flattened(), M, l, &mut inv_diag).is_err()
        || (0..M).any(|j| l[j * M + j] * l[j * M + j] <= 1e-14 * scale)
    {
        return false;
    }
    cholesky_solve(l, &inv_diag, b);
    true
}

fn norm<const M: usize>(e: &[f64; M]) -> f64 {
    e.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The IK, continuation and joint-space geometry of one model and task, with scratch.
struct Solver<'a, const M: usize> {
    model: &'a Model,
    offset: [f64; 3],
    rows: [usize; M],
    lo: Vec<f64>,
    hi: Vec<f64>,
    periodic: Vec<bool>,
    data: Data,
    /// Jacobian columns (task rows) at the current iterate.
    jac: Vec<[f64; M]>,
    /// Jacobian columns at the last `eval`.
    jac_trial: Vec<[f64; M]>,
    dq: Vec<f64>,
    q_trial: Vec<f64>,
    active: Vec<bool>,
    tol: f64,
    max_iterations: usize,
    corrector_iterations: usize,
}

impl<'a, const M: usize> Solver<'a, M> {
    fn new(model: &'a Model, settings: &Settings, rows: [usize; M], o: &TaskMapOptions) -> Self {
        let n = model.nq();
        let (lo, hi) = joint_ranges(model);
        let mut periodic = vec![false; n];
        for (i, j) in model.joints().iter().enumerate() {
            let unbounded = is_continuous(j.lower, j.upper);
            periodic[i] = j.kind == JointKind::Revolute
                && (unbounded || ((hi[i] - lo[i]) - 2.0 * PI).abs() <= 1e-9);
        }
        Solver {
            model,
            offset: settings.point,
            rows,
            lo,
            hi,
            periodic,
            data: Data::new(model),
            jac: vec![[0.0; M]; n],
            jac_trial: vec![[0.0; M]; n],
            dq: vec![0.0; n],
            q_trial: vec![0.0; n],
            active: vec![false; n],
            tol: o.position_tolerance,
            max_iterations: o.max_iterations,
            corrector_iterations: o.corrector_iterations,
        }
    }

    fn n(&self) -> usize {
        self.lo.len()
    }

    /// Residual x* − x(q) on the task rows; the task-row Jacobian columns into `jac_trial`.
    fn eval(&mut self, q: &[f64], target: &[f64; M]) -> [f64; M] {
        forward_kinematics(self.model, &mut self.data, q);
        jacobian(self.model, &mut self.data, &self.offset.into());
        for (i, col) in self.jac_trial.iter_mut().enumerate() {
            for (a, c) in col.iter_mut().enumerate() {
                *c = self.data.jacobian[(self.rows[a], i)];
            }
        }
        std::array::from_fn(|a| target[a] - self.data.op_position[self.rows[a]])
    }

    /// Moves joint i into its range: wrap (periodic) or clamp.
    fn wrap_or_clamp(&self, i: usize, x: f64) -> f64 {
        if self.periodic[i] {
            if x < self.lo[i] || x >= self.hi[i] {
                self.lo[i] + (x - self.lo[i]).rem_euclid(2.0 * PI)
            } else {
                x
            }
        } else {
            x.clamp(self.lo[i], self.hi[i])
        }
    }

    /// dq = J_Fᵀ (J_F J_Fᵀ + λI)⁻¹ e over the free joints F into `self.dq` (the others 0),
    /// from `self.jac`; a joint at a limit whose step points outward leaves F. False when the
    /// system is singular.
    fn step(&mut self, q: &[f64], e: &[f64; M], lambda: f64) -> bool {
        let n = self.n();
        self.active.fill(false);
        for _ in 0..=n {
            let mut g = [[0.0; M]; M];
            for (col, _) in self.jac.iter().zip(&self.active).filter(|(_, &a)| !a) {
                for a in 0..M {
                    for c in 0..=a {
                        g[a][c] += col[a] * col[c];
                    }
                }
            }
            for a in 0..M {
                g[a][a] += lambda;
                for c in a + 1..M {
                    g[a][c] = g[c][a];
                }
            }
            let mut y = *e;
            if !chol_solve(&g, &mut y) {
                return false;
            }
            let mut blocked = false;
            for i in 0..n {
                if self.active[i] {
                    self.dq[i] = 0.0;
                    continue;
                }
                let d: f64 = (0..M).map(|a| self.jac[i][a] * y[a]).sum();
                self.dq[i] = d;
                if !self.periodic[i]
                    && ((q[i] >= self.hi[i] && d > 0.0) || (q[i] <= self.lo[i] && d < 0.0))
                {
                    self.active[i] = true;
                    blocked = true;
                }
            }
            if !blocked {
                return true;
            }
        }
        true
    }

    /// Levenberg-Marquardt from `q` (moved into the box first); on convergence `q` holds the
    /// solution, `self.jac` its Jacobian, and the position error is returned. Gives up after
    /// `max_iterations`, when λ exceeds 1e8 m², or after 5 accepted steps in a row that each
    /// reduce the error by less than 5 % (stagnation at a residual minimum).
    fn ik(&mut self, q: &mut [f64], target: &[f64; M]) -> Option<f64> {
        for i in 0..q.len() {
            q[i] = self.wrap_or_clamp(i, q[i]);
        }
        let mut e = self.eval(q, target);
        std::mem::swap(&mut self.jac, &mut self.jac_trial);
        let mut err = norm(&e);
        let mut lambda = 1e-3;
        // Accepted steps in a row that gained less than 5 %: a residual minimum that is not a
        // solution (the target is out of reach from here); at that rate the tolerance is not
        // reached within the iteration budget anyway.
        let mut slow = 0;
        for _ in 0..self.max_iterations {
            if err < self.tol {
                return Some(err);
            }
            if !self.step(q, &e, lambda) {
                return None;
            }
            let mut qt = std::mem::take(&mut self.q_trial);
            for i in 0..q.len() {
                qt[i] = self.wrap_or_clamp(i, q[i] + self.dq[i]);
            }
            let et = self.eval(&qt, target);
            let errt = norm(&et);
            if errt < err {
                slow = if errt > 0.95 * err { slow + 1 } else { 0 };
                q.copy_from_slice(&qt);
                std::mem::swap(&mut self.jac, &mut self.jac_trial);
                e = et;
                err = errt;
                lambda = (lambda * 0.1).max(1e-15);
            } else {
                lambda *= 10.0;
            }
            self.q_trial = qt;
            if lambda > 1e8 || slow >= 5 {
                return None;
            }
        }
        (err < self.tol).then_some(err)
    }

    /// Gauss-Newton (minimum-norm, λ = 0) re-projection of `q` onto the target, keeping it in
    /// the box; on success `self.jac` is the Jacobian at the result.
    fn correct(&mut self, q: &mut [f64], target: &[f64; M]) -> Option<f64> {
        for it in 0..=self.corrector_iterations {
            let e = self.eval(q, target);
            std::mem::swap(&mut self.jac, &mut self.jac_trial);
            let err = norm(&e);
            if err < self.tol {
                return Some(err);
            }
            if it == self.corrector_iterations || !err.is_finite() || !self.step(q, &e, 0.0) {
                return None;
            }
            for i in 0..q.len() {
                q[i] = self.wrap_or_clamp(i, q[i] + self.dq[i]);
            }
        }
        None
    }

    /// t ← (I − Jᵀ(JJᵀ)⁻¹J) t with `self.jac`; false at a singularity.
    fn project_null(&self, t: &mut [f64]) -> bool {
        let mut g = [[0.0; M]; M];
        let mut jt = [0.0; M];
        for (col, &ti) in self.jac.iter().zip(t.iter()) {
            for a in 0..M {
                jt[a] += col[a] * ti;
                for c in 0..M {
                    g[a][c] += col[a] * col[c];
                }
            }
        }
        if !chol_solve(&g, &mut jt) {
            return false;
        }
        for (col, ti) in self.jac.iter().zip(t.iter_mut()) {
            *ti -= (0..M).map(|a| col[a] * jt[a]).sum::<f64>();
        }
        true
    }

    /// An orthonormal basis of the null space of `self.jac` (r vectors), by pivoted
    /// Gram-Schmidt on the columns of the projector; fewer at a singularity.
    fn null_basis(&self, r: usize) -> Vec<Vec<f64>> {
        let n = self.n();
        let mut cols: Vec<Vec<f64>> = (0..n)
            .filter_map(|i| {
                let mut t = vec![0.0; n];
                t[i] = 1.0;
                self.project_null(&mut t).then_some(t)
            })
            .collect();
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(r);
        while basis.len() < r {
            let norms: Vec<f64> = cols.iter().map(|c| sq(c)).collect();
            let Some((best, &nb)) = norms.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))
            else {
                break;
            };
            if nb.sqrt() < 1e-8 {
                break;
            }
            let b: Vec<f64> = cols[best].iter().map(|x| x / nb.sqrt()).collect();
            for c in &mut cols {
                let d: f64 = c.iter().zip(&b).map(|(x, y)| x * y).sum();
                for (x, y) in c.iter_mut().zip(&b) {
                    *x -= d * y;
                }
            }
            basis.push(b);
        }
        basis
    }

    /// Joint-space distance, rad (periodic joints the shorter way round).
    fn dist(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..a.len() {
            let mut d = (a[i] - b[i]).abs();
            if self.periodic[i] {
                d = d.min(2.0 * PI - d);
            }
            s += d * d;
        }
        s.sqrt()
    }

    /// Whether some member of `fam` other than number `except` is closer to `q` than `r`.
    fn near(&self, fam: &[f64], q: &[f64], r: f64, except: usize) -> bool {
        fam.chunks_exact(q.len())
            .enumerate()
            .any(|(k, m)| k != except && self.dist(m, q) < r)
    }

    /// The largest s ≥ 0 with q + s t inside the box on the non-periodic joints.
    fn room(&self, q: &[f64], t: &[f64]) -> f64 {
        let mut s = f64::INFINITY;
        for i in 0..q.len() {
            if self.periodic[i] || t[i] == 0.0 {
                continue;
            }
            let lim = if t[i] > 0.0 { self.hi[i] } else { self.lo[i] };
            s = s.min(((lim - q[i]) / t[i]).max(0.0));
        }
        s
    }

    /// Continuation walk from family member `start` along the unit null-space direction `t`;
    /// appends the members it finds. Returns whether it stopped at the step limit.
    fn walk(
        &mut self,
        fam: &mut Vec<f64>,
        errs: &mut Vec<f64>,
        start: usize,
        mut t: Vec<f64>,
        target: &[f64; M],
        o: &TaskMapOptions,
    ) -> bool {
        let (h, dedup, max_steps) = (
            o.self_motion_step,
            o.dedup_tolerance,
            o.max_self_motion_steps,
        );
        let n = self.n();
        let mut prev = start;
        let mut q: Vec<f64> = fam[start * n..(start + 1) * n].to_vec();
        let mut qn = vec![0.0; n];
        let mut tn = vec![0.0; n];
        for _ in 0..max_steps {
            let room = self.room(&q, &t);
            let (mut s, mut at_limit) = if room < h { (room, true) } else { (h, false) };
            if s < 1e-3 * h {
                return false;
            }
            let mut found = None;
            for _ in 0..6 {
                for i in 0..n {
                    qn[i] = self.wrap_or_clamp(i, q[i] + s * t[i]);
                }
                if let Some(err) = self.correct(&mut qn, target) {
                    found = Some(err);
                    break;
                }
                s *= 0.5;
                at_limit = false;
            }
            let Some(err) = found else {
                return false;
            };
            // Reaching the traced family (a closed loop, or another walk) ends the walk; the
            // point is still kept, so that no gap is wider than one step.
            let merged = self.near(fam, &qn, 0.75 * h, prev);
            if merged && self.near(fam, &qn, dedup, usize::MAX) {
                return false;
            }
            fam.extend_from_slice(&qn);
            errs.push(err);
            prev = errs.len() - 1;
            if at_limit || merged {
                return false;
            }
            // Transport the direction: project the previous one onto the new null space.
            tn.copy_from_slice(&t);
            if !self.project_null(&mut tn) {
                return false;
            }
            let l = sq(&tn).sqrt();
            if l.is_nan() || l <= 1e-6 {
                return false;
            }
            for (a, b) in t.iter_mut().zip(&tn) {
                *a = b / l;
            }
            std::mem::swap(&mut q, &mut qn);
        }
        true
    }

    /// Every configuration reaching `target` from the seeds (flattened, n per seed).
    fn family(&mut self, seeds: &[f64], target: &[f64; M], o: &TaskMapOptions) -> Family {
        let n = self.n();
        let r = n.saturating_sub(M);
        let mut fam: Vec<f64> = Vec::new();
        let mut errs: Vec<f64> = Vec::new();
        let mut q = vec![0.0; n];
        let (mut n_conv, mut n_walks, mut truncated) = (0, 0, false);
        for seed in seeds.chunks_exact(n) {
            q.copy_from_slice(seed);
            let Some(err) = self.ik(&mut q, target) else {
                continue;
            };
            n_conv += 1;
            if r == 0 {
                if !self.near(&fam, &q, o.dedup_tolerance, usize::MAX) {
                    fam.extend_from_slice(&q);
                    errs.push(err);
                }
                continue;
            }
            if self.near(&fam, &q, o.self_motion_step, usize::MAX) {
                continue;
            }
            fam.extend_from_slice(&q);
            errs.push(err);
            let start = errs.len() - 1;
            n_walks += 1;
            for b in self.null_basis(r) {
                for sign in [1.0, -1.0] {
                    // `self.jac` is overwritten by each walk: restore it at the start.
                    let s0: Vec<f64> = fam[start * n..(start + 1) * n].to_vec();
                    self.eval(&s0, target);
                    std::mem::swap(&mut self.jac, &mut self.jac_trial);
                    let t: Vec<f64> = b.iter().map(|x| sign * x).collect();
                    truncated |= self.walk(&mut fam, &mut errs, start, t, target, o);
                }
            }
        }
        Family {
            n_joints: n,
            q: fam,
            position_errors: errs,
            redundancy: r,
            n_converged_seeds: n_conv,
            n_walks,
            truncated,
        }
    }
}

/// Squared Euclidean norm.
fn sq(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum()
}

/// The IK seeds: the first `n_seeds` scrambled Sobol points over the joint box, flattened.
fn seeds(model: &Model, o: &TaskMapOptions) -> Result<Vec<f64>> {
    let n = model.nq();
    let (lo, hi) = joint_ranges(model);
    let sobol = Sobol::scrambled(n, o.seed)?;
    let mut out = vec![0.0; n * o.n_seeds];
    for (k, s) in out.chunks_exact_mut(n.max(1)).enumerate() {
        sobol.point(k as u32, s);
        for i in 0..n {
            s[i] = lo[i] + (hi[i] - lo[i]) * s[i];
        }
    }
    Ok(out)
}

fn check_rows<const M: usize>(model: &Model, rows: &[usize; M]) -> Result<()> {
    if M == 0 || rows.iter().any(|&r| r > 2) || (1..M).any(|k| rows[..k].contains(&rows[k])) {
        return Err(Error::InvalidOptions(format!(
            "task map: rows {rows:?} must be distinct position rows 0-2"
        )));
    }
    if model.nq() == 0 {
        return Err(Error::InvalidOptions(
            "task map: the model has no joint".into(),
        ));
    }
    Ok(())
}

/// Every configuration of `model` whose operational point (`settings.point`, tip link frame)
/// is at `target` (world, m) on the task `rows`, found as [`task_map`] does at one grid point
/// (see the module documentation): the IK branches (r = 0) or the sampled self-motion (r ≥ 1).
///
/// # Errors
/// [`Error::InvalidOptions`] for bad options or rows (they must be distinct, in 0-2).
pub fn reaching_configurations<const M: usize>(
    model: &Model,
    settings: &Settings,
    rows: [usize; M],
    target: [f64; 3],
    options: &TaskMapOptions,
) -> Result<Family> {
    options.validate()?;
    check_rows(model, &rows)?;
    let seeds = seeds(model, options)?;
    let mut s = Solver::new(model, settings, rows, options);
    let t = std::array::from_fn(|a| target[rows[a]]);
    Ok(s.family(&seeds, &t, options))
}

/// Per-worker scratch of [`task_map`].
struct Worker<'a, const M: usize> {
    solver: Solver<'a, M>,
    data: Data,
    metrics: Metrics<f64, M>,
    qd: Vec<f64>,
}

#[derive(Clone, Copy)]
struct Acc {
    min: f64,
    max: f64,
    sum: f64,
    n: usize,
    nonfinite: usize,
}

/// The task-space map of `model` over `grid` (see the module documentation).
///
/// `rows` are the position rows of the task (e.g. `[0, 1, 2]`, or `[0, 2]` for an arm moving
/// in the x–z plane); the metrics use the same rows ([`Metrics::with_rows`]), `settings` and
/// `weights`, at zero velocity. Runs on the current rayon pool.
///
/// # Errors
/// [`Error::InvalidOptions`] for a bad grid, options, settings or rows.
pub fn task_map<const M: usize>(
    model: &Model,
    settings: &Settings,
    weights: &CostWeights,
    rows: [usize; M],
    grid: &PlaneGrid,
    options: &TaskMapOptions,
) -> Result<TaskMap> {
    task_map_cancellable(model, settings, weights, rows, grid, options, None)
        .map(|m| m.expect("a map without a cancel flag is never cancelled"))
}

/// [`task_map`] that stops when `cancel` is set (checked before each grid point): `Ok(None)`.
///
/// # Errors
/// As [`task_map`].
pub fn task_map_cancellable<const M: usize>(
    model: &Model,
    settings: &Settings,
    weights: &CostWeights,
    rows: [usize; M],
    grid: &PlaneGrid,
    options: &TaskMapOptions,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Option<TaskMap>> {
    let stop = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    grid.validate()?;
    options.validate()?;
    settings
        .validate()
        .map_err(|e| Error::InvalidOptions(format!("task map: {e}")))?;
    check_rows(model, &rows)?;
    let seeds = seeds(model, options)?;
    let extreme = options.extreme_metric.as_deref().and_then(metric_index);
    let n = model.nq();
    let r = n.saturating_sub(M);

    let points: Option<Vec<PointResult>> = (0..grid.len())
        .into_par_iter()
        .map_init(
            || Worker {
                solver: Solver::new(model, settings, rows, options),
                data: Data::new(model),
                metrics: Metrics::with_rows(model, rows),
                qd: vec![0.0; n],
            },
            |w, k| {
                if stop() {
                    return None;
                }
                let (index, position) = grid.point(k);
                let (s, t) = grid.coords(index[0], index[1]);
                let target = std::array::from_fn(|a| position[rows[a]]);
                let fam = w.solver.family(&seeds, &target, options);
                let mut acc = [Acc {
                    min: f64::INFINITY,
                    max: f64::NEG_INFINITY,
                    sum: 0.0,
                    n: 0,
                    nonfinite: 0,
                }; NM];
                let mut values = [0.0; NM];
                let mut n_singular = 0;
                let mut ext: Option<(f64, usize, f64, usize)> = None;
                let mut configs = options.keep_configurations.then(Vec::new);
                for (c, q) in fam.configs().enumerate() {
                    evaluate(
                        model,
                        &mut w.data,
                        &mut w.metrics,
                        settings,
                        weights,
                        q,
                        &w.qd,
                        robot_request(),
                    );
                    let singular = w.metrics.flags.is_singular();
                    if let Some(v) = configs.as_mut() {
                        v.push(Configuration {
                            q: q.to_vec(),
                            singular,
                            position_error: fam.position_errors[c],
                        });
                    }
                    if singular {
                        n_singular += 1;
                        continue;
                    }
                    write_metrics(&w.metrics, &mut values);
                    for (a, &x) in acc.iter_mut().zip(&values) {
                        if x.is_finite() {
                            a.min = a.min.min(x);
                            a.max = a.max.max(x);
                            a.sum += x;
                            a.n += 1;
                        } else {
                            a.nonfinite += 1;
                        }
                    }
                    if let Some(e) = extreme {
                        let x = values[e];
                        if x.is_finite() {
                            ext = Some(match ext {
                                None => (x, c, x, c),
                                Some((lo, il, hi, ih)) => {
                                    let (lo, il) = if x < lo { (x, c) } else { (lo, il) };
                                    let (hi, ih) = if x > hi { (x, c) } else { (hi, ih) };
                                    (lo, il, hi, ih)
                                }
                            });
                        }
                    }
                }
                Some(PointResult {
                    index,
                    plane: [s, t],
                    position,
                    reachable: !fam.is_empty(),
                    n_configs: fam.len(),
                    n_singular,
                    max_position_error: fam.position_errors.iter().copied().reduce(f64::max),
                    truncated: fam.truncated,
                    metrics: acc
                        .iter()
                        .map(|a| {
                            (a.n > 0).then(|| MetricSummary {
                                min: a.min,
                                max: a.max,
                                mean: a.sum / a.n as f64,
                                n: a.n,
                                n_nonfinite: a.nonfinite,
                            })
                        })
                        .collect(),
                    extremes: ext.map(|(lo, il, hi, ih)| Extremes {
                        metric: METRICS[extreme.unwrap_or(0)].name.to_string(),
                        min_value: lo,
                        min_config: fam.config(il).to_vec(),
                        max_value: hi,
                        max_config: fam.config(ih).to_vec(),
                    }),
                    configurations: configs,
                })
            },
        )
        .collect();
    let Some(points) = points else {
        return Ok(None);
    };

    let max_err = points
        .iter()
        .filter_map(|p| p.max_position_error)
        .fold(0.0, f64::max);
    let n_truncated = points.iter().filter(|p| p.truncated).count();
    let seeds_text = format!(
        "the first {} points of an Owen-scrambled Sobol sequence (seed {}) over the joint box",
        options.n_seeds, options.seed
    );
    let statement = if r == 0 {
        format!(
            "Non-redundant task (n = m = {n}): each point's configurations are the distinct IK \
             branches found by Levenberg-Marquardt from {seeds_text}; branches closer than \
             {:e} rad are merged. Every configuration reaches its point to {:e} m (largest \
             error found {:e} m). A branch that no seed converges to is missed.",
            options.dedup_tolerance, options.position_tolerance, max_err
        )
    } else {
        format!(
            "Redundant task (n = {n}, m = {M}, redundancy {r}): from every converged IK seed \
             ({seeds_text}) not already on the traced family, the self-motion is traced by \
             null-space continuation with a joint-space step of {} rad, to the joint limits, \
             the closure of a loop or a singularity; min/max/mean are over these samples, so \
             an extreme between samples is missed by at most the change of the metric over \
             half a step. Every configuration reaches its point to {:e} m (largest error found \
             {:e} m). {} point(s) had a walk stopped after {} steps.{}",
            options.self_motion_step,
            options.position_tolerance,
            max_err,
            n_truncated,
            options.max_self_motion_steps,
            if r > 1 {
                " For r > 1 only curves through the seeds are sampled, not the whole manifold."
            } else {
                ""
            }
        )
    };
    Ok(Some(TaskMap {
        robot: model.name().to_string(),
        tip_link: model.tip_link().to_string(),
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        rows: rows.to_vec(),
        settings: settings.clone(),
        weights: *weights,
        grid: grid.clone(),
        metrics: METRICS
            .iter()
            .map(|d| MetricInfo {
                name: d.name.to_string(),
                unit: d.unit.to_string(),
            })
            .collect(),
        accuracy: Accuracy {
            position_tolerance: options.position_tolerance,
            max_position_error: max_err,
            n_seeds: options.n_seeds,
            seeds: seeds_text,
            redundancy: r,
            self_motion_step: (r > 0).then_some(options.self_motion_step),
            dedup_tolerance: options.dedup_tolerance,
            n_truncated,
            statement,
        },
        n_reachable: points.iter().filter(|p| p.reachable).count(),
        points,
    }))
}
