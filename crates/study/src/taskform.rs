//! The task-space form of the cost (SPEC §4 "Redundancy"): over a grid of operational-point
//! positions, the cost of the best configuration reaching each, averaged over the positions.
//!
//! The positions are an n × n grid (`cost.task_grid`) in the arm's vertical plane at joint
//! 1 = 0, in coordinates about the shoulder (the origin of the second joint's frame at
//! q = 0), over ±1.02 × the start design's reach bound, less the positions nearer the shoulder
//! than `workspace.min_radius` or that the start design cannot reach. At each position the
//! start design's configurations reaching it (its IK branches, or its self-motion sampled
//! every 0.02 rad) that the weight does not exclude (not singular, r(q) ≥ r_lo, inside the
//! joint box) are sampled evenly along the family, `cost.task_configurations` of them: the
//! seeds, fixed for the whole study like the joint form's sample points.
//!
//! At a design η each seed q₀ is carried onto the same position of the changed arm by a fixed
//! number of minimum-norm Gauss-Newton steps q ← q + Jᵀ(JJᵀ)⁻¹(x* − x(q)) (the position rows
//! of J), in the scalar of the evaluation, so the configuration and everything evaluated at it
//! are smooth in η and carry exact derivatives. A configuration that does not reach the
//! position to 1e-8 m is left out. Each configuration k has the weight w_k of SPEC §4 (joint
//! limits, conditioning band, minimum radius) and the cost c_k of the step's terms. The
//! position takes the soft minimum: probabilities π_k ∝ w_k exp(−(c_k − min c)/τ) with
//! τ = `cost.task_temperature` × the w-weighted mean of c_k (→ the best configuration as the
//! temperature → 0), every value X of the position is Σ π_k X_k and its weight Σ π_k w_k. The
//! workspace means are then taken over the positions with these weights. The gravity maximum
//! of the constraints stays the one over the joint-workspace samples.

use crate::eval::{scalar_re, smooth, Acc, Evaluator, Lane, WorkspaceValues, METRICS};
use crate::StudyError;
use artisan_analysis::positions::{arm_frame, shoulder, with_ranges};
use artisan_analysis::taskmap::{reach_bound, reaching_configurations, TaskMapOptions};
use artisan_dynamics::{forward_kinematics, gravity, jacobian, lit, Data, Model};
use artisan_opspace::{evaluate, Metrics};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// Gauss-Newton steps that carry a seed onto its position at η.
const PROJECTION_STEPS: usize = 6;

/// The fixed positions and seed configurations of the task form.
#[derive(Debug, Clone)]
pub(crate) struct TaskSamples {
    /// Target positions x*, world, m.
    targets: Vec<[f64; 3]>,
    /// Seeds of each position, flattened, n per configuration (joint order of the model).
    seeds: Vec<Vec<f64>>,
    /// Joint box of the design, and 1/δ_i of each joint-limit band (0: no band).
    lower: Vec<f64>,
    upper: Vec<f64>,
    inv_margin: Vec<f64>,
    temperature: f64,
}

impl TaskSamples {
    /// The grid and seeds from the start design of `ev` (see the module documentation).
    pub(crate) fn new(ev: &Evaluator) -> Result<Self, StudyError> {
        let design = ev.design;
        let file = &design.file;
        let model = with_ranges(&design.model::<f64>(&design.start()), Some(&design.ranges));
        let n = model.nq();
        let frame = arm_frame(&model, &ev.settings);
        let reach = reach_bound(&model, &ev.settings);
        let half = 1.02 * reach;
        let g = file.cost.task_grid;
        let coord = |k: usize| -half + 2.0 * half * (k as f64 / (g - 1) as f64);
        let min_radius = file.workspace.min_radius.unwrap_or(0.0);
        let (lower, upper): (Vec<f64>, Vec<f64>) =
            design.ranges.iter().map(|r| (r[0], r[1])).unzip();
        let margin = file.workspace.limit_margin;
        let inv_margin: Vec<f64> = lower
            .iter()
            .zip(&upper)
            .map(|(l, u)| {
                if margin > 0.0 && u > l {
                    1.0 / (margin * (u - l))
                } else {
                    0.0
                }
            })
            .collect();
        let options = TaskMapOptions::default();
        let band = ev.band;
        let keep = file.cost.task_configurations;
        let shoulder = Vector3::from(shoulder(&model));
        let cells: Vec<Option<([f64; 3], Vec<f64>)>> = (0..g * g)
            .into_par_iter()
            .map_init(
                || (Data::new(&model), Metrics::<f64, 3>::new(&model)),
                |(data, m), k| {
                    let target = [frame[0] + coord(k % g), frame[1], frame[2] + coord(k / g)];
                    let t = Vector3::from(target);
                    if (t - shoulder).norm() < min_radius {
                        return Ok(None);
                    }
                    let fam = reaching_configurations::<3>(
                        &model,
                        &ev.settings,
                        [0, 1, 2],
                        target,
                        &options,
                    )
                    .map_err(|e| StudyError::Workspace(e.to_string()))?;
                    let zero = vec![0.0; n];
                    let admissible: Vec<&[f64]> = fam
                        .configs()
                        .filter(|q| {
                            let inside = q
                                .iter()
                                .zip(lower.iter().zip(&upper))
                                .all(|(x, (l, u))| l < x && x < u);
                            if !inside {
                                return false;
                            }
                            evaluate(
                                &model,
                                data,
                                m,
                                &ev.settings,
                                &ev.weights,
                                q,
                                &zero,
                                ev.request,
                            );
                            !m.flags.is_singular()
                                && band.is_none_or(|(lo, _)| m.conditioning >= lo)
                        })
                        .collect();
                    if admissible.is_empty() {
                        return Ok(None);
                    }
                    let count = keep.min(admissible.len());
                    let mut seeds = Vec::with_capacity(count * n);
                    for c in 0..count {
                        let i = if count == 1 {
                            0
                        } else {
                            c * (admissible.len() - 1) / (count - 1)
                        };
                        seeds.extend_from_slice(admissible[i]);
                    }
                    Ok(Some((target, seeds)))
                },
            )
            .collect::<Result<_, StudyError>>()?;
        let (targets, seeds): (Vec<_>, Vec<_>) = cells.into_iter().flatten().unzip();
        if targets.is_empty() {
            return Err(StudyError::Input {
                file: design.path.clone(),
                line: None,
                key: Some("cost.form".into()),
                message: format!(
                    "the task form: no position of the {g}x{g} grid is reached by the start \
                     design outside the weight's dead zones"
                ),
            });
        }
        Ok(TaskSamples {
            targets,
            seeds,
            lower,
            upper,
            inv_margin,
            temperature: file.cost.task_temperature,
        })
    }

    /// Number of positions.
    pub(crate) fn positions(&self) -> usize {
        self.targets.len()
    }

    /// Number of seed configurations over all positions.
    pub(crate) fn configurations(&self, n: usize) -> usize {
        self.seeds.iter().map(|s| s.len() / n.max(1)).sum()
    }
}

impl Evaluator<'_> {
    /// The workspace values of the task form at `model` (see the module documentation).
    pub(crate) fn task_workspace<T: Lane>(
        &self,
        task: &TaskSamples,
        model: &Model<T>,
        terms: [bool; 3],
    ) -> WorkspaceValues<T> {
        let nm = METRICS.len();
        let n = model.nq();
        let nv = nm + 3;
        let on: Vec<(usize, f64)> = (0..3)
            .filter(|&i| terms[i] && self.weights.w[i] != 0.0)
            .map(|i| (i, self.weights.w[i]))
            .collect();
        let region = self.region();
        let point = Vector3::from(self.settings.point.map(lit::<T>));
        let shoulder = 1.min(n - 1);
        let acc: Vec<Acc<T>> = (0..task.positions())
            .into_par_iter()
            .map_init(
                || Worker {
                    data: Data::new(model),
                    m: Metrics::<T, 3>::new(model),
                    q: vec![T::zero(); n],
                    zero: vec![T::zero(); n],
                    w: Vec::new(),
                    c: Vec::new(),
                    values: Vec::new(),
                    e: Vec::new(),
                },
                |wk, p| {
                    let Worker {
                        data,
                        m,
                        q,
                        zero,
                        w: ws,
                        c: cs,
                        values,
                        e,
                    } = wk;
                    let mut a = Acc::new(nm, n);
                    let target = Vector3::from(task.targets[p].map(lit::<T>));
                    // The configurations with a finite cost: weight, cost, values (nv each);
                    // the others only count.
                    ws.clear();
                    cs.clear();
                    values.clear();
                    let (mut w_infinite, mut n_infinite) = (T::zero(), 0usize);
                    for seed in task.seeds[p].chunks_exact(n) {
                        for (qi, &x) in q.iter_mut().zip(seed) {
                            *qi = lit(x);
                        }
                        project(model, data, q, &target, &point);
                        evaluate(
                            model,
                            data,
                            m,
                            &self.settings,
                            &self.weights,
                            q,
                            zero,
                            self.request,
                        );
                        let miss: f64 = scalar_re((target - data.op_position).norm());
                        if m.flags.is_singular() || miss.is_nan() || miss >= 1e-8 {
                            continue;
                        }
                        let mut w = task.limit_factor(q);
                        if let Some((lo, hi)) = self.band {
                            w *= smooth(m.conditioning, lo, hi);
                        }
                        if let Some((r, blend)) = region {
                            let d = (target - data.bodies[shoulder].translation).norm();
                            w *= smooth(d, r, r + blend);
                        }
                        if w <= T::zero() {
                            continue;
                        }
                        let c = on
                            .iter()
                            .fold(T::zero(), |s, &(i, wi)| s + m.cost_terms[i] * lit(wi))
                            .finite_derivative();
                        let w = w.finite_derivative();
                        if !c.is_finite() {
                            w_infinite += w;
                            n_infinite += 1;
                            continue;
                        }
                        ws.push(w);
                        cs.push(c);
                        for (k, need) in self.needed.iter().enumerate() {
                            values.push(if *need {
                                METRICS[k].value(m)
                            } else {
                                T::zero()
                            });
                        }
                        values.extend_from_slice(&m.cost_terms);
                    }
                    if ws.is_empty() {
                        if n_infinite > 0 {
                            // Every configuration has an infinite cost: so has the position.
                            let w = w_infinite / lit(n_infinite as f64);
                            for i in 0..3 {
                                a.add(nm + i, w, lit(f64::INFINITY));
                            }
                            a.sw_all += w;
                        }
                        return a;
                    }
                    let sw = ws.iter().fold(T::zero(), |s, &w| s + w);
                    let mean_c = ws
                        .iter()
                        .zip(cs.iter())
                        .fold(T::zero(), |s, (&w, &c)| s + w * c)
                        / sw;
                    let tau = mean_c.abs() * lit(task.temperature) + lit(1e-300);
                    let c_min = cs
                        .iter()
                        .map(|&c| scalar_re(c))
                        .fold(f64::INFINITY, f64::min);
                    e.clear();
                    e.extend(
                        ws.iter()
                            .zip(cs.iter())
                            .map(|(&w, &c)| w * (-(c - lit(c_min)) / tau).exp()),
                    );
                    let z = e.iter().fold(T::zero(), |s, &x| s + x);
                    let weight = ws
                        .iter()
                        .zip(e.iter())
                        .fold(T::zero(), |s, (&w, &x)| s + x * w)
                        / z;
                    a.sw_all += weight.finite_derivative();
                    for i in 0..nv {
                        if i < nm && !self.needed[i] {
                            continue;
                        }
                        let x = values
                            .chunks_exact(nv)
                            .zip(e.iter())
                            .fold(T::zero(), |s, (v, &pk)| s + pk * v[i])
                            / z;
                        a.add(i, weight, x);
                    }
                    a
                },
            )
            .collect();
        let mut total = Acc::new(nm, n);
        for a in &acc {
            total.merge(a);
        }
        // The gravity maximum over the joint-workspace samples.
        let lse: Vec<Vec<T>> = (0..self.points.len())
            .into_par_iter()
            .fold_chunks(
                64,
                || (Data::new(model), vec![T::zero(); n], vec![T::zero(); n]),
                |(mut data, mut q, mut s), k| {
                    for (qi, &x) in q.iter_mut().zip(self.points.point(k)) {
                        *qi = lit(x);
                    }
                    forward_kinematics(model, &mut data, &q);
                    gravity(model, &mut data);
                    for (i, si) in s.iter_mut().enumerate() {
                        *si += self.lse_term(i, data.gravity[i]);
                    }
                    (data, q, s)
                },
            )
            .map(|(_, _, s)| s)
            .collect();
        for s in &lse {
            for (t, x) in total.lse.iter_mut().zip(s) {
                *t += *x;
            }
        }
        self.reduce(&total, n)
    }
}

impl TaskSamples {
    /// The joint-limit factor of w(q) at q, in T (SPEC §4).
    fn limit_factor<T: Lane>(&self, q: &[T]) -> T {
        let mut f = T::one();
        for (i, &x) in q.iter().enumerate() {
            if self.inv_margin[i] == 0.0 {
                continue;
            }
            let d_lo = x - lit(self.lower[i]);
            let d_hi = lit::<T>(self.upper[i]) - x;
            let d = if d_lo < d_hi { d_lo } else { d_hi };
            f *= smooth(d * lit(self.inv_margin[i]), 0.0, 1.0);
        }
        f
    }
}

/// Per-worker scratch of the task form: kinematics, metrics, and the buffers of one
/// position's configurations (reused, so a position allocates nothing but its sums).
struct Worker<T: Lane> {
    data: Data<T>,
    m: Metrics<T, 3>,
    q: Vec<T>,
    zero: Vec<T>,
    w: Vec<T>,
    c: Vec<T>,
    values: Vec<T>,
    e: Vec<T>,
}

/// Carries `q` onto `target` (world, m) by [`PROJECTION_STEPS`] minimum-norm Gauss-Newton
/// steps on the position rows of the Jacobian. Leaves `q` where it is when JJᵀ is singular.
fn project<T: Lane>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &mut [T],
    target: &Vector3<T>,
    point: &Vector3<T>,
) {
    for _ in 0..PROJECTION_STEPS {
        forward_kinematics(model, data, q);
        jacobian(model, data, point);
        let e = target - data.op_position;
        let j = &data.jacobian;
        let mut g = Matrix3::<T>::zeros();
        for a in 0..3 {
            for b in 0..3 {
                g[(a, b)] = (0..q.len()).fold(T::zero(), |s, i| s + j[(a, i)] * j[(b, i)]);
            }
        }
        let Some(gi) = g.try_inverse() else {
            return;
        };
        let y = gi * e;
        for (i, qi) in q.iter_mut().enumerate() {
            *qi += j[(0, i)] * y[0] + j[(1, i)] * y[1] + j[(2, i)] * y[2];
        }
    }
}
