//! Serial-chain kinematics and rigid-body dynamics of robot manipulators from URDF.
//!
//! An immutable [`Model`] (built by [`RobotDescription::build_model`]) and a reusable scratch
//! [`Data`], with free functions named after what they compute, as in Pinocchio:
//! [`forward_kinematics`], [`jacobian`], [`jdot_qd`], [`rnea`], [`gravity`],
//! [`coriolis_centrifugal`], [`crba`], [`cholesky`], [`kinetic_energy`]. Every kernel is generic over the
//! scalar ([`Scalar`]: `f64`, or dual numbers for exact derivatives) and allocates nothing.
//!
//! Units: metres, kilograms, seconds, radians; every vector in world axes unless stated.
//!
//! ```
//! use artisan_dynamics::*;
//! let urdf = r#"<robot name="r1">
//!   <link name="base"/>
//!   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
//!   <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
//!     <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
//! </robot>"#;
//! let model = RobotDescription::from_urdf_str(urdf)?.build_model(&ChainOptions::default())?;
//! let mut data = Data::new(&model);
//! forward_kinematics(&model, &mut data, &[0.0]);
//! crba(&model, &mut data);
//! assert!((data.mass_matrix[(0, 0)] - 2.0 * 0.25).abs() < 1e-12); // m r²
//! # Ok::<(), ModelError>(())
//! ```

mod actuators;
mod data;
mod dynamics;
mod error;
mod input;
mod kinematics;
mod linalg;
mod model;
mod template;
mod urdf;

pub use actuators::{ActuatorSpec, ActuatorTable};
pub use data::{BodyState, Data, Spatial};
pub use dynamics::{
    cholesky, coriolis_centrifugal, crba, gravity, joint_moving_no_mass, kinetic_energy, rnea,
    rnea_with,
};
pub use error::{ErrorKind, Location, ModelError};
pub use input::{read_input_file, MAX_INPUT_BYTES, MAX_XML_DEPTH};
pub use kinematics::{
    forward_kinematics, jacobian, jdot_qd, operational_frame, point_acceleration_from_rnea,
};
pub use linalg::{cholesky_factor, cholesky_solve};
pub use model::{lit, Actuator, Body, Inertia, Joint, JointKind, Model, Scalar};
pub use template::{ChainLayout, ChainParts};
pub use urdf::{
    ChainOptions, Finding, InertialIssue, JointDesc, LinkDesc, RobotDescription, Severity,
    UrdfJointType, MAX_VALUE, TRIANGLE_WARN_FRACTION,
};
