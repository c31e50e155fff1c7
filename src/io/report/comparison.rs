//! The comparison as JSON (`{"methods": [...], "notes": [...]}`, field names an interface)
//! and as a table like the paper's Tables I and II (angles in degrees).

use crate::analysis::compare::Comparison;
use crate::analysis::metrics::Satisfies;
use serde::Serialize;

#[derive(Serialize)]
struct MethodJson {
    name: &'static str,
    arrival_time: f64,
    max_swing: f64,
    max_velocity: f64,
    max_acceleration: f64,
    /// `null` when the acceleration jumps (unbounded jerk).
    max_jerk: Option<f64>,
    residual_swing: f64,
    satisfies: Satisfies,
}

#[derive(Serialize)]
struct ComparisonJson {
    methods: Vec<MethodJson>,
    notes: Vec<String>,
}

/// Pretty-printed JSON with a trailing newline.
pub fn comparison_json(c: &Comparison) -> String {
    let doc = ComparisonJson {
        methods: c
            .methods
            .iter()
            .map(|m| MethodJson {
                name: m.name,
                arrival_time: m.metrics.arrival_time,
                max_swing: m.metrics.max_swing,
                max_velocity: m.metrics.max_velocity,
                max_acceleration: m.metrics.max_acceleration,
                max_jerk: m.metrics.max_jerk,
                residual_swing: m.metrics.residual_swing,
                satisfies: m.satisfies,
            })
            .collect(),
        notes: c.notes.clone(),
    };
    serde_json::to_string_pretty(&doc).expect("comparison serializes") + "\n"
}

/// One row per method: arrival, extremes, residual swing, and C1-C4.
pub fn comparison_table(c: &Comparison) -> String {
    let mut out = format!(
        "{:<10} {:>11} {:>13} {:>11} {:>13} {:>13} {:>14}  C1  C2  C3  C4\n",
        "method",
        "arrival [s]",
        "max|θ| [deg]",
        "max|v| [m/s]",
        "max|a| [m/s²]",
        "max|j| [m/s³]",
        "residual [deg]"
    );
    let mark = |ok: bool| if ok { "yes" } else { "no" };
    for m in &c.methods {
        let x = &m.metrics;
        let jerk = x
            .max_jerk
            .map_or("unbounded".to_string(), |j| format!("{j:.4}"));
        let s = &m.satisfies;
        out += &format!(
            "{:<10} {:>11.4} {:>13.4} {:>11.4} {:>13.4} {:>13} {:>14.2e} {:>3} {:>3} {:>3} {:>3}\n",
            m.name,
            x.arrival_time,
            x.max_swing.to_degrees(),
            x.max_velocity,
            x.max_acceleration,
            jerk,
            x.residual_swing.to_degrees(),
            mark(s.swing),
            mark(s.velocity),
            mark(s.acceleration),
            mark(s.jerk)
        );
    }
    for note in &c.notes {
        out += &format!("note: {note}\n");
    }
    out
}
