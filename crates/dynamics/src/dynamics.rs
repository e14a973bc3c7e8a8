//! Joint-space dynamics A(q) q̈ + b(q, q̇) + g(q) = Γ (SPEC §1, eq. 5), world-frame spatial
//! algebra at the world origin (Featherstone's notation).

use crate::data::{Data, Spatial};
use crate::kinematics::{cross_motion, joint_motion};
use crate::linalg::cholesky_factor;
use crate::model::{Model, Scalar};
use nalgebra::Vector3;

/// Spatial inertia at the world origin times a motion (ω, v): (I_O ω + h × v, m v − h × ω).
#[inline(always)]
fn inertia_times<T: Scalar>(
    m: T,
    h: &Vector3<T>,
    i_o: &nalgebra::Matrix3<T>,
    mv: &Spatial<T>,
) -> Spatial<T> {
    (i_o * mv.0 + h.cross(&mv.1), mv.1 * m - h.cross(&mv.0))
}

/// Spatial force cross product v ×* f = (ω × n + v × f, ω × f).
#[inline(always)]
fn cross_force<T: Scalar>(v: &Spatial<T>, f: &Spatial<T>) -> Spatial<T> {
    (v.0.cross(&f.0) + v.1.cross(&f.1), v.0.cross(&f.1))
}

/// The motion axis S_i = (angular, linear) of joint i at the world origin.
#[inline(always)]
fn motion_axis<T: Scalar>(model: &Model<T>, data: &Data<T>, i: usize) -> Spatial<T> {
    let s = &data.bodies[i];
    joint_motion(model.joints[i].kind, s.axis, s.axis_linear, T::one())
}

/// Recursive Newton-Euler inverse dynamics: Γ = A(q) q̈ + b(q, q̇) + g(q), with the reflected
/// rotor inertia G²·Jm·q̈ included. `gravity_on = false` drops g(q); an empty `qdd` means q̈ = 0.
///
/// Requires [`crate::forward_kinematics`] at q; writes `data.tau` and the spatial scratch.
pub fn rnea_with<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    qd: &[T],
    qdd: &[T],
    gravity_on: bool,
) {
    let n = model.nq();
    assert!(
        qd.len() == n && (qdd.len() == n || qdd.is_empty()),
        "qd/qdd have the wrong length"
    );
    let g = if gravity_on {
        -model.gravity
    } else {
        Vector3::zeros()
    };
    let mut v: Spatial<T> = (Vector3::zeros(), Vector3::zeros());
    let mut a: Spatial<T> = (Vector3::zeros(), g);
    for i in 0..n {
        let s = motion_axis(model, data, i);
        let vj = (s.0 * qd[i], s.1 * qd[i]);
        v = (v.0 + vj.0, v.1 + vj.1);
        let c = cross_motion(&v, &vj);
        a = if qdd.is_empty() {
            (a.0 + c.0, a.1 + c.1)
        } else {
            (a.0 + s.0 * qdd[i] + c.0, a.1 + s.1 * qdd[i] + c.1)
        };
        let b = &data.bodies[i];
        let m = model.bodies[i].inertia.mass;
        let ia = inertia_times(m, &b.first_moment, &b.inertia_origin, &a);
        let iv = inertia_times(m, &b.first_moment, &b.inertia_origin, &v);
        let vf = cross_force(&v, &iv);
        data.velocity[i] = v;
        data.acceleration[i] = a;
        data.force[i] = (ia.0 + vf.0, ia.1 + vf.1);
    }
    let mut f: Spatial<T> = (Vector3::zeros(), Vector3::zeros());
    for i in (0..n).rev() {
        let fi = data.force[i];
        f = (f.0 + fi.0, f.1 + fi.1);
        let s = motion_axis(model, data, i);
        data.tau[i] = s.0.dot(&f.0) + s.1.dot(&f.1);
        if !qdd.is_empty() {
            data.tau[i] += model.joints[i].actuator.armature() * qdd[i];
        }
    }
}

/// RNEA with gravity: Γ = A q̈ + b + g. See [`rnea_with`].
pub fn rnea<T: Scalar>(model: &Model<T>, data: &mut Data<T>, qd: &[T], qdd: &[T]) {
    rnea_with(model, data, qd, qdd, true)
}

/// Gravity torques g(q) that hold the arm still, from composite masses: for a revolute joint
/// g_i = −z_i · ((h_i − M_i p_i) × g₀), prismatic g_i = −z_i · (M_i g₀), where M_i, h_i are the
/// mass and first moment of bodies i..n and g₀ the gravity acceleration.
///
/// Requires [`crate::forward_kinematics`]; writes `data.gravity`.
pub fn gravity<T: Scalar>(model: &Model<T>, data: &mut Data<T>) {
    let g0 = model.gravity;
    let mut mass = T::zero();
    let mut h = Vector3::zeros();
    for i in (0..model.nq()).rev() {
        let s = &data.bodies[i];
        mass += model.bodies[i].inertia.mass;
        h += s.first_moment;
        data.gravity[i] = match model.joints[i].kind {
            crate::JointKind::Revolute => -s.axis.dot(&(h - s.translation * mass).cross(&g0)),
            crate::JointKind::Prismatic => -s.axis.dot(&(g0 * mass)),
        };
    }
}

/// Coriolis and centrifugal torques b(q, q̇) (RNEA with q̈ = 0 and no gravity).
///
/// Requires [`crate::forward_kinematics`]; writes `data.coriolis` (and `data.tau`).
pub fn coriolis_centrifugal<T: Scalar>(model: &Model<T>, data: &mut Data<T>, qd: &[T]) {
    rnea_with(model, data, qd, &[], false);
    data.coriolis.copy_from(&data.tau);
}

/// Composite-rigid-body algorithm: the joint-space mass matrix A(q) with the reflected rotor
/// inertia G²·Jm on its diagonal. A_ij = S_iᵀ I^c_j S_j (i ≤ j), with I^c_j the spatial inertia
/// of bodies j..n at the world origin.
///
/// Requires [`crate::forward_kinematics`]; writes `data.mass_matrix` (both triangles).
pub fn crba<T: Scalar>(model: &Model<T>, data: &mut Data<T>) {
    let n = model.nq();
    let mut mass = T::zero();
    let mut h = Vector3::zeros();
    let mut inertia = nalgebra::Matrix3::zeros();
    for j in (0..n).rev() {
        let b = &data.bodies[j];
        mass += model.bodies[j].inertia.mass;
        h += b.first_moment;
        inertia += b.inertia_origin;
        let sj = motion_axis(model, data, j);
        let f = inertia_times(mass, &h, &inertia, &sj);
        for i in 0..=j {
            let si = motion_axis(model, data, i);
            let v = si.0.dot(&f.0) + si.1.dot(&f.1);
            data.mass_matrix[(i, j)] = v;
            data.mass_matrix[(j, i)] = v;
        }
        data.mass_matrix[(j, j)] += model.joints[j].actuator.armature();
    }
}

/// Kinetic energy ½ Σ (m |v_c|² + ωᵀ I_c ω) of the bodies plus ½ Σ G²·Jm q̇² of the rotors, J.
/// Computed from each body's centre-of-mass velocity (independently of [`crba`]).
///
/// Requires [`crate::forward_kinematics`].
pub fn kinetic_energy<T: Scalar>(model: &Model<T>, data: &Data<T>, qd: &[T]) -> T {
    let mut v: Spatial<T> = (Vector3::zeros(), Vector3::zeros());
    let mut e = T::zero();
    let half: T = crate::lit(0.5);
    for (i, &qdi) in qd.iter().enumerate().take(model.nq()) {
        let s = motion_axis(model, data, i);
        v = (v.0 + s.0 * qdi, v.1 + s.1 * qdi);
        let b = &data.bodies[i];
        let inertia = &model.bodies[i].inertia;
        let vc = v.1 + v.0.cross(&b.com);
        let ic = b.rotation * inertia.inertia_com * b.rotation.transpose();
        e += half * (inertia.mass * vc.norm_squared() + v.0.dot(&(ic * v.0)));
        e += half * model.joints[i].actuator.armature() * qdi * qdi;
    }
    e
}

/// The joint nearest the tip that moves no mass of its own: whose pivot D_i = S_iᵀ I^A_i S_i
/// (+ G²Jm) of the articulated-body recursion (the pivots of an LDLᵀ factorization of A(q),
/// eliminated from the tip) is at most 1e-10 of its diagonal A_ii, at two configurations
/// within the limits; `None` when A is positive definite at one of them. O(n) time and memory
/// (no n×n matrix), and relative to each joint's own inertia: a 1 g link with 1e-10 kg·m² is
/// not massless beside a 10 kg one.
pub fn joint_moving_no_mass(model: &Model<f64>) -> Option<usize> {
    use nalgebra::{Matrix6, Vector6};
    let n = model.nq();
    let mut failing = None;
    let mut axes: Vec<Vector6<f64>> = vec![Vector6::zeros(); n];
    let mut inertias: Vec<Matrix6<f64>> = vec![Matrix6::zeros(); n];
    for (k, frac) in [0.5f64, 0.3].into_iter().enumerate() {
        let (mut r_parent, mut p_parent) = (nalgebra::Matrix3::identity(), Vector3::zeros());
        for (i, (joint, body)) in model.joints.iter().zip(&model.bodies).enumerate() {
            let q = if joint.lower.is_finite() && joint.upper.is_finite() {
                let f = (frac + 0.1234 * (i * k) as f64).fract();
                joint.lower + f * (joint.upper - joint.lower)
            } else {
                0.9 * ((i + 1) * k) as f64
            };
            let r_joint = r_parent * joint.origin_rotation;
            let p_joint = r_parent * joint.origin_translation + p_parent;
            let z = r_joint * joint.axis;
            let (r, p, s) = match joint.kind {
                crate::JointKind::Revolute => (
                    r_joint * crate::kinematics::axis_angle(&joint.axis, q),
                    p_joint,
                    (z, p_joint.cross(&z)),
                ),
                crate::JointKind::Prismatic => (r_joint, p_joint + z * q, (Vector3::zeros(), z)),
            };
            let inertia = &body.inertia;
            let m = inertia.mass;
            let com = r * inertia.com + p;
            let h = com * m;
            let i_o = r * inertia.inertia_com * r.transpose()
                + (nalgebra::Matrix3::from_diagonal_element(com.norm_squared())
                    - com * com.transpose())
                    * m;
            // (n, f) = (I_O ω + h × v, m v − h × ω), as `inertia_times`.
            let hx = h.cross_matrix();
            let mut i6 = Matrix6::zeros();
            i6.fixed_view_mut::<3, 3>(0, 0).copy_from(&i_o);
            i6.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
            i6.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-hx));
            i6.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&nalgebra::Matrix3::from_diagonal_element(m));
            axes[i] = Vector6::new(s.0.x, s.0.y, s.0.z, s.1.x, s.1.y, s.1.z);
            inertias[i] = i6;
            r_parent = r;
            p_parent = p;
        }
        let mut articulated = Matrix6::zeros();
        let mut composite = Matrix6::zeros();
        let mut bad = None;
        for i in (0..n).rev() {
            articulated += inertias[i];
            composite += inertias[i];
            let s = &axes[i];
            let armature = model.joints[i].actuator.armature();
            let u = articulated * s;
            let d = s.dot(&u) + armature;
            let diagonal = s.dot(&(composite * s)) + armature;
            if !(diagonal > 0.0 && d > 1e-10 * diagonal) {
                bad = Some(i);
                break;
            }
            articulated -= u * u.transpose() / d;
        }
        match bad {
            None => return None,
            Some(j) if failing.is_none() => failing = Some(j),
            Some(_) => {}
        }
    }
    failing
}

/// Cholesky factorization A(q) = L Lᵀ of the mass matrix of the last [`crba`], into
/// `data.mass_cholesky` (L, lower triangle) and `data.mass_cholesky_inv_diag` (1/L_ii), by
/// [`cholesky_factor`].
///
/// `Err(j)` names the first joint j (in q order) whose pivot is not > 0: A is not positive
/// definite (a joint that moves no mass), and the factor is then not usable.
pub fn cholesky<T: Scalar>(data: &mut Data<T>) -> Result<(), usize> {
    let n = data.mass_matrix.nrows();
    cholesky_factor(
        data.mass_matrix.as_slice(),
        n,
        data.mass_cholesky.as_mut_slice(),
        data.mass_cholesky_inv_diag.as_mut_slice(),
    )
}
