//! Tests of the dynamics, one binary: derivatives by dual numbers ([`autodiff`]), malformed
//! robot files ([`bad_input`]), identities between the algorithms ([`identities`]), models
//! rebuilt from their parts ([`parts`]) and the PUMA 560 against published values ([`puma`]),
//! with the robot loading they share ([`util`]).

mod autodiff;
mod bad_input;
mod identities;
mod parts;
mod puma;
mod util;
