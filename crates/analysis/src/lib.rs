//! The robot workspace (SPEC §4, §5, §7): what `artisan-workspace`'s robot-agnostic integrator
//! integrates when the integrand is a manipulator.
//!
//! * [`robot`]: the operational-space metrics of a chain as an
//!   [`Integrand`](artisan_workspace::Integrand) ([`robot::RobotIntegrand`], one value per
//!   entry of [`artisan_opspace::METRICS`]), the joint box it is integrated over
//!   ([`robot::joint_domain`]), the task-space factor of the weight ([`robot::TaskRegion`]) and
//!   the calibration of the cost weights ([`robot::calibrated_cost_weights`]).
//! * [`taskmap`]: the metrics over a plane of operational-point positions, with every
//!   configuration that reaches each position (inverse kinematics, self-motion).
//! * [`results`]: the typed results of `metrics`, `analyze` and `compare`, as written to JSON.
//! * [`positions`]: designs compared over a common grid of operational-point positions
//!   (SPEC §7 (b)), and the shoulder and arm plane every comparison measures from.
//!
//! Errors are those of the integrator ([`artisan_workspace::Error`]).

#![warn(missing_docs)]

pub mod positions;
pub mod results;
pub mod robot;
pub mod taskmap;
