//! Per-thread scratch and results (Pinocchio's `Data`), sized once from a [`Model`].

use crate::model::{Model, Scalar};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3};

/// World-frame state of one body after [`crate::forward_kinematics`].
#[derive(Debug, Clone, Copy)]
pub struct BodyState<T> {
    /// Orientation of the body frame in world axes.
    pub rotation: Matrix3<T>,
    /// Origin of the body frame (the joint's origin) in world coordinates, m.
    pub translation: Vector3<T>,
    /// Unit joint axis in world axes.
    pub axis: Vector3<T>,
    /// Linear part of the joint's spatial motion axis at the world origin: p × z (revolute) or
    /// z (prismatic). Its angular part is z (revolute) or 0 (prismatic).
    pub axis_linear: Vector3<T>,
    /// Centre of mass of the body in world coordinates, m.
    pub com: Vector3<T>,
    /// First moment of mass m·c about the world origin, kg·m.
    pub first_moment: Vector3<T>,
    /// Rotational inertia about the world origin, world axes, kg·m².
    pub inertia_origin: Matrix3<T>,
}

impl<T: Scalar> BodyState<T> {
    fn zero() -> Self {
        BodyState {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
            axis: Vector3::zeros(),
            axis_linear: Vector3::zeros(),
            com: Vector3::zeros(),
            first_moment: Vector3::zeros(),
            inertia_origin: Matrix3::zeros(),
        }
    }
}

/// A spatial vector at the world origin: angular and linear parts.
pub type Spatial<T> = (Vector3<T>, Vector3<T>);

/// Reusable scratch and results of the kernels for one [`Model`]; no kernel allocates.
///
/// Which fields a kernel reads and writes is stated in its documentation.
#[derive(Debug, Clone)]
pub struct Data<T = f64> {
    /// Body states, world frame (from `forward_kinematics`).
    pub bodies: Vec<BodyState<T>>,
    /// Joint-space mass matrix A(q), n×n, reflected rotor inertia included (from `crba`).
    pub mass_matrix: DMatrix<T>,
    /// Cholesky factor L of A = L Lᵀ, lower triangle (the strict upper triangle is 0), from
    /// [`crate::cholesky`].
    pub mass_cholesky: DMatrix<T>,
    /// 1/L_ii, so that triangular solves multiply instead of divide (from [`crate::cholesky`]).
    pub mass_cholesky_inv_diag: DVector<T>,
    /// Geometric Jacobian, 6×n: rows 0-2 linear velocity of the operational point, rows 3-5
    /// angular velocity of the tip body, world axes (from `jacobian`).
    pub jacobian: Matrix6xX<T>,
    /// Operational point in world coordinates, m (from `jacobian`).
    pub op_position: Vector3<T>,
    /// Orientation of the tip link in world axes (from `jacobian`).
    pub op_rotation: Matrix3<T>,
    /// Joint torques of the last `rnea` call.
    pub tau: DVector<T>,
    /// Gravity torques g(q) (from `gravity`).
    pub gravity: DVector<T>,
    /// Coriolis and centrifugal torques b(q, q̇) (from `coriolis_centrifugal`).
    pub coriolis: DVector<T>,
    pub(crate) velocity: Vec<Spatial<T>>,
    pub(crate) acceleration: Vec<Spatial<T>>,
    pub(crate) force: Vec<Spatial<T>>,
}

impl<T: Scalar> Data<T> {
    /// Scratch sized for `model`.
    pub fn new(model: &Model<T>) -> Self {
        let n = model.nq();
        let zero3 = Vector3::zeros();
        Data {
            bodies: vec![BodyState::zero(); n],
            mass_matrix: DMatrix::zeros(n, n),
            mass_cholesky: DMatrix::zeros(n, n),
            mass_cholesky_inv_diag: DVector::zeros(n),
            jacobian: Matrix6xX::zeros(n),
            op_position: zero3,
            op_rotation: Matrix3::identity(),
            tau: DVector::zeros(n),
            gravity: DVector::zeros(n),
            coriolis: DVector::zeros(n),
            velocity: vec![(zero3, zero3); n],
            acceleration: vec![(zero3, zero3); n],
            force: vec![(zero3, zero3); n],
        }
    }
}
