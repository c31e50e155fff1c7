//! The command line's own modules (the binary's, not the library's): its grammar
//! ([`args`]), what each command does ([`commands`]) and what it shows while planning
//! ([`progress`]).

pub mod args;
pub mod commands;
pub mod progress;
