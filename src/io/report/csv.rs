//! CSV: the trajectory columns with a header row
//! (`t,x,v,theta,omega[,theta2,omega2],a[,jerk][,rope_length,rope_rate]`: the payload's columns
//! on the double pendulum, the jerk in the jerk model, the rope with hoisting), SI units,
//! radians, every number the shortest text that reads back as the same value
//! ([`crate::numbers::exact`]: plain decimals, exponents below 1e-5).

use crate::crane::trajectory::Trajectory;
use crate::numbers::exact;

/// The trajectory as CSV text.
pub fn trajectory_csv(tr: &Trajectory) -> String {
    let cols = tr.columns();
    let mut out = tr.column_names().join(",");
    out.push('\n');
    for k in 0..tr.t.len() {
        let row: Vec<String> = cols.iter().map(|c| exact(c[k])).collect();
        out += &row.join(",");
        out.push('\n');
    }
    out
}
