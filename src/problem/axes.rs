//! A move on two axes: the bridge along the runway (`x`) and the trolley across it (`y`),
//! under one rope.
//!
//! Linearized, the two swing planes decouple. With `θ_x`, `θ_y` the rope's angle components
//! in the x-z and y-z planes, the spherical pendulum's small-angle equations are
//!
//! ```text
//! l θ_x'' + g θ_x = −a_x        l θ_y'' + g θ_y = −a_y
//! ```
//!
//! (the products of angles and rates that couple them are of second order), so each axis is
//! today's one-axis crane ([`Problem`]) with its own drive, start, target and limits. What
//! couples them is the problem's: one horizon `N` for both (they arrive together), the swing
//! limit on the norm `√(θ_x² + θ_y²)` the payload feels ([`SwingLimit::Total`]), and a path on
//! the line from start to target ([`PathShape::Straight`]).

use super::{Problem, SwingModel};
use crate::error::Error;
use crate::numbers::approx;
use serde::{Deserialize, Serialize};

/// The most a start's vector may have across a straight path's line, relative to its size:
/// rounding of a vector written along it. What it leaves across the line moves freely; the
/// verification measures the payload's distance from the line at every sample, and a plan
/// that strays beyond [`crate::planner::two_axes::PATH_TOLERANCE`] is not returned.
pub const ALONG_LINE: f64 = 1e-9;

/// How the swing limit `limits.swing_angle` holds on two axes (`planner.swing_limit`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SwingLimit {
    /// `√(θ_x² + θ_y²) ≤ θ_max`: the rope's total angle from the vertical.
    #[default]
    Total,
    /// `|θ_x| ≤ θ_max` and `|θ_y| ≤ θ_max`, each component on its own.
    PerAxis,
}

impl SwingLimit {
    /// `total` or `per_axis`, as in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            SwingLimit::Total => "total",
            SwingLimit::PerAxis => "per_axis",
        }
    }
}

/// The payload's path on two axes (`planner.path`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum PathShape {
    /// Any path.
    #[default]
    Free,
    /// At every sample the payload (linearized: `x + l θ_x`, `y + l θ_y`) lies on the line
    /// from its start to the target, within [`crate::planner::two_axes::PATH_TOLERANCE`]; with
    /// a velocity target, on the line from its start along the commanded velocity (or, to a
    /// stop, along the start's motion). The start moves and swings along that line only
    /// ([`TwoAxisProblem::line_direction`]).
    Straight,
}

impl PathShape {
    /// `free` or `straight`, as in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            PathShape::Free => "free",
            PathShape::Straight => "straight",
        }
    }
}

/// A move on two axes: one [`Problem`] per axis, sharing crane, planner settings and hoist
/// moves, and what couples them.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TwoAxisProblem {
    /// The `x` axis (the bridge) and the `y` axis (the trolley). Each has its start, target
    /// and drive limits; `limits.swing_angle` is the same on both.
    pub axes: [Problem; 2],
    /// How the swing limit holds.
    pub swing_limit: SwingLimit,
    /// The payload's path.
    pub path: PathShape,
}

/// The axes' names in messages and reports.
pub const AXIS_NAMES: [&str; 2] = ["x", "y"];

impl TwoAxisProblem {
    /// The move of `x` and `y`, with the total swing limited and a free path. Not
    /// validated: see [`TwoAxisProblem::validate`].
    pub fn new(x: Problem, y: Problem) -> Self {
        TwoAxisProblem {
            axes: [x, y],
            swing_limit: SwingLimit::Total,
            path: PathShape::Free,
        }
    }

    /// Whether the axes are coupled beyond sharing `N`: planned as one LP.
    pub fn coupled(&self) -> bool {
        self.swing_limit == SwingLimit::Total || self.path == PathShape::Straight
    }

    /// The payload's position `x + l θ` (linearized) of axis `axis` at the start (m).
    pub fn payload_start(&self, axis: usize) -> f64 {
        let p = &self.axes[axis];
        p.start.position + p.crane.rope_length * p.start.swing_angle
    }

    /// The unit direction `ĉ` of a straight path's line, `None` when there is none: from the
    /// payload's start to the target; with a velocity target, the commanded velocity's, or to
    /// a stop, the start's motion's (its velocity, else its swing, swing rate, acceleration).
    pub fn line_direction(&self) -> Option<[f64; 2]> {
        let [x, y] = &self.axes;
        let unit = |d: [f64; 2]| {
            let length = d[0].hypot(d[1]);
            (length > 0.0 && length.is_finite()).then(|| d.map(|d| d / length))
        };
        match (x.target.position, y.target.position) {
            (Some(xf), Some(yf)) => unit([xf - self.payload_start(0), yf - self.payload_start(1)]),
            _ => unit([x.target.end_velocity(), y.target.end_velocity()]).or_else(|| {
                self.start_vectors()
                    .into_iter()
                    .find_map(|(_, _, w)| unit(w))
            }),
        }
    }

    /// The start's vectors `w` of both axes, each with its key and unit: velocity, swing,
    /// swing rate, acceleration.
    fn start_vectors(&self) -> [(&'static str, &'static str, [f64; 2]); 4] {
        let (sx, sy) = (&self.axes[0].start, &self.axes[1].start);
        [
            ("start.velocity", "m/s", [sx.velocity, sy.velocity]),
            ("start.swing_angle", "rad", [sx.swing_angle, sy.swing_angle]),
            ("start.swing_rate", "rad/s", [sx.swing_rate, sy.swing_rate]),
            (
                "start.acceleration",
                "m/s^2",
                [sx.acceleration, sy.acceleration],
            ),
        ]
    }

    /// Each of the start's vectors `w` across a straight path's line `ĉ`: its key, its unit,
    /// `w` and `n̂ · w`.
    fn across_line(&self, c: [f64; 2]) -> [(&'static str, &'static str, [f64; 2], f64); 4] {
        self.start_vectors()
            .map(|(key, unit, w)| (key, unit, w, c[0] * w[1] - c[1] * w[0]))
    }

    /// Checks each axis ([`Problem::validate`], a key of axis `i` named `key[i]` from 1, as a
    /// file writes `[x, y]`), that they share what one crane has, the start's total swing,
    /// and refuses what two axes do not support yet.
    pub fn validate(&self) -> Result<(), Error> {
        for (i, axis) in self.axes.iter().enumerate() {
            axis.validate().map_err(|e| component_error(e, i))?;
        }
        let [x, y] = &self.axes;
        let shared = [
            (x.crane != y.crane, "crane"),
            (x.robust != y.robust, "robust"),
            (x.planner != y.planner, "planner"),
            (x.hoist != y.hoist, "hoist"),
            (
                x.limits.swing_angle != y.limits.swing_angle,
                "limits.swing_angle",
            ),
            (
                x.limits.jerk.is_some() != y.limits.jerk.is_some(),
                "limits.jerk",
            ),
        ];
        if let Some((_, what)) = shared.iter().find(|(differs, _)| *differs) {
            return Err(Error::invalid(
                what,
                "(differs between the axes)",
                "must be the same on both axes: one crane, one rope, one planner (limits.jerk \
                 on both or on neither)",
            ));
        }
        let not_yet = "is not supported on two axes yet (a number per axis, [x, y], makes a \
                       two-axis problem)";
        let unsupported = [
            (
                x.robust.is_some()
                    && self.swing_limit == SwingLimit::Total
                    && self.path == PathShape::Free
                    && x.planner.between_samples,
                "robust",
                "[robust]",
                "with planner.swing_limit = \"total\" on a free path holds the total swing at \
                 the samples only, not yet with planner.between_samples = true (\"per_axis\" or \
                 a straight path hold it between samples too)",
            ),
            (
                x.requirement.is_some() && x.robust.is_some(),
                "requirement",
                "[requirement]",
                "with [robust] is not supported on two axes yet",
            ),
            (
                x.planner.model == SwingModel::Nonlinear,
                "planner.model",
                "\"nonlinear\"",
                not_yet,
            ),
        ];
        if let Some((_, key, value, rule)) = unsupported.iter().find(|(used, ..)| *used) {
            return Err(Error::invalid(key, value, *rule));
        }
        if self.coupled() {
            self.validate_coupled()?;
        }
        Ok(())
    }

    /// The start within the total swing limit, and what one LP of both axes does not hold
    /// yet.
    fn validate_coupled(&self) -> Result<(), Error> {
        let [x, y] = &self.axes;
        let limit = x.limits.swing_angle;
        let starts = [
            (
                "start.swing_angle",
                x.start.swing_angle,
                y.start.swing_angle,
            ),
            (
                "start.swing_angle2",
                x.start.swing_angle2,
                y.start.swing_angle2,
            ),
        ];
        for (key, sx, sy) in starts {
            let total = sx.hypot(sy);
            if self.swing_limit == SwingLimit::Total && total > limit {
                return Err(Error::invalid(
                    key,
                    format!("[{}, {}]", approx(sx), approx(sy)),
                    format!(
                        "has a total swing sqrt(x^2 + y^2) = {} above limits.swing_angle = {} \
                         (rad), which planner.swing_limit = \"total\" holds",
                        approx(total),
                        approx(limit)
                    ),
                ));
            }
        }
        // (refused, the key, its value, what it is not supported with)
        let unsupported = match self.path {
            PathShape::Free => Vec::new(),
            PathShape::Straight => {
                let with = |what: &str| format!("planner.path = \"straight\" and {what}");
                vec![
                    (
                        x.crane.is_double(),
                        "crane.rigging_length",
                        "(set)",
                        with("the double pendulum"),
                    ),
                    (x.hoists(), "hoist", "[[hoist]]", with("hoisting")),
                ]
            }
        };
        if let Some((_, key, value, what)) = unsupported.iter().find(|u| u.0) {
            return Err(Error::invalid(
                key,
                value,
                format!(
                    "is not supported with {what} yet (planner.swing_limit = \"per_axis\" and \
                     planner.path = \"free\" support it)"
                ),
            ));
        }
        if self.path == PathShape::Straight {
            self.validate_line()?;
        }
        Ok(())
    }

    /// A straight path has a line, and the start moves and swings along it: across it, the
    /// line's plan cannot steer (each axis is driven by its share of the line's input).
    fn validate_line(&self) -> Result<(), Error> {
        let Some(c) = self.line_direction() else {
            let rule = match self.axes[0].target.is_velocity() {
                true => {
                    "needs a direction: the target velocity, or a start that moves or \
                         swings, sets the line (both are zero)"
                }
                false => {
                    "needs a move: the payload starts at the target, so there is no line to \
                          keep to"
                }
            };
            return Err(Error::invalid("planner.path", "\"straight\"", rule));
        };
        for (key, unit, w, across) in self.across_line(c) {
            if across.abs() > ALONG_LINE * w[0].hypot(w[1]) {
                return Err(Error::invalid(
                    key,
                    format!("[{}, {}]", approx(w[0]), approx(w[1])),
                    format!(
                        "has {} {unit} across the line of planner.path = \"straight\" \
                         (direction [{}, {}]): a start on a straight path moves and swings along \
                         its line only",
                        approx(across),
                        approx(c[0]),
                        approx(c[1])
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// `error` of axis `axis` with its key named as the file's component, `key[axis + 1]`, when
/// the key is one that takes a number per axis.
pub fn component_error(error: Error, axis: usize) -> Error {
    match error {
        Error::InvalidParameter { key, value, rule }
            if crate::schema::AXIS_KEYS.contains(&key.as_str()) =>
        {
            Error::InvalidParameter {
                key: format!("{key}[{}]", axis + 1),
                value,
                rule,
            }
        }
        other => other,
    }
}
