//! Limits between samples (`planner.between_samples`): check points inside each interval and
//! a margin that covers the stretch between them.
//!
//! Inside an interval the state is `q(t_k + τ) = G(τ) q_k + H(τ) u_k` (eq. 11 with `T`
//! replaced by `τ`), linear in the LP's variables, so a bound at `τ` is one more LP row. With
//! check points every `h = T/M` (the samples included), a bound `c` at every check point and
//! `|f''| ≤ F` everywhere, `|f| ≤ c + F h²/8` everywhere (Taylor about the peak, from the
//! nearer check point, at most `h/2` away). So:
//!
//! * swing: `θ'' = −w² θ − a/l`. With `c = θ_max − (w² θ_max + a_max/l) h²/8` at the check
//!   points, a peak `M` obeys `M ≤ c + (w² M + a_max/l) h²/8`, i.e.
//!   `(M − θ_max)(1 − w²h²/8) ≤ 0`, and `M ≤ θ_max` because `w h ≤ wT ≤ π/2`;
//! * velocity (jerk model only; elsewhere `v` is linear between samples): `|v''| = |j| ≤ j_max`,
//!   `c = v_max − j_max h²/8`.
//!
//! * both swings of the double pendulum: each angle's `θ_b''` is its rate row of the model,
//!   `θ_b'' = Σ_c A_bc θ_c + B_b a`, so `|θ_b''| ≤ (Σ_c |A_bc|) Θ + |B_b| a_max` with `Θ` the
//!   larger peak; with `c` from that bound at `θ_max` for every block, a peak `M` obeys
//!   `(M − θ_max)(1 − (Σ_c |A_bc|) h²/8) ≤ 0`, and the check points are dense enough that
//!   `(Σ_c |A_bc|) h²/8 ≤ 1/2`;
//! * swing with hoisting (`[[hoist]]`): `θ'' = −(g θ + a + 2 l' ω)/l`, so with `l ≥ l_min`,
//!   `|l'| ≤ r` and `|ω|` bounded by `Ω_s` at the samples (the a-priori bound of the swing
//!   rows, `formulation::rate_bounds`, over every stage map) and so by `Ω_s + F T/2`
//!   between them, `F ≤ (g Θ + a_max + 2 r Ω_s)/(l_min − r T)` with `Θ` the peak. The same
//!   argument as above with `c = θ_max − F(θ_max) h²/8` gives `(M − θ_max)(1 − g h²/(8 (l_min
//!   − r T))) ≤ 0`, so `M ≤ θ_max` when `g T² < 8 (l_min − r T)`, which validation demands.
//!   The check points of an interval where the rope moves are that interval's own maps to
//!   `t_k + τ_i` ([`crate::crane::hoisting::maps_into`]).
//!
//! The acceleration is held or linear between samples, so C3 and C4 at the samples already
//! hold everywhere. `M` is the least number of sub-intervals for which each margin is at most
//! `MARGIN_FRACTION` (1e-4) of its limit, but at most `MAX_SUBINTERVALS` (64) (with a larger margin)
//! unless the margin would then exceed `MAX_MARGIN_FRACTION` (0.1); the cost in arrival time is
//! what that margin costs.

use super::formulation::{add_box, origin_state, rate_bounds, relaxation, start_state, HorizonLp};
use crate::crane::discretize::AffineStep;
use crate::crane::discretize::{zero_order_hold, DiscreteModel};
use crate::crane::hoisting::{maps_into, StageMaps};
use crate::crane::model::{ContinuousModel, ModelKind};
use crate::problem::Limit;
use crate::problem::{Problem, RopeProfile};
use nalgebra::{DMatrix, DVector};
use std::sync::OnceLock;

/// Largest margin, as a fraction of its limit, that the check points leave when at most
/// [`MAX_SUBINTERVALS`] per interval suffice.
pub(crate) const MARGIN_FRACTION: f64 = 1e-4;
/// Most sub-intervals per sample interval, unless the margin would exceed
/// [`MAX_MARGIN_FRACTION`]: a coarse sample period with a jerk limit far above the
/// acceleration limit would otherwise ask for hundreds per interval (a million rows).
pub(crate) const MAX_SUBINTERVALS: usize = 64;
/// The margin the check points may leave at most, as a fraction of its limit.
pub(crate) const MAX_MARGIN_FRACTION: f64 = 0.1;

/// The check points of one interval and the bounds that hold there.
#[derive(Debug, Clone, PartialEq)]
pub struct Intersample {
    /// Sub-intervals `M` per sample interval (the check points are `i T / M`, `0 < i < M`).
    pub subintervals: usize,
    /// The interior check points `τ_i = i T / M`, `i = 1 … M−1`, as ZOH models of length `τ_i`.
    pub points: Vec<DiscreteModel>,
    /// With hoisting, the check points of each interval while the rope moves (its own maps
    /// to `t_k + τ_i`), made when an LP first needs them; `points` serve every later interval.
    pub(crate) staged: Option<StagedChecks>,
    /// Bound on `|θ|` at every check point (rad).
    pub swing_bound: f64,
    /// Bound on `|v|` at every check point (m/s).
    pub velocity_bound: f64,
}

impl Intersample {
    /// The check points and bounds for `problem` on its `continuous` model.
    pub fn new(problem: &Problem, continuous: &ContinuousModel) -> Self {
        let lim = &problem.limits;
        let layout = continuous.layout;
        let swing_curvature = match layout.blocks {
            1 => {
                let w2 = problem.crane.gravity / problem.crane.rope_length;
                w2 * lim.swing_angle + lim.acceleration / problem.crane.rope_length
            }
            // The double pendulum: each angle's θ'' is a row of the model (module docs).
            _ => (0..layout.blocks)
                .map(|b| {
                    let row = layout.rate(b);
                    let drive = match layout.acceleration() {
                        Some(acc) => continuous.a[(row, acc)],
                        None => continuous.b[row],
                    };
                    angle_coupling(continuous, b) * lim.swing_angle + drive.abs() * lim.acceleration
                })
                .fold(0.0, f64::max),
        };
        let coupling = (0..layout.blocks)
            .map(|b| angle_coupling(continuous, b))
            .fold(0.0, f64::max);
        let mut checks = Self::with_curvature(problem, continuous, swing_curvature);
        // The argument needs (Σ_c |A_bc|) h²/8 < 1: at most 1/2 here (on the single pendulum
        // `w h ≤ π/2` already gives 0.31).
        let widest = (4.0 / coupling).sqrt();
        let h = problem.planner.sample_period / checks.subintervals as f64;
        if h > widest {
            let m = (problem.planner.sample_period / widest).ceil() as usize;
            checks = Self::with_subintervals(problem, continuous, swing_curvature, m);
        }
        checks
    }

    /// The check points and bounds on the hoisting rope of `maps` (module docs): `points` on
    /// the final rope, `staged` for every interval while it moves.
    pub fn hoisting(problem: &Problem, maps: &StageMaps) -> Self {
        let mut checks = Self::hoisting_margins(problem, maps);
        checks.staged = Some(StagedChecks {
            kind: problem.model_kind(),
            gravity: problem.crane.gravity,
            sample_period: problem.planner.sample_period,
            profile: problem.rope_profile(),
            offsets: checks.points.iter().map(|p| p.sample_period).collect(),
            intervals: vec![OnceLock::new(); maps.stages.len()],
        });
        checks
    }

    /// [`Intersample::hoisting`]'s subintervals and bounds, with `points` on the final rope
    /// only (a caller with its own check points, the nonlinear refinement, needs no more).
    pub fn hoisting_margins(problem: &Problem, maps: &StageMaps) -> Self {
        let lim = &problem.limits;
        let profile = problem.rope_profile();
        let (g, t) = (problem.crane.gravity, problem.planner.sample_period);
        let (rate, _) = profile.fastest();
        let layout = maps.after.layout;
        // Every horizon searched starts within this of the target.
        let dx = t * lim.velocity
            + t * t * lim.acceleration / 2.0
            + t * t * t * lim.jerk.unwrap_or(0.0) / 6.0;
        let x_bound = (problem.start.position - problem.reference_position()).abs()
            + problem.max_samples() as f64 * dx;
        let sample_rate = (0..=maps.stages.len())
            .flat_map(|k| rate_bounds(problem, layout, maps.g(k), maps.h(k), None, x_bound))
            .fold(0.0, f64::max);
        let curvature = (g * lim.swing_angle + lim.acceleration + 2.0 * rate * sample_rate)
            / (profile.shortest() - rate * t);
        let continuous = ContinuousModel::crane(problem.model_kind(), profile.final_length(), g);
        Self::with_curvature(problem, &continuous, curvature)
    }

    /// The interior check points of interval `k`.
    pub fn points_of(&self, k: usize) -> &[DiscreteModel] {
        match &self.staged {
            Some(staged) if k < staged.intervals.len() => staged.intervals[k].get_or_init(|| {
                maps_into(
                    (staged.kind, staged.gravity, staged.sample_period),
                    &staged.profile,
                    k,
                    &staged.offsets,
                )
            }),
            _ => &self.points,
        }
    }

    /// The check points and bounds for a bound `swing_curvature` on `|θ''|` at the swing
    /// limit (module docs), on `continuous` for the points.
    fn with_curvature(
        problem: &Problem,
        continuous: &ContinuousModel,
        swing_curvature: f64,
    ) -> Self {
        let t = problem.planner.sample_period;
        let lim = &problem.limits;
        let mut h_max = (8.0 * MARGIN_FRACTION * lim.swing_angle / swing_curvature).sqrt();
        let jerk = match continuous.kind() {
            ModelKind::Jerk => lim.jerk.unwrap_or(0.0),
            ModelKind::Acceleration => 0.0,
        };
        if jerk > 0.0 {
            h_max = h_max.min((8.0 * MARGIN_FRACTION * lim.velocity / jerk).sqrt());
        }
        // As many check points as the margin fraction needs, but at most MAX_SUBINTERVALS
        // unless the margin would then exceed MAX_MARGIN_FRACTION (it grows with 1/M²).
        let needed = (t / h_max).ceil().max(1.0);
        let widest = (needed * (MARGIN_FRACTION / MAX_MARGIN_FRACTION).sqrt()).ceil();
        let m = needed.min(widest.max(MAX_SUBINTERVALS as f64)) as usize;
        Self::with_subintervals(problem, continuous, swing_curvature, m)
    }

    /// The check points `i T / m` and the bounds they leave for the curvature bound
    /// `swing_curvature` (module docs).
    fn with_subintervals(
        problem: &Problem,
        continuous: &ContinuousModel,
        swing_curvature: f64,
        m: usize,
    ) -> Self {
        let t = problem.planner.sample_period;
        let lim = &problem.limits;
        let jerk = match continuous.kind() {
            ModelKind::Jerk => lim.jerk.unwrap_or(0.0),
            ModelKind::Acceleration => 0.0,
        };
        let h = t / m as f64;
        Intersample {
            subintervals: m,
            points: (1..m)
                .map(|i| zero_order_hold(continuous, i as f64 * h))
                .collect(),
            staged: None,
            swing_bound: lim.swing_angle - swing_curvature * h * h / 8.0,
            velocity_bound: lim.velocity - jerk * h * h / 8.0,
        }
    }
}

/// `Σ_c |A_{ω_b θ_c}|`: how strongly the angles drive block `b`'s `θ''` in `continuous`.
fn angle_coupling(continuous: &ContinuousModel, b: usize) -> f64 {
    let layout = continuous.layout;
    (0..layout.blocks)
        .map(|c| continuous.a[(layout.rate(b), layout.swing(c))].abs())
        .sum()
}

/// The check points of the intervals where a hoisting rope moves, each interval's made once,
/// when the first LP that reaches it is built: their memory grows with the largest LP built,
/// which the plan's size limit bounds, not with the hoist's length.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StagedChecks {
    kind: ModelKind,
    gravity: f64,
    sample_period: f64,
    profile: RopeProfile,
    /// The check points' offsets `τ_i` into an interval (s).
    offsets: Vec<f64>,
    /// Interval `k`'s maps to `t_k + τ_i`, once made.
    intervals: Vec<OnceLock<Vec<DiscreteModel>>>,
}

impl HorizonLp {
    /// Rows `±c(τ_i) ≤ bound` for every interval and interior check point: the swing, and
    /// the velocity in the jerk model.
    pub(super) fn add_intersample_rows(&mut self, problem: &Problem, checks: &Intersample) {
        for k in 0..self.horizon {
            for point in checks.points_of(k) {
                self.add_check_point(problem, checks, k, &point.g, &point.h, None);
            }
        }
    }

    /// The check-point rows for a time-varying model: `points[k][i]` maps the
    /// state and input of sample `k` to the state at its `i`-th interior check point.
    pub fn add_varying_intersample_rows(
        &mut self,
        problem: &Problem,
        checks: &Intersample,
        points: &[Vec<AffineStep>],
    ) {
        for (k, interval) in points.iter().enumerate().take(self.horizon) {
            for p in interval {
                self.add_check_point(problem, checks, k, &p.g, &p.h, Some(&p.c));
            }
        }
    }

    /// `|e_cᵀ (G q_k + H u_k + c)| ≤ bound` for the bounded components, in the LP's scaled
    /// deviation variables: `q_k = q_o + S ζ_k` (for `k ≥ 1`; `q_0` is the start).
    fn add_check_point(
        &mut self,
        problem: &Problem,
        checks: &Intersample,
        k: usize,
        g: &DMatrix<f64>,
        h: &DVector<f64>,
        offset: Option<&DVector<f64>>,
    ) {
        let layout = self.layout;
        let mut bounded: Vec<(usize, f64, Limit)> = (0..layout.blocks)
            .map(|b| (layout.swing(b), checks.swing_bound, Limit::Swing))
            .collect();
        if problem.model_kind() == ModelKind::Jerk {
            bounded.push((layout.velocity(), checks.velocity_bound, Limit::Velocity));
        }
        let base = if k == 0 {
            start_state(problem)
        } else {
            origin_state(problem)
        };
        let s = self.state_scale.clone();
        for (c, bound, limit) in bounded {
            let constant = (g.row(c) * &base)[0] + offset.map_or(0.0, |o| o[c]);
            let mut terms = Vec::with_capacity(self.state_dim + 1);
            for j in 0..self.state_dim {
                if let Some(col) = self.state_index(k, j) {
                    terms.push((col, g[(c, j)] * s[j] / s[c]));
                }
            }
            terms.push((self.input_index(k), h[c] * self.input_scale / s[c]));
            self.add_two_sided(&terms, constant / s[c], bound / s[c]);
            self.mark(limit, k);
        }
    }

    /// Component `c` of `G q_k + H u_k` as an affine form of the LP's variables: its terms
    /// and its constant (in the component's unit, not scaled).
    pub fn state_at(
        &self,
        problem: &Problem,
        k: usize,
        g: &DMatrix<f64>,
        h: &DVector<f64>,
        c: usize,
    ) -> (Vec<(usize, f64)>, f64) {
        let base = if k == 0 {
            start_state(problem)
        } else {
            origin_state(problem)
        };
        let s = &self.state_scale;
        let mut terms = Vec::with_capacity(self.state_dim + 1);
        for j in 0..self.state_dim {
            if let Some(col) = self.state_index(k, j) {
                terms.push((col, g[(c, j)] * s[j]));
            }
        }
        terms.push((self.input_index(k), h[c] * self.input_scale));
        (terms, (g.row(c) * &base)[0])
    }

    /// `|Σ terms + constant| ≤ bound`, as two rows relaxed by `t · bound`.
    fn add_two_sided(&mut self, terms: &[(usize, f64)], constant: f64, bound: f64) {
        if let [(col, coef)] = terms {
            if constant == 0.0 && *coef == 1.0 {
                return add_box(&mut self.lp, *col, bound);
            }
        }
        for sign in [1.0, -1.0] {
            let row = self.lp.inequalities.push_row(bound - sign * constant);
            for &(col, coef) in terms {
                self.lp.inequalities.add(row, col, sign * coef);
            }
            self.lp.relaxation_weights.push(relaxation(bound));
        }
    }
}
