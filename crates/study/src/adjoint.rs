//! The gradient of the joint-form workspace cost and of the gravity maxima by adjoints
//! (reverse mode written out): one f64 pass over the samples carries, per sample, the adjoint
//! of the sample's cost back to A(q), J(q), g(q) and the peak torques, and from there to the
//! model's own parameters (each body's mass, centre of mass and inertia in its frame, each
//! joint origin's translation in its parent's frame, the tip's, the peak torques and reflected
//! rotor inertias). Those sums are then contracted once with the tangent of the model η ↦
//! Model (dual numbers, one model per pass of [`LANES`] directions), so the sample pass costs
//! the same whatever the number of parameters.
//!
//! With W_t the cost weights, c_k = Σ_t W_t C_t(q_k) and S = Σ_k w_k over the counting
//! samples, the objective T = Σ_k w_k c_k / S has the gradient
//! dT = (Σ_k w_k dc_k + Σ_k (c_k − T) dw_k) / S (quotient rule; w depends on η through the
//! conditioning of J and the distance of the operational point from the shoulder).
//!
//! Per sample, with E = J A⁻¹ (m×n), Λ⁻¹ = J A⁻¹ Jᵀ, C1 = λ_max(Λ) + α₁ λ_max/λ_min and
//! C2 = 1/σ_max(E0) + α₂ σ_max/σ_min (E0 = E N0, N0_i = τ_i − |γ_i| where positive, γ = ḡ or g):
//! - a simple eigenvalue λ of a symmetric S has dλ = tr(P dS), P = v vᵀ = adj(S − λI) /
//!   tr adj(S − λI); a singular value σ of E0 has dσ = tr(P E0 dE0ᵀ)/σ with P the projector of
//!   E0 E0ᵀ at σ²;
//! - Λ̄ ↦ (Λ⁻¹)‾ = −Λ Λ̄ Λ; Ē ↦ J̄ += Ē A⁻¹, Ā −= Eᵀ Ē A⁻¹; (Λ⁻¹)‾ = L̄ ↦ J̄ += (L̄ + L̄ᵀ) E,
//!   Ā −= Eᵀ L̄ E; ḡ = Jᵀ Λ E g ↦ J̄, Λ̄, Ē and the adjoint of g;
//! - A = Σ_b Σ_{i,j≤b} S_iᵀ I_b S_j (I_b the spatial inertia at the world origin: mass m,
//!   first moment h, rotational inertia I_o) and g_i = −z_i·((h_{≥i} − p_i m_{≥i}) × g₀) give
//!   the adjoints of (m, h, I_o) per body, mapped to the body frame through
//!   h = m (R c + p), I_o = R I_c Rᵀ + m (|c_w|² 1 − c_w c_wᵀ);
//! - translating joint i's origin by Δ (world) moves bodies i.. rigidly: the operational point
//!   by Δ, J's columns j < i by z_j × Δ, g_j (j < i) by −m_{≥i} Δ·(g₀ × z_j), and A_jk
//!   (j < i) by Δ·(u_k × z_j) (k ≥ i, u_k = z_k × (h_{≥k} − m_{≥k} p_k)) or
//!   Δ·(w_ik × z_j) + Δ·(w_ij × z_k) (k < i, w_ik = z_k × (h_{≥i} − m_{≥i} p_k)).
//!
//! With the Frobenius norm, ‖X‖_F = √tr(XᵀX) gives Λ̄ = Λ/‖Λ‖_F, (Λ⁻¹)‾ = Λ⁻¹/‖Λ⁻¹‖_F,
//! Ē0 = E0/‖E0‖_F and, for ‖E0⁺‖_F² = tr (E0 E0ᵀ)⁻¹, Ē0 = −G⁻² E0/‖E0⁺‖_F (G = E0 E0ᵀ).
//!
//! Where it applies ([`Evaluator::adjoint_applies`]: the joint form, a position task,
//! C3 and the uniformity term not counted, no bound on a workspace statistic of a
//! metric, revolute joints, parameters that move joint origins and the tip only by
//! translation) it gives what forward mode gives to rounding; elsewhere
//! [`Evaluator::values_and_gradients`] uses forward mode.

use crate::design::ConstrainedQuantity;
use crate::eval::{
    eps, seeded, Evaluator, Sample, Values, ValuesAndGradients, WorkspaceValues, LANES,
};
use crate::file::TaskKind;
use artisan_dynamics::{cholesky_solve, lit, ChainParts, Data, JointKind, Model};
use artisan_opspace::{eigenprojector, GravityBound, Norm, METRICS};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::{Derivative, DualSVec64};

type Dual = DualSVec64<LANES>;

/// Sums over the samples of one output's adjoint with respect to the model's parameters,
/// in the frames the model holds them in.
#[derive(Debug, Clone)]
struct ModelAdjoint {
    /// ∂/∂ body mass, per body.
    mass: Vec<f64>,
    /// ∂/∂ centre of mass (body frame), per body.
    com: Vec<Vector3<f64>>,
    /// ∂/∂ rotational inertia about the centre of mass (body frame, symmetric), per body.
    inertia: Vec<Matrix3<f64>>,
    /// ∂/∂ joint origin translation (parent frame), per joint; the last entry is the tip
    /// translation (tip body frame).
    origin: Vec<Vector3<f64>>,
    /// ∂/∂ peak torque, per joint.
    torque: Vec<f64>,
    /// ∂/∂ reflected rotor inertia G² J_m, per joint.
    armature: Vec<f64>,
}

impl ModelAdjoint {
    fn new(n: usize) -> Self {
        ModelAdjoint {
            mass: vec![0.0; n],
            com: vec![Vector3::zeros(); n],
            inertia: vec![Matrix3::zeros(); n],
            origin: vec![Vector3::zeros(); n + 1],
            torque: vec![0.0; n],
            armature: vec![0.0; n],
        }
    }

    fn merge(&mut self, o: &Self) {
        let add = |a: &mut [f64], b: &[f64]| a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        add(&mut self.mass, &o.mass);
        add(&mut self.torque, &o.torque);
        add(&mut self.armature, &o.armature);
        self.com.iter_mut().zip(&o.com).for_each(|(x, y)| *x += y);
        self.inertia
            .iter_mut()
            .zip(&o.inertia)
            .for_each(|(x, y)| *x += y);
        self.origin
            .iter_mut()
            .zip(&o.origin)
            .for_each(|(x, y)| *x += y);
    }

    /// Σ adjoint × tangent of the model along lane `l`.
    fn contract(&self, model: &Model<Dual>, l: usize) -> f64 {
        let v = |x: &Vector3<Dual>| Vector3::new(eps(&x[0], l), eps(&x[1], l), eps(&x[2], l));
        let mut s = 0.0;
        for (b, body) in model.bodies().iter().enumerate() {
            let i = &body.inertia;
            s += self.mass[b] * eps(&i.mass, l) + self.com[b].dot(&v(&i.com));
            let di = i.inertia_com.map(|x| eps(&x, l));
            s += self.inertia[b].component_mul(&di).sum();
        }
        s + origin_contraction(&self.origin, model, l)
            + model
                .joints()
                .iter()
                .enumerate()
                .map(|(i, j)| {
                    self.torque[i] * eps(&j.actuator.peak_torque, l)
                        + self.armature[i] * eps(&j.actuator.armature(), l)
                })
                .sum::<f64>()
    }
}

/// Σ adjoint · tangent of the joint origin translations and of the tip translation.
fn origin_contraction(origin: &[Vector3<f64>], model: &Model<Dual>, l: usize) -> f64 {
    let v = |x: &Vector3<Dual>| Vector3::new(eps(&x[0], l), eps(&x[1], l), eps(&x[2], l));
    let n = model.nq();
    let joints: f64 = model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| origin[i].dot(&v(&j.origin_translation)))
        .sum();
    joints + origin[n].dot(&v(model.tip_frame().1))
}

/// Whether the model's tangent along every lane moves joint origins and the tip by
/// translation only (rotations, axes and gravity fixed), which the adjoint pass assumes.
fn translations_only(model: &Model<Dual>) -> bool {
    let fixed = |x: &Dual| x.eps.0.as_ref().is_none_or(|e| e.iter().all(|&d| d == 0.0));
    model.joints().iter().all(|j| {
        j.kind == JointKind::Revolute
            && j.origin_rotation.iter().all(fixed)
            && j.axis.iter().all(fixed)
    }) && model.tip_frame().0.iter().all(fixed)
        && model.gravity().iter().all(fixed)
}

/// The sums of one chunk of samples.
struct Sums {
    /// Σ_k w_k × adjoint of c_k.
    cost: ModelAdjoint,
    /// Σ_k c_k ∂w_k/∂(joint origins, tip), and Σ_k ∂w_k/∂(joint origins, tip).
    weight_cost: Vec<Vector3<f64>>,
    weight: Vec<Vector3<f64>>,
    /// Per joint i: Σ_k exp((|g_i| − c_i)/s_i) sign(g_i) × adjoint of g_i(q_k).
    gravity: Vec<ModelAdjoint>,
}

impl Sums {
    fn new(n: usize) -> Self {
        Sums {
            cost: ModelAdjoint::new(n),
            weight_cost: vec![Vector3::zeros(); n + 1],
            weight: vec![Vector3::zeros(); n + 1],
            gravity: vec![ModelAdjoint::new(n); n],
        }
    }

    fn merge(&mut self, o: &Self) {
        self.cost.merge(&o.cost);
        for (a, b) in self.weight_cost.iter_mut().zip(&o.weight_cost) {
            *a += b;
        }
        for (a, b) in self.weight.iter_mut().zip(&o.weight) {
            *a += b;
        }
        for (a, b) in self.gravity.iter_mut().zip(&o.gravity) {
            a.merge(b);
        }
    }
}

/// The world-frame geometry of one sample that every contraction reads.
struct Geometry {
    /// Mass and first moment (world, kg·m) of bodies i.. (entry n: 0).
    mass_from: Vec<f64>,
    moment_from: Vec<Vector3<f64>>,
    /// u_k = z_k × (h_{≥k} − m_{≥k} p_k).
    u: Vec<Vector3<f64>>,
}

/// A chunk's sums and the working buffers of its samples.
struct Worker<const M: usize> {
    sums: Sums,
    geo: Geometry,
    /// Adjoints of one sample: J's task columns, Ē's columns, A (n×n, row-major), g,
    /// and J's columns in world rows.
    jbar: Vec<SVector<f64, M>>,
    ebar: Vec<SVector<f64, M>>,
    /// Eᵀ = A⁻¹ Jᵀ, one m-vector per joint.
    et: Vec<SVector<f64, M>>,
    abar: Vec<f64>,
    gbar: Vec<f64>,
    jbar3: Vec<Vector3<f64>>,
    /// A joint-origin adjoint of one sample (the weight's).
    origin: Vec<Vector3<f64>>,
}

impl<const M: usize> Worker<M> {
    fn new(n: usize) -> Self {
        Worker {
            sums: Sums::new(n),
            geo: Geometry {
                mass_from: vec![0.0; n + 1],
                moment_from: vec![Vector3::zeros(); n + 1],
                u: vec![Vector3::zeros(); n],
            },
            jbar: vec![SVector::zeros(); n],
            ebar: vec![SVector::zeros(); n],
            et: vec![SVector::zeros(); n],
            abar: vec![0.0; n * n],
            gbar: vec![0.0; n],
            jbar3: vec![Vector3::zeros(); n],
            origin: vec![Vector3::zeros(); n + 1],
        }
    }
}

/// Solves A Z = B in place (rows of B and Z as m-vectors) by the Cholesky factor of A that
/// `evaluate` left in `data`.
fn solve_mass<const M: usize>(data: &Data<f64>, rows: &mut [SVector<f64, M>]) {
    cholesky_solve(
        data.mass_cholesky.as_slice(),
        data.mass_cholesky_inv_diag.as_slice(),
        rows,
    );
}

/// d s(t)/dx of the smoothstep s((x − lo)/(hi − lo)).
fn smooth_slope(x: f64, lo: f64, hi: f64) -> f64 {
    artisan_workspace::smoothstep_slope((x - lo) / (hi - lo)) / (hi - lo)
}

impl Evaluator<'_> {
    /// Whether [`Evaluator::values_and_gradients`] takes its gradients by adjoints for a step
    /// counting the cost terms `terms` (see the module `adjoint`): the joint form, a position
    /// task, C3 and the uniformity term not counted, no bound on a workspace statistic of a
    /// metric. The parameters must also move joint origins and the tip by
    /// translation only, on revolute joints; that is checked on the model at each call.
    pub fn adjoint_applies(&self, terms: [bool; 3], uniformity: bool) -> bool {
        let d = self.design;
        self.task.is_none()
            && matches!(d.task, TaskKind::Position | TaskKind::PlanarXz)
            && !(terms[2] && self.weights.w[2] != 0.0)
            && !(uniformity && d.file.cost.uniformity.is_some())
            && !d
                .constraints
                .iter()
                .any(|c| matches!(c.quantity, ConstrainedQuantity::Metric { .. }))
    }

    /// [`Evaluator::values_and_gradients`] by adjoints; `None` where the model's tangent is not a pure
    /// translation of joint origins or a cost term that counts is infinite (forward mode then).
    pub fn adjoint_values_and_gradients(
        &self,
        eta: &[f64],
        free: &[usize],
        terms: [bool; 3],
    ) -> Option<ValuesAndGradients> {
        // Per pass of LANES directions: η, the parts and the model in dual numbers (the
        // model's tangent, and what the constraints are evaluated on).
        let passes: Vec<(Vec<Dual>, ChainParts<Dual>, Model<Dual>)> = free
            .chunks(LANES)
            .map(|w| {
                let x = seeded(eta, w);
                let parts = self.design.parts(&x);
                let m = self.design.layout.model(&parts);
                (x, parts, m)
            })
            .collect();
        if !passes.iter().all(|(_, _, m)| translations_only(m)) {
            return None;
        }
        let model = self.design.model::<f64>(eta);
        let n = model.nq();
        let on = [
            terms[0] && self.weights.w[0] != 0.0,
            terms[1] && self.weights.w[1] != 0.0,
        ];
        let (total, sums) = match self.design.task {
            TaskKind::Position => self.adjoint_sweep::<3>(&model, [0, 1, 2], on),
            TaskKind::PlanarXz => self.adjoint_sweep::<2>(&model, [0, 2], on),
            TaskKind::Pose => return None,
        };
        let ws = self.reduce(&total, n);
        let nm = METRICS.len();
        if (0..2).any(|t| on[t] && total.w_inf[nm + t] > 0.0) {
            return None;
        }
        let cost = self.objective(&ws, terms, false);
        let s = total.sw_all;
        let mut grad = vec![0.0; free.len()];
        let mut jac = vec![vec![0.0; free.len()]; self.design.constraints.len()];
        let mut constraints = None;
        // The weight's part of the cost gradient, Σ_k (c_k − T) ∂w_k/∂(origins), T the cost.
        let weighted: Vec<Vector3<f64>> = sums
            .weight_cost
            .iter()
            .zip(&sums.weight)
            .map(|(a, b)| a - b * cost)
            .collect();
        for (pass, (x, parts, md)) in passes.iter().enumerate() {
            let lanes = free.len().min((pass + 1) * LANES) - pass * LANES;
            let dual = |re: f64, d: &dyn Fn(usize) -> f64| {
                let mut e = SVector::<f64, LANES>::zeros();
                for (l, v) in e.iter_mut().enumerate().take(lanes) {
                    *v = d(l);
                }
                Dual::new(re, Derivative::some(e))
            };
            for l in 0..lanes {
                grad[pass * LANES + l] = if s > 0.0 {
                    (sums.cost.contract(md, l) + origin_contraction(&weighted, md, l)) / s
                } else {
                    0.0
                };
            }
            // The constraints read the gravity maxima (the only workspace values a design
            // on this path constrains); the other workspace values enter as constants.
            let c = |v: f64| -> Dual { lit(v) };
            let wsd = WorkspaceValues {
                terms: ws.terms.map(c),
                mean: ws.mean.iter().map(|&v| c(v)).collect(),
                std_over_mean: ws.std_over_mean.iter().map(|&v| c(v)).collect(),
                gravity_max: (0..n)
                    .map(|i| {
                        dual(ws.gravity_max[i], &|l| {
                            sums.gravity[i].contract(md, l) / total.lse[i]
                        })
                    })
                    .collect(),
                weight: c(ws.weight),
                infinite_share: ws.infinite_share,
            };
            let cons = self.constraints_on(x, parts, md, &wsd);
            for (r, v) in cons.iter().enumerate() {
                for l in 0..lanes {
                    jac[r][pass * LANES + l] = eps(v, l);
                }
            }
            if constraints.is_none() {
                constraints = Some(cons.iter().map(|v| v.re).collect());
            }
        }
        let constraints = constraints.unwrap_or_else(|| self.constraints(eta, &ws));
        Some((
            Values {
                workspace: ws,
                cost,
                constraints,
            },
            grad,
            jac,
        ))
    }

    /// The f64 sweep with the adjoint sums of every chunk merged in order.
    fn adjoint_sweep<const M: usize>(
        &self,
        model: &Model<f64>,
        rows: [usize; M],
        on: [bool; 2],
    ) -> (crate::eval::Acc<f64>, Sums) {
        let n = model.nq();
        let holding = self
            .design
            .constraints
            .iter()
            .any(|c| matches!(c.quantity, ConstrainedQuantity::GravityHolding { .. }));
        let (total, workers) = self.sweep(
            model,
            rows,
            || Worker::<M>::new(n),
            |w, p| self.adjoint_sample(model, rows, (on, holding), w, p),
        );
        let mut sums = Sums::new(n);
        for w in &workers {
            sums.merge(&w.sums);
        }
        (total, sums)
    }

    /// One sample's adjoints into the worker's sums: of the cost terms `on` (C1, C2) and, with
    /// `holding` (a gravity-holding constraint), of the gravity maxima.
    fn adjoint_sample<const M: usize>(
        &self,
        model: &Model<f64>,
        rows: [usize; M],
        (on, holding): ([bool; 2], bool),
        w: &mut Worker<M>,
        p: &Sample<f64, M>,
    ) {
        let n = model.nq();
        let data = p.data;
        // Bodies i.. : mass and first moment; u_k.
        w.geo.mass_from[n] = 0.0;
        w.geo.moment_from[n] = Vector3::zeros();
        for i in (0..n).rev() {
            w.geo.mass_from[i] = w.geo.mass_from[i + 1] + model.bodies()[i].inertia.mass;
            w.geo.moment_from[i] = w.geo.moment_from[i + 1] + data.bodies[i].first_moment;
            let b = &data.bodies[i];
            w.geo.u[i] = b
                .axis
                .cross(&(w.geo.moment_from[i] - b.translation * w.geo.mass_from[i]));
        }
        // The gravity maxima count every sample; only the holding constraints read them.
        for i in (0..n).filter(|_| holding) {
            let g = data.gravity[i];
            let sigma = self.lse_term(i, g) * if g < 0.0 { -1.0 } else { 1.0 };
            gravity_adjoint(model, data, &w.geo, i, sigma, &mut w.sums.gravity[i]);
        }
        if !p.counts {
            return;
        }
        let m = p.metrics;
        let wk = p.weight;
        let ck: f64 = (0..2)
            .filter(|&t| on[t])
            .map(|t| self.weights.w[t] * m.cost_terms[t])
            .sum();
        let jcol = |i: usize| SVector::<f64, M>::from_fn(|a, _| data.jacobian[(rows[a], i)]);
        // Eᵀ = A⁻¹ Jᵀ (rows e_i; `evaluate` forms it only for the groups past Λ).
        for i in 0..n {
            w.et[i] = jcol(i);
        }
        solve_mass(data, &mut w.et);
        let et = &w.et;
        let e = |i: usize| et[i];
        for i in 0..n {
            w.jbar[i] = SVector::zeros();
            w.ebar[i] = SVector::zeros();
            w.gbar[i] = 0.0;
        }
        let lambda = m.lambda;
        let mut lbar = SMatrix::<f64, M, M>::zeros();
        // The adjoint of Λ⁻¹ taken directly (the Frobenius κ's ‖Λ⁻¹‖_F).
        let mut lbar_inv = SMatrix::<f64, M, M>::zeros();
        let frobenius = self.settings.norm == Norm::Frobenius;
        if on[0] {
            let (a1, w1) = (self.weights.alpha[0], self.weights.w[0]);
            if frobenius {
                // C1 = ‖Λ‖_F (1 + α₁ ‖Λ⁻¹‖_F): d‖X‖_F = tr(X dX)/‖X‖_F.
                let (nf, ni) = (lambda.norm(), m.lambda_inv.norm());
                lbar += lambda * (w1 * (1.0 + a1 * ni) / nf);
                lbar_inv += m.lambda_inv * (w1 * a1 * nf / ni);
            } else {
                let (lmin, lmax) = (m.lambda_eigenvalues[0], m.lambda_eigenvalues[M - 1]);
                lbar += eigenprojector(&lambda, lmax) * (w1 * (1.0 + a1 / lmin));
                if a1 != 0.0 {
                    lbar -= eigenprojector(&lambda, lmin) * (w1 * a1 * lmax / (lmin * lmin));
                }
            }
        }
        if on[1] {
            let (smin, smax) = (m.sigma_e0[0], m.sigma_e0[M - 1]);
            let (a2, w2) = (self.weights.alpha[1], self.weights.w[1]);
            let e0 = |i: usize| SVector::<f64, M>::from_fn(|a, _| m.e0t[(i, a)]);
            let mut gram = SMatrix::<f64, M, M>::zeros();
            for i in 0..n {
                let c = e0(i);
                gram += c * c.transpose();
            }
            // Ē0 = q E0.
            let q = if frobenius {
                // C2 = 1/‖E0‖_F + α₂ ‖E0‖_F ‖E0⁺‖_F with ‖E0‖_F² = tr G and ‖E0⁺‖_F² =
                // tr G⁻¹ (G = E0 E0ᵀ): d tr G⁻¹ = −2 tr(E0ᵀ G⁻² dE0).
                let Some(gi) = gram.try_inverse() else {
                    return;
                };
                let (nf, np) = (gram.trace().sqrt(), gi.trace().sqrt());
                SMatrix::<f64, M, M>::identity() * (w2 * (-1.0 / (nf * nf) + a2 * np) / nf)
                    - gi * gi * (w2 * a2 * nf / np)
            } else {
                // dσ = tr(P E0 dE0ᵀ)/σ.
                let mut q =
                    eigenprojector(&gram, smax * smax) * (w2 * (-1.0 / (smax * smax)) / smax);
                if a2 != 0.0 {
                    q += eigenprojector(&gram, smax * smax) * (w2 * a2 / smin / smax);
                    q -= eigenprojector(&gram, smin * smin)
                        * (w2 * a2 * smax / (smin * smin) / smin);
                }
                q
            };
            let projected = self.settings.gravity_bound == GravityBound::Projected;
            let mut t_bar = SVector::<f64, M>::zeros();
            for i in 0..n {
                let e0b = q * e0(i);
                w.ebar[i] = e0b * m.n0[i];
                if m.n0[i] > 0.0 {
                    let n0b = e0b.dot(&e(i));
                    w.sums.cost.torque[i] += wk * n0b;
                    let gamma = if projected { m.gbar[i] } else { m.g[i] };
                    let gam_bar = if gamma < 0.0 { n0b } else { -n0b };
                    if projected {
                        // γ = Jᵀ t, t = Λ s, s = E g.
                        w.jbar[i] += m.p * gam_bar;
                        t_bar += jcol(i) * gam_bar;
                    } else {
                        w.gbar[i] += gam_bar;
                    }
                }
            }
            if projected {
                let mut s = SVector::<f64, M>::zeros();
                for i in 0..n {
                    s += e(i) * m.g[i];
                }
                lbar += t_bar * s.transpose();
                let s_bar = lambda * t_bar;
                for i in 0..n {
                    w.ebar[i] += s_bar * m.g[i];
                    w.gbar[i] += e(i).dot(&s_bar);
                }
            }
        }
        // (Λ⁻¹)‾ = −Λ Λ̄ Λ.
        let lib = lbar_inv - lambda * lbar * lambda;
        let lsym = lib + lib.transpose();
        // Z = A⁻¹ Ēᵀ (rows z_i).
        solve_mass(data, &mut w.ebar);
        for i in 0..n {
            w.jbar[i] += w.ebar[i] + lsym * e(i);
        }
        // Ā = −Eᵀ (Z ᵀ + L̄ E), symmetrized.
        for i in 0..n {
            let yi = w.ebar[i] + lib * e(i);
            for j in 0..=i {
                let yj = w.ebar[j] + lib * e(j);
                let v = -0.5 * (e(i).dot(&yj) + e(j).dot(&yi));
                w.abar[i * n + j] = v;
                w.abar[j * n + i] = v;
            }
        }
        for i in 0..n {
            w.jbar3[i] = Vector3::zeros();
            for (a, &r) in rows.iter().enumerate() {
                w.jbar3[i][r] = w.jbar[i][a];
            }
        }
        inertial_adjoint(model, data, Some(&w.abar), &w.gbar, wk, &mut w.sums.cost);
        origin_adjoint(
            model,
            data,
            &w.geo,
            Some(&w.abar),
            Some(&w.jbar3),
            Some(&w.gbar),
            &Vector3::zeros(),
            &Vector3::zeros(),
            wk,
            &mut w.sums.cost.origin,
        );

        // The weight w = base · band(r) · region(d).
        let shoulder = 1.min(n - 1);
        let band = self.band.map(|(lo, hi)| {
            let r = m.conditioning;
            (crate::eval::smooth(r, lo, hi), smooth_slope(r, lo, hi))
        });
        let arm = data.op_position - data.bodies[shoulder].translation;
        let dist = arm.norm();
        let region = self.region().map(|(r, blend)| {
            (
                crate::eval::smooth(dist, r, r + blend),
                smooth_slope(dist, r, r + blend),
            )
        });
        let (b, db) = band.unwrap_or((1.0, 0.0));
        let (h, dh) = region.unwrap_or((1.0, 0.0));
        if db == 0.0 && dh == 0.0 {
            return;
        }
        for i in 0..n {
            w.jbar3[i] = Vector3::zeros();
        }
        if db != 0.0 {
            // r = σ_min/σ_max of J's task rows; dσ = tr(P J dJᵀ)/σ.
            let (smin, smax) = (m.sigma_j[0], m.sigma_j[M - 1]);
            let mut gram = SMatrix::<f64, M, M>::zeros();
            for i in 0..n {
                let c = jcol(i);
                gram += c * c.transpose();
            }
            let dr = p.base * db * h;
            let q = eigenprojector(&gram, smin * smin) * (dr / (smax * smin))
                - eigenprojector(&gram, smax * smax) * (dr * smin / (smax * smax * smax));
            for i in 0..n {
                let v = q * jcol(i);
                for (a, &r) in rows.iter().enumerate() {
                    w.jbar3[i][r] = v[a];
                }
            }
        }
        let x_op = if dh != 0.0 && dist > 0.0 {
            arm * (p.base * b * dh / dist)
        } else {
            Vector3::zeros()
        };
        for o in w.origin.iter_mut() {
            *o = Vector3::zeros();
        }
        origin_adjoint(
            model,
            data,
            &w.geo,
            None,
            Some(&w.jbar3),
            None,
            &x_op,
            &(-x_op),
            1.0,
            &mut w.origin,
        );
        for i in 0..=n {
            w.sums.weight_cost[i] += w.origin[i] * ck;
            w.sums.weight[i] += w.origin[i];
        }
    }
}

/// The adjoint of g_i scaled by `sigma` into `out` (its mass, centre-of-mass and origin
/// parts).
fn gravity_adjoint(
    model: &Model<f64>,
    data: &Data<f64>,
    geo: &Geometry,
    i: usize,
    sigma: f64,
    out: &mut ModelAdjoint,
) {
    let n = model.nq();
    let g0 = *model.gravity();
    let gz = g0.cross(&data.bodies[i].axis) * sigma;
    // Bodies b ≥ i: h̄ = −σ (g₀ × z_i), m̄ = σ p_i·(g₀ × z_i).
    let m_bar = data.bodies[i].translation.dot(&gz);
    for b in i..n {
        let s = &data.bodies[b];
        let mass = model.bodies()[b].inertia.mass;
        out.com[b] -= s.rotation.transpose() * gz * mass;
        out.mass[b] += m_bar - gz.dot(&s.com);
    }
    // Translating joint k > i's origin by Δ changes g_i by −m_{≥k} Δ·(g₀ × z_i).
    for k in i + 1..n {
        out.origin[k] -= data.bodies[k - 1].rotation.transpose() * gz * geo.mass_from[k];
    }
}

/// The adjoints of the body parameters (body frame) from Ā (symmetric, row-major, n×n) and
/// ḡ, scaled by `scale`, into `out`; Ā's diagonal also gives the reflected rotor inertias'.
fn inertial_adjoint(
    model: &Model<f64>,
    data: &Data<f64>,
    abar: Option<&[f64]>,
    gbar: &[f64],
    scale: f64,
    out: &mut ModelAdjoint,
) {
    let n = model.nq();
    let g0 = *model.gravity();
    // World-frame adjoints of (I_o, h, m) of body b: Σ over joints i, j ≤ b.
    let mut io = Matrix3::zeros();
    let mut h = Vector3::zeros();
    let mut m = 0.0;
    for b in 0..n {
        let sb = &data.bodies[b];
        let (z, zl) = (sb.axis, sb.axis_linear);
        if let Some(a) = abar {
            let mut av = Vector3::zeros();
            let mut alv = Vector3::zeros();
            for j in 0..b {
                av += data.bodies[j].axis * a[b * n + j];
                alv += data.bodies[j].axis_linear * a[b * n + j];
            }
            let abb = a[b * n + b];
            io += z * av.transpose() + av * z.transpose() + z * z.transpose() * abb;
            h += (zl.cross(&av) + alv.cross(&z) + zl.cross(&z) * abb) * 2.0;
            m += 2.0 * zl.dot(&alv) + abb * zl.norm_squared();
            out.armature[b] += scale * abb;
        }
        let gz = g0.cross(&z) * gbar[b];
        h -= gz;
        m += sb.translation.dot(&gz);
        let r = &sb.rotation;
        let c = sb.com;
        let mass = model.bodies()[b].inertia.mass;
        let tr = io.trace();
        let io_c = io * c;
        out.inertia[b] += r.transpose() * io * r * scale;
        out.com[b] += r.transpose() * (h + c * (2.0 * tr) - io_c * 2.0) * (mass * scale);
        out.mass[b] += (m + h.dot(&c) + tr * c.norm_squared() - c.dot(&io_c)) * scale;
    }
}

/// The adjoints of the joint origin translations (parent frames) and of the tip translation
/// (tip body frame), scaled by `scale`, added into `out` (n + 1 entries): from Ā, J̄ (world
/// rows), ḡ, and the adjoints of the operational point and of the shoulder (origin of body 1).
#[allow(clippy::too_many_arguments)]
fn origin_adjoint(
    model: &Model<f64>,
    data: &Data<f64>,
    geo: &Geometry,
    abar: Option<&[f64]>,
    jbar: Option<&[Vector3<f64>]>,
    gbar: Option<&[f64]>,
    x_op: &Vector3<f64>,
    x_shoulder: &Vector3<f64>,
    scale: f64,
    out: &mut [Vector3<f64>],
) {
    let n = model.nq();
    let g0 = *model.gravity();
    let shoulder = 1.min(n - 1);
    let mut jz = Vector3::zeros();
    let mut gz = Vector3::zeros();
    for i in 0..=n {
        let mut gi = *x_op;
        if i <= shoulder && i < n {
            gi += x_shoulder;
        }
        gi += jz;
        if i < n {
            gi -= g0.cross(&gz) * geo.mass_from[i];
            if let Some(a) = abar {
                let (hi, mi) = (geo.moment_from[i], geo.mass_from[i]);
                for j in 0..i {
                    let mut v = Vector3::zeros();
                    for k in i..n {
                        v += geo.u[k] * a[j * n + k];
                    }
                    let mut zs = Vector3::zeros();
                    let mut zls = Vector3::zeros();
                    for k in 0..i {
                        zs += data.bodies[k].axis * a[j * n + k];
                        zls += data.bodies[k].axis_linear * a[j * n + k];
                    }
                    v += zs.cross(&hi) + zls * mi;
                    gi += v.cross(&data.bodies[j].axis) * 2.0;
                }
            }
        }
        let local = if i == 0 {
            gi
        } else {
            data.bodies[i - 1].rotation.transpose() * gi
        };
        out[i] += local * scale;
        if i < n {
            let z = data.bodies[i].axis;
            if let Some(jb) = jbar {
                jz += jb[i].cross(&z);
            }
            if let Some(g) = gbar {
                gz += z * g[i];
            }
        }
    }
}
