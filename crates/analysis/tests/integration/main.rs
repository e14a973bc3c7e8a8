//! Tests of the robot workspace, one binary: the integrand over real arms ([`robot`]) and
//! the task-space maps ([`taskmap`]), with the robot loading they share ([`util`]).

mod robot;
mod taskmap;
mod util;
