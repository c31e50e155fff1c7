//! The program of both axes at one horizon with the total swing limited, its checked answer,
//! and the check of a two-axis plan's coupling.
//!
//! Variables are the two axes' LPs' ([`HorizonLp`]) side by side, `z = (z_x, z_y)`; the rows
//! are both axes' rows (block-diagonal, their per-axis swing rows included: the total swing
//! implies them), and the total swing `√(θ_x,k² + θ_y,k²) ≤ θ_max` at every sample
//! `k = 1 … N−1` and for every pendulum block is a second-order cone ([`NormBound`]), which
//! Clarabel solves as one. Its margin program relaxes the cones as the rows are,
//! `‖θ_k‖ ≤ θ_max (1 + t)`. With `planner.between_samples` each axis has its own check
//! points and rows ([`Intersample`]), and the total swing a cone at every check point of
//! its own, on the affine forms `θ(t_k + τ) = G(τ) q_k + H(τ) u_k`. For the peak
//! `M = ‖θ(t*)‖` and its direction `n`, `f = n · θ` peaks at `t*` too, with
//! `f'' = −w² f − n · a / l` and `|n · a| ≤ ‖(a_x,max, a_y,max)‖`: the one-axis argument of
//! [`Intersample`] with that acceleration bound gives the bound at the check points. On the
//! double pendulum and a hoisting rope the same projection holds block by block
//! (`total_checks`), and the plan's total swing is checked at every step of both axes'
//! stepped re-simulation ([`stepped_total_swing`]).
//!
//! With `[robust]` every model length is a pendulum block of each axis, with its cones at
//! every sample; `JointOracle::with_total_residual` adds, for every block free at arrival,
//! the total residual swing `√(A_x² + A_y²) ≤ ρ` as a cone of dimension 5 on
//! `(θ_x, ω_x/w, θ_y, ω_y/w)` at `N`. Each axis's own residual polygon stays in its rows (it
//! holds each component a little inside the circle: conservative, as the planning LP is).
//!
//! **The certificate is an LP's.** When `t* > 0`, the cone duals `(y_0, y_1, y_2)_k` give each
//! sample a direction `d_k = −(y_1, y_2)/‖(y_1, y_2)‖` and the tangent row
//! `d_k · θ_k ≤ θ_max`, which every point of the cone obeys (the same in any dimension: the
//! residual cones' tangents are rows on their four forms). The LP of the rows and these
//! tangents is a relaxation of the cone program, and the duals (each tangent weighted by
//! `‖(y_1, y_2)‖`) are its Farkas certificate: [`certificate::check`] proves it exactly, and
//! with it the cone program's infeasibility. The a priori bounds on `|z_i|` each axis's rows
//! imply still hold, as the rows are all there.
//!
//! A plan is read back axis by axis, landed exactly on its target (as one axis's is) and
//! re-simulated by each axis's own verification; then the coupling is checked on the
//! re-simulated samples (not the program's, [`check_coupling`]): the total swing within the
//! limit (relative [`LIMIT_TOLERANCE`]), and on a straight path the payload within
//! [`super::PATH_TOLERANCE`] of the line.

use crate::crane::discretize::{zero_order_hold, DiscreteModel};
use crate::crane::hoisting::StageMaps;
use crate::crane::linear_model;
use crate::crane::trajectory::Trajectory;
use crate::planner::lp::binding::{Binding, RowLimit};
use crate::planner::lp::certificate;
use crate::planner::lp::clarabel_backend::NormBound;
use crate::planner::lp::formulation::{start_state, target_state, Dynamics, Scales};
use crate::planner::lp::intersample::Intersample;
use crate::planner::lp::landing::land;
use crate::planner::lp::{
    ClarabelBackend, FarkasCertificate, FeasibilityLp, HorizonLp, LpAnswer, LpBackend, SparseRows,
};
use crate::planner::search::{
    Attempt, AttemptProblem, FailureCause, Infeasibility, Purpose, SearchFailure, Solve, Work,
};
use crate::planner::verify::{
    step_angles, stepped_steps, verify, VerificationFailure, VerifiedPlan, LIMIT_TOLERANCE,
};
use crate::problem::{Limit, PathShape, Problem, SwingLimit, TwoAxisProblem};
use std::time::Instant;

/// The program of both axes at one horizon.
struct JointProgram {
    lp: FeasibilityLp,
    norms: Vec<NormBound>,
    /// The sample and the limit of each norm bound.
    norm_rows: Vec<(usize, Limit)>,
    axes: [HorizonLp; 2],
    /// `z_y` starts here.
    offset: usize,
    bounds: Vec<f64>,
    row_limits: Vec<RowLimit>,
}

/// Copies the rows of `from` into `into`, their variables shifted by `shift`.
fn append_rows(into: &mut SparseRows, from: &SparseRows, shift: usize) {
    let first = into.len();
    for &rhs in &from.rhs {
        into.push_row(rhs);
    }
    for ((&r, &c), &v) in from.row.iter().zip(&from.col).zip(&from.val) {
        into.add(first + r, c + shift, v);
    }
}

/// What the program of one problem needs at every horizon: the axes' own check points
/// between samples, and the total swing's.
struct Checks {
    /// Each axis's ([`Intersample`]), for its own rows.
    axes: [Intersample; 2],
    /// The total swing's: the check points of the first axis's model with the bound that
    /// the norm of both axes' accelerations leaves ([`total_checks`]).
    total: Intersample,
}

/// The total swing's check points between samples. For the peak `M = ‖θ(t*)‖` and its
/// direction `n`, `f = n · θ` peaks at `t*` too, and `f'' = −w² f − n · a / l` with
/// `|n · a| ≤ ‖(a_x,max, a_y,max)‖`: the one-axis argument of [`Intersample`] with that
/// acceleration bound, so the first axis's check points for a copy of it whose acceleration
/// limit is the norm give the bound on `‖θ‖` at the check points.
///
/// The same projection serves the double pendulum (both axes have the same blocks, so
/// `f_b = n · θ_b` obeys block `b`'s row with `|n · θ_c| ≤ θ_max` for every block `c`) and a
/// hoisting rope (`l f'' + 2 l' f' + g f = −n · a`, with `|n · ω| ≤ ‖ω‖`: the copy's rate
/// bound takes the norms of both axes' velocity and jerk limits and of their distances from
/// the target, the bounds its rows are built on).
fn total_checks(problem: &TwoAxisProblem) -> Intersample {
    let [x, y] = &problem.axes;
    let mut norm = x.clone();
    let l = &mut norm.limits;
    l.acceleration = x.limits.acceleration.hypot(y.limits.acceleration);
    if !x.hoists() {
        return Intersample::new(&norm, &linear_model(&norm));
    }
    l.velocity = x.limits.velocity.hypot(y.limits.velocity);
    l.jerk = x.limits.jerk.zip(y.limits.jerk).map(|(a, b)| a.hypot(b));
    let offset = |p: &Problem| p.start.position - p.reference_position();
    norm.start.position = norm.reference_position() + offset(x).hypot(offset(y));
    Intersample::hoisting(&norm, &StageMaps::of(&norm))
}

/// One axis's own check points between samples: on a hoisting rope, its intervals' own.
fn axis_checks(axis: &Problem) -> Intersample {
    match axis.hoists() {
        true => Intersample::hoisting(axis, &StageMaps::of(axis)),
        false => Intersample::new(axis, &linear_model(axis)),
    }
}

impl JointProgram {
    fn build(
        problem: &TwoAxisProblem,
        dynamics: Dynamics,
        horizon: usize,
        checks: Option<&Checks>,
        total_residual: Option<f64>,
    ) -> Self {
        // One scale for both axes' states but the position, and for their inputs (the
        // larger), so that each cone's two components are of one size (Clarabel scales a
        // cone as a whole) and neither axis's variables dwarf the other's. Each position
        // keeps its own move's scale.
        let layout = HorizonLp::layout_of(&problem.axes[0], dynamics);
        let mut scales = [0, 1].map(|a| Scales::of(&problem.axes[a], layout));
        for i in (0..layout.dim()).filter(|&i| i != layout.position()) {
            let shared = scales[0].state[i].max(scales[1].state[i]);
            scales[0].state[i] = shared;
            scales[1].state[i] = shared;
        }
        let input = scales[0].input.max(scales[1].input);
        scales[0].input = input;
        scales[1].input = input;
        let [sx, sy] = scales;
        let axes = [(0, sx), (1, sy)].map(|(a, scales)| {
            let own = checks.map(|c| &c.axes[a]);
            HorizonLp::build_scaled(&problem.axes[a], dynamics, horizon, own, Some(scales))
        });
        let offset = axes[0].lp.num_vars;
        let mut lp = FeasibilityLp {
            num_vars: offset + axes[1].lp.num_vars,
            ..FeasibilityLp::default()
        };
        let mut row_limits = Vec::new();
        for (a, axis) in axes.iter().enumerate() {
            append_rows(&mut lp.equalities, &axis.lp.equalities, a * offset);
            append_rows(&mut lp.inequalities, &axis.lp.inequalities, a * offset);
            lp.relaxation_weights
                .extend_from_slice(&axis.lp.relaxation_weights);
            row_limits.extend_from_slice(&axis.row_limits);
        }
        let limit = problem.axes[0].limits.swing_angle;
        let layout = axes[0].layout;
        let (mut norms, mut norm_rows) = (Vec::new(), Vec::new());
        for k in 1..horizon {
            for b in 0..layout.blocks {
                let i = layout.swing(b);
                let columns = [axes[0].state_index(k, i), axes[1].state_index(k, i)];
                if let [Some(cx), Some(cy)] = columns {
                    norms.push(NormBound {
                        terms: vec![
                            vec![(cx, axes[0].state_scale[i])],
                            vec![(cy + offset, axes[1].state_scale[i])],
                        ],
                        constants: vec![0.0, 0.0],
                        bound: limit,
                    });
                    norm_rows.push((k, Limit::Swing));
                }
            }
        }
        if let Some(checks) = checks {
            let total = &checks.total;
            for k in 0..horizon {
                for point in total.points_of(k) {
                    for b in 0..layout.blocks {
                        let i = layout.swing(b);
                        let forms = [0, 1].map(|a| {
                            let form = axes[a].state_at(&problem.axes[a], k, &point.g, &point.h, i);
                            let shift = a * offset;
                            let terms = form.0.into_iter().map(|(c, v)| (c + shift, v)).collect();
                            (terms, form.1)
                        });
                        let [(tx, dx), (ty, dy)] = forms;
                        norms.push(NormBound {
                            terms: vec![tx, ty],
                            constants: vec![dx, dy],
                            bound: total.swing_bound,
                        });
                        norm_rows.push((k, Limit::Swing));
                    }
                }
            }
        }
        if let Some(bound) = total_residual {
            for terms_and_constants in residual_forms(problem, dynamics, &axes, offset) {
                let (terms, constants) = terms_and_constants.into_iter().unzip();
                norms.push(NormBound {
                    terms,
                    constants,
                    bound,
                });
                norm_rows.push((horizon, Limit::ResidualSwing));
            }
        }
        let bounds = axes
            .iter()
            .flat_map(|a| a.variable_bounds.iter().copied())
            .collect();
        JointProgram {
            lp,
            norms,
            norm_rows,
            axes,
            offset,
            bounds,
            row_limits,
        }
    }

    /// The LP of the rows and the tangents of the duals `norm_duals` (module docs), with the
    /// certificate `cert` extended by the tangents' weights.
    fn tangent_lp(
        &self,
        cert: &FarkasCertificate,
        norm_duals: &[Vec<f64>],
    ) -> (FeasibilityLp, FarkasCertificate, Vec<RowLimit>) {
        let mut lp = self.lp.clone();
        let mut y_le = cert.y_le.clone();
        let mut rows = self.row_limits.clone();
        for ((norm, y), &(sample, limit)) in self.norms.iter().zip(norm_duals).zip(&self.norm_rows)
        {
            let Some(forms) = y.get(1..).filter(|f| f.len() == norm.terms.len()) else {
                continue;
            };
            let weight = forms.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(weight > 0.0 && weight.is_finite()) {
                continue;
            }
            // d · f(z) ≤ bound, the constants moved to the right-hand side.
            let d: Vec<f64> = forms.iter().map(|v| -v / weight).collect();
            let shift: f64 = d.iter().zip(&norm.constants).map(|(d, c)| d * c).sum();
            let row = lp.inequalities.push_row(norm.bound - shift);
            for (terms, &d) in norm.terms.iter().zip(&d) {
                for &(i, c) in terms {
                    lp.inequalities.add(row, i, d * c);
                }
            }
            lp.relaxation_weights.push(norm.bound);
            y_le.push(weight);
            rows.push(RowLimit {
                limit: Some(limit),
                sample,
            });
        }
        let cert = FarkasCertificate {
            y_eq: cert.y_eq.clone(),
            y_le,
        };
        (lp, cert, rows)
    }
}

/// For every pendulum block free at arrival (a robust model length `l_m`, `w_m = √(g/l_m)`):
/// the affine forms of `(θ_x,N, ω_x,N/w_m, θ_y,N, ω_y,N/w_m)` in both axes' variables, each
/// `q_N = G_{N−1} q_{N−1} + H_{N−1} u_{N−1}`: the norm is the total residual amplitude
/// `√(A_x² + A_y²)`.
fn residual_forms(
    problem: &TwoAxisProblem,
    dynamics: Dynamics,
    axes: &[HorizonLp; 2],
    offset: usize,
) -> Vec<Vec<AffineForm>> {
    let layout = axes[0].layout;
    let last = axes[0].horizon - 1;
    let (g, h) = (dynamics.g(last), dynamics.h(last));
    let x = &problem.axes[0];
    let first_free = layout.blocks - layout.free_blocks;
    x.model_lengths()
        .iter()
        .enumerate()
        .skip(first_free)
        .map(|(block, length)| {
            let stretch = (length / x.crane.gravity).sqrt();
            let mut forms = Vec::with_capacity(4);
            for (a, axis) in axes.iter().enumerate() {
                for (i, scale) in [(layout.swing(block), 1.0), (layout.rate(block), stretch)] {
                    let (terms, constant) = axis.state_at(&problem.axes[a], last, g, h, i);
                    let terms = terms
                        .into_iter()
                        .map(|(c, v)| (c + a * offset, v * scale))
                        .collect();
                    forms.push((terms, constant * scale));
                }
            }
            forms
        })
        .collect()
}

/// `(terms (i, c_i), constant d)` of `Σ_i c_i z_i + d`.
type AffineForm = (Vec<(usize, f64)>, f64);

/// The straight path's unit normal `n̂` and the payload's start `p_0` (linearized).
fn line(problem: &TwoAxisProblem) -> ([f64; 2], [f64; 2]) {
    let p0 = [problem.payload_start(0), problem.payload_start(1)];
    let c = problem.line_direction().unwrap_or([1.0, 0.0]);
    ([-c[1], c[0]], p0)
}

/// What the coupling measures on two re-simulated axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupled {
    /// `max_k √(θ_x,k² + θ_y,k²)` over the samples and every pendulum block (rad).
    pub max_total_swing: f64,
    /// `max_k |n̂ · (p_k − p_0)|`, the payload's distance from the line of a straight path
    /// (m); `None` for a free path.
    pub max_path_deviation: Option<f64>,
    /// The largest total swing for all `t`, with `planner.between_samples` (rad; see
    /// [`continuous_total_swing`]).
    pub max_total_swing_continuous: Option<f64>,
}

/// The largest total swing between samples of `trajectories` on a fixed rope: each interval
/// re-simulated from its sample by the closed form ([`crate::crane::closed_form::advance`],
/// the verification's, not the LP's) at `G` points, with `G` such that the curvature bound
/// `F = w² θ_max + ‖(a_x,max, a_y,max)‖ / l` leaves at most `F h² / 8 ≤ θ_max ε / 10`
/// between them (`ε` = [`LIMIT_TOLERANCE`]), so that a limit held at the points within `ε/2`
/// holds everywhere within `ε`. Returns the largest value at the points and its time (s).
pub fn continuous_total_swing(
    problem: &TwoAxisProblem,
    trajectories: [&Trajectory; 2],
) -> (f64, f64) {
    use crate::crane::closed_form::{advance, CraneState};
    let [x, y] = &problem.axes;
    let (l, g, t) = (
        x.crane.rope_length,
        x.crane.gravity,
        x.planner.sample_period,
    );
    let limit = x.limits.swing_angle;
    let curvature = g / l * limit + x.limits.acceleration.hypot(y.limits.acceleration) / l;
    let h_max = (0.8 * limit * LIMIT_TOLERANCE / curvature).sqrt();
    let points = (t / h_max).ceil().clamp(1.0, 4096.0) as usize;
    let state = |tr: &Trajectory, k: usize| CraneState {
        x: tr.x[k],
        v: tr.v[k],
        theta: tr.theta[k],
        omega: tr.omega[k],
        a: tr.a[k],
    };
    let jerk = |tr: &Trajectory, k: usize| tr.jerk.as_ref().map_or(0.0, |j| j[k]);
    let mut worst = (0.0, 0.0);
    for k in 0..trajectories[0].t.len().saturating_sub(1) {
        for j in 1..points {
            let tau = t * j as f64 / points as f64;
            let [ax, ay] = trajectories.map(|tr| advance(state(tr, k), jerk(tr, k), tau, l, g));
            let total = ax.theta.hypot(ay.theta);
            if total > worst.0 {
                worst = (total, trajectories[0].t[k] + tau);
            }
        }
    }
    worst
}

/// The largest total swing between samples of `trajectories` on the double pendulum or a
/// hoisting rope, over every block: both axes' inputs re-simulated by the verification's
/// stepped integration ([`crate::planner::verify`]), the norm taken at every step. Returns
/// the largest value and its time (s).
pub fn stepped_total_swing(problem: &TwoAxisProblem, trajectories: [&Trajectory; 2]) -> (f64, f64) {
    let inputs = |tr: &Trajectory| {
        let n = tr.samples();
        match &tr.jerk {
            Some(jerk) => jerk[..n].to_vec(),
            None => tr.a[..n].to_vec(),
        }
    };
    let [ax, ay] = [0, 1].map(|a| step_angles(&problem.axes[a], &inputs(trajectories[a])));
    let steps = stepped_steps(&problem.axes[0]) as f64;
    let h = problem.axes[0].planner.sample_period / steps;
    let mut worst = (0.0, 0.0);
    for (i, (x, y)) in ax.iter().zip(&ay).enumerate() {
        let total = x[0].hypot(y[0]).max(x[1].hypot(y[1]));
        if total > worst.0 {
            worst = (total, (i + 1) as f64 * h);
        }
    }
    worst
}

/// Measures the coupling on the re-simulated `trajectories` of `problem`'s axes and checks
/// it: the total swing (with [`SwingLimit::Total`]) and the straight path.
pub fn check_coupling(
    problem: &TwoAxisProblem,
    trajectories: [&Trajectory; 2],
) -> Result<Coupled, VerificationFailure> {
    let [x, y] = trajectories;
    let limit = problem.axes[0].limits.swing_angle;
    let mut blocks = vec![(&x.theta, &y.theta)];
    if let (Some(x2), Some(y2)) = (&x.theta2, &y.theta2) {
        blocks.push((x2, y2));
    }
    let mut max_total_swing: f64 = 0.0;
    for (tx, ty) in blocks {
        for (k, (a, b)) in tx.iter().zip(ty.iter()).enumerate() {
            let total = a.hypot(*b);
            max_total_swing = max_total_swing.max(total);
            if problem.swing_limit == SwingLimit::Total && total > limit * (1.0 + LIMIT_TOLERANCE) {
                return Err(VerificationFailure::Limit {
                    limit: Limit::Swing,
                    time: x.t[k],
                    value: total,
                    bound: limit,
                    between_samples: false,
                    nonlinear: false,
                });
            }
        }
    }
    let between =
        problem.swing_limit == SwingLimit::Total && problem.axes[0].planner.between_samples;
    let stepped = x.theta2.is_some() || x.rope_length.is_some();
    let continuous = between.then(|| match stepped {
        true => stepped_total_swing(problem, trajectories),
        false => continuous_total_swing(problem, trajectories),
    });
    let max_total_swing_continuous = continuous.map(|(worst, _)| worst);
    // At the steps, the tolerance of each axis's own check there; between the closed form's
    // points, half of it (the other half is the curvature's, [`continuous_total_swing`]).
    let tolerance = if stepped {
        LIMIT_TOLERANCE
    } else {
        LIMIT_TOLERANCE / 2.0
    };
    if let Some((worst, time)) = continuous {
        if worst > limit * (1.0 + tolerance) {
            return Err(VerificationFailure::Limit {
                limit: Limit::Swing,
                time,
                value: worst,
                bound: limit,
                between_samples: true,
                nonlinear: false,
            });
        }
    }
    let max_path_deviation = match problem.path {
        PathShape::Free => None,
        PathShape::Straight => {
            let (normal, p0) = line(problem);
            let l = problem.axes[0].crane.rope_length;
            let mut worst: f64 = 0.0;
            for k in 0..x.t.len() {
                let p = [x.x[k] + l * x.theta[k], y.x[k] + l * y.theta[k]];
                let distance = (normal[0] * (p[0] - p0[0]) + normal[1] * (p[1] - p0[1])).abs();
                worst = worst.max(distance);
                if distance > super::PATH_TOLERANCE {
                    return Err(VerificationFailure::OffPath {
                        time: x.t[k],
                        distance,
                        tolerance: super::PATH_TOLERANCE,
                    });
                }
            }
            Some(worst)
        }
    };
    Ok(Coupled {
        max_total_swing,
        max_path_deviation,
        max_total_swing_continuous,
    })
}

/// A plan of both axes: each re-simulated within its limits, and the coupling held.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointPlan {
    pub(crate) plans: [VerifiedPlan; 2],
    pub(crate) coupled: Coupled,
    /// `−t*`: every limit holds with this relative slack to spare.
    pub(crate) slack: f64,
}

/// A checked answer of the joint program.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum JointProbe {
    /// A plan.
    Feasible(Box<JointPlan>),
    /// No plan of both axes at this horizon.
    Infeasible(Infeasibility),
}

/// Builds, solves and checks the joint programs of one problem (as
/// [`crate::planner::search::HorizonOracle`] does for one axis): the first checked answer
/// of the backends in order is the probe's.
pub(crate) struct JointOracle<'a> {
    problem: &'a TwoAxisProblem,
    backends: &'a [ClarabelBackend],
    work: &'a Work<'a>,
    model: DiscreteModel,
    stages: Option<StageMaps>,
    /// With `planner.between_samples`.
    checks: Option<Checks>,
    /// The bound on the total residual swing of every robust model length but the nominal
    /// (rad; [`JointOracle::with_total_residual`]).
    total_residual: Option<f64>,
}

impl<'a> JointOracle<'a> {
    /// Discretizes the crane once (with hoisting, every interval while the rope moves).
    pub fn new(
        problem: &'a TwoAxisProblem,
        backends: &'a [ClarabelBackend],
        work: &'a Work<'a>,
    ) -> Self {
        let x = &problem.axes[0];
        let checks = x.planner.between_samples.then(|| Checks {
            axes: [0, 1].map(|a| axis_checks(&problem.axes[a])),
            total: total_checks(problem),
        });
        JointOracle {
            problem,
            backends,
            work,
            model: zero_order_hold(&linear_model(x), x.planner.sample_period),
            stages: x.hoists().then(|| StageMaps::of(x)),
            checks,
            total_residual: None,
        }
    }

    /// Holds the total residual swing `√(A_x² + A_y²)` of every robust model length but the
    /// nominal within `bound` (rad) at arrival: a cone of dimension 5 per length.
    pub fn with_total_residual(mut self, bound: f64) -> Self {
        self.total_residual = Some(bound);
        self
    }

    fn dynamics(&self) -> Dynamics<'_> {
        match &self.stages {
            Some(maps) => Dynamics::Staged(maps),
            None => Dynamics::Invariant(&self.model),
        }
    }

    /// Decides horizon `samples ≥ 1`.
    pub fn probe(&self, samples: usize) -> Result<JointProbe, SearchFailure> {
        let fail = |cause| SearchFailure { samples, cause };
        let joint = JointProgram::build(
            self.problem,
            self.dynamics(),
            samples,
            self.checks.as_ref(),
            self.total_residual,
        );
        let size = joint.lp.nonzeros() + joint.norms.iter().map(NormBound::dim).sum::<usize>();
        self.work.may_build(size).map_err(fail)?;
        let mut attempts = Vec::new();
        let mut unproven = None;
        for (position, backend) in self.backends.iter().enumerate() {
            if !self
                .work
                .admit(position, backend, size, &mut attempts)
                .map_err(fail)?
            {
                continue;
            }
            let started = Instant::now();
            let (answer, norm_duals) =
                backend.solve_with_norms(&joint.lp, &joint.norms, &self.work.context());
            let margin = match &answer {
                LpAnswer::Margin { margin, .. } => Some(*margin),
                _ => None,
            };
            let checked = self.check(&joint, answer, &norm_duals);
            let solve = Solve {
                samples,
                purpose: Purpose::Search,
                backend: backend.name(),
                feasible: match &checked {
                    Ok(probe) => Some(matches!(probe, JointProbe::Feasible(..))),
                    Err(_) => None,
                },
                sign_only: false,
            };
            let why = checked.as_ref().err().map(|p| match p {
                AttemptProblem::Failed(f) => f.to_string(),
                AttemptProblem::Unverified(v) => v.to_string(),
            });
            self.work.record(solve, margin, why, started.elapsed());
            match checked {
                Ok(JointProbe::Infeasible(evidence)) if !evidence.farkas.proven => {
                    unproven.get_or_insert(evidence);
                }
                Ok(probe) => return Ok(probe),
                Err(problem) => attempts.push(Attempt {
                    backend: backend.name(),
                    problem,
                }),
            }
        }
        match unproven {
            Some(evidence) => Ok(JointProbe::Infeasible(evidence)),
            None => Err(fail(FailureCause::Unanswered(attempts))),
        }
    }

    /// Checks `answer` for `joint`: a plan landed and verified, a certificate made an LP's
    /// and checked (module docs).
    fn check(
        &self,
        joint: &JointProgram,
        answer: LpAnswer,
        norm_duals: &[Vec<f64>],
    ) -> Result<JointProbe, AttemptProblem> {
        let period = self.problem.axes[0].planner.sample_period;
        let infeasible = |shortfall, cert: &FarkasCertificate| {
            let (lp, cert, rows) = joint.tangent_lp(cert, norm_duals);
            JointProbe::Infeasible(Infeasibility {
                limit_shortfall: shortfall,
                farkas: certificate::check(&lp, &joint.bounds, &cert),
                sign_only: false,
                binding: Binding::of(&rows, &lp.relaxation_weights, &cert.y_le, period),
                multipliers: None,
            })
        };
        match answer {
            LpAnswer::Margin { margin, z, .. } if margin <= 0.0 => {
                let (zx, zy) = z.split_at(joint.offset);
                let axes = &self.problem.axes;
                let plans = [
                    self.verify_axis(&joint.axes[0], &axes[0], zx)?,
                    self.verify_axis(&joint.axes[1], &axes[1], zy)?,
                ];
                let coupled =
                    check_coupling(self.problem, [&plans[0].trajectory, &plans[1].trajectory])
                        .map_err(AttemptProblem::Unverified)?;
                Ok(JointProbe::Feasible(Box::new(JointPlan {
                    plans,
                    coupled,
                    slack: -margin,
                })))
            }
            LpAnswer::Margin { margin, dual, .. } => Ok(infeasible(Some(margin), &dual)),
            LpAnswer::Infeasible(cert) => Ok(infeasible(None, &cert)),
            LpAnswer::Failed(why) => Err(AttemptProblem::Failed(why)),
        }
    }

    /// One axis's inputs from its part of `z`, landed on its target and re-simulated.
    fn verify_axis(
        &self,
        lp: &HorizonLp,
        axis: &Problem,
        z: &[f64],
    ) -> Result<VerifiedPlan, AttemptProblem> {
        let mut inputs = lp.inputs(z);
        land(
            self.dynamics(),
            &start_state(axis),
            &target_state(axis),
            &lp.state_scale,
            lp.input_scale,
            &mut inputs,
            lp.layout.free_at_arrival(),
        );
        verify(axis, inputs).map_err(AttemptProblem::Unverified)
    }
}
