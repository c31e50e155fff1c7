//! The methods crane builders use today, as full motions to compare against the minimum.
//!
//! * [`bang_bang`]: time-optimal under `|a| ≤ a_max` only (paper ref. \[29\], BBOC);
//! * [`rigid_body`] profiles shaped by [`shaping`]: ZV and ZVD input shaping (Singer and
//!   Seering) of the trapezoidal or S-curve rigid-body move.
//!
//! CABM (ref. \[14\]) and PPBM (ref. \[26\]) are not included; see the README.

pub mod bang_bang;
pub mod rigid_body;
pub mod shaping;
