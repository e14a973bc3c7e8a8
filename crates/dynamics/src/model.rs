//! The immutable serial-chain model: joints, the rigid bodies they carry, actuators.

use nalgebra::{Matrix3, RealField, Vector3};

/// The scalar every kernel works in: `f64`, or a dual number for forward-mode derivatives.
///
/// `Copy` keeps the generic code free of clones, so the `f64` instantiation compiles to the
/// same code as a hand-written `f64` version.
pub trait Scalar: RealField + Copy {}
impl<T: RealField + Copy> Scalar for T {}

/// Converts an `f64` into the scalar `T` (exact for `f64`, a constant for dual numbers).
#[inline(always)]
pub fn lit<T: Scalar>(x: f64) -> T {
    nalgebra::convert(x)
}

/// How an active joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the axis, radians (URDF `revolute` or `continuous`).
    Revolute,
    /// Translation along the axis, metres (URDF `prismatic`).
    Prismatic,
}

/// Actuator data of one joint, all on the joint side except the rotor inertia.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator<T = f64> {
    /// Gear ratio G: motor turns per joint turn (its sign does not matter here).
    pub gear_ratio: T,
    /// Rotor inertia Jm on the motor side, kg·m² (kg for a prismatic joint's motor mass).
    pub rotor_inertia: T,
    /// Peak joint torque τ (N·m, or N for a prismatic joint): |Γ| ≤ τ.
    pub peak_torque: T,
    /// Maximum joint speed q̇max, rad/s (m/s).
    pub max_speed: T,
    /// No-load joint speed ω0 of a linear torque-speed line τ(ω) = τ (1 − |ω|/ω0), if given.
    pub no_load_speed: Option<T>,
}

impl<T: Scalar> Actuator<T> {
    /// Reflected rotor inertia G²·Jm added to the diagonal of A (SPEC §1, "armature").
    #[inline]
    pub fn armature(&self) -> T {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// Available torque at joint speed ω: τ (1 − |ω|/ω0) clamped at 0, or τ without a line.
    pub fn torque_at_speed(&self, omega: T) -> T {
        match self.no_load_speed {
            Some(w0) => {
                let t = self.peak_torque * (T::one() - omega.abs() / w0);
                if t > T::zero() {
                    t
                } else {
                    T::zero()
                }
            }
            None => self.peak_torque,
        }
    }
}

/// One active joint of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint<T = f64> {
    /// URDF name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Rotation of the joint frame in the frame of the body that carries it (the parent body;
    /// for the first joint, the root link's frame, which is the world frame).
    pub origin_rotation: Matrix3<T>,
    /// Position of the joint frame's origin in the parent body frame, metres.
    pub origin_translation: Vector3<T>,
    /// Unit joint axis in the joint frame.
    pub axis: Vector3<T>,
    /// Lower position limit (rad or m); −∞ for a continuous joint.
    pub lower: f64,
    /// Upper position limit (rad or m); +∞ for a continuous joint.
    pub upper: f64,
    /// The actuator driving the joint.
    pub actuator: Actuator<T>,
}

/// Mass properties of one rigid body (links merged through fixed or locked joints).
#[derive(Debug, Clone, PartialEq)]
pub struct Inertia<T = f64> {
    /// Mass, kg.
    pub mass: T,
    /// Centre of mass in the body frame, metres.
    pub com: Vector3<T>,
    /// Inertia tensor about the centre of mass, body axes, kg·m².
    pub inertia_com: Matrix3<T>,
}

impl<T: Scalar> Inertia<T> {
    /// A body with no mass.
    pub fn zero() -> Self {
        Inertia {
            mass: T::zero(),
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }

    /// This inertia seen from a frame in which the body frame has rotation `r` and origin `p`.
    pub fn transformed(&self, r: &Matrix3<T>, p: &Vector3<T>) -> Self {
        Inertia {
            mass: self.mass,
            com: r * self.com + p,
            inertia_com: r * self.inertia_com * r.transpose(),
        }
    }

    /// The union of two bodies expressed in the same frame (parallel-axis theorem).
    pub fn merged(&self, other: &Self) -> Self {
        let m = self.mass + other.mass;
        if m <= T::zero() {
            return Inertia {
                mass: T::zero(),
                com: Vector3::zeros(),
                inertia_com: self.inertia_com + other.inertia_com,
            };
        }
        let c = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |i: &Self| {
            let d = i.com - c;
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * i.mass
        };
        Inertia {
            mass: m,
            com: c,
            inertia_com: self.inertia_com + other.inertia_com + shift(self) + shift(other),
        }
    }

    /// Converts to another scalar type.
    pub fn cast<U: Scalar>(&self) -> Inertia<U>
    where
        T: Into<f64>,
    {
        Inertia {
            mass: lit(self.mass.into()),
            com: self.com.map(|x| lit(x.into())),
            inertia_com: self.inertia_com.map(|x| lit(x.into())),
        }
    }
}

/// The rigid body that an active joint carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Body<T = f64> {
    /// Names of the URDF links merged into this body, the joint's child link first.
    pub links: Vec<String>,
    /// Mass properties in the body frame (the frame of the joint that carries it).
    pub inertia: Inertia<T>,
}

/// An immutable serial-chain model from the root link to a tip link (Pinocchio's `Model`).
///
/// Joint `i` carries body `i`; body `i`'s frame is joint `i`'s frame moved by `q_i`. The world
/// frame is the root link's frame. Joints off the root-to-tip path and locked joints are rigid
/// and their links are merged into the body that carries them. The model holds no derived or
/// cached state: every kernel computes from these fields, so editing a field through the
/// `*_mut` accessors (as a design parametrization does) never leaves it stale.
#[derive(Debug, Clone, PartialEq)]
pub struct Model<T = f64> {
    pub(crate) name: String,
    pub(crate) joints: Vec<Joint<T>>,
    pub(crate) bodies: Vec<Body<T>>,
    pub(crate) base: Body<T>,
    pub(crate) tip_link: String,
    pub(crate) tip_rotation: Matrix3<T>,
    pub(crate) tip_translation: Vector3<T>,
    pub(crate) gravity: Vector3<T>,
    pub(crate) locked: Vec<(String, f64)>,
}

impl<T: Scalar> Model<T> {
    /// Robot name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of active joints n.
    #[inline]
    pub fn nq(&self) -> usize {
        self.joints.len()
    }
    /// Active joints from base to tip (the order of q).
    pub fn joints(&self) -> &[Joint<T>] {
        &self.joints
    }
    /// Mutable access to the joints, for design parametrizations.
    pub fn joints_mut(&mut self) -> &mut [Joint<T>] {
        &mut self.joints
    }
    /// The moving bodies; `bodies()[i]` is carried by joint `i`.
    pub fn bodies(&self) -> &[Body<T>] {
        &self.bodies
    }
    /// Mutable access to the bodies, for design parametrizations.
    pub fn bodies_mut(&mut self) -> &mut [Body<T>] {
        &mut self.bodies
    }
    /// The links fixed to the world (they move no joint but count in the total mass).
    pub fn base(&self) -> &Body<T> {
        &self.base
    }
    /// Name of the tip link.
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }
    /// Pose of the tip link frame in the last body's frame: rotation and translation (m).
    pub fn tip_frame(&self) -> (&Matrix3<T>, &Vector3<T>) {
        (&self.tip_rotation, &self.tip_translation)
    }
    /// Sets the tip link frame in the last body's frame.
    pub fn set_tip_frame(&mut self, rotation: Matrix3<T>, translation: Vector3<T>) {
        self.tip_rotation = rotation;
        self.tip_translation = translation;
    }
    /// Gravity acceleration in world axes, m/s² (default (0, 0, −9.81)).
    pub fn gravity(&self) -> &Vector3<T> {
        &self.gravity
    }
    /// Sets the gravity acceleration, m/s², world axes.
    pub fn set_gravity(&mut self, g: Vector3<T>) {
        self.gravity = g;
    }
    /// Joints locked by the user, with their values, in the order given.
    pub fn locked(&self) -> &[(String, f64)] {
        &self.locked
    }
    /// Index of the active joint with this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// Total mass of every link merged into the model, kg (base included).
    pub fn total_mass(&self) -> T {
        self.bodies
            .iter()
            .fold(self.base.inertia.mass, |m, b| m + b.inertia.mass)
    }
    /// Mass of the moving bodies, kg.
    pub fn moving_mass(&self) -> T {
        self.bodies
            .iter()
            .fold(T::zero(), |m, b| m + b.inertia.mass)
    }
    /// Lower and upper joint limits as vectors.
    pub fn limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.joints.iter().map(|j| j.lower).collect(),
            self.joints.iter().map(|j| j.upper).collect(),
        )
    }
    /// The operational point `offset` (metres, tip link frame) expressed in the last body's frame.
    pub fn operational_point(&self, offset: &Vector3<T>) -> Vector3<T> {
        self.tip_rotation * offset + self.tip_translation
    }
}

impl Model<f64> {
    /// The same model in another scalar type (e.g. dual numbers), all values as constants.
    pub fn cast<U: Scalar>(&self) -> Model<U> {
        let c = |x: f64| -> U { lit(x) };
        let v = |x: &Vector3<f64>| x.map(c);
        let m = |x: &Matrix3<f64>| x.map(c);
        Model {
            name: self.name.clone(),
            joints: self
                .joints
                .iter()
                .map(|j| Joint {
                    name: j.name.clone(),
                    kind: j.kind,
                    origin_rotation: m(&j.origin_rotation),
                    origin_translation: v(&j.origin_translation),
                    axis: v(&j.axis),
                    lower: j.lower,
                    upper: j.upper,
                    actuator: Actuator {
                        gear_ratio: c(j.actuator.gear_ratio),
                        rotor_inertia: c(j.actuator.rotor_inertia),
                        peak_torque: c(j.actuator.peak_torque),
                        max_speed: c(j.actuator.max_speed),
                        no_load_speed: j.actuator.no_load_speed.map(c),
                    },
                })
                .collect(),
            bodies: self
                .bodies
                .iter()
                .map(|b| Body {
                    links: b.links.clone(),
                    inertia: b.inertia.cast(),
                })
                .collect(),
            base: Body {
                links: self.base.links.clone(),
                inertia: self.base.inertia.cast(),
            },
            tip_link: self.tip_link.clone(),
            tip_rotation: m(&self.tip_rotation),
            tip_translation: v(&self.tip_translation),
            gravity: v(&self.gravity),
            locked: self.locked.clone(),
        }
    }
}
