//! The fast backend: a primal-dual interior-point method whose Newton step is a Riccati
//! recursion, `O(N)` per iteration, for LPs with a [`StageLayout`].
//!
//! It solves the same margin LP as [`super::ClarabelBackend`] (see [`super`]), in the
//! standard form `min C t  s.t.  E z = b_e,  A z − w t + s = b,  s ≥ 0`, with Mehrotra's
//! predictor-corrector: with `σ = λ / s` per row, each Newton step solves
//!
//! ```text
//! [Gᵀ diag(σ) G   Eᵀ] [Δx]   [−r_d − Gᵀ S⁻¹(Λ r_i − r_c)]
//! [E              0 ] [Δν] = [−r_e                        ],   G = [A, −w],
//! ```
//!
//! then `Δs = −r_i − G Δx`, `Δλ = S⁻¹(−r_c − Λ Δs)`, with the residuals
//! `r_d = C e_t + Eᵀν + Gᵀλ`, `r_e = E z − b_e`, `r_i = G x + s − b` and `r_c = s ∘ λ`
//! (predictor) or `s ∘ λ + Δs_a ∘ Δλ_a − σ_c μ` (corrector, `σ_c = (μ_a / μ)³`). The first
//! block is an optimal-control problem in time, solved by a Riccati recursion (see
//! `src/lp/structured/riccati.rs`). `C = Σ w_r` keeps the
//! multipliers of order one; the reported ones are divided by `C`, as Clarabel's would be.
//!
//! The start is primal feasible: `z` of least `‖G x − b‖` subject to the dynamics (one
//! Riccati solve with `σ = 1`), `t` a little above the worst row, so `r_e = r_i = 0` up to
//! rounding from the first iterate on; the multipliers are the least-norm dual solution,
//! shifted positive (Mehrotra's heuristic).
//!
//! [`LpBackend::solve`] stops when the residuals are below `TOLERANCE` (1e-8) and the duality
//! gap `(C t − dual objective) / C` is below `TOLERANCE` or [`MARGIN_ACCURACY`]` |t|`.
//! [`LpBackend::solve_roughly`] stops the same way at a gap of [`ROUGH_ACCURACY`]` |t|`, and
//! answers a positive margin by its dual bound.
//! [`LpBackend::solve_for_sign`] stops as soon as the sign of `t*` is decided: at a primal
//! feasible iterate with `t < 0` (answering that `t`, the margin of the point returned) or at
//! dual feasible multipliers with a positive dual objective (answering that lower bound).
//! It also accepts evidence that the planner makes exact downstream: a point whose limits
//! hold with `t < −CLAIM_MARGIN` and whose dynamics miss by at most `CLAIM_TOLERANCE`
//! (the planner lands its inputs on the target, `planner::lp::landing`, and
//! re-simulates them), or multipliers with a dual residual of at most `CLAIM_TOLERANCE`
//! (the planner rebuilds the certificate exactly, [`crate::planner::lp::certificate`]). On
//! long horizons (tens of thousands of samples) the terminal system is too ill-conditioned
//! for the dynamics to close to `TOLERANCE`, and these answers are what the iterate has.
//! Either reports [`LpAnswer::Failed`] when the iteration breaks down, diverges or runs past
//! `MAX_ITERATIONS` (80) or the deadline; the planner then asks its next backend
//! (the search's horizon oracle). Before failing, [`LpBackend::solve`] answers
//! with the last iterate that decided the sign, if one did: on long
//! horizons the margin is often settled to three digits, and its sign proven, a few
//! iterations before the terminal system's rounding stops the iteration.

mod riccati;
mod stages;

use super::{
    FarkasCertificate, FeasibilityLp, LpAnswer, LpBackend, LpFailure, SolveContext, StageLayout,
    MAX_MARGIN,
};
use crate::planner::settings::Event;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn};
use riccati::{Factor, Hessian, Step, StepRhs, Work};
use stages::{Space, Stage, StageLp, Vector};

/// The stopping test (Clarabel's default tolerance): every equality and inequality residual
/// (scaled units), every dual residual relative to the largest multiplier, and the duality gap
/// relative to `max(1, |t|)` at most this.
pub(crate) const TOLERANCE: f64 = 1e-8;
/// The margin's relative accuracy: the solve also stops once `t*` is known to this fraction
/// of itself, which decides its sign (`[t − gap, t]` excludes 0). Far from the boundary this
/// saves iterations; near it, where `|t*|` is small, `TOLERANCE` (1e-8) is what stops it.
pub const MARGIN_ACCURACY: f64 = 1e-3;
/// The margin's relative accuracy of [`LpBackend::solve_roughly`]: a search step that
/// interpolates margins misses by a fraction of the step for a percent of the margin, and
/// far from `t* = 0` the last digits cost a third of the iterations (a moving start in the
/// jerk model at 45 453 samples, `t* = 0.14`: 17 iterations to this accuracy, 23 to
/// [`MARGIN_ACCURACY`]).
pub const ROUGH_ACCURACY: f64 = 1e-2;
/// When the Newton step breaks down numerically (weights `σ` spanning over 20 orders of
/// magnitude near the optimum), the iterate is the answer if its error is at most this. It
/// is trusted no more than any answer: its plan is landed and re-simulated, its certificate
/// rebuilt and checked; only the margin's value is less exact. (At 1e-7, 7 of 46 soak
/// failures broke down between 1e-7 and 1e-5 on large jerk-model LPs, and planned at 1e-5.)
pub(crate) const REDUCED_TOLERANCE: f64 = 1e-5;
/// Iterations before giving up.
pub(crate) const MAX_ITERATIONS: usize = 80;
/// The residual a sign-only solve may leave where the planner makes its answer exact:
/// the dynamics of a plan (landed on the target, then verified) or the dual residual of a
/// certificate (rebuilt, then checked). See [`LpBackend::solve_for_sign`].
pub(crate) const CLAIM_TOLERANCE: f64 = 1e-4;
/// The margin a plan with inexact dynamics must keep to be claimed (its landing moves it).
pub(crate) const CLAIM_MARGIN: f64 = 1e-6;
/// An error this many times above the best one seen means the iteration has broken down.
pub(crate) const BREAKDOWN_GROWTH: f64 = 1e6;
/// Fraction of the distance to the boundary of `s, λ ≥ 0` taken per step.
const STEP_FRACTION: f64 = 0.99;

/// Mehrotra's predictor-corrector on the Riccati step; needs [`FeasibilityLp::stages`].
#[derive(Debug, Clone, Copy, Default)]
pub struct StructuredBackend;

impl LpBackend for StructuredBackend {
    fn name(&self) -> &'static str {
        "structured-ipm"
    }

    fn solve(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        solve(lp, Goal::Margin, context)
    }

    fn solve_for_sign(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        solve(lp, Goal::Sign, context)
    }

    fn solve_roughly(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        solve(lp, Goal::Rough, context)
    }
}

/// The last iterate of a margin solve whose evidence decided the sign of `t*` (a primal
/// point with `t < 0` or multipliers with a positive dual bound, as
/// [`LpBackend::solve_for_sign`] would answer), kept so that a margin solve that then breaks
/// down can answer with it: the planner lands and re-simulates its plan, or rebuilds and
/// checks its certificate, as for any answer. Only the margin's value is less exact.
struct Decided<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    margin: f64,
    y: Vec<Stage<D>>,
    t: f64,
    lambda: Vec<f64>,
    nu: Vec<Vector<D>>,
}

/// When the interior-point method may stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Goal {
    /// At `t*` (to [`MARGIN_ACCURACY`]).
    Margin,
    /// As soon as the sign of `t*` is decided by a primal point with `t < 0` or dual
    /// multipliers with a positive objective.
    Sign,
    /// At `t*` to [`ROUGH_ACCURACY`]; a positive one answered by its dual bound.
    Rough,
}

impl Goal {
    /// The duality gap allowed, relative to `|t|`.
    fn accuracy(self) -> f64 {
        match self {
            Goal::Rough => ROUGH_ACCURACY,
            Goal::Margin | Goal::Sign => MARGIN_ACCURACY,
        }
    }
}

fn solve(lp: &FeasibilityLp, goal: Goal, context: &SolveContext) -> LpAnswer {
    let Some(layout) = lp.stages else {
        return LpAnswer::Failed(LpFailure::NoStageLayout);
    };
    match layout.state_dim {
        4 => solve_stages::<Const<4>>(lp, layout, goal, context),
        5 => solve_stages::<Const<5>>(lp, layout, goal, context),
        6 => solve_stages::<Const<6>>(lp, layout, goal, context),
        7 => solve_stages::<Const<7>>(lp, layout, goal, context),
        8 => solve_stages::<Const<8>>(lp, layout, goal, context),
        9 => solve_stages::<Const<9>>(lp, layout, goal, context),
        10 => solve_stages::<Const<10>>(lp, layout, goal, context),
        11 => solve_stages::<Const<11>>(lp, layout, goal, context),
        _ => solve_stages::<Dyn>(lp, layout, goal, context),
    }
}

/// The interior-point method on `lp` read in stage form with state dimension type `D`
/// (see [`stages`]: `Const<n>` for the models' sizes, `Dyn` for any other).
fn solve_stages<D: Dim>(
    lp: &FeasibilityLp,
    layout: StageLayout,
    goal: Goal,
    context: &SolveContext,
) -> LpAnswer
where
    DefaultAllocator: Space<D>,
{
    match StageLp::<D>::read(lp, layout) {
        Ok(stages) => Ipm::new(&stages).run(goal, context),
        Err(why) => LpAnswer::Failed(why.into()),
    }
}

/// The iterate and its workspace.
struct Ipm<'a, D: Dim>
where
    DefaultAllocator: Space<D>,
{
    lp: &'a StageLp<D>,
    /// Objective coefficient `C` of `t`.
    scale: f64,
    y: Vec<Stage<D>>,
    t: f64,
    s: Vec<f64>,
    lambda: Vec<f64>,
    nu: Vec<Vector<D>>,
    // Residuals.
    r_e: Vec<Vector<D>>,
    r_i: Vec<f64>,
    r_d: Vec<Stage<D>>,
    r_dt: f64,
    // Newton step workspace.
    hess: Hessian<D>,
    factor: Factor<D>,
    work: Work<D>,
    g: Vec<Stage<D>>,
    e: Vec<Vector<D>>,
    rc: Vec<f64>,
    inv_s: Vec<f64>,
    sigma: Vec<f64>,
    /// The last iterate that decided the sign, in a margin solve.
    decided: Option<Decided<D>>,
}

/// The complementarity right-hand side `r_c` of a Newton step.
enum Complementarity<'a, D: Dim>
where
    DefaultAllocator: Space<D>,
{
    /// `s ∘ λ`: the affine-scaling (predictor) direction.
    Affine,
    /// `s ∘ λ + Δs_a ∘ Δλ_a − σ_c μ`: Mehrotra's corrector.
    Corrector {
        affine: &'a Direction<D>,
        target: f64,
    },
}

/// A full step: the Newton direction and the slack and multiplier changes.
struct Direction<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    step: Step<D>,
    ds: Vec<f64>,
    dlambda: Vec<f64>,
}

impl<'a, D: Dim> Ipm<'a, D>
where
    DefaultAllocator: Space<D>,
{
    /// The workspace for `lp`; [`Ipm::start`] sets the first iterate.
    fn new(lp: &'a StageLp<D>) -> Self {
        let (horizon, rows) = (lp.horizon, lp.rows());
        let scale = lp.weight.iter().sum::<f64>().max(1.0);
        Ipm {
            lp,
            scale,
            y: vec![lp.zero_stage(); horizon],
            t: 0.0,
            s: vec![1.0; rows],
            lambda: vec![1.0; rows],
            nu: vec![lp.zero_vector(); horizon],
            r_e: vec![lp.zero_vector(); horizon],
            r_i: vec![0.0; rows],
            r_d: vec![lp.zero_stage(); horizon],
            r_dt: 0.0,
            hess: Hessian::new(lp),
            factor: Factor::new(lp),
            work: Work::new(lp),
            g: vec![lp.zero_stage(); horizon],
            e: vec![lp.zero_vector(); horizon],
            rc: vec![0.0; rows],
            inv_s: vec![0.0; rows],
            sigma: vec![0.0; rows],
            decided: None,
        }
    }

    fn run(mut self, goal: Goal, context: &SolveContext) -> LpAnswer {
        let rows = self.lp.rows();
        let mut affine = Direction::new(self.lp);
        let mut combined = Direction::new(self.lp);
        if !self.start(&mut affine) {
            return LpAnswer::Failed(LpFailure::NoStart);
        }
        let mut best = f64::INFINITY;
        for iteration in 0..MAX_ITERATIONS {
            self.residuals();
            let mu = self.complementarity();
            if let Some(observer) = context.observer {
                observer.notify(&Event::Iteration {
                    samples: self.lp.horizon,
                    iteration,
                    margin: self.t,
                    mu,
                });
            }
            if !(self.t.abs() <= MAX_MARGIN && mu.is_finite()) {
                let margin = self.t;
                return self.fail(LpFailure::Diverged(margin));
            }
            if context.expired() {
                return LpAnswer::Failed(LpFailure::Deadline);
            }
            let (error, decided) = self.error(goal.accuracy());
            if error <= TOLERANCE {
                return match (goal, decided) {
                    (Goal::Rough, Some(lower)) if self.t > 0.0 => self.answer(lower),
                    _ => self.answer(self.t),
                };
            }
            best = best.min(error);
            if error > BREAKDOWN_GROWTH * best {
                return self.give_up(error, "the error grows");
            }
            match (goal, decided) {
                (Goal::Sign, Some(margin)) => return self.answer(margin),
                (Goal::Margin | Goal::Rough, Some(margin)) => self.keep(margin),
                _ => {}
            }
            for r in 0..rows {
                self.inv_s[r] = 1.0 / self.s[r];
                self.sigma[r] = self.lambda[r] * self.inv_s[r];
            }
            self.hess.assemble(self.lp, &self.sigma);
            if !self.factor.factor(self.lp, &self.hess) {
                return self.give_up(error, "a Riccati pivot is not positive");
            }
            let Some((ap, ad)) = self.direction(&mut affine, Complementarity::Affine) else {
                return self.give_up(error, "singular terminal system");
            };
            let (ap, ad) = (ap.min(1.0), ad.min(1.0));
            let mu_affine = (0..rows)
                .map(|r| {
                    (self.s[r] + ap * affine.ds[r]) * (self.lambda[r] + ad * affine.dlambda[r])
                })
                .sum::<f64>()
                / rows.max(1) as f64;
            let centering = (mu_affine / mu).powi(3).min(1.0);
            let corrector = Complementarity::Corrector {
                affine: &affine,
                target: centering * mu,
            };
            let Some((ap, ad)) = self.direction(&mut combined, corrector) else {
                return self.give_up(error, "singular terminal system");
            };
            let (ap, ad) = ((STEP_FRACTION * ap).min(1.0), (STEP_FRACTION * ad).min(1.0));
            self.take(&combined, ap, ad);
        }
        self.fail(LpFailure::NoConvergence(MAX_ITERATIONS))
    }

    /// The starting point, after Mehrotra's: `z` minimizing `‖G x − b‖` subject to
    /// `E z = b_e`, and the multipliers of least norm with `C e_t + Eᵀν + Gᵀλ = 0`, both from
    /// one factorization with `σ = 1`. Then `t` just above the worst row, so that
    /// `s = b + w t − A z > 0` and the start is primal feasible, and `λ` shifted positive.
    fn start(&mut self, dir: &mut Direction<D>) -> bool {
        let lp = self.lp;
        let rows = lp.rows();
        self.hess.assemble(lp, &vec![1.0; rows]);
        if !self.factor.factor(lp, &self.hess) {
            return false;
        }
        // Primal: min ½‖G x‖² − (Gᵀb)ᵀx subject to the dynamics.
        let mut g_t = 0.0;
        for k in 0..lp.horizon {
            let g = &mut self.g[k];
            g.x.fill(0.0);
            g.u = 0.0;
            for r in lp.rows_of(k) {
                lp.add_row(r, -lp.rhs[r], g);
                g_t -= lp.weight[r] * lp.rhs[r];
            }
            self.e[k].copy_from(&lp.c[k]);
        }
        if !self.solve_step(g_t, &mut dir.step) {
            return false;
        }
        self.y.clone_from_slice(&dir.step.y);
        // The least margin making every weighted row hold, plus 0.1: then s ≥ 0.1 w and the
        // start is primal feasible (the dynamics hold too, and Newton steps keep them).
        let mut t = f64::NEG_INFINITY;
        for k in 0..lp.horizon {
            for r in lp.rows_of(k).filter(|&r| lp.weight[r] > 0.0) {
                t = t.max((lp.row_times(r, &self.y[k]) - lp.rhs[r]) / lp.weight[r]);
            }
        }
        self.t = if t.is_finite() { t + 0.1 } else { dir.step.t };
        for k in 0..lp.horizon {
            for r in lp.rows_of(k) {
                self.s[r] = lp.rhs[r] - lp.row_times(r, &self.y[k]) + lp.weight[r] * self.t;
            }
        }
        // Dual: Gᵀ G w + Eᵀ ν' = C e_t, E w = 0; then λ = −G w, ν = −ν'.
        for k in 0..lp.horizon {
            self.g[k].x.fill(0.0);
            self.g[k].u = 0.0;
            self.e[k].fill(0.0);
        }
        if !self.solve_step(self.scale, &mut dir.step) {
            return false;
        }
        for k in 0..lp.horizon {
            for r in lp.rows_of(k) {
                let g_w = lp.row_times(r, &dir.step.y[k]) - lp.weight[r] * dir.step.t;
                self.lambda[r] = -g_w;
            }
        }
        for (nu, d) in self.nu.iter_mut().zip(&dir.step.nu) {
            nu.copy_from(d);
            nu.neg_mut();
        }
        // Rows without weight may start violated: their slack starts at 1.
        for s in self.s.iter_mut().filter(|s| **s <= 0.0) {
            *s = 1.0;
        }
        let lowest = self.lambda.iter().fold(f64::INFINITY, |m, x| m.min(*x));
        let shift = (-1.5 * lowest).max(0.0);
        self.lambda.iter_mut().for_each(|l| *l += shift);
        let sl: f64 = self.s.iter().zip(&self.lambda).map(|(s, l)| s * l).sum();
        let sum_s: f64 = self.s.iter().sum();
        let shift = 0.5 * sl / sum_s;
        self.lambda.iter_mut().for_each(|l| *l += shift);
        self.s
            .iter()
            .chain(&self.lambda)
            .all(|v| *v > 0.0 && v.is_finite())
    }

    /// Solves the step problem with the gradients `self.g`, offsets `self.e` and `g_t`.
    fn solve_step(&mut self, g_t: f64, step: &mut Step<D>) -> bool {
        let rhs = StepRhs {
            g: &self.g,
            g_t,
            e: &self.e,
        };
        self.factor
            .solve(self.lp, &self.hess, &rhs, &mut self.work, step)
    }

    /// `r_e`, `r_i`, `r_d` at the current iterate.
    fn residuals(&mut self) {
        let lp = self.lp;
        let n = lp.horizon;
        for k in 0..n {
            // r_e = ζ_{k+1} − A_k ζ_k − B_k μ_k − c_k, with ζ_N = 0.
            let r = &mut self.r_e[k];
            if k + 1 < n {
                r.copy_from(&self.y[k + 1].x);
            } else {
                r.fill(0.0);
            }
            r.gemv(-1.0, &lp.a[k], &self.y[k].x, 1.0);
            r.axpy(-self.y[k].u, &lp.b[k], 1.0);
            *r -= &lp.c[k];
        }
        for k in 0..n {
            for r in lp.rows_of(k) {
                let g_x = lp.row_times(r, &self.y[k]) - lp.weight[r] * self.t;
                self.r_i[r] = g_x + self.s[r] - lp.rhs[r];
            }
        }
        self.r_dt = self.scale;
        for k in 0..n {
            // r_d = ν_{k−1} − A_kᵀ ν_k + Σ λ_r a_r over the state, −B_kᵀ ν_k + … over the input.
            let d = &mut self.r_d[k];
            if k > 0 {
                d.x.copy_from(&self.nu[k - 1]);
            } else {
                d.x.fill(0.0);
            }
            d.x.gemv_tr(-1.0, &lp.a[k], &self.nu[k], 1.0);
            d.u = -lp.b[k].dot(&self.nu[k]);
            for r in lp.rows_of(k) {
                lp.add_row(r, self.lambda[r], d);
                self.r_dt -= lp.weight[r] * self.lambda[r];
            }
            if k == 0 {
                d.x.fill(0.0);
            }
        }
    }

    /// `μ = sᵀλ / m`.
    fn complementarity(&self) -> f64 {
        let rows = self.lp.rows().max(1);
        self.s
            .iter()
            .zip(&self.lambda)
            .map(|(s, l)| s * l)
            .sum::<f64>()
            / rows as f64
    }

    /// The largest of the primal residual, the dual residual (relative to the largest
    /// multiplier) and the duality gap scaled so that the gap allowed (`accuracy |t|`, or
    /// [`TOLERANCE`] when more) maps to [`TOLERANCE`], for the stopping tests.
    ///
    /// Also the margin's sign when it is decided: `t` once `t < 0` at a primal feasible
    /// point, or the dual bound once it is positive at dual feasible multipliers.
    fn error(&self, accuracy: f64) -> (f64, Option<f64>) {
        let dynamics = self.r_e.iter().map(|r| r.amax()).fold(0.0, f64::max);
        let rows = self.r_i.iter().map(|r| r.abs()).fold(0.0, f64::max);
        let primal = dynamics.max(rows);
        let lambda_max = self.lambda.iter().fold(1.0, |m: f64, l| m.max(*l));
        let dual = self
            .r_d
            .iter()
            .map(|d| d.x.amax().max(d.u.abs()))
            .fold(self.r_dt.abs(), f64::max)
            / lambda_max;
        let dual_objective = -(0..self.lp.horizon)
            .map(|k| self.lp.c[k].dot(&self.nu[k]))
            .sum::<f64>()
            - self
                .lp
                .rhs
                .iter()
                .zip(&self.lambda)
                .map(|(b, l)| b * l)
                .sum::<f64>();
        let gap = (self.scale * self.t - dual_objective).abs() / self.scale;
        let allowed_gap = (TOLERANCE * self.t.abs().max(1.0)).max(accuracy * self.t.abs());
        let lower = dual_objective / self.scale;
        // The sign may also be claimed on looser evidence that the planner makes exact: a
        // plan whose limits hold and whose dynamics miss by at most CLAIM_TOLERANCE (it is
        // landed on the target exactly and re-simulated), or multipliers whose dual residual
        // is at most CLAIM_TOLERANCE (the certificate is rebuilt exactly and checked).
        let margin_to_spare = self.t < -CLAIM_MARGIN;
        let decided = if rows <= TOLERANCE
            && ((dynamics <= TOLERANCE && self.t < -TOLERANCE)
                || (dynamics <= CLAIM_TOLERANCE && margin_to_spare))
        {
            Some(self.t)
        } else if dual <= CLAIM_TOLERANCE && lower > TOLERANCE {
            Some(lower)
        } else {
            None
        };
        (primal.max(dual).max(gap * TOLERANCE / allowed_gap), decided)
    }

    /// Solves the Newton system into `dir` with the complementarity right-hand side `rc`
    /// of `kind`; returns the largest steps keeping `s ≥ 0` and `λ ≥ 0` (`∞` when nothing
    /// decreases), or `None` when the terminal system is singular.
    fn direction(
        &mut self,
        dir: &mut Direction<D>,
        kind: Complementarity<D>,
    ) -> Option<(f64, f64)> {
        let lp = self.lp;
        let mut g_t = -self.r_dt;
        for k in 0..lp.horizon {
            let g = &mut self.g[k];
            g.clone_from(&self.r_d[k]);
            for r in lp.rows_of(k) {
                self.rc[r] = self.s[r] * self.lambda[r]
                    + match &kind {
                        Complementarity::Affine => 0.0,
                        Complementarity::Corrector { affine, target } => {
                            affine.ds[r] * affine.dlambda[r] - target
                        }
                    };
                let rho = (self.lambda[r] * self.r_i[r] - self.rc[r]) * self.inv_s[r];
                lp.add_row(r, rho, g);
                g_t += lp.weight[r] * rho;
            }
            // The step problem's gradient is −r_x = r_d + Gᵀ S⁻¹(Λ r_i − r_c).
            self.e[k].copy_from(&self.r_e[k]);
            self.e[k].neg_mut();
        }
        if !self.solve_step(g_t, &mut dir.step) {
            return None;
        }
        let (mut primal, mut dual) = (f64::INFINITY, f64::INFINITY);
        for k in 0..lp.horizon {
            for r in lp.rows_of(k) {
                let g_dx = lp.row_times(r, &dir.step.y[k]) - lp.weight[r] * dir.step.t;
                let ds = -self.r_i[r] - g_dx;
                let dl = (-self.rc[r] - self.lambda[r] * ds) * self.inv_s[r];
                (dir.ds[r], dir.dlambda[r]) = (ds, dl);
                if ds < 0.0 && -self.s[r] > primal * ds {
                    primal = -self.s[r] / ds;
                }
                if dl < 0.0 && -self.lambda[r] > dual * dl {
                    dual = -self.lambda[r] / dl;
                }
            }
        }
        Some((primal, dual))
    }

    fn take(&mut self, dir: &Direction<D>, ap: f64, ad: f64) {
        for k in 1..self.lp.horizon {
            self.y[k].x.axpy(ap, &dir.step.y[k].x, 1.0);
        }
        for k in 0..self.lp.horizon {
            self.y[k].u += dir.step.y[k].u * ap;
            self.nu[k].axpy(ad, &dir.step.nu[k], 1.0);
        }
        self.t += dir.step.t * ap;
        for r in 0..self.lp.rows() {
            self.s[r] += dir.ds[r] * ap;
            self.lambda[r] += dir.dlambda[r] * ad;
        }
    }

    /// The answer when the step breaks down: the iterate if it is close enough.
    fn give_up(self, error: f64, what: &'static str) -> LpAnswer {
        if error <= REDUCED_TOLERANCE {
            self.answer(self.t)
        } else {
            self.fail(LpFailure::Breakdown { what, error })
        }
    }

    /// Keeps the iterate as [`Decided`] with `margin`, reusing the kept buffers.
    fn keep(&mut self, margin: f64) {
        let kept = self.decided.get_or_insert_with(|| Decided {
            margin,
            y: Vec::new(),
            t: 0.0,
            lambda: Vec::new(),
            nu: Vec::new(),
        });
        kept.margin = margin;
        kept.t = self.t;
        kept.y.clone_from(&self.y);
        kept.lambda.clone_from(&self.lambda);
        kept.nu.clone_from(&self.nu);
    }

    /// The answer when the iteration ends without one: the last [`Decided`] iterate if a
    /// margin solve kept one, else `failure`.
    fn fail(mut self, failure: LpFailure) -> LpAnswer {
        let Some(kept) = self.decided.take() else {
            return LpAnswer::Failed(failure);
        };
        (self.y, self.t, self.lambda, self.nu) = (kept.y, kept.t, kept.lambda, kept.nu);
        self.answer(kept.margin)
    }

    /// The iterate as the answer, with `margin` (`t`, or the dual bound).
    fn answer(&self, margin: f64) -> LpAnswer {
        let c = self.scale;
        LpAnswer::Margin {
            margin,
            z: self.lp.flatten(&self.y),
            dual: FarkasCertificate {
                y_eq: self
                    .lp
                    .dynamics_multipliers(&self.nu)
                    .iter()
                    .map(|x| x / c)
                    .collect(),
                y_le: self
                    .lp
                    .unorder(&self.lambda)
                    .iter()
                    .map(|l| l / c)
                    .collect(),
            },
        }
    }
}

impl<D: Dim> Direction<D>
where
    DefaultAllocator: Space<D>,
{
    fn new(lp: &StageLp<D>) -> Self {
        let rows = lp.rows();
        Direction {
            step: Step::new(lp),
            ds: vec![0.0; rows],
            dlambda: vec![0.0; rows],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::model::ContinuousModel;
    use crate::planner::lp::{ClarabelBackend, HorizonLp, StageFormError, StageLayout};
    use crate::problem::{paper_simulation, Problem};

    fn margins(p: &Problem, horizon: usize) -> (f64, f64) {
        let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
        let model = zero_order_hold(&c, p.planner.sample_period);
        let lp = HorizonLp::build(p, &model, horizon);
        let get = |a: LpAnswer| match a {
            LpAnswer::Margin { margin, .. } => margin,
            other => panic!("{other:?}"),
        };
        (
            get(StructuredBackend.solve(&lp.lp, &SolveContext::default())),
            get(ClarabelBackend::default().solve(&lp.lp, &SolveContext::default())),
        )
    }

    #[test]
    fn an_lp_that_is_not_in_its_claimed_stage_form_is_refused_with_the_reason() {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.1;
        let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
        let model = zero_order_hold(&c, p.planner.sample_period);
        let lp = HorizonLp::build(&p, &model, 80);
        let layout = lp.lp.stages.unwrap();
        let context = SolveContext::default();
        let refused = |d: LpAnswer| match d {
            LpAnswer::Failed(LpFailure::NotStageForm(why)) => why,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            refused(solve_stages::<Const<5>>(
                &lp.lp,
                layout,
                Goal::Margin,
                &context
            )),
            StageFormError::KernelDimension {
                kernel: 5,
                state_dim: 4
            }
        );
        let longer = StageLayout {
            horizon: 81,
            ..layout
        };
        assert_eq!(
            refused(solve_stages::<Dyn>(&lp.lp, longer, Goal::Margin, &context)),
            StageFormError::Variables {
                variables: lp.lp.num_vars,
                horizon: 81,
                state_dim: 4
            }
        );
        // A dynamics row that reaches two steps ahead is not a stage map.
        let mut skewed = lp.lp.clone();
        let entry = skewed.equalities.row.iter().position(|&r| r == 0).unwrap();
        skewed.equalities.col[entry] += 3 * (layout.state_dim + 1);
        assert_eq!(
            refused(solve_stages::<Const<4>>(
                &skewed,
                layout,
                Goal::Margin,
                &context
            )),
            StageFormError::DynamicsOutsideStep(0)
        );
    }

    #[test]
    fn the_dynamic_size_kernel_gives_the_fixed_size_kernels_answers() {
        // The paper's LPs read with `Dyn` instead of `Const<4>` / `Const<5>`: the same
        // algorithm on other storage, so the same margins and points up to rounding.
        for jerk in [false, true] {
            let mut p = paper_simulation();
            p.planner.sample_period = 0.1;
            if jerk {
                p.limits.jerk = Some(2.0);
            }
            let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
            let model = zero_order_hold(&c, p.planner.sample_period);
            for n in [70, 77, 90] {
                let lp = HorizonLp::build(&p, &model, n);
                let layout = lp.lp.stages.unwrap();
                let context = SolveContext::default();
                let fixed = if jerk {
                    solve_stages::<Const<5>>(&lp.lp, layout, Goal::Margin, &context)
                } else {
                    solve_stages::<Const<4>>(&lp.lp, layout, Goal::Margin, &context)
                };
                let dynamic = solve_stages::<Dyn>(&lp.lp, layout, Goal::Margin, &context);
                let (
                    LpAnswer::Margin {
                        margin: a, z: za, ..
                    },
                    LpAnswer::Margin {
                        margin: b, z: zb, ..
                    },
                ) = (&fixed, &dynamic)
                else {
                    panic!("jerk {jerk}, N = {n}: {fixed:?} / {dynamic:?}");
                };
                assert!(
                    (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                    "N = {n}: {a} vs {b}"
                );
                let worst = za
                    .iter()
                    .zip(zb)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                assert!(
                    worst <= 1e-9,
                    "jerk {jerk}, N = {n}: points differ by {worst:e}"
                );
            }
        }
    }

    /// Counts the interior-point iterations it hears of.
    #[derive(Default)]
    struct Iterations(std::sync::atomic::AtomicUsize);

    impl crate::planner::settings::Observer for Iterations {
        fn notify(&self, event: &Event) {
            if matches!(event, Event::Iteration { .. }) {
                self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
        }
    }

    #[test]
    fn a_rough_solve_bounds_a_shortfall_from_below_to_a_percent_in_fewer_iterations() {
        let p = paper_simulation();
        let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
        let model = zero_order_hold(&c, p.planner.sample_period);
        // N* = 384 at T = 0.02 s: 330 samples are short by about a tenth.
        let lp = HorizonLp::build(&p, &model, 330);
        let solve = |goal: Goal| {
            let counted = Iterations::default();
            let context = SolveContext {
                observer: Some(&counted),
                deadline: None,
            };
            let answer = solve(&lp.lp, goal, &context);
            (answer, counted.0.into_inner())
        };
        let (LpAnswer::Margin { margin: exact, .. }, exact_iterations) = solve(Goal::Margin) else {
            panic!("no margin");
        };
        let (LpAnswer::Margin { margin, dual, .. }, iterations) = solve(Goal::Rough) else {
            panic!("no rough margin");
        };
        let reference = match ClarabelBackend::default().solve(&lp.lp, &SolveContext::default()) {
            LpAnswer::Margin { margin, .. } => margin,
            other => panic!("{other:?}"),
        };
        assert!(reference > 0.05, "{reference}");
        assert!((exact - reference).abs() <= MARGIN_ACCURACY * reference);
        // A lower bound, within the accuracy, proven by its own multipliers.
        assert!(
            margin <= reference * (1.0 + 1e-9),
            "{margin} vs {reference}"
        );
        assert!(
            margin >= reference * (1.0 - ROUGH_ACCURACY),
            "{margin} vs {reference}"
        );
        let check = crate::planner::lp::certificate::check(
            &lp.lp,
            &lp.variable_bounds,
            &lp.rebuild_certificate(&dual),
        );
        assert!(check.proven, "{check:?}");
        assert!(
            iterations < exact_iterations,
            "{iterations} rough against {exact_iterations}"
        );
    }

    #[test]
    fn agrees_with_clarabel_on_the_paper_case() {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.1;
        for n in [60, 76, 77, 90] {
            let (fast, reference) = margins(&p, n);
            let allowed = (MARGIN_ACCURACY * reference.abs()).max(1e-7);
            assert!(
                (fast - reference).abs() < allowed,
                "N = {n}: {fast} vs {reference}"
            );
        }
    }
}
