//! Forward kinematics, the operational point, its Jacobian and J̇q̇ (SPEC §2), world axes.

use crate::data::Data;
use crate::model::{JointKind, Model, Scalar};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Rotation by `angle` about the unit `axis` (Rodrigues: c I + s [a]× + (1 − c) a aᵀ).
#[inline(always)]
pub(crate) fn axis_angle<T: Scalar>(a: &Vector3<T>, angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let t = T::one() - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Matrix3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// Forward kinematics of every body at configuration `q` (rad or m, length n).
///
/// Writes `data.bodies`: pose, world joint axis, spatial motion axis at the world origin, and
/// the body's centre of mass, first moment and rotational inertia about the world origin, which
/// the dynamics kernels use. Every other kernel requires this call first at the same `q`.
pub fn forward_kinematics<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    assert_eq!(q.len(), model.nq(), "q has the wrong length");
    let mut r_parent = Matrix3::identity();
    let mut p_parent = Vector3::zeros();
    for (i, (joint, body)) in model.joints.iter().zip(&model.bodies).enumerate() {
        let r_joint = r_parent * joint.origin_rotation;
        let p_joint = r_parent * joint.origin_translation + p_parent;
        let z = r_joint * joint.axis;
        let (r, p, z_lin) = match joint.kind {
            JointKind::Revolute => (
                r_joint * axis_angle(&joint.axis, q[i]),
                p_joint,
                p_joint.cross(&z),
            ),
            JointKind::Prismatic => (r_joint, p_joint + z * q[i], z),
        };
        let inertia = &body.inertia;
        let com = r * inertia.com + p;
        let m = inertia.mass;
        let first_moment = com * m;
        let ic = r * inertia.inertia_com * r.transpose();
        let steiner = Matrix3::from_diagonal_element(com.norm_squared()) - com * com.transpose();
        let s = &mut data.bodies[i];
        s.rotation = r;
        s.translation = p;
        s.axis = z;
        s.axis_linear = z_lin;
        s.com = com;
        s.first_moment = first_moment;
        s.inertia_origin = ic + steiner * m;
        r_parent = r;
        p_parent = p;
    }
}

/// The operational point (`offset` in the tip link frame, m) and tip link orientation, world.
///
/// Requires [`forward_kinematics`].
pub fn operational_frame<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    offset: &Vector3<T>,
) -> (Vector3<T>, Matrix3<T>) {
    match data.bodies.last() {
        Some(last) => (
            last.rotation * model.operational_point(offset) + last.translation,
            last.rotation * model.tip_rotation,
        ),
        None => (Vector3::zeros(), Matrix3::identity()),
    }
}

/// Geometric Jacobian of the operational point (`offset` in the tip link frame, m), 6×n.
///
/// Column i: revolute (z_i × (o − p_i); z_i), prismatic (z_i; 0), world axes. Rows 0-2 give
/// the point's linear velocity, rows 3-5 the tip body's angular velocity (SPEC §2). Writes
/// `data.jacobian`, `data.op_position`, `data.op_rotation`; requires [`forward_kinematics`].
pub fn jacobian<T: Scalar>(model: &Model<T>, data: &mut Data<T>, offset: &Vector3<T>) {
    let (o, rot) = operational_frame(model, data, offset);
    data.op_position = o;
    data.op_rotation = rot;
    for (i, (joint, s)) in model.joints.iter().zip(&data.bodies).enumerate() {
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (s.axis.cross(&(o - s.translation)), s.axis),
            JointKind::Prismatic => (s.axis, Vector3::zeros()),
        };
        let mut col = data.jacobian.column_mut(i);
        col.fixed_rows_mut::<3>(0).copy_from(&lin);
        col.fixed_rows_mut::<3>(3).copy_from(&ang);
    }
}

/// J̇(q, q̇) q̇ of the operational point (`offset`, tip link frame): the point's linear
/// acceleration and the tip body's angular acceleration when q̈ = 0, world axes (rows as in
/// [`jacobian`]). Requires [`forward_kinematics`]; uses the velocity/acceleration scratch.
pub fn jdot_qd<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    qd: &[T],
    offset: &Vector3<T>,
) -> Vector6<T> {
    assert_eq!(qd.len(), model.nq(), "qd has the wrong length");
    let mut v: (Vector3<T>, Vector3<T>) = (Vector3::zeros(), Vector3::zeros());
    let mut a = v;
    for (i, (joint, s)) in model.joints.iter().zip(&data.bodies).enumerate() {
        let vj = joint_motion(joint.kind, s.axis, s.axis_linear, qd[i]);
        v = (v.0 + vj.0, v.1 + vj.1);
        let c = cross_motion(&v, &vj);
        a = (a.0 + c.0, a.1 + c.1);
    }
    let (o, _) = operational_frame(model, data, offset);
    let (w, v_o) = v;
    let (wd, a_o) = a;
    let v_point = v_o + w.cross(&o);
    let lin = a_o + wd.cross(&o) + w.cross(&v_point);
    Vector6::new(lin.x, lin.y, lin.z, wd.x, wd.y, wd.z)
}

/// Classical acceleration of the operational point `data.op_position` (set by [`jacobian`] at
/// the same q) and angular acceleration of the tip body, world axes, from the spatial velocity
/// and acceleration of the last body left by the last [`crate::rnea_with`] call. After
/// `coriolis_centrifugal(q̇)` (q̈ = 0, no gravity) this is J̇q̇, without a second pass.
pub fn point_acceleration_from_rnea<T: Scalar>(data: &Data<T>) -> Vector6<T> {
    let (Some(&(w, v_o)), Some(&(wd, a_o))) = (data.velocity.last(), data.acceleration.last())
    else {
        return Vector6::zeros();
    };
    let o = data.op_position;
    let v_point = v_o + w.cross(&o);
    let lin = a_o + wd.cross(&o) + w.cross(&v_point);
    Vector6::new(lin.x, lin.y, lin.z, wd.x, wd.y, wd.z)
}

/// Spatial joint velocity S q̇ at the world origin.
#[inline(always)]
pub(crate) fn joint_motion<T: Scalar>(
    kind: JointKind,
    z: Vector3<T>,
    z_lin: Vector3<T>,
    qd: T,
) -> (Vector3<T>, Vector3<T>) {
    match kind {
        JointKind::Revolute => (z * qd, z_lin * qd),
        JointKind::Prismatic => (Vector3::zeros(), z * qd),
    }
}

/// Spatial motion cross product v ×ₘ m = (ω × ω', ω × v' + v × ω').
#[inline(always)]
pub(crate) fn cross_motion<T: Scalar>(
    v: &(Vector3<T>, Vector3<T>),
    m: &(Vector3<T>, Vector3<T>),
) -> (Vector3<T>, Vector3<T>) {
    (v.0.cross(&m.0), v.0.cross(&m.1) + v.1.cross(&m.0))
}
