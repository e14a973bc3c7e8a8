//! The workspace cost and the constraints of a design at η, in any scalar: `f64` for values,
//! dual vectors for exact gradients (forward mode, up to [`LANES`] directions per pass), and
//! for the designs the module `adjoint` covers, the same gradients by adjoints over one f64
//! pass. The sample points are fixed (common random numbers) and the weight w(q, η) is
//! differentiated with the rest, so the mean Σ w C / Σ w carries the quotient rule.

use crate::design::{ConstrainedQuantity, Design, Sense};
use crate::file::{Statistic, TaskKind};
use artisan_analysis::robot::{first_joint_is_vertical, rest_value};
use artisan_dynamics::{
    forward_kinematics, gravity, jacobian, lit, ChainParts, Data, Model, Scalar,
};
pub use artisan_opspace::METRICS;
use artisan_opspace::{evaluate, union, CostWeights, MetricId, Metrics, Request, Settings};
use artisan_workspace::{Domain, PointSet, Sampler, Weight};
use nalgebra::Vector3;
use num_dual::DualSVec64;
use rayon::prelude::*;

/// Directions per forward-mode pass.
pub const LANES: usize = 8;

/// A scalar whose derivative part can be checked: a sample whose value is finite but whose
/// derivative is not (a singular value's derivative where two coincide, √ at 0) keeps its
/// value and contributes no derivative.
pub trait Lane: Scalar + Send + Sync {
    /// `self` with every non-finite derivative component replaced by 0.
    fn finite_derivative(self) -> Self;
}

impl Lane for f64 {
    fn finite_derivative(self) -> Self {
        self
    }
}

impl<const N: usize> Lane for DualSVec64<N> {
    fn finite_derivative(mut self) -> Self {
        if let Some(e) = self.eps.0.as_mut() {
            e.iter_mut()
                .filter(|x| !x.is_finite())
                .for_each(|x| *x = 0.0);
        }
        self
    }
}

/// Workspace means of a design at one η.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceValues<T> {
    /// Weighted means of C1, C2, C3 (α included); +∞ when the term is infinite on part of
    /// the weighted workspace.
    pub terms: [T; 3],
    /// Weighted mean of each metric of [`METRICS`] the study needs (others 0).
    pub mean: Vec<T>,
    /// Weighted std/mean of each needed metric (others 0).
    pub std_over_mean: Vec<T>,
    /// Smooth maximum over the samples of |g_i(q)| per joint, N·m.
    pub gravity_max: Vec<T>,
    /// Σ w over the samples (× volume), and the share of the weight where each of C1..C3 is
    /// infinite.
    pub weight: T,
    /// Share of the weight where C1, C2, C3 are infinite (left out of their means).
    pub infinite_share: [f64; 3],
}

/// Values, the objective's gradient and the constraints' Jacobian (a row per constraint) with
/// respect to the free parameters, in their order.
pub type ValuesAndGradients = (Values<f64>, Vec<f64>, Vec<Vec<f64>>);

/// Values of the objective and every constraint of a step at one η.
#[derive(Debug, Clone, PartialEq)]
pub struct Values<T> {
    /// Workspace means.
    pub workspace: WorkspaceValues<T>,
    /// The objective Σ wᵢ mean(Cᵢ) (+ uniformity term) of the terms that count.
    pub cost: T,
    /// Every constraint's value (in its own unit), in design order.
    pub constraints: Vec<T>,
}

/// One sample point of [`Evaluator::sweep`] after its evaluation.
pub(crate) struct Sample<'s, T: Scalar, const M: usize> {
    /// The dynamics at the point (forward kinematics and g(q) always; the rest when the
    /// point was evaluated).
    pub(crate) data: &'s Data<T>,
    /// The metrics at the point (meaningful when it was evaluated, `base > 0`).
    pub(crate) metrics: &'s Metrics<T, M>,
    /// The η-independent part of the weight: the joint-limit factor × the sampler's density
    /// weight (0: the point counts for the gravity maxima only).
    pub(crate) base: f64,
    /// w(q, η): `base` × the conditioning band × the task-space factor.
    pub(crate) weight: T,
    /// Whether the point counts in the means (evaluated, not singular, w > 0).
    pub(crate) counts: bool,
}

/// Evaluates a design over a fixed sample set.
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    /// The design.
    pub design: &'a Design,
    /// The fixed points.
    pub points: PointSet,
    /// η-independent joint-limit factor of w(q) per point.
    pub(crate) limit_factor: Vec<f64>,
    /// Metric settings.
    pub settings: Settings,
    /// α and w of the cost (fixed for the study, SPEC §6).
    pub weights: CostWeights,
    /// Metrics the study needs.
    pub(crate) needed: Vec<bool>,
    pub(crate) request: Request,
    pub(crate) band: Option<(f64, f64)>,
    /// Scale s_i and shift c_i of the log-sum-exp smooth maximum of |g_i|.
    pub(crate) lse: Vec<(f64, f64)>,
    /// Which joints were integrated out (vertical first joint).
    pub dropped_first: bool,
    /// The positions and configurations of the task form of the cost, when the design asks
    /// for it.
    pub(crate) task: Option<crate::taskform::TaskSamples>,
}

impl<'a> Evaluator<'a> {
    /// The evaluator of `design` with its own sample count, or `samples` points.
    pub fn new(
        design: &'a Design,
        samples: Option<u64>,
        weights: CostWeights,
    ) -> Result<Self, crate::StudyError> {
        let w = &design.file.workspace;
        let c = &design.file.cost;
        let settings = Settings::default()
            .with_point(design.file.robot.point)
            .with_norm(c.norm)
            .with_length(c.length)
            .with_gravity_bound(c.gravity_bound)
            .with_speed_fraction(c.speed_fraction);
        let ws = |e: artisan_workspace::Error| crate::StudyError::Workspace(e.to_string());
        let lo: Vec<f64> = design.ranges.iter().map(|r| r[0]).collect();
        let hi: Vec<f64> = design.ranges.iter().map(|r| r[1]).collect();
        let mut domain = Domain::new(lo, hi).map_err(ws)?;
        let model0 = design.model::<f64>(&design.start());
        let dropped_first = !w.keep_vertical && first_joint_is_vertical(&model0);
        if dropped_first {
            domain = domain
                .fix(0, rest_value(design.ranges[0][0], design.ranges[0][1]))
                .map_err(ws)?;
        }
        let sampler = Sampler::Sobol {
            n: samples.unwrap_or(w.samples),
            seed: w.seed,
        };
        let points = PointSet::new(&domain, &sampler, 0).map_err(ws)?;
        let weight = Weight::default().with_limit_fraction(w.limit_margin);
        weight.validate(&domain).map_err(ws)?;
        let limit_factor = (0..points.len())
            .map(|k| weight.limit_factor(&domain, points.point(k)))
            .collect();
        let mut needed = vec![false; METRICS.len()];
        // The κ halves of the terms that count (calibration of α, SPEC §4).
        let kappas = [MetricId::KappaLambda, MetricId::KappaE0, MetricId::KappaEv];
        for (k, &w) in kappas.iter().zip(&weights.w) {
            needed[*k as usize] = w != 0.0;
        }
        for con in &design.constraints {
            if let ConstrainedQuantity::Metric { metric, .. } = con.quantity {
                needed[metric] = true;
            }
        }
        if let Some(u) = &c.uniformity {
            if let Some(k) = METRICS.iter().position(|d| d.name == u.metric) {
                needed[k] = true;
            }
        }
        // Only what the terms with a non-zero weight need (Nv, Ev and their 2^(n-1) velocity
        // sign vectors only when C3 counts).
        let mut request = Request {
            conditioning: true,
            ..Request::cost(&weights)
        };
        for (d, &n) in METRICS.iter().zip(&needed) {
            if n {
                request = union(request, d.needs);
            }
        }
        let band = Some((w.conditioning[0], w.conditioning[1]));
        let mut ev = Evaluator {
            design,
            points,
            limit_factor,
            settings,
            weights,
            needed,
            request,
            band,
            lse: vec![(1.0, 0.0); design.nq()],
            dropped_first,
            task: None,
        };
        // The smooth maximum's shift and scale from the start design: c_i = max |g_i|,
        // s_i = 0.003 c_i (overestimates the maximum by at most s_i ln N).
        let g = ev.gravity_maxima(&design.start());
        ev.lse = g.iter().map(|&c| (0.003 * c.max(1e-9), c)).collect();
        if design.file.cost.form == crate::CostForm::Task {
            ev.task = Some(crate::taskform::TaskSamples::new(&ev)?);
        }
        Ok(ev)
    }

    /// The evaluator of `design` with its cost in the joint form whatever the design file
    /// says (the calibration of α and w, SPEC §4, is always over the joint workspace).
    pub fn joint_form(mut self) -> Self {
        self.task = None;
        self
    }

    /// The number of positions and of configurations of the task form (SPEC §4
    /// "Redundancy"); `None` for the joint form.
    pub fn task_form_size(&self) -> Option<(usize, usize)> {
        self.task
            .as_ref()
            .map(|t| (t.positions(), t.configurations(self.design.nq())))
    }

    /// The same evaluator computing every metric of [`METRICS`] (for reports).
    pub fn with_all_metrics(mut self) -> Self {
        self.needed = vec![true; METRICS.len()];
        for d in &METRICS {
            self.request = union(self.request, d.needs);
        }
        self
    }

    /// The metrics computed (index into [`METRICS`]).
    pub fn computed_metrics(&self) -> Vec<usize> {
        (0..METRICS.len()).filter(|&k| self.needed[k]).collect()
    }

    /// The largest |g_i(q)| over the samples per joint, N·m (exact, f64).
    pub fn gravity_maxima(&self, eta: &[f64]) -> Vec<f64> {
        let model = self.design.model::<f64>(eta);
        let mut data = Data::new(&model);
        let mut out = vec![0.0f64; model.nq()];
        for k in 0..self.points.len() {
            forward_kinematics(&model, &mut data, self.points.point(k));
            gravity(&model, &mut data);
            for (o, g) in out.iter_mut().zip(data.gravity.iter()) {
                *o = o.max(g.abs());
            }
        }
        out
    }

    /// Number of sample points.
    pub fn samples(&self) -> usize {
        self.points.len()
    }

    /// Workspace means at design η in scalar T (the task form picks each position's
    /// configuration by the whole cost).
    pub fn workspace<T: Lane>(&self, eta: &[T]) -> WorkspaceValues<T> {
        self.workspace_for(eta, [true; 3])
    }

    /// Workspace means at design η in scalar T; the task form picks each position's
    /// configuration by the cost terms `terms` (those with a non-zero weight).
    pub fn workspace_for<T: Lane>(&self, eta: &[T], terms: [bool; 3]) -> WorkspaceValues<T> {
        self.workspace_on(&self.design.model(eta), terms)
    }

    /// [`Evaluator::workspace_for`] of the design's model at η, already built.
    fn workspace_on<T: Lane>(&self, model: &Model<T>, terms: [bool; 3]) -> WorkspaceValues<T> {
        if let Some(task) = &self.task {
            return self.task_workspace(task, model, terms);
        }
        match self.design.task {
            TaskKind::Position => self.workspace_m::<T, 3>(model, [0, 1, 2]),
            TaskKind::Pose => self.workspace_m::<T, 6>(model, [0, 1, 2, 3, 4, 5]),
            TaskKind::PlanarXz => self.workspace_m::<T, 2>(model, [0, 2]),
        }
    }

    fn workspace_m<T: Lane, const M: usize>(
        &self,
        model: &Model<T>,
        rows: [usize; M],
    ) -> WorkspaceValues<T> {
        let (total, _) = self.sweep(model, rows, || (), |_, _| {});
        self.reduce(&total, model.nq())
    }

    /// Evaluates every sample point in T and sums what the workspace values need; `visit`
    /// sees each sample after its evaluation (into a per-chunk `X` made by `init`; the chunks'
    /// `X` come back in point order, so merging them in order is deterministic).
    pub(crate) fn sweep<T: Lane, const M: usize, X: Send>(
        &self,
        model: &Model<T>,
        rows: [usize; M],
        init: impl Fn() -> X + Sync,
        visit: impl Fn(&mut X, &Sample<T, M>) + Sync,
    ) -> (Acc<T>, Vec<X>) {
        let nm = METRICS.len();
        let n = model.nq();
        const CHUNK: usize = 32;
        let chunks = self.points.len().div_ceil(CHUNK);
        let shoulder = 1.min(n - 1);
        let region = self.region();
        let parts: Vec<(Acc<T>, X)> = (0..chunks)
            .into_par_iter()
            .map(|c| {
                let mut data = Data::new(model);
                let mut m = Metrics::<T, M>::with_rows(model, rows);
                let zero = vec![T::zero(); n];
                let mut a = Acc::new(nm, n);
                let mut x = init();
                let mut q = vec![T::zero(); n];
                // Whether `evaluate` computes g(q) (every group past Λ does).
                let r = self.request;
                let gives_gravity =
                    r.jbar || r.accel || r.velocity || r.polytope || r.manipulability || r.mu;
                for k in c * CHUNK..((c + 1) * CHUNK).min(self.points.len()) {
                    for (qi, &x) in q.iter_mut().zip(self.points.point(k)) {
                        *qi = lit(x);
                    }
                    let lf = self.limit_factor[k];
                    if lf == 0.0 {
                        forward_kinematics(model, &mut data, &q);
                    } else {
                        evaluate(
                            model,
                            &mut data,
                            &mut m,
                            &self.settings,
                            &self.weights,
                            &q,
                            &zero,
                            self.request,
                        );
                    }
                    // The gravity maximum counts every sample (its kinematics are the
                    // evaluation's, or the forward kinematics above).
                    if lf == 0.0 || !gives_gravity || m.flags.is_singular() {
                        gravity(model, &mut data);
                    }
                    for i in 0..n {
                        a.lse[i] += self.lse_term(i, data.gravity[i]);
                    }
                    let base = lf * self.points.rho[k];
                    let mut w: T = lit(base);
                    let counts = lf != 0.0 && {
                        if let Some((lo, hi)) = self.band {
                            w *= smooth(m.conditioning, lo, hi);
                        }
                        if let Some((r, blend)) = region {
                            // `evaluate` placed the operational point (its Jacobian step).
                            let d = (data.op_position - data.bodies[shoulder].translation).norm();
                            w *= smooth(d, r, r + blend);
                        }
                        !m.flags.is_singular() && w > T::zero()
                    };
                    visit(
                        &mut x,
                        &Sample {
                            data: &data,
                            metrics: &m,
                            base,
                            weight: w,
                            counts,
                        },
                    );
                    if !counts {
                        continue;
                    }
                    a.sw_all += w.finite_derivative();
                    for (i, &t) in m.cost_terms.iter().enumerate() {
                        a.add(nm + i, w, t);
                    }
                    for (k2, &need) in self.needed.iter().enumerate() {
                        if need {
                            a.add(k2, w, METRICS[k2].value(&m));
                        }
                    }
                }
                (a, x)
            })
            .collect();
        let mut total = Acc::new(nm, n);
        let mut xs = Vec::with_capacity(parts.len());
        for (a, x) in parts {
            total.merge(&a);
            xs.push(x);
        }
        (total, xs)
    }

    /// The minimum radius about the shoulder and the blend of the weight's task-space factor
    /// (m), when the design keeps one.
    pub(crate) fn region(&self) -> Option<(f64, f64)> {
        let w = &self.design.file.workspace;
        w.min_radius.map(|r| (r, w.blend))
    }

    /// The term exp((|g_i| − c_i)/s_i) of joint i's log-sum-exp smooth maximum of |g_i|.
    #[inline]
    pub(crate) fn lse_term<T: Scalar>(&self, i: usize, g: T) -> T {
        let (s, c0) = self.lse[i];
        ((g.abs() - lit(c0)) / lit(s)).exp()
    }

    /// The workspace values from the sums over every sample.
    pub(crate) fn reduce<T: Lane>(&self, total: &Acc<T>, n: usize) -> WorkspaceValues<T> {
        let nm = METRICS.len();
        let mean = |i: usize| -> T {
            if total.sw[i] > T::zero() {
                total.swx[i] / total.sw[i]
            } else {
                T::zero()
            }
        };
        // A term that is infinite on part of the weighted workspace (κ = ∞ where torque bounds
        // saturate) makes the cost infinite: leaving those samples out would reward designs
        // that saturate more of the workspace.
        let term = |i: usize| -> T {
            if total.w_inf[i] > 0.0 {
                lit(f64::INFINITY)
            } else {
                mean(i)
            }
        };
        let terms = [term(nm), term(nm + 1), term(nm + 2)];
        let mut means = vec![T::zero(); nm];
        let mut rel = vec![T::zero(); nm];
        for k in 0..nm {
            if self.needed[k] && total.sw[k] > T::zero() {
                let mu = mean(k);
                let var = total.swx2[k] / total.sw[k] - mu * mu;
                let var = if var > T::zero() { var } else { T::zero() };
                means[k] = mu;
                rel[k] = if mu != T::zero() {
                    var.sqrt() / mu.abs()
                } else {
                    T::zero()
                };
            }
        }
        let gravity_max = (0..n)
            .map(|i| {
                let (s, c0) = self.lse[i];
                total.lse[i].ln() * lit(s) + lit(c0)
            })
            .collect();
        let wsum = total.sw_all;
        let share = |i: usize| -> f64 {
            let all: f64 = scalar_re(wsum);
            if all > 0.0 {
                total.w_inf[i] / all
            } else {
                0.0
            }
        };
        WorkspaceValues {
            terms,
            mean: means,
            std_over_mean: rel,
            gravity_max,
            weight: wsum,
            infinite_share: [share(nm), share(nm + 1), share(nm + 2)],
        }
    }

    /// Objective of a step (its cost terms) and every constraint at η.
    pub fn values<T: Lane>(&self, eta: &[T], terms: [bool; 3], uniformity: bool) -> Values<T> {
        let parts = self.design.parts(eta);
        let model = self.design.layout.model(&parts);
        let ws = self.workspace_on(&model, terms);
        let cost = self.objective(&ws, terms, uniformity);
        let constraints = self.constraints_on(eta, &parts, &model, &ws);
        Values {
            workspace: ws,
            cost,
            constraints,
        }
    }

    /// The objective Σ wᵢ mean(Cᵢ) over the terms that count (+ the uniformity term).
    pub(crate) fn objective<T: Scalar>(
        &self,
        ws: &WorkspaceValues<T>,
        terms: [bool; 3],
        uniformity: bool,
    ) -> T {
        let mut cost = T::zero();
        for ((&on, &t), &w) in terms.iter().zip(&ws.terms).zip(&self.weights.w) {
            if on && w != 0.0 {
                cost += t * lit(w);
            }
        }
        if uniformity {
            if let Some(u) = &self.design.file.cost.uniformity {
                let k = METRICS.iter().position(|d| d.name == u.metric).unwrap_or(0);
                cost += ws.std_over_mean[k] * lit(u.weight);
            }
        }
        cost
    }

    pub(crate) fn constraints<T: Scalar>(&self, eta: &[T], ws: &WorkspaceValues<T>) -> Vec<T> {
        let parts = self.design.parts(eta);
        let model = self.design.layout.model(&parts);
        self.constraints_on(eta, &parts, &model, ws)
    }

    /// Every constraint's value at η, whose parts and model are given.
    pub(crate) fn constraints_on<T: Scalar>(
        &self,
        eta: &[T],
        parts: &ChainParts<T>,
        model: &Model<T>,
        ws: &WorkspaceValues<T>,
    ) -> Vec<T> {
        let d = self.design;
        let point: Vector3<T> = Vector3::new(
            lit(self.settings.point[0]),
            lit(self.settings.point[1]),
            lit(self.settings.point[2]),
        );
        d.constraints
            .iter()
            .map(|c| match &c.quantity {
                ConstrainedQuantity::Reach { q, shoulder } => {
                    let mut data = Data::new(model);
                    let qt: Vec<T> = q.iter().map(|&x| lit(x)).collect();
                    forward_kinematics(model, &mut data, &qt);
                    jacobian(model, &mut data, &point);
                    (data.op_position - data.bodies[*shoulder].translation).norm()
                }
                ConstrainedQuantity::MovingMass => model.moving_mass(),
                ConstrainedQuantity::TorqueSum => model
                    .joints()
                    .iter()
                    .fold(T::zero(), |s, j| s + j.actuator.peak_torque),
                ConstrainedQuantity::GravityHolding { joint, margin } => {
                    ws.gravity_max[*joint] * lit(1.0 + margin)
                        - model.joints()[*joint].actuator.peak_torque
                }
                ConstrainedQuantity::Deflection { q } => {
                    crate::deflection::deflection(d, parts, model, eta, q, &point).norm()
                }
                ConstrainedQuantity::Linear(terms) => terms
                    .iter()
                    .fold(T::zero(), |s, &(i, c)| s + eta[i] * lit(c)),
                ConstrainedQuantity::Metric { metric, statistic } => match statistic {
                    Statistic::Mean => ws.mean[*metric],
                    Statistic::StdOverMean => ws.std_over_mean[*metric],
                },
            })
            .collect()
    }

    /// Values and the gradient (with respect to the parameters `free`, in that order) of the
    /// objective and of every constraint: by adjoints over the samples where
    /// [`Evaluator::adjoint_applies`] (the cost of the gradient then barely depends on the
    /// number of parameters), by forward mode otherwise.
    pub fn values_and_gradients(
        &self,
        eta: &[f64],
        free: &[usize],
        terms: [bool; 3],
        uniformity: bool,
    ) -> ValuesAndGradients {
        if self.adjoint_applies(terms, uniformity) {
            if let Some(r) = self.adjoint_values_and_gradients(eta, free, terms) {
                return r;
            }
        }
        self.forward_values_and_gradients(eta, free, terms, uniformity)
    }

    /// [`Evaluator::values_and_gradients`] by forward mode whatever the design: [`LANES`]
    /// directions per pass through the whole pipeline.
    pub fn forward_values_and_gradients(
        &self,
        eta: &[f64],
        free: &[usize],
        terms: [bool; 3],
        uniformity: bool,
    ) -> ValuesAndGradients {
        let mut grad = vec![0.0; free.len()];
        let mut jac = vec![vec![0.0; free.len()]; self.design.constraints.len()];
        let mut values = None;
        for (pass, window) in free.chunks(LANES).enumerate() {
            let x = seeded(eta, window);
            let v = self.values(&x, terms, uniformity);
            for (l, _) in window.iter().enumerate() {
                let col = pass * LANES + l;
                grad[col] = eps(&v.cost, l);
                for (r, c) in v.constraints.iter().enumerate() {
                    jac[r][col] = eps(c, l);
                }
            }
            if values.is_none() {
                values = Some(re_values(&v));
            }
        }
        let values = values.unwrap_or_else(|| self.values(eta, terms, uniformity));
        (values, grad, jac)
    }
}

/// η as dual numbers whose lane l is the direction of parameter `window[l]`.
pub(crate) fn seeded(eta: &[f64], window: &[usize]) -> Vec<DualSVec64<LANES>> {
    eta.iter()
        .enumerate()
        .map(|(i, &v)| {
            let d = DualSVec64::<LANES>::from_re(v);
            match window.iter().position(|&f| f == i) {
                Some(l) => d.derivative(l),
                None => d,
            }
        })
        .collect()
}

/// s((x − lo)/(hi − lo)) in T.
pub(crate) fn smooth<T: Scalar>(x: T, lo: f64, hi: f64) -> T {
    let t = (x - lit(lo)) / lit(hi - lo);
    if t <= T::zero() {
        T::zero()
    } else if t >= T::one() {
        T::one()
    } else {
        t * t * (lit::<T>(3.0) - t * lit(2.0))
    }
}

pub(crate) fn scalar_re<T: Scalar>(x: T) -> f64 {
    // The real part of a scalar: f64 and dual numbers both order by it.
    x.to_subset().unwrap_or(f64::NAN)
}

pub(crate) fn eps(x: &DualSVec64<LANES>, l: usize) -> f64 {
    x.eps.0.as_ref().map_or(0.0, |v| v[l])
}

fn re_values(v: &Values<DualSVec64<LANES>>) -> Values<f64> {
    let re = |x: &DualSVec64<LANES>| x.re;
    let w = &v.workspace;
    Values {
        workspace: WorkspaceValues {
            terms: [re(&w.terms[0]), re(&w.terms[1]), re(&w.terms[2])],
            mean: w.mean.iter().map(re).collect(),
            std_over_mean: w.std_over_mean.iter().map(re).collect(),
            gravity_max: w.gravity_max.iter().map(re).collect(),
            weight: re(&w.weight),
            infinite_share: w.infinite_share,
        },
        cost: re(&v.cost),
        constraints: v.constraints.iter().map(re).collect(),
    }
}

/// Per-chunk sums: Σ w, Σ w x, Σ w x² per value (finite values only; the weight where a value
/// is infinite apart), Σ w over the samples, Σ exp of the gravity LSE per joint.
pub(crate) struct Acc<T> {
    pub(crate) sw: Vec<T>,
    pub(crate) swx: Vec<T>,
    pub(crate) swx2: Vec<T>,
    pub(crate) w_inf: Vec<f64>,
    pub(crate) sw_all: T,
    pub(crate) lse: Vec<T>,
}

impl<T: Lane> Acc<T> {
    pub(crate) fn new(nm: usize, n: usize) -> Self {
        let z = || vec![T::zero(); nm + 3];
        Acc {
            sw: z(),
            swx: z(),
            swx2: z(),
            w_inf: vec![0.0; nm + 3],
            sw_all: T::zero(),
            lse: vec![T::zero(); n],
        }
    }

    pub(crate) fn add(&mut self, i: usize, w: T, x: T) {
        let (w, x) = (w.finite_derivative(), x.finite_derivative());
        if x.is_finite() {
            self.sw[i] += w;
            self.swx[i] += w * x;
            self.swx2[i] += w * x * x;
        } else {
            self.w_inf[i] += scalar_re(w);
        }
    }

    pub(crate) fn merge(&mut self, o: &Self) {
        for i in 0..self.sw.len() {
            self.sw[i] += o.sw[i];
            self.swx[i] += o.swx[i];
            self.swx2[i] += o.swx2[i];
            self.w_inf[i] += o.w_inf[i];
        }
        self.sw_all += o.sw_all;
        for (a, b) in self.lse.iter_mut().zip(&o.lse) {
            *a += *b;
        }
    }
}

/// The signed violation of a constraint's bound: `value − target` (equality), `value − max`,
/// `min − value` (≤ 0 is feasible).
pub fn violation(sense: Sense, value: f64) -> f64 {
    match sense {
        Sense::Equal(t) => value - t,
        Sense::Max(b) => value - b,
        Sense::Min(b) => b - value,
    }
}
