//! Operational-space metrics of a manipulator at one configuration (Khatib; SPEC §2-§4):
//! Λ⁻¹ = J A⁻¹ Jᵀ, Λ, the dynamically consistent inverse J̄, the null-space projector Nᵀ, μ, p,
//! E = J A⁻¹, b̄, ḡ, the torque bounds N0 and Nv, E0 = W E N0 and Ev = W E Nv with norms and
//! condition numbers, the exact minimum available acceleration (zonotope), Yoshikawa's dynamic
//! manipulability and the design cost terms C1, C2, C3.
//!
//! One [`Metrics`] buffer per thread; [`evaluate`] fills the groups a [`Request`] asks for, and
//! nothing more, without allocating. The task dimension is the const parameter `M` (3: the
//! point's position; 6: position and orientation). Generic over the scalar like the dynamics.

mod linalg;
mod metrics;
mod settings;

pub use linalg::{
    certainly_well_conditioned, det, eigenprojector, null_vector, spd_inverse, spd_inverse_into,
    symmetric_eigen, symmetric_eigenvalues,
};
pub use metrics::{
    evaluate, extremes_exact, Flags, Metrics, MAX_EXACT_FACETS, MAX_EXACT_SIGN_JOINTS,
};
pub use settings::{CostWeights, GravityBound, InvalidSetting, Norm, Request, Settings};

mod table;
pub use table::{metric, union, write_values, MetricDef, MetricId, METRICS, METRICS_REQUEST};
