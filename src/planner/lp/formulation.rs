//! The sparse feasibility LP for a horizon of `N` samples (paper eq. 33-39, Remark 2).
//!
//! Variables are the inputs `u_0 … u_{N-1}` and the free states `q_1 … q_{N-1}`, interleaved
//! in time (`u_0, q_1, u_1, q_2, …, u_{N-1}`), so the constraint matrix is banded; `q_0` is the
//! start and `q_N` the target at rest (or moving at the target velocity), both constants.
//! Rows:
//!
//! * dynamics, eq. (10): `q_{k+1} − G q_k − H u_k = 0` for `k = 0 … N−1`;
//! * C1, C2 (and C3 on the acceleration state of the jerk model): `|θ_k| ≤ θ_max` for the
//!   angle of every pendulum block (the hook's and the payload's on the double pendulum),
//!   `|v_k| ≤ v_max` (`|a_k| ≤ a_max`) for `k = 1 … N−1`;
//! * the input bound, C3 or C4: `|u_k| ≤ u_max` for `k = 0 … N−1`;
//! * optionally no overshoot: `s x_k ≤ s x_f` with `s` the direction of the move.
//!
//! Each inequality row carries its weight in the margin LP (see [`super`]): the bound itself
//! for the limits, the move length for no overshoot.
//!
//! Which component of `q` is which comes from the model's [`StateLayout`]
//! (`[x, v, θ_1, ω_1, …, θ_M, ω_M, (a)]`), so the same rows serve any number of blocks.
//!
//! Writing the states as variables (instead of substituting eq. 12) keeps the matrix sparse:
//! `O(N)` nonzeros instead of `O(N²)`.
//!
//! The variables are scaled deviations from the origin `q_o` (rest at the target position,
//! `origin_state`), `ζ_{k,i} = (q_{k,i} − q_{o,i}) / s_i` and `ζ_{u,k} = u_k / s_u`, with
//! `s` the natural size of each quantity in this move (`Scales`), and each dynamics row is
//! divided by `s_i`. Since `G q_o = q_o`, the deviations obey the same eq. (10).
//!
//! A velocity target (the joystick) ends at `q_f = q_o + v_f e_v` instead, moving: the last
//! step's rows hold `ζ_N = (q_f − q_o) / s`, a constant in their right-hand side, and the
//! position is free at arrival (it has no row there and no limit anywhere, so it takes what
//! the motion gives). The origin is then at the start's position. Holding `q_f` one more
//! sample with zero input keeps it (the pendulum hangs still under a trolley at constant
//! speed), so feasibility stays monotone in `N` and the search carries over. Every variable is then of order one, which the
//! interior-point method needs on fine sample periods (at `T = 0.005 s` the jerk enters `x`
//! through `T³/6 ≈ 2e-8`) and on moves far smaller than the limits (a 1e-7 m move, whose
//! states are 1e-7 of the limits: a solver tolerance of 1e-8 on the limits' scale would
//! admit plans that miss the target by more than the move).

use super::binding::{Binding, RowLimit};
use super::intersample::Intersample;
use super::{FeasibilityLp, SparseRows, StageLayout};
use crate::crane::discretize::{AffineStep, DiscreteModel};
use crate::crane::hoisting::StageMaps;
use crate::crane::layout::StateLayout;
use crate::crane::model::ModelKind;
use crate::planner::search::bounds::rigid_body_time;
use crate::problem::Limit;
use crate::problem::Problem;
use nalgebra::{DMatrix, DVector};

/// The maps of the dynamics rows.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Dynamics<'a> {
    /// The linear crane's ZOH model at every step (eq. 10).
    Invariant(&'a DiscreteModel),
    /// One affine map per step (`steps.len() ≥ N`), with the sample period of `model`.
    Varying {
        /// Sample period and model kind.
        model: &'a DiscreteModel,
        /// The maps, step by step.
        steps: &'a [AffineStep],
    },
    /// The linear crane on a hoisting rope: one map per sample interval while the rope moves,
    /// the final length's ZOH model after ([`StageMaps`]).
    Staged(&'a StageMaps),
}

impl Dynamics<'_> {
    fn model(&self) -> &DiscreteModel {
        match self {
            Dynamics::Invariant(m) | Dynamics::Varying { model: m, .. } => m,
            Dynamics::Staged(maps) => &maps.after,
        }
    }

    /// `G_k`.
    pub(crate) fn g(&self, k: usize) -> &DMatrix<f64> {
        match self {
            Dynamics::Invariant(m) => &m.g,
            Dynamics::Varying { steps, .. } => &steps[k].g,
            Dynamics::Staged(maps) => maps.g(k),
        }
    }

    /// `H_k`.
    pub(crate) fn h(&self, k: usize) -> &DVector<f64> {
        match self {
            Dynamics::Invariant(m) => &m.h,
            Dynamics::Varying { steps, .. } => &steps[k].h,
            Dynamics::Staged(maps) => maps.h(k),
        }
    }

    /// `q_{k+1} = G_k q_k + H_k u_k` (`+ c_k` for maps that vary), into `next`.
    pub(crate) fn step(&self, k: usize, q: &DVector<f64>, u: f64, next: &mut DVector<f64>) {
        next.gemv(1.0, self.g(k), q, 0.0);
        next.axpy(u, self.h(k), 1.0);
        if let Dynamics::Varying { steps, .. } = self {
            *next += &steps[k].c;
        }
    }

    /// The constant of step `k` in deviation coordinates, `c + G q_f − q_f` (0 for the linear
    /// model, whose target is an equilibrium whatever the rope length does).
    fn deviation_offset(&self, k: usize, target: &DVector<f64>) -> Option<DVector<f64>> {
        match self {
            Dynamics::Invariant(_) | Dynamics::Staged(_) => None,
            Dynamics::Varying { steps, .. } => {
                let st = &steps[k];
                Some(&st.c + &st.g * target - target)
            }
        }
    }
}

/// How far a row no margin relaxes (a trust region's) may be exceeded, in the LP's scaled
/// units, by a plan [`HorizonLp::margin_at`] evaluates: rounding.
pub(crate) const UNRELAXED_ROUNDING: f64 = 1e-12;

/// The LP for one horizon, with the map from variables back to inputs and states.
#[derive(Debug, Clone)]
pub struct HorizonLp {
    /// Horizon `N` (samples).
    pub horizon: usize,
    /// State dimension `n` (`layout.dim()`).
    pub state_dim: usize,
    /// Where each quantity sits in the state.
    pub layout: StateLayout,
    /// The LP itself.
    pub lp: FeasibilityLp,
    /// A priori bound on `|z_i|` for every feasible `z`, implied by the rows (used to turn an
    /// approximate Farkas certificate into a proof, see [`super::certificate`]).
    pub variable_bounds: Vec<f64>,
    /// Scale `s_i` of each state component.
    pub state_scale: Vec<f64>,
    /// Scale `s_u` of the input.
    pub input_scale: f64,
    /// The origin `q_o` of the deviation coordinates ([`origin_state`]).
    origin: DVector<f64>,
    /// The scaled deviation `(q_f − q_o) / s` of the state the move ends in
    /// ([`target_state`]): nonzero only in the velocity, for a velocity target.
    arrival: DVector<f64>,
    /// What each inequality row holds, and at which sample ([`RowLimit`]).
    pub row_limits: Vec<RowLimit>,
}

/// The initial state `q0` of `problem` in its layout ([`crate::crane::state_layout`]); the
/// start's swing is the first block's (the double pendulum's payload starts at rest), and
/// every block's of a robust plan (the rope's angle is measured, whatever its length).
pub fn start_state(problem: &Problem) -> DVector<f64> {
    let layout = crate::crane::state_layout(problem);
    let s = &problem.start;
    let mut q = DVector::zeros(layout.dim());
    q[layout.position()] = s.position;
    q[layout.velocity()] = s.velocity;
    let swinging = match problem.robust {
        Some(_) => layout.blocks,
        None => 1,
    };
    for b in 0..swinging {
        q[layout.swing(b)] = s.swing_angle;
        q[layout.rate(b)] = s.swing_rate;
    }
    if problem.crane.is_double() {
        // The payload's block.
        q[layout.swing(1)] = s.swing_angle2;
        q[layout.rate(1)] = s.swing_rate2;
    }
    if let Some(acc) = layout.acceleration() {
        q[acc] = s.acceleration;
    }
    q
}

/// The origin `q_o` of the LP's deviation coordinates: at rest with no swing at
/// [`Problem::reference_position`] (the target position, or the start's for a velocity
/// target). It is an equilibrium of the linear models, `G q_o = q_o`.
pub(crate) fn origin_state(problem: &Problem) -> DVector<f64> {
    let layout = crate::crane::state_layout(problem);
    let mut q = DVector::zeros(layout.dim());
    q[layout.position()] = problem.reference_position();
    q
}

/// The state `q_f` the move ends in: `q_o` moving at the target velocity `v_f` (0 for a
/// position target), no swing, no acceleration. For a velocity target the position of
/// `q_f` is free at arrival ([`StateLayout::free_at_arrival`]) and its value here, the
/// start's, is never held.
pub fn target_state(problem: &Problem) -> DVector<f64> {
    let layout = crate::crane::state_layout(problem);
    let mut q = origin_state(problem);
    q[layout.velocity()] = problem.target.end_velocity();
    q
}

/// Sides of the polygon that holds a robust model length's residual swing
/// ([`HorizonLp`]'s residual rows): 16 sides keep the circle of radius `ρ` inside and lose at
/// most `1 − cos(π/16) ≈ 1.9 %` of the circle of radius `ρ / cos(π/16)` around them.
pub(crate) const RESIDUAL_SIDES: usize = 16;

/// The nonzeros of a problem's LP as a function of its horizon, known before the LP is built:
/// every sample but the first and the last adds the same rows, so past the first few the
/// count is affine in `N`, `size(N) = size(N₀) + (N − N₀) · (size(N₀ + 1) − size(N₀))`,
/// read off two small builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SizeRule {
    from: usize,
    at_from: usize,
    per_sample: usize,
}

impl SizeRule {
    /// The rule for `problem` on `model`, with `intersample`'s check points when given.
    pub fn of(problem: &Problem, model: &DiscreteModel, intersample: Option<&Intersample>) -> Self {
        let from = model.g.nrows() + 1;
        let size = |horizon| {
            HorizonLp::build_with(problem, Dynamics::Invariant(model), horizon, intersample)
                .lp
                .nonzeros()
        };
        let at_from = size(from);
        SizeRule {
            from,
            at_from,
            per_sample: size(from + 1).saturating_sub(at_from),
        }
    }

    /// The nonzeros at horizon `samples` (exact from `N₀ = n + 1` on, the affine
    /// extrapolation below it).
    pub fn size(&self, samples: usize) -> usize {
        if samples >= self.from {
            self.at_from
                .saturating_add((samples - self.from).saturating_mul(self.per_sample))
        } else {
            self.at_from
                .saturating_sub((self.from - samples).saturating_mul(self.per_sample))
        }
    }
}

impl HorizonLp {
    /// Builds the LP deciding whether `problem` can arrive in `horizon ≥ 1` samples, with the
    /// limits at the samples only.
    pub fn build(problem: &Problem, model: &DiscreteModel, horizon: usize) -> Self {
        Self::build_with(problem, Dynamics::Invariant(model), horizon, None)
    }

    /// [`HorizonLp::build`], with the limits held between samples too when `intersample`
    /// is given (see [`super::intersample`]): the margins at the samples, and for
    /// [`Dynamics::Invariant`] the check-point rows (a varying model adds its own with
    /// [`HorizonLp::add_varying_intersample_rows`]).
    pub fn build_with(
        problem: &Problem,
        dynamics: Dynamics,
        horizon: usize,
        intersample: Option<&Intersample>,
    ) -> Self {
        Self::build_scaled(problem, dynamics, horizon, intersample, None)
    }

    /// The layout of `problem`'s LP on `dynamics`.
    pub fn layout_of(problem: &Problem, dynamics: Dynamics) -> StateLayout {
        StateLayout {
            free_position: problem.target.is_velocity(),
            ..dynamics.model().layout
        }
    }

    /// [`HorizonLp::build_with`] with the variables scaled by `scales` instead of the
    /// problem's own ([`Scales::of`]): the feasible set is the same, the conditioning is
    /// the caller's (two axes share their swing's scales).
    pub(crate) fn build_scaled(
        problem: &Problem,
        dynamics: Dynamics,
        horizon: usize,
        intersample: Option<&Intersample>,
        scales: Option<Scales>,
    ) -> Self {
        let model = dynamics.model();
        assert!(horizon >= 1, "a horizon has at least one sample");
        let layout = Self::layout_of(problem, dynamics);
        let n = layout.dim();
        debug_assert_eq!(n, model.g.nrows());
        // Room for the rows of the limits at the samples; check points may add more.
        let limit_rows = horizon * (2 * n + 1);
        let scales = scales.unwrap_or_else(|| Scales::of(problem, layout));
        let mut this = HorizonLp {
            horizon,
            state_dim: n,
            layout,
            lp: FeasibilityLp {
                num_vars: horizon * (n + 1) - n,
                equalities: SparseRows::with_capacity(horizon * n, horizon * n * (n + 2)),
                inequalities: SparseRows::with_capacity(limit_rows, limit_rows),
                relaxation_weights: Vec::with_capacity(limit_rows),
                stages: Some(StageLayout {
                    horizon,
                    state_dim: n,
                    free_at_arrival: layout.free_at_arrival(),
                }),
            },
            variable_bounds: Vec::new(),
            state_scale: scales.state,
            input_scale: scales.input,
            origin: origin_state(problem),
            arrival: DVector::zeros(n),
            row_limits: Vec::with_capacity(limit_rows),
        };
        this.arrival = {
            let q_f = target_state(problem);
            DVector::from_fn(n, |i, _| this.encode_state(i, q_f[i]))
        };
        this.add_dynamics(problem, dynamics);
        this.add_bounds(problem, intersample);
        this.add_residual_rows(problem, dynamics);
        // The check points of a linearization are its caller's: the invariant model's would
        // bound the linear crane's swing, not the linearization's. A hoisting rope's are in
        // `intersample` ([`Intersample::hoisting`]).
        if let (Some(checks), Dynamics::Invariant(_) | Dynamics::Staged(_)) =
            (intersample, &dynamics)
        {
            this.add_intersample_rows(problem, checks);
        }
        this.variable_bounds = this.a_priori_bounds(problem, dynamics);
        debug_assert_eq!(this.row_limits.len(), this.lp.inequalities.len());
        this
    }

    /// Which limits a certificate's inequality multipliers `y_le` blame, at sample period
    /// `period` (s) ([`Binding::of`]).
    pub fn binding(&self, y_le: &[f64], period: f64) -> Option<Binding> {
        Binding::of(&self.row_limits, &self.lp.relaxation_weights, y_le, period)
    }

    /// Marks the inequality rows added since the last mark as holding `limit` (`None`: no
    /// limit) at `sample`.
    pub(super) fn mark(&mut self, limit: impl Into<Option<Limit>>, sample: usize) {
        let limit = limit.into();
        let rows = self.lp.inequalities.len();
        self.row_limits.resize(rows, RowLimit { limit, sample });
    }

    /// Adds `|u_k − center_k| ≤ radius` for every input (not relaxed by the margin).
    pub fn add_trust_region(&mut self, center: &[f64], radius: f64) {
        for (k, &c) in center.iter().enumerate().take(self.horizon) {
            let col = self.input_index(k);
            for sign in [1.0, -1.0] {
                let rhs = (radius + sign * c) / self.input_scale;
                let row = self.lp.inequalities.push_row(rhs);
                self.lp.inequalities.add(row, col, sign);
                self.lp.relaxation_weights.push(0.0);
            }
            self.mark(None, k);
        }
    }

    /// Scaled deviation of the start state, `(q_0 − q_f) / s`.
    pub fn start_deviation(&self, problem: &Problem) -> DVector<f64> {
        let q0 = start_state(problem);
        DVector::from_fn(self.state_dim, |i, _| self.encode_state(i, q0[i]))
    }

    /// Variable index of the input `u_k`, `k < N`.
    pub fn input_index(&self, k: usize) -> usize {
        k * (self.state_dim + 1)
    }

    /// Variable index of state component `i` at sample `k`, for `1 ≤ k ≤ N−1`.
    pub fn state_index(&self, k: usize, i: usize) -> Option<usize> {
        (k >= 1 && k < self.horizon).then(|| (k - 1) * (self.state_dim + 1) + 1 + i)
    }

    /// The sample `k` and state component `i` of variable `col`, when it is a state's
    /// (inverse of [`HorizonLp::state_index`]).
    pub fn state_of_variable(&self, col: usize) -> Option<(usize, usize)> {
        let stride = self.state_dim + 1;
        let within = col % stride;
        (within > 0 && col < self.lp.num_vars).then(|| (col / stride + 1, within - 1))
    }

    /// The input sequence `u_0 … u_{N-1}` read from a solution `z`.
    pub fn inputs(&self, z: &[f64]) -> Vec<f64> {
        (0..self.horizon)
            .map(|k| self.input_scale * z[self.input_index(k)])
            .collect()
    }

    /// The margin `max_r (a_r z − b_r) / w_r` of the inequality rows at the plan `inputs` from
    /// `start` ([`start_state`]): `z` holds the scaled inputs and the states the LP's own maps
    /// give, `q_{k+1} = G_k q_k + H_k u_k`, encoded ([`HorizonLp::encode_state`]), so the
    /// dynamics rows hold to rounding. `+∞` when a row no margin relaxes (`w_r = 0`) is broken
    /// by more than `UNRELAXED_ROUNDING` (1e-12). A plan found without this LP (a replan's warm start)
    /// is one of its plans when this is at most 0, as a solver's is.
    pub fn margin_at(&self, dynamics: Dynamics, start: &DVector<f64>, inputs: &[f64]) -> f64 {
        let mut z = vec![0.0; self.lp.num_vars];
        let (mut q, mut next) = (start.clone(), DVector::zeros(self.state_dim));
        for (k, &u) in inputs.iter().enumerate().take(self.horizon) {
            z[self.input_index(k)] = u / self.input_scale;
            dynamics.step(k, &q, u, &mut next);
            std::mem::swap(&mut q, &mut next);
            for i in 0..self.state_dim {
                if let Some(col) = self.state_index(k + 1, i) {
                    z[col] = self.encode_state(i, q[i]);
                }
            }
        }
        let le = &self.lp.inequalities;
        let mut value: Vec<f64> = le.rhs.iter().map(|b| -b).collect();
        for ((&r, &c), &v) in le.row.iter().zip(&le.col).zip(&le.val) {
            value[r] += v * z[c];
        }
        value
            .iter()
            .zip(&self.lp.relaxation_weights)
            .map(|(&excess, &w)| match w > 0.0 {
                true => excess / w,
                false if excess <= UNRELAXED_ROUNDING => f64::NEG_INFINITY,
                false => f64::INFINITY,
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The variable value `ζ_{k,i}` that encodes state value `q_i` (inverse of the scaling).
    pub fn encode_state(&self, i: usize, q_i: f64) -> f64 {
        (q_i - self.origin[i]) / self.state_scale[i]
    }

    fn add_dynamics(&mut self, problem: &Problem, dynamics: Dynamics) {
        let (n, horizon) = (self.state_dim, self.horizon);
        let s = self.state_scale.clone();
        let deviation0 = dynamics.g(0) * (start_state(problem) - &self.origin);
        for k in 0..horizon {
            let (g, h) = (dynamics.g(k), dynamics.h(k));
            let offset = dynamics.deviation_offset(k, &self.origin);
            for i in 0..n {
                if k + 1 == horizon && self.layout.free_at_arrival().contains(i) {
                    continue;
                }
                let mut rhs = if k == 0 { deviation0[i] / s[i] } else { 0.0 };
                if k + 1 == horizon {
                    // The row on the constant ζ_N: `−G ζ_{N−1} − H u_{N−1} = −ζ_N`.
                    rhs -= self.arrival[i];
                }
                if let Some(d) = &offset {
                    rhs += d[i] / s[i];
                }
                let row = self.lp.equalities.push_row(rhs);
                if let Some(next) = self.state_index(k + 1, i) {
                    self.lp.equalities.add(row, next, 1.0);
                }
                for j in 0..n {
                    if let Some(col) = self.state_index(k, j) {
                        self.lp.equalities.add(row, col, -g[(i, j)] * s[j] / s[i]);
                    }
                }
                let u = self.input_index(k);
                let coef = -h[i] * self.input_scale / s[i];
                self.lp.equalities.add(row, u, coef);
            }
        }
    }

    /// The residual swing of every block free at arrival (a robust model length `l_m`):
    /// its amplitude `√(θ_N² + (l_m/g) ω_N²)` at most `ρ = robust.residual_swing`, held by
    /// the `K =` [`RESIDUAL_SIDES`] rows `cos φ_j θ_N + sin φ_j √(l_m/g) ω_N ≤ ρ`,
    /// `φ_j = 2π j / K`: a polygon around the circle of radius `ρ` in `(θ, √(l/g) ω)`, inside
    /// the circle of radius `ρ / cos(π/K)`. With `q_N = G_{N−1} q_{N−1} + H_{N−1} u_{N−1}`
    /// each row sits on step `N − 1`; each is divided by `ρ` and relaxed by `t ρ` in the
    /// margin LP, like a limit.
    fn add_residual_rows(&mut self, problem: &Problem, dynamics: Dynamics) {
        let Some(robust) = &problem.robust else {
            return;
        };
        if self.layout.free_blocks == 0 {
            return;
        }
        let (n, last) = (self.state_dim, self.horizon - 1);
        let (g, h) = (dynamics.g(last), dynamics.h(last));
        let lengths = problem.model_lengths();
        // Each row divided by ρ, so that it is of order one like the scaled limit rows.
        let rho = robust.residual_swing;
        // At N = 1, q_{N−1} is the start: a constant, in the right-hand side.
        let start = (last == 0).then(|| g * (start_state(problem) - &self.origin));
        let first_free = self.layout.blocks - self.layout.free_blocks;
        for (block, length) in lengths.iter().enumerate().skip(first_free) {
            let (theta, omega) = (self.layout.swing(block), self.layout.rate(block));
            let stretch = (length / problem.crane.gravity).sqrt();
            for j in 0..RESIDUAL_SIDES {
                let phi = std::f64::consts::TAU * j as f64 / RESIDUAL_SIDES as f64;
                let (c, d) = (phi.cos() / rho, phi.sin() * stretch / rho);
                let constant = start.as_ref().map_or(0.0, |q| c * q[theta] + d * q[omega]);
                let row = self.lp.inequalities.push_row(1.0 - constant);
                for col_state in 0..n {
                    let coef = c * g[(theta, col_state)] + d * g[(omega, col_state)];
                    if let (Some(col), true) = (self.state_index(last, col_state), coef != 0.0) {
                        self.lp
                            .inequalities
                            .add(row, col, coef * self.state_scale[col_state]);
                    }
                }
                let coef = c * h[theta] + d * h[omega];
                self.lp
                    .inequalities
                    .add(row, self.input_index(last), coef * self.input_scale);
                self.lp.relaxation_weights.push(relaxation(1.0));
            }
        }
        self.mark(Limit::ResidualSwing, self.horizon);
    }

    fn add_bounds(&mut self, problem: &Problem, intersample: Option<&Intersample>) {
        let limits = &problem.limits;
        let (velocity, swing) = match intersample {
            Some(checks) => (checks.velocity_bound, checks.swing_bound),
            None => (limits.velocity, limits.swing_angle),
        };
        let layout = self.layout;
        let mut bounded = vec![(layout.velocity(), velocity, Limit::Velocity)];
        bounded.extend((0..layout.blocks).map(|b| (layout.swing(b), swing, Limit::Swing)));
        bounded.extend(
            layout
                .acceleration()
                .map(|acc| (acc, limits.acceleration, Limit::Acceleration)),
        );
        for k in 1..self.horizon {
            for &(i, bound, limit) in &bounded {
                let col = self.state_index(k, i).expect("k in 1..N");
                add_box(&mut self.lp, col, bound / self.state_scale[i]);
                self.mark(limit, k);
            }
            if problem.planner.no_overshoot {
                // s (x_k − x_f) ≤ 0, in deviation variables.
                let col = self.state_index(k, layout.position()).expect("k in 1..N");
                // Relaxed by t times the move length in the margin LP.
                let row = self.lp.inequalities.push_row(0.0);
                self.lp.inequalities.add(row, col, problem.direction());
                self.lp.relaxation_weights.push(1.0);
                self.mark(Limit::Overshoot, k);
            }
        }
        let input = match layout.kind {
            ModelKind::Acceleration => Limit::Acceleration,
            ModelKind::Jerk => Limit::Jerk,
        };
        for k in 0..self.horizon {
            let col = self.input_index(k);
            let bound = problem.input_limit() / self.input_scale;
            add_box(&mut self.lp, col, bound);
            self.mark(input, k);
        }
    }

    /// Bounds on every variable that any feasible point obeys:
    /// `|u| ≤ u_max`, `|v| ≤ v_max`, `|θ_b| ≤ θ_max`, `|a| ≤ a_max` directly;
    /// `|x_k − x_f| ≤ |x_0 − x_f| + k (T v_max + T² a_max/2 + T³ j_max/6)` from the position
    /// row of eq. (10); and the rates from the swing rows of step `k`, which give
    /// `W ω_k = θ_{k+1} − G_θθ θ_k − G_θx x_k − G_θv v_k − G_θa a_k − H_θ u_k − d_θ` with
    /// `W = G_θω` (the blocks' angle rows and rate columns, `d` the step's constant in
    /// deviation coordinates), so
    /// `|ω_{k,b}| ≤ Σ_c |W⁻¹|_bc r_c` with `r_c` the bound of the right-hand side's row `c`
    /// from the bounds above. For one block `W = G_θω ≈ sin(wT)/w > 0`, because `T` is under
    /// half a period; a `W` that cannot be inverted leaves the rates unbounded (infinite).
    fn a_priori_bounds(&self, problem: &Problem, dynamics: Dynamics) -> Vec<f64> {
        let l = &problem.limits;
        let layout = self.layout;
        let t = dynamics.model().sample_period;
        let u_max = problem.input_limit();
        let j_max = l.jerk.unwrap_or(0.0);
        let dx = t * l.velocity + t * t * l.acceleration / 2.0 + t * t * t * j_max / 6.0;
        let x_offset = (problem.start.position - problem.reference_position()).abs();
        let x_bound = |k: usize| x_offset + k as f64 * dx;
        let blocks = layout.blocks;
        let omega_max = |k: usize| -> Vec<f64> {
            let offset = dynamics.deviation_offset(k, &self.origin);
            let (g, h) = (dynamics.g(k), dynamics.h(k));
            rate_bounds(problem, layout, g, h, offset.as_ref(), x_bound(k))
        };
        // The invariant model's rows, and so its rate bounds, are the same at every step
        // when the angles do not see the position (whose bound grows with k).
        let invariant = match dynamics {
            Dynamics::Invariant(m) => (0..blocks)
                .all(|r| m.g[(layout.swing(r), layout.position())] == 0.0)
                .then(|| omega_max(1)),
            _ => None,
        };
        let mut bounds = vec![u_max / self.input_scale; self.lp.num_vars];
        let mut per_state = vec![0.0; self.state_dim];
        per_state[layout.velocity()] = l.velocity;
        for b in 0..blocks {
            per_state[layout.swing(b)] = l.swing_angle;
        }
        if let Some(acc) = layout.acceleration() {
            per_state[acc] = l.acceleration;
        }
        for k in 1..self.horizon {
            per_state[layout.position()] = x_bound(k);
            let omegas: std::borrow::Cow<[f64]> = match &invariant {
                Some(omegas) => omegas.into(),
                None => omega_max(k).into(),
            };
            for (b, &omega) in omegas.iter().enumerate() {
                per_state[layout.rate(b)] = omega;
            }
            for (i, &b) in per_state.iter().enumerate() {
                bounds[self.state_index(k, i).expect("k in 1..N")] = b / self.state_scale[i];
            }
        }
        bounds
    }
}

/// Bounds on the rates `|ω_b|` at the sample a step with maps `g`, `h` (and constant `offset`
/// in deviation coordinates) ends on, for every feasible point, with `x_bound` a bound on the
/// position's deviation at the step's start: the swing rows give `W ω = θ_{k+1} − G_θθ θ_k −
/// G_θx x_k − G_θv v_k − G_θa a_k − H_θ u_k − d_θ` with `W = G_θω`, so `|ω_b| ≤ Σ_c |W⁻¹|_bc
/// r_c` ([`HorizonLp`]'s a-priori bounds); infinite when `W` cannot be inverted.
pub(crate) fn rate_bounds(
    problem: &Problem,
    layout: StateLayout,
    g: &DMatrix<f64>,
    h: &DVector<f64>,
    offset: Option<&DVector<f64>>,
    x_bound: f64,
) -> Vec<f64> {
    let l = &problem.limits;
    let blocks = layout.blocks;
    let u_max = problem.input_limit();
    let w = DMatrix::from_fn(blocks, blocks, |r, c| g[(layout.swing(r), layout.rate(c))]);
    let rhs: Vec<f64> = (0..blocks)
        .map(|r| {
            let row = layout.swing(r);
            let angles: f64 = (0..blocks).map(|c| g[(row, layout.swing(c))].abs()).sum();
            let acc = layout
                .acceleration()
                .map_or(0.0, |acc| g[(row, acc)].abs() * l.acceleration);
            // A position the angles do not see adds nothing, however far it may be.
            let position = match g[(row, layout.position())] {
                0.0 => 0.0,
                gx => gx.abs() * x_bound,
            };
            l.swing_angle * (1.0 + angles)
                + position
                + g[(row, layout.velocity())].abs() * l.velocity
                + acc
                + h[row].abs() * u_max
                + offset.map_or(0.0, |d| d[row].abs())
        })
        .collect();
    match w.try_inverse() {
        Some(inverse) => (0..blocks)
            .map(|b| (0..blocks).map(|c| inverse[(b, c)].abs() * rhs[c]).sum())
            .collect(),
        None => vec![f64::INFINITY; blocks],
    }
}

/// The natural size of each quantity in a move, which the LP's variables are measured in.
///
/// With `L = |x_f − x_0|`, the rigid-body time `t_rb` of the move at `v_max` and `a_max`
/// ([`rigid_body_time`], moving starts included) and `τ = max(t_rb, n T)` (an `n`-state
/// model needs `n` samples), the move's own sizes are
///
/// ```text
/// a = max(a_max (t_rb/τ)², |a_0|, g |θ_0| + l w |ω_0|),   v = max(v_e t_e/τ_e, |v_0|),
/// θ = max(a / (g + l/τ²), |θ_0|, |ω_0|/w),   ω = max(θ max(w, 1/τ), |ω_0|),
/// x = max(L, v τ / K),   u = a (acceleration model) or a / (n T) (jerk model),
/// ```
///
/// where the velocity is the rigid profile's peak `v_e = min(v_max, √(a_e L))` at the
/// acceleration `a_e = min(a_max, g θ_max)` the payload can keep up (its acceleration is
/// `−g θ`), with `t_e`, `τ_e` the times at `a_e`. A move that takes more than `n` samples
/// has `τ = t_rb` and sizes at its limits (`v_e` for the velocity); a move far shorter than
/// `n T` has sizes proportional to `L`. The swing limit does not shrink the accelerations:
/// held only at the samples, it lets a plan use accelerations far beyond `g θ_max` within
/// one sample.
/// Each scale is `K = `[`SCALE_SPAN`] times its size, but never above its limit (`θ_max w`
/// for `ω`) and never below [`SCALE_FLOOR`] of it; the position's is the move's length.
/// For a velocity target (the change `Δv = v_f − v_0`) `t_rb = |Δv| / a_max`, `a = a_max
/// t_rb / τ`, `v = max(|v_f|, |v_0|)` and `L = v τ + a τ² / 2`, the distance on the way. On the paper's cases every scale is the
/// limit. Every pendulum block gets the same `θ` and `ω` scales, with `w` the fastest mode
/// ([`Problem::swing_frequency`]). The scaling changes the LP's conditioning, not its
/// feasible set.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Scales {
    /// `s_i` of each state component.
    pub state: Vec<f64>,
    /// `s_u` of the input.
    pub input: f64,
}

/// How far above its estimated size a quantity's scale is set ([`Scales`]).
pub(crate) const SCALE_SPAN: f64 = 10.0;
/// The least scale, relative to the quantity's limit ([`Scales`]).
pub(crate) const SCALE_FLOOR: f64 = 1e-12;
/// The least position scale, relative to `max(|x_0|, |x_f|)`: where rounding lies. The
/// position is always scaled by the move itself, so that a plan that gets the move wrong
/// misses by the whole move in the LP's units.
pub(crate) const POSITION_FLOOR: f64 = 1e-12;

impl Scales {
    /// The scales of `problem` for a model with the states of `layout`.
    pub fn of(problem: &Problem, layout: StateLayout) -> Self {
        let n = layout.dim();
        let lim = &problem.limits;
        let s = &problem.start;
        let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
        let w = problem.swing_frequency();
        let t = problem.planner.sample_period;
        let shortest = n as f64 * t;
        let (a_move, v_move, tau, length) = match problem.target.position {
            Some(x_f) => {
                let d = x_f - s.position;
                let length = d.abs();
                let t_rb = rigid_body_time(d, s.velocity, lim.velocity, lim.acceleration);
                let tau = t_rb.max(shortest);
                let ratio = t_rb / tau;
                let a_e = lim.acceleration.min(g * lim.swing_angle);
                let t_e = rigid_body_time(d, s.velocity, lim.velocity, a_e);
                let v_peak = lim.velocity.min((a_e * length).sqrt());
                let v = v_peak * t_e / t_e.max(shortest);
                (lim.acceleration * ratio * ratio, v, tau, length)
            }
            None => {
                // A velocity change `Δv` at `a_max` takes `|Δv| / a_max`; the position
                // travels `v τ + a τ² / 2` on the way.
                let v_f = problem.target.end_velocity();
                let t_rb = (v_f - s.velocity).abs() / lim.acceleration;
                let tau = t_rb.max(shortest);
                let a = lim.acceleration * t_rb / tau;
                let v = v_f.abs();
                (
                    a,
                    v,
                    tau,
                    v.max(s.velocity.abs()) * tau + a * tau * tau / 2.0,
                )
            }
        };
        let a = a_move
            .max(s.acceleration.abs())
            .max(g * s.swing_angle.abs() + l * w * s.swing_rate.abs());
        let v = v_move.max(s.velocity.abs());
        let theta = (a / (g + l / (tau * tau)))
            .max(s.swing_angle.abs())
            .max(s.swing_angle2.abs())
            .max(s.swing_rate.abs() / w);
        let omega = (theta * w.max(1.0 / tau)).max(s.swing_rate.abs());
        let x = length.max(v * tau / SCALE_SPAN);
        let u = match problem.model_kind() {
            ModelKind::Acceleration => a,
            ModelKind::Jerk => a / (n as f64 * t),
        };
        let scaled = |size: f64, limit: f64| {
            let scale = (SCALE_SPAN * size).min(limit);
            if scale.is_finite() {
                scale.max(SCALE_FLOOR * limit)
            } else {
                limit
            }
        };
        let positions = s.position.abs().max(problem.reference_position().abs());
        let mut state = vec![0.0; n];
        state[layout.position()] = x.max(POSITION_FLOOR * positions).max(f64::MIN_POSITIVE);
        state[layout.velocity()] = scaled(v, lim.velocity);
        for b in 0..layout.blocks {
            state[layout.swing(b)] = scaled(theta, lim.swing_angle);
            state[layout.rate(b)] = scaled(omega, lim.swing_angle * w);
        }
        if let Some(acc) = layout.acceleration() {
            state[acc] = scaled(a, lim.acceleration);
        }
        Scales {
            state,
            input: scaled(u, problem.input_limit()),
        }
    }
}

/// Adds `z_col ≤ bound` and `−z_col ≤ bound`, each relaxed by `t ·`[`relaxation`]`(bound)`
/// in the margin LP.
pub(super) fn add_box(lp: &mut FeasibilityLp, col: usize, bound: f64) {
    for sign in [1.0, -1.0] {
        let row = lp.inequalities.push_row(bound);
        lp.inequalities.add(row, col, sign);
        lp.relaxation_weights.push(relaxation(bound));
    }
}

/// The largest weight of a row in the margin LP: a limit row's weight is its scaled bound,
/// but at most this (see the module docs of [`crate::planner::lp`]).
pub(crate) const MAX_WEIGHT: f64 = 1e3;

/// The weight of a limit row with scaled bound `b`: `b` itself (so that `t` relaxes every
/// limit by the same fraction), but at most [`MAX_WEIGHT`]. Any weights `w ≥ 0` leave the
/// LP feasible iff `t* ≤ 0`, with the same certificates; a bound far above the move's own
/// size (`b` in the millions: a limit a million times the motion it bounds) would otherwise
/// put `t*` at `−1 + 1e-7` and make `b + w t` cancel seven digits. On every move whose scales
/// are its limits `b = 1` and nothing changes.
pub(super) fn relaxation(bound: f64) -> f64 {
    bound.min(MAX_WEIGHT)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::model::ContinuousModel;
    use crate::problem::{Crane, Limits};

    fn problem(jerk: Option<f64>) -> Problem {
        let mut p = Problem::new(Crane::new(1.2, 9.8), 1.0, Limits::new(0.1, 2.0, 1.0), 0.1);
        p.limits.jerk = jerk;
        p.planner.no_overshoot = true;
        p.planner.max_duration = Some(60.0);
        p
    }

    #[test]
    fn a_simulated_trajectory_satisfies_the_dynamics_rows() {
        // Any input sequence, simulated with eq. (10) and ending exactly at the target
        // by construction of the right-hand side, must satisfy the equality rows.
        for jerk in [None, Some(2.0)] {
            let p = problem(jerk);
            let kind = p.model_kind();
            let model = zero_order_hold(
                &ContinuousModel::crane(kind, p.crane.rope_length, p.crane.gravity),
                p.planner.sample_period,
            );
            let horizon = 7;
            let inputs: Vec<f64> = (0..horizon).map(|k| (k as f64 * 0.7).sin()).collect();
            let mut q = start_state(&p);
            let lp = HorizonLp::build(&p, &model, horizon);
            let mut z = vec![0.0; lp.lp.num_vars];
            for (k, &u) in inputs.iter().enumerate() {
                z[lp.input_index(k)] = u / lp.input_scale;
                q = model.step(&q, u);
                for i in 0..lp.state_dim {
                    if let Some(col) = lp.state_index(k + 1, i) {
                        z[col] = lp.encode_state(i, q[i]);
                    }
                }
            }
            for (got, want) in lp.inputs(&z).iter().zip(&inputs) {
                assert!((got - want).abs() < 1e-15);
            }
            // The last step lands at q, not at the target: the violation of the scaled rows
            // is exactly the largest scaled miss |q_i - q_f,i| / s_i.
            let miss = (0..lp.state_dim)
                .map(|i| lp.encode_state(i, q[i]).abs())
                .fold(0.0, f64::max);
            let violation = lp.lp.equalities.max_violation(&z, true);
            assert!((violation - miss).abs() < 1e-12, "{violation} vs {miss}");
            assert_eq!(lp.lp.equalities.len(), horizon * lp.state_dim);
        }
    }

    #[test]
    fn the_margin_at_a_plan_is_its_tightest_limit_s_relative_excess() {
        // a <= 1 m/s^2 and 1.1 m/s^2 held for one sample: every other limit keeps far inside
        // (0.11 m/s of 2, 0.01 rad of 0.1, 5 cm of the 1 m move), so the margin is the input's
        // (1.1 - 1) / 1. With no input at all every row is a full limit inside: -1.
        let p = problem(None);
        let model = zero_order_hold(
            &ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity),
            p.planner.sample_period,
        );
        let lp = HorizonLp::build(&p, &model, 7);
        let start = start_state(&p);
        let margin = |inputs: &[f64]| lp.margin_at(Dynamics::Invariant(&model), &start, inputs);
        let pulse = margin(&[0.0, 0.0, 1.1, 0.0, 0.0, 0.0, 0.0]);
        assert!((pulse - 0.1).abs() < 1e-12, "{pulse}");
        let still = margin(&[0.0; 7]);
        assert!((still + 1.0).abs() < 1e-12, "{still}");
        // A trust region (a row no margin relaxes) broken: no margin makes the plan the LP's.
        let mut region = lp.clone();
        region.add_trust_region(&[0.0; 7], 0.5);
        let broken = region.margin_at(
            Dynamics::Invariant(&model),
            &start,
            &[0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 0.0],
        );
        assert_eq!(broken, f64::INFINITY);
    }

    #[test]
    fn rows_count_every_bound() {
        let p = problem(Some(2.0));
        let model = zero_order_hold(&ContinuousModel::crane(ModelKind::Jerk, 1.2, 9.8), 0.1);
        let lp = HorizonLp::build(&p, &model, 5);
        // 4 free samples × (3 boxes × 2 + 1 no-overshoot) + 5 inputs × 2.
        assert_eq!(lp.lp.inequalities.len(), 4 * 7 + 10);
        assert_eq!(lp.lp.num_vars, 5 * 6 - 5);
    }

    #[test]
    fn the_size_rule_is_the_size_of_every_lp_it_predicts() {
        use crate::planner::lp::intersample::Intersample;
        for (jerk, between, moving) in [
            (None, false, false),
            (Some(2.0), false, true),
            (None, true, true),
            (Some(2.0), true, false),
        ] {
            let mut p = problem(jerk);
            p.planner.between_samples = between;
            if moving {
                p.start.velocity = 0.3;
                p.start.swing_angle = -0.02;
            }
            let continuous = ContinuousModel::crane(p.model_kind(), 1.2, 9.8);
            let model = zero_order_hold(&continuous, 0.1);
            let checks = between.then(|| Intersample::new(&p, &continuous));
            let rule = SizeRule::of(&p, &model, checks.as_ref());
            for horizon in (model.g.nrows() + 1..40).chain([97, 400]) {
                let lp = HorizonLp::build_with(
                    &p,
                    Dynamics::Invariant(&model),
                    horizon,
                    checks.as_ref(),
                );
                assert_eq!(rule.size(horizon), lp.lp.nonzeros(), "N = {horizon}");
            }
        }
    }

    #[test]
    fn a_varying_model_equal_to_the_invariant_one_gives_the_same_lp_between_samples() {
        // Each step and check point of the varying model is the invariant one (constant 0):
        // the LP must be the invariant LP row for row, the check points not counted twice.
        use crate::crane::discretize::AffineStep;
        use crate::planner::lp::intersample::Intersample;
        let mut p = problem(Some(2.0));
        p.planner.between_samples = true;
        let continuous = ContinuousModel::crane(ModelKind::Jerk, 1.2, 9.8);
        let model = zero_order_hold(&continuous, 0.1);
        let checks = Intersample::new(&p, &continuous);
        assert!(checks.points.len() >= 2);
        let horizon = 6;
        let affine = |m: &DiscreteModel| AffineStep {
            g: m.g.clone(),
            h: m.h.clone(),
            c: DVector::zeros(m.g.nrows()),
        };
        let steps = vec![affine(&model); horizon];
        let points = vec![checks.points.iter().map(affine).collect::<Vec<_>>(); horizon];
        let invariant =
            HorizonLp::build_with(&p, Dynamics::Invariant(&model), horizon, Some(&checks));
        let varying = Dynamics::Varying {
            model: &model,
            steps: &steps,
        };
        let mut lp = HorizonLp::build_with(&p, varying, horizon, Some(&checks));
        lp.add_varying_intersample_rows(&p, &checks, &points);
        assert_eq!(lp.lp.inequalities.len(), invariant.lp.inequalities.len());
        assert_eq!(lp.lp, invariant.lp);
    }
}

#[cfg(test)]
mod scale_tests {
    use super::*;
    use crate::problem::paper_simulation;

    #[test]
    fn the_paper_case_is_scaled_by_its_limits() {
        let p = paper_simulation();
        let s = Scales::of(&p, StateLayout::single(ModelKind::Acceleration));
        let w = p.swing_frequency();
        assert_eq!(s.state, vec![10.0, 2.0, 0.1, 0.1 * w]);
        assert_eq!(s.input, 1.0);
        let mut jerk = p.clone();
        jerk.limits.jerk = Some(2.0);
        let s = Scales::of(&jerk, StateLayout::single(ModelKind::Jerk));
        assert_eq!(s.state[4], 1.0);
        assert_eq!(s.input, 2.0);
    }

    #[test]
    fn a_tiny_move_is_scaled_by_its_length() {
        let mut p = paper_simulation();
        p.target.position = Some(1e-7);
        p.planner.sample_period = 0.1;
        let s = Scales::of(&p, StateLayout::single(ModelKind::Acceleration));
        assert_eq!(s.state[0], 1e-7);
        // Every scale is proportional to the move, far below its limit.
        for (scale, limit) in s.state[1..]
            .iter()
            .zip([2.0, 0.1, 0.1 * p.swing_frequency()])
        {
            assert!(*scale < 1e-4 * limit, "{scale} vs {limit}");
        }
        let mut q = p.clone();
        q.target.position = Some(2e-7);
        let twice = Scales::of(&q, StateLayout::single(ModelKind::Acceleration));
        for (a, b) in s.state.iter().zip(&twice.state) {
            assert!((b / a - 2.0).abs() < 1e-9, "{a} {b}");
        }
    }
}
