//! Outputs for people and programs: a table, JSON and CSV, written whole or not at all.

pub mod comparison;
pub mod csv;
pub mod json;
pub mod table;
pub mod write;
