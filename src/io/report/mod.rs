//! Every report, for people (tables, angles in degrees) and programs (JSON, CSV, SI units and
//! radians): plans, comparisons, evaluations and simulations.

pub mod comparison;
pub mod csv;
pub mod evaluation;
pub mod plan_json;
pub mod plan_table;
pub mod simulation;
pub mod two_axes;
