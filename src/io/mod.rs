//! What talks to people and files: problem files ([`problem_file`]), reports for people and
//! programs ([`report`]), plots ([`plot`]), whole-or-nothing writes ([`mod@write`]) and many problems at once
//! ([`batch`]).
//!
//! It is the top layer of the library: it imports everything below and nothing imports it.

pub mod batch;
pub mod plot;
pub mod problem_file;
pub mod recording_file;
pub mod report;
pub mod write;
