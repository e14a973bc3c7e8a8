//! The per-configuration operational-space metrics (SPEC §2-§4) into a reusable buffer.
//!
//! `evaluate` runs the dynamics it needs (forward kinematics, CRBA, Jacobian, Cholesky,
//! gravity, RNEA) and then one function per group of [`Metrics`], in this order, each filling
//! its own fields, as Pinocchio's algorithms each fill their part of `Data`:
//!
//! | group | module | reads | writes |
//! |---|---|---|---|
//! | conditioning | `conditioning` | J's task rows (Λ, A for the 6-D bound) | `sigma_j`, `conditioning`, `kappa_j`, the singularity flags |
//! | Λ | `lambda` | A, J's task rows | `lambda_inv`, `et`, `lambda`, `mean_effective_inertia`, spectrum, eigenvectors |
//! | consistent inverse, μ | `inverse` | `et`, `lambda`, g(q), b(q, q̇), J̇q̇ | `jt`, `jbar`, `n_t`, `p`, `gbar`; `b`, `h`, `mu`, `bbar` |
//! | transmission | `accel` | `et`, `g` or `gbar`, peak torques | `n0`, `e0t`, σ, ‖·‖, κ of E0; manipulability |
//! | velocity bounds | `velocity` | `et`, `lambda`, `jt`, `gbar`, RNEA at speed | `beta`, `nv`, `evt`, σ, ‖·‖, κ of Ev |
//! | polytope | `polytope` | `et`, `g`, the velocity centres | `a_min`, `a_min_v` |
//! | costs | `cost` | the norms and κ above | `cost_terms`, `cost` |
//!
//! Working buffers that hold no result live in a private scratch inside `Metrics`.

mod accel;
mod conditioning;
mod cost;
mod inverse;
mod lambda;
mod polytope;
mod singular;
mod velocity;

use crate::settings::{CostWeights, GravityBound, Request, Settings};
use artisan_dynamics::{crba, forward_kinematics, gravity, jacobian, lit, Data, Model, Scalar};
use conditioning::SingularityTest;
use nalgebra::{Const, DMatrix, DVector, Dyn, OMatrix, SMatrix, SVector, Vector3};

/// Why a configuration is flagged. Several can hold at once.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Flags {
    /// The task has more dimensions than the chain has joints (m > n): Λ never exists.
    pub task_exceeds_joints: bool,
    /// σ_min(WJ)/σ_max(WJ) is below the singularity threshold: Λ is not computed.
    pub kinematic_singularity: bool,
    /// A(q) is not positive definite (a model that moves no mass at this configuration).
    pub mass_matrix_singular: bool,
    /// a_min ≤ 0: the actuators cannot hold the arm against gravity here.
    pub cannot_hold: bool,
    /// a_min_v ≤ 0: not even zero acceleration is available at maximum velocity.
    pub cannot_hold_at_speed: bool,
    /// Some N0_i = 0 (gravity uses up joint i's torque): κ(E0) may be infinite.
    pub torque_saturated: bool,
    /// Some Nv_i = 0.
    pub torque_saturated_at_speed: bool,
    /// E0 has fewer independent columns than joints with N0_i > 0 (they are dependent, or
    /// nearly: σ² ≤ 32 ε σ_max², see `saturated_singular_values`): κ(E0) = ∞.
    pub e0_rank_deficient: bool,
    /// The same for Ev and Nv: κ(Ev) = ∞.
    pub ev_rank_deficient: bool,
}

impl Flags {
    /// Whether Λ and what follows could not be computed.
    pub fn is_singular(&self) -> bool {
        self.task_exceeds_joints || self.kinematic_singularity || self.mass_matrix_singular
    }
    /// Whether anything is flagged.
    pub fn any(&self) -> bool {
        *self != Flags::default()
    }
}

/// Results of [`evaluate`] for one model and task dimension `M` (3 or 6), with the working
/// buffers it needs (private).
///
/// Allocated once by [`Metrics::new`]; [`evaluate`] never allocates. A field is meaningful only
/// when its group is in [`Metrics::computed`]; matrices with a row per joint are n×m
/// transposes of the SPEC's m×n matrices (`et` is Eᵀ, `e0t` is E0ᵀ), which is how they are used.
#[derive(Debug, Clone)]
pub struct Metrics<T: Scalar, const M: usize> {
    pub computed: Request,
    /// Singularity and saturation flags of the last call.
    pub flags: Flags,
    /// Singular values of WJ, ascending.
    pub sigma_j: SVector<T, M>,
    /// σ_min(WJ)/σ_max(WJ) (the r(q) of the workspace weight).
    pub conditioning: T,
    /// Kinematic condition number κ(WJ) (+∞ when σ_min = 0).
    pub kappa_j: T,
    /// Jᵀ (n×m) of the task rows (with `jbar`).
    pub jt: OMatrix<T, Dyn, Const<M>>,
    /// Λ⁻¹ = J A⁻¹ Jᵀ (eq. 9), m×m.
    pub lambda_inv: SMatrix<T, M, M>,
    /// Λ, m×m, kg (m = 3) / mixed units (m = 6).
    pub lambda: SMatrix<T, M, M>,
    /// Eigenvalues of Λ, ascending.
    pub lambda_eigenvalues: SVector<T, M>,
    /// Unit eigenvectors of Λ as columns (with `ellipsoid`).
    pub lambda_eigenvectors: SMatrix<T, M, M>,
    /// ‖Λ‖ (spectral: λ_max).
    pub norm_lambda: T,
    /// κ(Λ).
    pub kappa_lambda: T,
    /// trace(Λ)/m, the mean effective inertia.
    pub mean_effective_inertia: T,
    /// Eᵀ = A⁻¹ Jᵀ (n×m), E = J A⁻¹ (eq. 13).
    pub et: OMatrix<T, Dyn, Const<M>>,
    /// J̄ = A⁻¹ Jᵀ Λ (n×m, eq. 7).
    pub jbar: OMatrix<T, Dyn, Const<M>>,
    /// Nᵀ = I − Jᵀ J̄ᵀ (n×n, eq. 8).
    pub n_t: DMatrix<T>,
    /// p = J̄ᵀ g (eq. 11).
    pub p: SVector<T, M>,
    /// ḡ = Jᵀ J̄ᵀ g (eq. 15).
    pub gbar: DVector<T>,
    /// g(q).
    pub g: DVector<T>,
    /// b(q, q̇) at the given q̇.
    pub b: DVector<T>,
    /// h = J̇q̇ at the given q̇ (task rows).
    pub h: SVector<T, M>,
    /// μ = J̄ᵀ b − Λ h (eq. 10).
    pub mu: SVector<T, M>,
    /// b̄ = Jᵀ J̄ᵀ b − Jᵀ Λ h = Jᵀ μ (eq. 14).
    pub bbar: DVector<T>,
    /// Diagonal of N0: max(τ_i − |ḡ_i|, 0).
    pub n0: DVector<T>,
    /// Diagonal of Nv: max(τ_i(q̇max_i) − |ḡ_i| − β_i, 0).
    pub nv: DVector<T>,
    /// β_i = max over sign vectors of |b̄_i(q, s∘q̇max)| (beyond [`MAX_EXACT_SIGN_JOINTS`]
    /// joints, an upper bound: see [`Metrics::extremes_exact`]).
    pub beta: DVector<T>,
    /// E0ᵀ = (W E N0)ᵀ (n×m, eq. 18).
    pub e0t: OMatrix<T, Dyn, Const<M>>,
    /// Evᵀ = (W E Nv)ᵀ (n×m, eq. 19).
    pub evt: OMatrix<T, Dyn, Const<M>>,
    /// Singular values of E0, ascending.
    pub sigma_e0: SVector<T, M>,
    /// Singular values of Ev, ascending.
    pub sigma_ev: SVector<T, M>,
    /// ‖E0‖.
    pub norm_e0: T,
    /// κ(E0) (+∞ when σ_min = 0).
    pub kappa_e0: T,
    /// ‖Ev‖.
    pub norm_ev: T,
    /// κ(Ev).
    pub kappa_ev: T,
    /// Exact minimum available acceleration at zero velocity, m/s² (SPEC §3); a lower bound
    /// when [`Metrics::extremes_exact`] is false.
    pub a_min: T,
    /// The same at maximum velocity, worst sign vector (a lower bound likewise).
    pub a_min_v: T,
    /// √det(E Eᵀ).
    pub manipulability: T,
    /// √det(E0 E0ᵀ).
    pub manipulability_torque: T,
    /// C1, C2, C3 (zero for a switched-off term).
    pub cost_terms: [T; 3],
    /// C = Σ wᵢ Cᵢ.
    pub cost: T,
    /// The Jacobian rows of the task.
    rows: [usize; M],
    /// Whether β, Nv and a_min_v run over every velocity sign vector.
    exact_signs: bool,
    /// Whether a_min and a_min_v run over every facet normal.
    exact_facets: bool,
    scratch: Scratch<T, M>,
}

/// The working buffers of [`evaluate`], none of them a result: sized once by
/// [`Metrics::with_rows`].
#[derive(Debug, Clone)]
struct Scratch<T: Scalar, const M: usize> {
    /// The task rows of J, one m-vector per joint (the rows of Jᵀ).
    jrows: Vec<SVector<T, M>>,
    /// Y = L⁻¹ Jᵀ (A = L Lᵀ), one m-vector per joint.
    y: Vec<SVector<T, M>>,
    /// A joint velocity for the RNEA of the velocity bounds.
    qd_s: Vec<T>,
    /// The velocity polytope centres E(ḡ + b̄_s), one per sign vector (one, c̄, without the
    /// sign vectors).
    centres_v: Vec<SVector<T, M>>,
    /// The zonotope's facet normals.
    normals: Vec<SVector<T, M>>,
    /// The zonotope's directions W E[:, i].
    dirs: Vec<SVector<T, M>>,
    /// z(v_j e_j), one per joint.
    z_single: Vec<SVector<T, M>>,
    /// P_jk = z(v_j e_j + v_k e_k) − z(v_j e_j) − z(v_k e_k), j < k.
    z_pairs: Vec<SVector<T, M>>,
    /// An n×m matrix (the columns d_i τ_i of the ball-radius bound).
    nm: OMatrix<T, Dyn, Const<M>>,
}

/// Up to this many joints, β, Nv and a_min_v run over every one of the 2ⁿ⁻¹ velocity sign
/// vectors (32 768 at the limit). Beyond it, the quadratic form z(s∘v) = z̄ + Σ_{j<k} s_j s_k
/// P_jk is bounded by the triangle inequality, |uᵀz(s∘v)| ≤ |uᵀz̄| + Σ_{j<k} |uᵀP_jk|, which
/// overestimates β (so Nv, Ev and a_min_v err on the safe side) at O(n³) cost.
pub const MAX_EXACT_SIGN_JOINTS: usize = 16;

/// Up to this many facet normals (C(n, m−1) sets of m−1 columns), a_min and a_min_v are
/// minimized over every facet of the zonotope. Beyond it they are the lower bound
/// σ_min(W E T) − ‖centre‖ of the ball inside the image of the unit ball (‖t‖₂ ≤ 1 lies in
/// ‖t‖_∞ ≤ 1).
pub const MAX_EXACT_FACETS: usize = 8192;

/// Whether a chain of `n` joints and a task of `m` rows gets exact β, Nv, Ev, a_min and
/// a_min_v ([`MAX_EXACT_SIGN_JOINTS`], [`MAX_EXACT_FACETS`]) rather than conservative bounds.
pub fn extremes_exact(n: usize, m: usize) -> bool {
    n <= MAX_EXACT_SIGN_JOINTS
        && binomial_capped(n, m.saturating_sub(1), MAX_EXACT_FACETS) <= MAX_EXACT_FACETS
}

impl<T: Scalar, const M: usize> Metrics<T, M> {
    /// Buffers sized for `model`, for the task made of the first M rows of the 6-row Jacobian
    /// (M = 3: the point's position; M = 6: position and orientation).
    pub fn new(model: &Model<T>) -> Self {
        Self::with_rows(model, std::array::from_fn(|a| a))
    }

    /// Buffers for a task made of the given rows of the 6-row Jacobian (0-2: linear velocity
    /// of the point along world x, y, z; 3-5: angular velocity), e.g. `[0, 2]` for a planar arm
    /// moving in the x-z plane. Rows 3-5 are weighted by the length L of [`Settings`].
    pub fn with_rows(model: &Model<T>, rows: [usize; M]) -> Self {
        assert!(
            rows.iter().all(|&r| r < 6) && (1..M).all(|k| !rows[..k].contains(&rows[k])),
            "task rows must be distinct and below 6"
        );
        let n = model.nq();
        let z = T::zero();
        let nm = || OMatrix::<T, Dyn, Const<M>>::zeros(n);
        let combos = binomial_capped(n, M.saturating_sub(1), MAX_EXACT_FACETS);
        let exact_signs = n <= MAX_EXACT_SIGN_JOINTS;
        let exact_facets = combos <= MAX_EXACT_FACETS;
        debug_assert_eq!(exact_signs && exact_facets, extremes_exact(n, M));
        Metrics {
            computed: Request::default(),
            flags: Flags::default(),
            sigma_j: SVector::zeros(),
            conditioning: z,
            kappa_j: z,
            jt: nm(),
            lambda_inv: SMatrix::zeros(),
            lambda: SMatrix::zeros(),
            lambda_eigenvalues: SVector::zeros(),
            lambda_eigenvectors: SMatrix::identity(),
            norm_lambda: z,
            kappa_lambda: z,
            mean_effective_inertia: z,
            et: nm(),
            jbar: nm(),
            n_t: DMatrix::zeros(n, n),
            p: SVector::zeros(),
            gbar: DVector::zeros(n),
            g: DVector::zeros(n),
            b: DVector::zeros(n),
            h: SVector::zeros(),
            mu: SVector::zeros(),
            bbar: DVector::zeros(n),
            n0: DVector::zeros(n),
            nv: DVector::zeros(n),
            beta: DVector::zeros(n),
            e0t: nm(),
            evt: nm(),
            sigma_e0: SVector::zeros(),
            sigma_ev: SVector::zeros(),
            norm_e0: z,
            kappa_e0: z,
            norm_ev: z,
            kappa_ev: z,
            a_min: z,
            a_min_v: z,
            manipulability: z,
            manipulability_torque: z,
            cost_terms: [z; 3],
            cost: z,
            rows,
            exact_signs,
            exact_facets,
            scratch: Scratch {
                jrows: vec![SVector::zeros(); n],
                y: vec![SVector::zeros(); n],
                qd_s: vec![z; n],
                centres_v: vec![
                    SVector::zeros();
                    if exact_signs {
                        1usize << n.saturating_sub(1)
                    } else {
                        1
                    }
                ],
                normals: Vec::with_capacity(if exact_facets { combos } else { 0 }),
                dirs: vec![SVector::zeros(); n],
                z_single: vec![SVector::zeros(); n],
                z_pairs: vec![SVector::zeros(); n * n.saturating_sub(1) / 2],
                nm: nm(),
            },
        }
    }

    /// Whether β, Nv, Ev, a_min and a_min_v are exact (n ≤ [`MAX_EXACT_SIGN_JOINTS`] and at
    /// most [`MAX_EXACT_FACETS`] facet normals) rather than conservative bounds.
    pub fn extremes_exact(&self) -> bool {
        self.exact_signs && self.exact_facets
    }

    /// The Jacobian rows of the task.
    pub fn rows(&self) -> [usize; M] {
        self.rows
    }

    /// Effective inertia uᵀ Λ u along the unit direction `u` (kg for m = 3).
    pub fn effective_inertia(&self, u: &SVector<T, M>) -> T {
        u.dot(&(self.lambda * u))
    }
}

impl<T: Scalar> Metrics<T, 3> {
    /// Shape matrix P Λ Λ Pᵀ of the inertia ellipsoid {Λu : ‖u‖ = 1} projected on the plane with
    /// the 2×3 orthonormal basis `p`: the projection is {x : xᵀ (P Λ Λ Pᵀ)⁻¹ x = 1}.
    pub fn ellipsoid_projection(&self, p: &SMatrix<T, 2, 3>) -> SMatrix<T, 2, 2> {
        let pl = p * self.lambda;
        pl * pl.transpose()
    }
}

/// C(n, k), or `cap + 1` when it exceeds `cap`.
fn binomial_capped(n: usize, k: usize, cap: usize) -> usize {
    if k > n {
        return 0;
    }
    // After step i, acc = C(n, i + 1), which grows with i up to k ≤ n/2.
    let k = k.min(n - k);
    let mut acc: u128 = 1;
    for i in 0..k {
        acc = acc * (n - i) as u128 / (i + 1) as u128;
        if acc > cap as u128 {
            return cap + 1;
        }
    }
    acc as usize
}

/// The gravity torque of joint i that N0 and Nv subtract: ḡ_i (the paper's) or g_i.
#[inline]
fn gravity_torque<T: Scalar, const M: usize>(
    out: &Metrics<T, M>,
    settings: &Settings,
    i: usize,
) -> T {
    match settings.gravity_bound {
        GravityBound::Projected => out.gbar[i],
        GravityBound::Full => out.g[i],
    }
}

/// The task weighting W (SPEC §3): 1 on the linear rows, L on the angular rows (m = 6).
#[inline]
fn w_row<T: Scalar>(row: usize, length: T) -> T {
    if row < 3 {
        T::one()
    } else {
        length
    }
}

/// The task rows of J into the scratch (`jrows`, one m-vector per joint).
///
/// Reads `data.jacobian` (from [`jacobian`]).
#[inline(always)] // the Λ-alone path, see `evaluate`
fn task_rows<T: Scalar, const M: usize>(data: &Data<T>, out: &mut Metrics<T, M>) {
    let all_rows = (0..M).all(|a| out.rows[a] == a);
    for i in 0..out.scratch.jrows.len() {
        let col = data.jacobian.column(i);
        out.scratch.jrows[i] = if all_rows {
            // The whole column (m = 6, rows in order): a straight copy.
            SVector::<T, M>::from_fn(|a, _| col[a])
        } else {
            SVector::<T, M>::from_fn(|a, _| col[out.rows[a]])
        };
    }
}

/// Computes the requested metrics at configuration `q` (and velocity `qd` for μ and b̄) into
/// `out` (SPEC §2-§4). `data` is the dynamics scratch of the same model. Never allocates.
///
/// A kinematic singularity (σ_min(WJ)/σ_max(WJ) < `settings.singular_ratio`) or m > n sets the
/// flag and stops after the Jacobian: Λ and everything after it are then not in `out.computed`.
/// The singular values of WJ (`sigma_j`, `conditioning`, `kappa_j`) are computed when
/// `request.conditioning` is set and whenever a configuration is flagged.
///
/// After the dynamics it needs, the groups run in this order, each when the request (with what
/// the asked-for groups need added) asks for it: conditioning of WJ, Λ (with its
/// spectrum and eigenvectors), the consistent inverse J̄, μ, the transmission E0, the velocity
/// bounds Ev, the polytope a_min and a_min_v, the manipulability, the costs.
#[allow(clippy::too_many_arguments)]
pub fn evaluate<T: Scalar, const M: usize>(
    model: &Model<T>,
    data: &mut Data<T>,
    out: &mut Metrics<T, M>,
    settings: &Settings,
    weights: &CostWeights,
    q: &[T],
    qd: &[T],
    request: Request,
) {
    let n = model.nq();
    let req = request.closed(weights);
    out.flags = Flags::default();
    out.computed = Request::default();
    let length: T = lit(settings.length);
    let point = Vector3::new(
        lit(settings.point[0]),
        lit(settings.point[1]),
        lit(settings.point[2]),
    );

    forward_kinematics(model, data, q);
    // CRBA right after the forward kinematics (and before the Jacobian) when the mass matrix
    // will be needed: measured 3-4 % faster for Λ alone than the Jacobian first, with the same
    // work (it wastes a CRBA only at a flagged kinematic singularity).
    let needs_x = req.lambda || req.polytope || req.accel;
    if needs_x {
        crba(model, data);
    }
    jacobian(model, data, &point);
    // The groups on the path of Λ alone (the task rows, the test before Λ, Λ⁻¹ and Λ) are
    // inlined here: callgrind, Λ alone per configuration 5 043 / 3 819 / 8 550 instructions
    // (ARTISAN-like, PUMA wrist locked, PUMA 6-D) against 5 082 / 3 860 / 8 538 as calls.
    task_rows(data, out);
    // Conditioning of WJ: exact singular values when asked for or when a cheap bound cannot
    // certify σ_min/σ_max ≥ the threshold. For m ≤ 3 (and whenever Λ is not computed) the
    // bound is 1/(tr G · tr G⁻¹) on G = W J Jᵀ W (linalg); for m > 3 with Λ, the test waits
    // for Λ and first tries a bound from Λ and the rotor inertias
    // (`conditioning::test_from_lambda`), which saves forming and factorizing G in ~97 % of
    // the PUMA 560's workspace.
    let test = SingularityTest {
        ratio: lit(settings.singular_ratio),
        length,
        n,
        deferred: M > 3 && req.lambda && !req.conditioning && n >= M,
    };
    if !test.deferred && conditioning::test_from_jacobian(out, &test, req.conditioning) {
        return;
    }
    if !needs_x {
        return;
    }

    let with_et = req.jbar || req.polytope || req.accel;
    if !lambda::lambda_inverse(data, out, with_et) {
        if test.deferred {
            conditioning::exact(out, &test);
        }
        out.flags.mass_matrix_singular = true;
        return;
    }
    if req.lambda {
        if !lambda::lambda(model, data, out, &test) {
            return;
        }
        if req.spectrum && !lambda::spectrum(out, settings.norm, &test) {
            return;
        }
        if req.ellipsoid {
            lambda::eigenvectors(out);
        }
    }

    if with_et {
        gravity(model, data);
        out.g.copy_from(&data.gravity);
    }
    if req.jbar {
        inverse::consistent_inverse(out);
    }
    if req.mu {
        inverse::mu(model, data, out, qd);
    }
    if req.accel {
        accel::transmission(model, out, settings);
    }
    if req.velocity {
        velocity::velocity_bounds(model, data, out, settings, req.polytope_velocity);
    }
    if req.polytope || req.polytope_velocity {
        polytope::polytope(
            model,
            out,
            length,
            req.polytope,
            req.polytope_velocity,
            lit(settings.speed_fraction),
        );
    }
    if req.manipulability {
        accel::manipulability(out);
    }
    if req.cost {
        cost::costs(out, weights, req.spectrum);
    }
}
