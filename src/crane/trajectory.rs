//! A planned motion sampled at `t_k = k T`, `k = 0 … N`.

use crate::crane::closed_form::CraneState;
use serde::Serialize;

/// States and inputs over the sample instants. All columns have `N + 1` entries. The model's
/// input (`a` in the acceleration model, `jerk` in the jerk model) at index `k` is held on
/// `[t_k, t_{k+1})`; its last entry is 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// Time (s).
    pub t: Vec<f64>,
    /// Trolley position (m).
    pub x: Vec<f64>,
    /// Trolley velocity (m/s).
    pub v: Vec<f64>,
    /// Swing angle (rad).
    pub theta: Vec<f64>,
    /// Swing rate (rad/s).
    pub omega: Vec<f64>,
    /// The payload's swing angle on the double pendulum (rad; `theta` is then the hook's);
    /// absent on the single pendulum.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta2: Option<Vec<f64>>,
    /// The payload's swing rate on the double pendulum (rad/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega2: Option<Vec<f64>>,
    /// Trolley acceleration (m/s²): the held input, or the state of the jerk model.
    pub a: Vec<f64>,
    /// Jerk (m/s³), held input of the jerk model; absent in the acceleration model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jerk: Option<Vec<f64>>,
    /// The rope length (m) with hoisting; absent when the rope keeps its length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rope_length: Option<Vec<f64>>,
    /// The rope's rate of change `l'` (m/s) with hoisting.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rope_rate: Option<Vec<f64>>,
}

impl Trajectory {
    /// An empty trajectory with room for `rows` samples, with a jerk column when `with_jerk`.
    pub fn with_capacity(rows: usize, with_jerk: bool) -> Self {
        Trajectory {
            t: Vec::with_capacity(rows),
            x: Vec::with_capacity(rows),
            v: Vec::with_capacity(rows),
            theta: Vec::with_capacity(rows),
            omega: Vec::with_capacity(rows),
            theta2: None,
            omega2: None,
            a: Vec::with_capacity(rows),
            rope_length: None,
            rope_rate: None,
            jerk: with_jerk.then(|| Vec::with_capacity(rows)),
        }
    }

    /// The same, with the hoisting rope's columns `rope_length` and `rope_rate`.
    pub fn with_rope_columns(mut self) -> Self {
        let rows = self.t.capacity();
        self.rope_length = Some(Vec::with_capacity(rows));
        self.rope_rate = Some(Vec::with_capacity(rows));
        self
    }

    /// Appends the rope's length and rate (with hoisting only).
    pub fn push_rope(&mut self, length: f64, rate: f64) {
        if let (Some(l), Some(r)) = (self.rope_length.as_mut(), self.rope_rate.as_mut()) {
            l.push(length);
            r.push(rate);
        }
    }

    /// The same, with the payload's columns `theta2` and `omega2` of the double pendulum.
    pub fn with_payload_columns(mut self) -> Self {
        let rows = self.t.capacity();
        self.theta2 = Some(Vec::with_capacity(rows));
        self.omega2 = Some(Vec::with_capacity(rows));
        self
    }

    /// Appends the payload's angle and rate to `theta2`, `omega2` (double pendulum only).
    pub fn push_payload(&mut self, theta2: f64, omega2: f64) {
        if let (Some(t), Some(w)) = (self.theta2.as_mut(), self.omega2.as_mut()) {
            t.push(theta2);
            w.push(omega2);
        }
    }

    /// Appends the sample at time `t`: the state `s` and, when there is a jerk column, `jerk`.
    pub fn push(&mut self, t: f64, s: &CraneState, jerk: f64) {
        self.t.push(t);
        self.x.push(s.x);
        self.v.push(s.v);
        self.theta.push(s.theta);
        self.omega.push(s.omega);
        self.a.push(s.a);
        if let Some(j) = self.jerk.as_mut() {
            j.push(jerk);
        }
    }

    /// Number of samples `N` (one less than the number of rows).
    pub fn samples(&self) -> usize {
        self.t.len().saturating_sub(1)
    }

    /// Column names in output order: `t, x, v, theta, omega`, `theta2, omega2` when present,
    /// `a`, and `jerk` when present.
    pub fn column_names(&self) -> Vec<&'static str> {
        let mut names = vec!["t", "x", "v", "theta", "omega"];
        if self.theta2.is_some() {
            names.extend(["theta2", "omega2"]);
        }
        names.push("a");
        if self.jerk.is_some() {
            names.push("jerk");
        }
        if self.rope_length.is_some() {
            names.extend(["rope_length", "rope_rate"]);
        }
        names
    }

    /// Columns in the order of [`Trajectory::column_names`].
    pub fn columns(&self) -> Vec<&[f64]> {
        let mut cols: Vec<&[f64]> = vec![&self.t, &self.x, &self.v, &self.theta, &self.omega];
        if let (Some(theta2), Some(omega2)) = (&self.theta2, &self.omega2) {
            cols.extend([theta2.as_slice(), omega2.as_slice()]);
        }
        cols.push(&self.a);
        if let Some(j) = &self.jerk {
            cols.push(j);
        }
        if let (Some(l), Some(r)) = (&self.rope_length, &self.rope_rate) {
            cols.extend([l.as_slice(), r.as_slice()]);
        }
        cols
    }

    /// Largest `|value|` in a column.
    pub fn max_abs(column: &[f64]) -> f64 {
        column.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}
