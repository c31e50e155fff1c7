//! The comparison as JSON (`{"craneplan_version", "methods": [...], "notes": [...]}`, field
//! names an interface), as CSV (one row per method, the same fields, SI units and radians),
//! and as a table like the paper's Tables I and II (angles in degrees). With `[robust]` each
//! method has `range` (`worst_residual_swing`, `worst_swing`, and the sensitivity curve
//! `lengths`, `residual`) in the JSON, two more CSV columns (`worst_residual_swing`,
//! `worst_swing`) and one more table column.

use crate::analysis::compare::Comparison;
use crate::analysis::metrics::Satisfies;
use crate::numbers::{exact, fixed, sci};
use serde::Serialize;

#[derive(Serialize)]
struct MethodJson<'a> {
    name: &'static str,
    label: &'static str,
    arrival_time: f64,
    max_swing: f64,
    max_velocity: f64,
    max_acceleration: f64,
    /// `null` when the acceleration jumps (unbounded jerk).
    max_jerk: Option<f64>,
    residual_swing: f64,
    satisfies: Satisfies,
    #[serde(skip_serializing_if = "Option::is_none")]
    range: Option<RangeJson<'a>>,
}

#[derive(Serialize)]
struct RangeJson<'a> {
    worst_residual_swing: f64,
    worst_swing: f64,
    lengths: &'a [f64],
    residual: &'a [f64],
}

#[derive(Serialize)]
struct ComparisonJson<'a> {
    craneplan_version: &'static str,
    methods: Vec<MethodJson<'a>>,
    notes: Vec<String>,
}

fn methods(c: &Comparison) -> Vec<MethodJson<'_>> {
    c.methods
        .iter()
        .map(|m| MethodJson {
            name: m.name,
            label: m.label,
            arrival_time: m.metrics.arrival_time,
            max_swing: m.metrics.max_swing,
            max_velocity: m.metrics.max_velocity,
            max_acceleration: m.metrics.max_acceleration,
            max_jerk: m.metrics.max_jerk,
            residual_swing: m.metrics.residual_swing,
            satisfies: m.satisfies,
            range: m.range.as_ref().map(|r| RangeJson {
                worst_residual_swing: r.worst_residual_swing,
                worst_swing: r.worst_swing,
                lengths: &r.lengths,
                residual: &r.residual,
            }),
        })
        .collect()
}

/// Pretty-printed JSON with a trailing newline.
pub fn comparison_json(c: &Comparison) -> String {
    let doc = ComparisonJson {
        craneplan_version: crate::VERSION,
        methods: methods(c),
        notes: c.notes.clone(),
    };
    serde_json::to_string_pretty(&doc).expect("the comparison serializes") + "\n"
}

/// One row per method: `name,arrival_time,max_swing,max_velocity,max_acceleration,max_jerk,
/// residual_swing,swing_ok,velocity_ok,acceleration_ok,jerk_ok` (and
/// `worst_residual_swing,worst_swing` with `[robust]`); an unbounded jerk is an empty cell.
/// The notes are left out (they are in the JSON and the table).
pub fn comparison_csv(c: &Comparison) -> String {
    let ranged = c.methods.iter().any(|m| m.range.is_some());
    let mut out = String::from(
        "name,arrival_time,max_swing,max_velocity,max_acceleration,max_jerk,residual_swing,\
         swing_ok,velocity_ok,acceleration_ok,jerk_ok",
    );
    if ranged {
        out += ",worst_residual_swing,worst_swing";
    }
    out.push('\n');
    for m in methods(c) {
        let s = m.satisfies;
        let mut cells = vec![
            m.name.to_string(),
            exact(m.arrival_time),
            exact(m.max_swing),
            exact(m.max_velocity),
            exact(m.max_acceleration),
            m.max_jerk.map(exact).unwrap_or_default(),
            exact(m.residual_swing),
            s.swing.to_string(),
            s.velocity.to_string(),
            s.acceleration.to_string(),
            s.jerk.to_string(),
        ];
        if ranged {
            cells.extend(match &m.range {
                Some(r) => [exact(r.worst_residual_swing), exact(r.worst_swing)],
                None => [String::new(), String::new()],
            });
        }
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

/// One row per method: arrival, extremes, residual swing, and C1-C4 (and the worst residual
/// over the range with `[robust]`).
pub fn comparison_table(c: &Comparison) -> String {
    let ranged = c.methods.iter().any(|m| m.range.is_some());
    let mut out = format!(
        "{:<18} {:>11} {:>13} {:>12} {:>13} {:>13} {:>14}  C1  C2  C3  C4",
        "method",
        "arrival [s]",
        "max|θ| [deg]",
        "max|v| [m/s]",
        "max|a| [m/s²]",
        "max|j| [m/s³]",
        "residual [deg]"
    );
    if ranged {
        out += "  worst residual over the range [deg]";
    }
    out.push('\n');
    let mark = |ok: bool| if ok { "yes" } else { "no" };
    for m in &c.methods {
        let x = &m.metrics;
        let jerk = x.max_jerk.map_or("unbounded".to_string(), |j| fixed(j, 4));
        let s = &m.satisfies;
        out += &format!(
            "{:<18} {:>11} {:>13} {:>12} {:>13} {:>13} {:>14} {:>3} {:>3} {:>3} {:>3}",
            m.label,
            fixed(x.arrival_time, 4),
            fixed(x.max_swing.to_degrees(), 4),
            fixed(x.max_velocity, 4),
            fixed(x.max_acceleration, 4),
            jerk,
            sci(x.residual_swing.to_degrees(), 3),
            mark(s.swing),
            mark(s.velocity),
            mark(s.acceleration),
            mark(s.jerk)
        );
        if let Some(r) = &m.range {
            out += &format!("  {:>34}", sci(r.worst_residual_swing.to_degrees(), 3));
        }
        out.push('\n');
    }
    for note in &c.notes {
        out += &format!("note: {note}\n");
    }
    out
}
