//! CSV: the trajectory columns with a header row (`t,x,v,theta,omega,a[,jerk]`), SI units,
//! radians, shortest round-trip decimal numbers.

use crate::crane::trajectory::Trajectory;
use std::fmt::Write;

/// The trajectory as CSV text.
pub fn trajectory_csv(tr: &Trajectory) -> String {
    let cols = tr.columns();
    let mut out = tr.column_names().join(",");
    out.push('\n');
    for k in 0..tr.t.len() {
        let row: Vec<String> = cols.iter().map(|c| c[k].to_string()).collect();
        writeln!(out, "{}", row.join(",")).expect("writing to a String");
    }
    out
}
