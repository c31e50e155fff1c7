//! The problem-file format, defined once: every table and key, the kind of value it takes, its
//! unit, the range it must lie in and its default.
//!
//! Everything else reads it: the file parser ([`crate::io::problem_file`]) checks names,
//! kinds and ranges against it before anything is built, [`crate::Problem::validate`] and
//! the simulation setup apply the same range rules to values built in code
//! ([`check_number`]), `craneplan plan --help` prints [`reference_toml`], and a test holds
//! the README's copy of that text to it.
//!
//! **The range rule**, for every number of every table: finite, and at most
//! [`MAX_MAGNITUDE`] in magnitude (SI units). A [`Range::Positive`] quantity must be at least
//! [`MIN_POSITIVE`]; a [`Range::NonNegative`] one at least 0; a swing angle limit
//! ([`Range::SwingLimit`]) also below π/2 rad, where the small-angle model ends. Rules that
//! relate two values (the start within the limits, the sample period within a quarter of
//! the pendulum period, the horizon cap) are [`crate::Problem::validate`]'s.

use crate::error::Error;

/// Largest magnitude accepted for any value, in its SI unit (m, m/s, rad, s, kg, N, ...).
/// Cranes live far inside it; beyond it the LP's scaling would lose accuracy.
pub const MAX_MAGNITUDE: f64 = 1e6;
/// Smallest value of a positive quantity (rope length, gravity, limits, sample period, masses,
/// gains, durations), in its SI unit.
pub const MIN_POSITIVE: f64 = 1e-6;

/// Default gravity (m/s²) when `crane.gravity` is absent.
pub const DEFAULT_GRAVITY: f64 = 9.81;
/// Default cap on the arrival time searched, `planner.max_duration` (s), when the horizon cap
/// allows it (see [`crate::problem::MAX_HORIZON_SAMPLES`]).
pub const DEFAULT_MAX_DURATION: f64 = 600.0;
/// Default trolley mass `M` (kg), closed-loop simulation only.
pub const DEFAULT_TROLLEY_MASS: f64 = 7.0;
/// Default payload mass `m` (kg), closed-loop simulation only.
pub const DEFAULT_PAYLOAD_MASS: f64 = 1.0;
/// Default viscous friction of the trolley on its rail (N·s/m), closed-loop simulation only.
pub const DEFAULT_FRICTION: f64 = 5.0;
/// Default length of an impulse disturbance (s).
pub const DEFAULT_PULSE: f64 = 0.05;
/// Default correlation time of the wind's turbulence (s).
pub const DEFAULT_CORRELATION_TIME: f64 = 1.0;

/// Where a number must lie, beyond being finite and at most [`MAX_MAGNITUDE`] in magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Range {
    /// Any sign.
    Any,
    /// At least [`MIN_POSITIVE`].
    Positive,
    /// At least 0.
    NonNegative,
    /// At least [`MIN_POSITIVE`] and below π/2 rad.
    SwingLimit,
}

/// The kind of value a key takes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Kind {
    /// A number in `unit`, within `range`; integers are accepted.
    Number {
        /// SI unit, as messages print it (`m/s^2`).
        unit: &'static str,
        /// Where it must lie.
        range: Range,
    },
    /// `true` or `false`.
    Bool,
    /// One of the strings.
    Choice(&'static [&'static str]),
}

/// One key of a table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// Its name inside the table.
    pub name: &'static str,
    /// Whether a file must have it (when it has the table).
    pub required: bool,
    /// What it takes.
    pub kind: Kind,
    /// An example value, as written in [`reference_toml`].
    pub example: &'static str,
    /// What it means, its default and rules, for [`reference_toml`].
    pub doc: &'static str,
}

/// One table of the file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table {
    /// Its name, `[name]`.
    pub name: &'static str,
    /// Whether a file must have it.
    pub required: bool,
    /// Whether only `craneplan simulate --controller pd` reads it (or, for `[crane]`, the keys
    /// marked so).
    pub simulation_only: bool,
    /// An array of tables (`[[name]]`, any number of them), named `name[i]` (from 1) in
    /// messages.
    pub repeated: bool,
    /// Its keys, in the order [`reference_toml`] lists them.
    pub keys: &'static [Key],
}

const fn number(
    name: &'static str,
    required: bool,
    unit: &'static str,
    range: Range,
    example: &'static str,
    doc: &'static str,
) -> Key {
    Key {
        name,
        required,
        kind: Kind::Number { unit, range },
        example,
        doc,
    }
}

const fn flag(name: &'static str, example: &'static str, doc: &'static str) -> Key {
    Key {
        name,
        required: false,
        kind: Kind::Bool,
        example,
        doc,
    }
}

/// Keys that stand instead of another of their table, `(table, key, instead of)`: a file has
/// exactly one of each pair ([`reference_toml`] shows the alternative commented out).
pub const ALTERNATIVE_KEYS: [(&str, &str, &str); 1] = [("target", "velocity", "position")];

/// Keys of `[disturbance]` that only `kind = "wind"` takes ([`reference_toml`] shows them
/// commented out, beside the impulse it shows).
pub const WIND_KEYS: [&str; 3] = ["turbulence", "correlation_time", "seed"];

/// The keys that take a number or two, `[x, y]`: one per axis of a two-axis problem
/// ([`crate::problem::TwoAxisProblem`]). One number keeps the one-axis problem in `start` and
/// `target`, and means the same for both drives in `limits`.
pub const AXIS_KEYS: [&str; 12] = [
    "start.position",
    "start.velocity",
    "start.swing_angle",
    "start.swing_rate",
    "start.swing_angle2",
    "start.swing_rate2",
    "start.acceleration",
    "target.position",
    "target.velocity",
    "limits.velocity",
    "limits.acceleration",
    "limits.jerk",
];

/// The keys of `[crane]` that only closed-loop simulation reads (`payload_mass` too, unless
/// the crane is a double pendulum).
pub const SIMULATION_CRANE_KEYS: [&str; 3] = ["trolley_mass", "payload_mass", "friction"];

/// The file format.
pub const SCHEMA: &[Table] = &[
    Table {
        name: "crane",
        required: true,
        simulation_only: false,
        repeated: false,
        keys: &[
            number("rope_length", true, "m", Range::Positive, "1.2", "m"),
            number(
                "gravity",
                false,
                "m/s^2",
                Range::Positive,
                "9.8",
                "m/s^2; default 9.81",
            ),
            number(
                "rigging_length",
                false,
                "m",
                Range::Positive,
                "1.5",
                "m, hook to the payload's centre of mass; present: a double pendulum \
                 (rope_length is then trolley to hook); needs hook_mass and payload_mass",
            ),
            number(
                "hook_mass",
                false,
                "kg",
                Range::Positive,
                "1.0",
                "kg; the hook block, with rigging_length only",
            ),
            number(
                "trolley_mass",
                false,
                "kg",
                Range::Positive,
                "7.0",
                "kg; default 7; simulate --controller pd or replan only",
            ),
            number(
                "payload_mass",
                false,
                "kg",
                Range::Positive,
                "1.0",
                "kg; required with rigging_length; else default 1, simulate --controller pd or replan only",
            ),
            number(
                "friction",
                false,
                "N s/m",
                Range::NonNegative,
                "5.0",
                "N s/m, >= 0; default 5; simulate --controller pd or replan only",
            ),
        ],
    },
    Table {
        name: "start",
        required: false,
        simulation_only: false,
        repeated: false,
        keys: &[
            number("position", false, "m", Range::Any, "0.0", "m; default 0"),
            number(
                "velocity",
                false,
                "m/s",
                Range::Any,
                "0.0",
                "m/s, |v0| <= limits.velocity; default 0",
            ),
            number(
                "swing_angle",
                false,
                "rad",
                Range::Any,
                "0.0",
                "rad, |theta0| <= limits.swing_angle; default 0",
            ),
            number(
                "swing_rate",
                false,
                "rad/s",
                Range::Any,
                "0.0",
                "rad/s; default 0",
            ),
            number(
                "swing_angle2",
                false,
                "rad",
                Range::Any,
                "0.0",
                "rad, |theta2_0| <= limits.swing_angle: the payload's angle on the double \
                 pendulum (swing_angle is then the hook's); default 0",
            ),
            number(
                "swing_rate2",
                false,
                "rad/s",
                Range::Any,
                "0.0",
                "rad/s: the payload's rate on the double pendulum; default 0",
            ),
            number(
                "acceleration",
                false,
                "m/s^2",
                Range::Any,
                "0.0",
                "m/s^2, jerk model only, |a0| <= limits.acceleration; default 0",
            ),
        ],
    },
    Table {
        name: "target",
        required: true,
        simulation_only: false,
        repeated: false,
        keys: &[
            number(
                "position",
                false,
                "m",
                Range::Any,
                "10.0",
                "m; the crane ends there at rest, no swing; exactly one of position and velocity",
            ),
            number(
                "velocity",
                false,
                "m/s",
                Range::Any,
                "1.0",
                "m/s, |v_f| <= limits.velocity; the joystick: the crane ends moving at this speed \
                 with no swing (and no acceleration), anywhere; instead of position",
            ),
        ],
    },
    Table {
        name: "limits",
        required: true,
        simulation_only: false,
        repeated: false,
        keys: &[
            number(
                "swing_angle",
                true,
                "rad",
                Range::SwingLimit,
                "0.1",
                "rad, < pi/2",
            ),
            number("velocity", true, "m/s", Range::Positive, "2.0", "m/s"),
            number(
                "acceleration",
                true,
                "m/s^2",
                Range::Positive,
                "1.0",
                "m/s^2",
            ),
            number(
                "jerk",
                false,
                "m/s^3",
                Range::Positive,
                "2.0",
                "m/s^3; optional: when present the jerk-driven model is used",
            ),
        ],
    },
    Table {
        name: "planner",
        required: true,
        simulation_only: false,
        repeated: false,
        keys: &[
            number(
                "sample_period",
                true,
                "s",
                Range::Positive,
                "0.02",
                "s, at most a quarter of the pendulum period 2 pi sqrt(l/g)",
            ),
            flag(
                "no_overshoot",
                "false",
                "never pass the target; default false",
            ),
            number(
                "max_duration",
                false,
                "s",
                Range::Positive,
                "600.0",
                "s, cap on the search; default 600, or less when the horizon cap demands",
            ),
            flag(
                "between_samples",
                "false",
                "keep every limit for all t, not only at samples; default false",
            ),
            Key {
                name: "model",
                required: false,
                kind: Kind::Choice(&["linear", "nonlinear"]),
                example: "\"linear\"",
                doc: "\"nonlinear\" makes the plan hold on eq. (1); default \"linear\"",
            },
            Key {
                name: "swing_limit",
                required: false,
                kind: Kind::Choice(&["total", "per_axis"]),
                example: "\"total\"",
                doc: "two axes: \"total\" holds sqrt(theta_x^2 + theta_y^2) <= \
                      limits.swing_angle, \"per_axis\" each component; default \"total\" \
                      (one axis: the same)",
            },
            Key {
                name: "path",
                required: false,
                kind: Kind::Choice(&["free", "straight"]),
                example: "\"free\"",
                doc: "two axes: \"straight\" keeps the payload on the line from its start to \
                      the target at every sample (within 1e-6 m); default \"free\" (one \
                      axis: the same)",
            },
        ],
    },
    Table {
        name: "hoist",
        required: false,
        simulation_only: false,
        repeated: true,
        keys: &[
            number(
                "rope_length",
                true,
                "m",
                Range::Positive,
                "1.0",
                "m, the length this hoist move ends at (from the length before it)",
            ),
            number(
                "velocity",
                true,
                "m/s",
                Range::Positive,
                "0.5",
                "m/s, hoist speed limit",
            ),
            number(
                "acceleration",
                true,
                "m/s^2",
                Range::Positive,
                "0.5",
                "m/s^2, hoist acceleration limit",
            ),
            number(
                "start_time",
                false,
                "s",
                Range::NonNegative,
                "0.0",
                "s, >= 0; default: when the previous hoist move ends (0 for the first)",
            ),
        ],
    },
    Table {
        name: "robust",
        required: false,
        simulation_only: false,
        repeated: false,
        keys: &[
            number(
                "rope_length_min",
                true,
                "m",
                Range::Positive,
                "0.96",
                "m, <= crane.rope_length: the shortest true rope length",
            ),
            number(
                "rope_length_max",
                true,
                "m",
                Range::Positive,
                "1.44",
                "m, >= crane.rope_length: the longest true rope length",
            ),
            number(
                "residual_swing",
                true,
                "rad",
                Range::Positive,
                "0.004",
                "rad, <= limits.swing_angle: the largest residual swing amplitude at arrival \
                 for every length in the range",
            ),
        ],
    },
    Table {
        name: "requirement",
        required: false,
        simulation_only: false,
        repeated: false,
        keys: &[number(
            "arrival_time",
            true,
            "s",
            Range::Positive,
            "7.5",
            "s: the move must arrive within this time; plan answers whether it can (exit 1 \
             when not), and by how much every limit would have to loosen",
        )],
    },
    Table {
        name: "controller",
        required: false,
        simulation_only: true,
        repeated: false,
        keys: &[
            number("kp", true, "N/m", Range::Positive, "2613.0", "N/m"),
            number("kd", true, "N s/m", Range::Positive, "289.0", "N s/m"),
        ],
    },
    Table {
        name: "noise",
        required: false,
        simulation_only: true,
        repeated: false,
        keys: &[
            number(
                "swing_angle",
                false,
                "rad",
                Range::NonNegative,
                "0.0005",
                "rad, >= 0: standard deviation of the measured swing angle's error (Gaussian, \
                 every sample); replan only; default 0",
            ),
            number(
                "swing_rate",
                false,
                "rad/s",
                Range::NonNegative,
                "0.0",
                "rad/s, >= 0: the same for the measured swing rate; default 0",
            ),
            number(
                "seed",
                false,
                "a whole number",
                Range::NonNegative,
                "1",
                "a whole number; the same seed gives the same errors; default 0",
            ),
        ],
    },
    Table {
        name: "disturbance",
        required: false,
        simulation_only: true,
        repeated: false,
        keys: &[
            Key {
                name: "kind",
                required: true,
                kind: Kind::Choice(&["impulse", "step", "gust", "wind"]),
                example: "\"impulse\"",
                doc: "\"impulse\" (a pulse on the trolley), \"step\" (a constant force on the \
                      trolley from `time` on), \"gust\" (a pulse on the payload, horizontal, \
                      where wind acts) or \"wind\" (a gust with seeded turbulence)",
            },
            number("time", true, "s", Range::NonNegative, "2.0", "s, >= 0"),
            number(
                "force",
                true,
                "N",
                Range::Any,
                "20.0",
                "N; the wind's mean force",
            ),
            number(
                "duration",
                false,
                "s",
                Range::Positive,
                "0.05",
                "s, impulse, gust and wind only; default 0.05",
            ),
            number(
                "turbulence",
                false,
                "N",
                Range::NonNegative,
                "0.2",
                "N, >= 0, wind only: standard deviation of the force about its mean; default 0",
            ),
            number(
                "correlation_time",
                false,
                "s",
                Range::Positive,
                "1.0",
                "s, wind only: how long the turbulence remembers (first-order, exact); \
                 default 1",
            ),
            number(
                "seed",
                false,
                "a whole number",
                Range::NonNegative,
                "1",
                "a whole number, wind only; the same seed gives the same wind; default 0",
            ),
        ],
    },
];

/// The table `name`.
pub fn table(name: &str) -> Option<&'static Table> {
    SCHEMA.iter().find(|t| t.name == name)
}

/// The key `table.key` (dotted); a repeated table's key also as `table[i].key`.
pub fn key(dotted: &str) -> Option<&'static Key> {
    let (t, k) = dotted.split_once('.')?;
    let t = match t.split_once('[') {
        Some((name, index)) if index.ends_with(']') && table(name)?.repeated => name,
        Some(_) => return None,
        None => t,
    };
    table(t)?.keys.iter().find(|key| key.name == k)
}

impl Range {
    /// Whether `value` lies in the range.
    pub fn contains(self, value: f64) -> bool {
        self.broken_by(value, "").is_none()
    }

    /// The rule `value` breaks, stated in `unit` (`must be > 0 (rad)`), or `None` when it
    /// lies in the range.
    pub fn broken_by(self, value: f64, unit: &str) -> Option<String> {
        let rule = if !value.is_finite() {
            "must be a finite number".to_string()
        } else if value.abs() > MAX_MAGNITUDE {
            format!("must be at most {MAX_MAGNITUDE:e} in magnitude")
        } else {
            match self {
                Range::Any => return None,
                Range::Positive | Range::SwingLimit if value <= 0.0 => "must be > 0".to_string(),
                Range::Positive | Range::SwingLimit if value < MIN_POSITIVE => {
                    format!("must be at least {MIN_POSITIVE:e}")
                }
                Range::NonNegative if value < 0.0 => "must be >= 0".to_string(),
                Range::SwingLimit if value >= std::f64::consts::FRAC_PI_2 => {
                    return Some(
                        "must be < pi/2 rad (the model is a small-angle linearization)".into(),
                    )
                }
                _ => return None,
            }
        };
        Some(format!("{rule} ({unit})"))
    }
}

/// Checks `value` of the number key `dotted` against its range; the error names the key, the
/// value and the rule in the key's unit. Panics on a key that is not a number of the schema
/// (a bug, not bad input).
pub fn check_number(dotted: &str, value: f64) -> Result<(), Error> {
    let Some(Key {
        kind: Kind::Number { unit, range },
        ..
    }) = key(dotted)
    else {
        panic!("{dotted} is not a number key of the schema");
    };
    match range.broken_by(value, unit) {
        None => Ok(()),
        Some(rule) => Err(Error::invalid(dotted, crate::numbers::exact(value), rule)),
    }
}

/// Checks every number of `document` (tables of the file format, as values serialize) against
/// its range: the range rule applied to every key of every table, whatever built the values.
pub fn check_values(document: &toml::Table) -> Result<(), Error> {
    for t in SCHEMA {
        // (the table's name in messages, its values)
        let tables: Vec<(String, &toml::Table)> = match document.get(t.name) {
            Some(toml::Value::Table(values)) => vec![(t.name.to_string(), values)],
            Some(toml::Value::Array(items)) if t.repeated => items
                .iter()
                .enumerate()
                .filter_map(|(i, item)| item.as_table().map(|v| (repeated_name(t.name, i), v)))
                .collect(),
            _ => continue,
        };
        for (name, values) in tables {
            for k in t.keys {
                let number = match values.get(k.name) {
                    Some(toml::Value::Float(v)) => *v,
                    Some(toml::Value::Integer(i)) => *i as f64,
                    _ => continue,
                };
                if let Kind::Number { .. } = k.kind {
                    check_number(&format!("{name}.{}", k.name), number)?;
                }
            }
        }
    }
    Ok(())
}

/// The name of the `index`-th (from 0) table of a repeated table in messages: `hoist[1]`.
pub fn repeated_name(table: &str, index: usize) -> String {
    format!("{table}[{}]", index + 1)
}

/// Serializes `values` (a [`crate::Problem`], a simulation setup) into the tables of the file
/// format and [`check_values`] them.
pub fn check_serialized(values: &impl serde::Serialize) -> Result<(), Error> {
    // The types that call this serialize to tables of numbers, booleans and strings, which
    // TOML always represents (NaN and infinities included).
    let document = toml::Table::try_from(values).expect("the file's types serialize to TOML");
    check_values(&document)
}

/// The annotated format: every table and key with an example value, its unit, rules and
/// default, as `craneplan plan --help` and the README show it.
pub fn reference_toml() -> String {
    let mut out = String::new();
    for t in SCHEMA {
        let mut header = match t.repeated {
            true => format!("[[{}]]", t.name),
            false => format!("[{}]", t.name),
        };
        let note = match (t.required, t.simulation_only, t.repeated) {
            (_, true, _) => "optional; simulate --controller pd or replan only",
            (false, false, true) => "optional; any number, in time order, not overlapping",
            (false, false, false) => "optional",
            (true, false, _) => "",
        };
        if !note.is_empty() {
            header = format!("{header:<25}# {note}");
        }
        out += &header;
        out.push('\n');
        for k in t.keys {
            let alternative = ALTERNATIVE_KEYS
                .iter()
                .any(|&(table, key, _)| table == t.name && key == k.name);
            let wind = t.name == "disturbance" && WIND_KEYS.contains(&k.name);
            let comment = if alternative || wind { "# " } else { "" };
            let line = format!("{comment}{} = {}", k.name, k.example);
            let required = if k.required && !t.required && !t.simulation_only {
                "required in the table; "
            } else {
                ""
            };
            let axes = match AXIS_KEYS.contains(&format!("{}.{}", t.name, k.name).as_str()) {
                true => "; [x, y] on two axes",
                false => "",
            };
            out += &format!("{line:<25}# {required}{}{axes}\n", k.doc);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_found_by_its_dotted_name() {
        for t in SCHEMA {
            for k in t.keys {
                assert_eq!(key(&format!("{}.{}", t.name, k.name)), Some(k));
            }
        }
        assert_eq!(key("crane.rope_lenght"), None);
        assert_eq!(key("crane"), None);
    }

    #[test]
    fn the_range_rule_has_its_edges() {
        assert!(Range::Positive.contains(MIN_POSITIVE));
        assert!(!Range::Positive.contains(MIN_POSITIVE * 0.999));
        assert!(Range::Any.contains(-MAX_MAGNITUDE));
        assert!(!Range::Any.contains(-MAX_MAGNITUDE * 1.001));
        assert!(!Range::Any.contains(f64::NAN));
        assert!(Range::NonNegative.contains(0.0) && !Range::NonNegative.contains(-1e-300));
        assert!(!Range::SwingLimit.contains(std::f64::consts::FRAC_PI_2));
    }

    #[test]
    fn a_number_out_of_range_names_key_value_and_unit() {
        let msg = check_number("crane.rope_length", 1e7)
            .unwrap_err()
            .to_string();
        assert_eq!(
            msg,
            "crane.rope_length = 10000000: must be at most 1e6 in magnitude (m)"
        );
        let msg = check_number("limits.velocity", 1e-7)
            .unwrap_err()
            .to_string();
        assert_eq!(msg, "limits.velocity = 1e-7: must be at least 1e-6 (m/s)");
        let msg = check_number("limits.velocity", -2.0)
            .unwrap_err()
            .to_string();
        assert_eq!(msg, "limits.velocity = -2: must be > 0 (m/s)");
        assert!(check_number("start.position", -3.0).is_ok());
    }
}
