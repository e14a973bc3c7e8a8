//! Dynamic design optimization of manipulators (SPEC §4, §6): a design file
//! ([`DesignFile`]) checked against its robot ([`Design`]), the parametrization
//! η ↦ [`artisan_dynamics::Model<T>`] for any scalar, the workspace cost and the constraints
//! with exact gradients ([`Evaluator`]), and the three-step SQP study ([`run_study`]).

mod adjoint;
mod deflection;
mod design;
mod error;
mod eval;
mod export;
mod family;
mod file;
mod study;
mod taskform;

pub use deflection::deflection;
pub use design::{
    tube_area_moment, tube_inertia, ActuatorChoice, ConstrainedQuantity, Constraint, Design, Lump,
    Parameter, Sense, Slot, Step, Tube,
};
pub use error::StudyError;
pub use eval::{
    violation, Evaluator, Lane, Values, ValuesAndGradients, WorkspaceValues, LANES, METRICS,
};
pub use family::{CatalogueFile, CataloguePoint, Family, PowerLaw, SizedActuator};
pub use file::*;
pub use study::{
    calibrate, run_study, Calibration, Checkpoint, ConstraintRow, IterationRow, ParameterRow,
    Progress, StepResult, StudyResult,
};

/// Reads a text input file within the limits of [`artisan_dynamics::read_input_file`].
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, StudyError> {
    Ok(artisan_dynamics::read_input_file(path)?)
}
