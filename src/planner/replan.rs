//! Replanning in the loop: a [`Replanner`] is made once for a crane, its limits and its
//! target, then asked every cycle for the next set-point, from the state measured then.
//!
//! Each replan is a minimum-time plan from the measured state `(x, v, θ, ω)` (both angles
//! and rates on the double pendulum, and the current acceleration `a` in the jerk model, so
//! that the new plan starts where the trolley is: the jerk limit holds across the join),
//! certified and verified as every plan is. It is
//! warm-started from the plan it replaces: that plan, shifted by the `m` samples since it
//! began, arrives in `N − m` samples from where the crane should be now, so the search
//! decides `N − m` and `N − m − 1` first ([`PlanSettings::horizon_hint`]); when the crane is
//! where the old plan said, those two LPs are the whole search.
//!
//! Between replans ([`Replanner::follow`]) the set-points come from the plan being followed.
//! A replan that does not answer in time (a deadline, [`Replanner::with_deadline`]) or at
//! all keeps the plan it has and says so ([`ReplanStatus::Kept`]).
//!
//! A measured state outside the limits (a gust pushed the swing past its limit, an operator
//! drove faster than the limit) has no plan within them: the replanner loosens each limit the
//! state breaks to the measured value plus [`RELAXATION_ROOM`]. A state within the limits
//! may still have no plan within them (the swing at its limit and growing): then the margin
//! LP at the previous plan's remaining horizon, solved to its optimum, says by how much every
//! limit must loosen, `t*`, and the replanner plans within limits `1 + t* (1 +`
//! [`RELAXATION_ROOM`]`)` times the full ones. Either way it says which limits it loosened
//! ([`ReplanStatus::Relaxed`]), and the next replan is held to the full limits again.
//!
//! With thresholds ([`Replanner::with_thresholds`]) a replan is made only when the measured
//! state is farther from where the plan being followed says the crane is now than a
//! threshold in some component; otherwise the plan is followed ([`ReplanStatus::Followed`]).
//! A noisy measurement needs them: replanning the minimum time from every noisy sample
//! answers the noise, every sample, with a new move.
//!
//! A measured state at the target already ([`AT_TARGET`]) is held, not planned: the plan
//! would be a move of the size of rounding ([`ReplanStatus::AtTarget`]).
//!
//! With hoisting the replanner counts the set-points it has handed out, `m`: the measured
//! state is `m T` after the problem's start on the hoist moves' clock, and the replan plans
//! on their profile from then on ([`HoistClock`], `crane.rope_length` the length then). A
//! measured rope length off that profile by more than [`ROPE_TOLERANCE`] keeps the plan.
//!
//! A replan searches at most [`CAP_FACTOR`] times the previous plan's remaining horizon,
//! plus [`CAP_PERIODS`] pendulum periods (never more than the problem's own cap): in the
//! loop a plan much slower than the one it replaces is no answer, and proving that none
//! exists up to the problem's cap would cost the cycle.

use crate::crane::hoisting::StageMaps;
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::numbers::approx;
use crate::planner::lp::warm_start::{StageMultipliers, WarmStart};
use crate::planner::plan::{
    decide_horizon, plan_warm, plan_with, HorizonAnswer, Status, Unplanned,
};
use crate::planner::search::{Solve, WARM_START};
use crate::planner::settings::PlanSettings;
use crate::problem::{HoistClock, Limits, Problem, Target};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How far above a broken limit the measured value the relaxed limit is (relative).
pub const RELAXATION_ROOM: f64 = 0.01;
/// The most a relaxed swing limit becomes (rad): below π/2, as the schema's rule wants.
pub const MAX_RELAXED_SWING: f64 = 1.5;
/// A replan's cap on the horizon, in remaining horizons of the plan it replaces (module
/// docs).
pub const CAP_FACTOR: f64 = 2.0;
/// A measured state is at the target when each component is within this fraction of its
/// scale of the target's: the velocity of `v_max`, the angle of `θ_max`, the rate of
/// `θ_max w`, the acceleration of `a_max`, the position of `max(1 m, |x_f|)`.
pub const AT_TARGET: f64 = 1e-9;
/// A replan's cap on the horizon, beyond [`CAP_FACTOR`], in pendulum periods.
pub const CAP_PERIODS: f64 = 2.0;
/// How far (relative) a measured rope length may be from the hoist moves' profile.
pub const ROPE_TOLERANCE: f64 = 1e-3;

/// The crane's state measured at a replanning instant (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measured {
    /// Trolley position `x` (m).
    pub position: f64,
    /// Trolley velocity `v` (m/s).
    pub velocity: f64,
    /// Rope angle `θ` (rad); the hook's on the double pendulum.
    pub swing_angle: f64,
    /// Rope angle rate `ω` (rad/s); the hook's on the double pendulum.
    pub swing_rate: f64,
    /// The payload's angle `θ2` (rad) on the double pendulum (`swing_angle` is then the
    /// hook's); 0 on a single pendulum.
    pub swing_angle2: f64,
    /// The payload's rate `ω2` (rad/s) on the double pendulum; 0 on a single pendulum.
    pub swing_rate2: f64,
    /// Trolley acceleration `a` (m/s²): the jerk model starts its plan from it; the
    /// acceleration model ignores it.
    pub acceleration: f64,
    /// With hoisting, the rope length `l` (m) measured: the plan follows the hoist moves'
    /// profile, so a length off it by more than [`ROPE_TOLERANCE`] keeps the plan (the hoist
    /// is not where its moves say). `None`: not measured.
    pub rope_length: Option<f64>,
}

impl Measured {
    /// The state `trajectory` has at sample `k`: what a crane on that plan is measured as
    /// (both angles on the double pendulum; the acceleration, which only the jerk model
    /// reads; no rope length).
    pub fn at_sample(trajectory: &Trajectory, k: usize) -> Self {
        let payload = |column: &Option<Vec<f64>>| column.as_ref().map_or(0.0, |c| c[k]);
        Measured {
            position: trajectory.x[k],
            velocity: trajectory.v[k],
            swing_angle: trajectory.theta[k],
            swing_rate: trajectory.omega[k],
            swing_angle2: payload(&trajectory.theta2),
            swing_rate2: payload(&trajectory.omega2),
            acceleration: trajectory.a[k],
            rope_length: None,
        }
    }
}

/// What the trolley should do over the next sample: the plan's state at its end and the
/// input held until then.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    /// `x` at the end of the next sample (m).
    pub position: f64,
    /// `v` at the end of the next sample (m/s).
    pub velocity: f64,
    /// The model's input over the next sample: the acceleration (m/s²), or the jerk (m/s³)
    /// in the jerk model.
    pub input: f64,
}

/// How a replan went.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ReplanStatus {
    /// A new minimum-time plan from the measured state, within the limits.
    Planned,
    /// The measured state is the target's ([`AT_TARGET`]): it is held.
    AtTarget,
    /// The measured state is within the thresholds of the plan's: it is followed.
    Followed,
    /// A new plan within limits loosened to what the measured state breaks.
    Relaxed {
        /// Which limits were loosened, each with the value used (`limits.swing_angle`, ...).
        loosened: Vec<(&'static str, f64)>,
    },
    /// No new plan (the deadline passed, or no plan exists): the previous plan goes on.
    Kept {
        /// Why.
        reason: KeptReason,
    },
}

/// Why a replan kept the plan it had.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KeptReason {
    /// The measured rope length is off the hoist moves' profile by more than
    /// [`ROPE_TOLERANCE`]: the plan follows the profile.
    #[error(
        "the measured rope length {} m is off the hoist moves' {} m at t = {} s: the plan \
         follows their profile",
        approx(*measured), approx(*profile), approx(*time)
    )]
    RopeOffProfile {
        /// The measured length (m).
        measured: f64,
        /// The profile's length then (m).
        profile: f64,
        /// The time on the hoist moves' clock (s).
        time: f64,
    },
    /// No plan from the measured state: nothing arrives within the replan's cap, even within
    /// the limits the margin LP loosened; no usable answer (the deadline passed, or the
    /// solvers failed); or a refused problem (a measured value out of the range rule).
    #[error(transparent)]
    Unplanned(Unplanned),
}

/// One cycle's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Replan {
    /// How it went.
    pub status: ReplanStatus,
    /// The next set-point; `None` when there is no plan to follow at all.
    pub setpoint: Option<Setpoint>,
    /// The samples left in the plan being followed, after this cycle.
    pub remaining_samples: usize,
    /// The horizons this replan decided: the LPs it solved, with those its warm start
    /// decided.
    pub lp_solves: usize,
    /// Of `lp_solves`, those the warm start decided without an LP: the plan followed, moved
    /// on and landed, verified at its remaining horizon, or its certificate, moved on,
    /// proven at the one below ([`crate::planner::lp::warm_start`]).
    pub warm_started: usize,
    /// Its wall time.
    pub solve_time: Duration,
}

/// How far the measured state may be from the plan's before a replan is made (SI units,
/// radians; `f64::INFINITY`: never for that component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Position (m).
    pub position: f64,
    /// Velocity (m/s).
    pub velocity: f64,
    /// Swing angle (rad).
    pub swing_angle: f64,
    /// Swing rate (rad/s).
    pub swing_rate: f64,
}

/// The plan being followed and how far along it is.
#[derive(Debug, Clone)]
struct Followed {
    trajectory: Trajectory,
    inputs: Vec<f64>,
    /// The samples of it already handed out.
    done: usize,
    /// `T` (s).
    period: f64,
    /// The multipliers of its certificate at one sample less, if an LP's proved it.
    multipliers: Option<StageMultipliers>,
}

impl Followed {
    /// The set-point of sample `done`, and one sample further along; after the plan's end its
    /// final state held with zero input (at rest, or moving on at a velocity target's speed).
    fn next(&mut self) -> Setpoint {
        let k = self.done;
        let n = self.trajectory.samples();
        self.done += 1;
        match self.inputs.get(k) {
            Some(&input) => Setpoint {
                position: self.trajectory.x[k + 1],
                velocity: self.trajectory.v[k + 1],
                input,
            },
            None => {
                let (x, v) = (self.trajectory.x[n], self.trajectory.v[n]);
                Setpoint {
                    position: x + v * (k + 1 - n) as f64 * self.period,
                    velocity: v,
                    input: 0.0,
                }
            }
        }
    }

    fn remaining(&self) -> usize {
        self.inputs.len().saturating_sub(self.done)
    }

    /// The plan and its certificate from the sample the crane is at on
    /// ([`crate::planner::lp::warm_start`]).
    fn warm_start(&self) -> WarmStart {
        WarmStart {
            inputs: self.inputs[self.done.min(self.inputs.len())..].to_vec(),
            multipliers: self.multipliers.as_ref().and_then(|m| m.shifted(self.done)),
            stages: None,
        }
    }
}

/// A planner for one crane, called every cycle (module docs).
#[derive(Debug, Clone)]
pub struct Replanner {
    problem: Problem,
    settings: PlanSettings,
    followed: Option<Followed>,
    thresholds: Option<Thresholds>,
    /// Set-points handed out since the first call: the samples since the problem's start,
    /// which is where the hoist moves' clock is.
    elapsed: usize,
    /// With hoisting, the rope's stage maps from the problem's start, made once: a replan
    /// `m` samples on takes them from sample `m` ([`StageMaps::from_sample`]).
    stages: Option<Arc<StageMaps>>,
}

impl Replanner {
    /// A replanner for `problem`'s crane, limits, target and planner settings (its start is
    /// replaced by each measured state), planning with `settings`. Errors for an invalid
    /// problem or settings.
    pub fn new(problem: &Problem, settings: &PlanSettings) -> Result<Self, Error> {
        problem.validate()?;
        settings.validate()?;
        Ok(Replanner {
            problem: problem.clone(),
            settings: settings.clone(),
            followed: None,
            thresholds: None,
            elapsed: 0,
            stages: problem.hoists().then(|| Arc::new(StageMaps::of(problem))),
        })
    }

    /// Gives up a replan after `deadline` and keeps the previous plan.
    pub fn with_deadline(mut self, deadline: Duration) -> Self {
        self.settings.time_limit = Some(deadline);
        self
    }

    /// Replans only when the measured state is farther than `thresholds` from the plan's
    /// (module docs); without, every call replans.
    pub fn with_thresholds(mut self, thresholds: Thresholds) -> Self {
        self.thresholds = Some(thresholds);
        self
    }

    /// Whether `m` is within the thresholds of where the plan followed is now.
    fn on_plan(&self, m: &Measured) -> bool {
        let (Some(t), Some(f)) = (&self.thresholds, &self.followed) else {
            return false;
        };
        let k = f.done.min(f.trajectory.samples());
        let plan = Measured::at_sample(&f.trajectory, k);
        // After its end the plan moves on at its last speed.
        let ahead = (f.done - k) as f64 * f.period;
        (m.position - (plan.position + plan.velocity * ahead)).abs() <= t.position
            && (m.velocity - plan.velocity).abs() <= t.velocity
            && (m.swing_angle - plan.swing_angle).abs() <= t.swing_angle
            && (m.swing_rate - plan.swing_rate).abs() <= t.swing_rate
            && (m.swing_angle2 - plan.swing_angle2).abs() <= t.swing_angle
            && (m.swing_rate2 - plan.swing_rate2).abs() <= t.swing_rate
    }

    /// A new target for the next replans. Errors (and keeps the old one) when the problem
    /// with it is invalid.
    pub fn set_target(&mut self, target: Target) -> Result<(), Error> {
        self.change(|p| p.target = target)
    }

    /// New limits for the next replans. Errors (and keeps the old ones) when the problem with
    /// them is invalid.
    pub fn set_limits(&mut self, limits: Limits) -> Result<(), Error> {
        self.change(|p| p.limits = limits)
    }

    /// Applies `change` to the problem when the result, from rest, is valid.
    fn change(&mut self, change: impl FnOnce(&mut Problem)) -> Result<(), Error> {
        let mut changed = self.problem.clone();
        change(&mut changed);
        let start = std::mem::take(&mut changed.start);
        changed.validate()?;
        changed.start = start;
        self.problem = changed;
        Ok(())
    }

    /// The plan being followed, from its start, if any.
    pub fn plan(&self) -> Option<&Trajectory> {
        self.followed.as_ref().map(|f| &f.trajectory)
    }

    /// The samples of the plan being followed already handed out.
    pub fn progress(&self) -> usize {
        self.followed.as_ref().map_or(0, |f| f.done)
    }

    /// The next set-point of the plan being followed, without replanning.
    pub fn follow(&mut self) -> Option<Setpoint> {
        let next = self.followed.as_mut().map(Followed::next);
        self.elapsed += usize::from(next.is_some());
        next
    }

    /// The problem from the state `measured`, `elapsed` samples after the problem's start:
    /// with hoisting, on the hoist moves' clock from then on ([`HoistClock`]). Errors when
    /// the measured rope is off the moves' profile.
    fn problem_at(&self, m: &Measured) -> Result<Problem, KeptReason> {
        let mut problem = self.problem.clone();
        let s = &mut problem.start;
        s.position = m.position;
        s.velocity = m.velocity;
        s.swing_angle = m.swing_angle;
        s.swing_rate = m.swing_rate;
        s.swing_angle2 = m.swing_angle2;
        s.swing_rate2 = m.swing_rate2;
        s.acceleration = match problem.limits.jerk {
            Some(_) => m.acceleration,
            None => 0.0,
        };
        if problem.hoists() {
            let base = self.problem.hoist_clock.unwrap_or(HoistClock {
                initial_length: self.problem.crane.rope_length,
                time: 0.0,
            });
            let time = base.time + self.elapsed as f64 * problem.planner.sample_period;
            let length = self.problem.rope_profile().length(time - base.time);
            if let Some(l) = m
                .rope_length
                .filter(|l| (l - length).abs() > ROPE_TOLERANCE * length)
            {
                return Err(KeptReason::RopeOffProfile {
                    measured: l,
                    profile: length,
                    time,
                });
            }
            problem.crane.rope_length = length;
            problem.hoist_clock = Some(HoistClock { time, ..base });
        }
        Ok(problem)
    }

    /// Whether `measured` is the target's state ([`AT_TARGET`]).
    fn at_target(&self, m: &Measured) -> bool {
        let p = &self.problem;
        let l = &p.limits;
        let near = |value: f64, scale: f64| value.abs() <= AT_TARGET * scale;
        let position = p
            .target
            .position
            .is_none_or(|x_f| near(m.position - x_f, x_f.abs().max(1.0)));
        let acceleration = p.limits.jerk.is_none() || near(m.acceleration, l.acceleration);
        position
            && acceleration
            && near(m.velocity - p.target.end_velocity(), l.velocity)
            && near(m.swing_angle, l.swing_angle)
            && near(m.swing_rate, l.swing_angle * p.swing_frequency())
            && near(m.swing_angle2, l.swing_angle)
            && near(m.swing_rate2, l.swing_angle * p.swing_frequency())
    }

    /// Plans from `measured` (module docs) and returns the next set-point.
    pub fn replan(&mut self, measured: &Measured) -> Replan {
        let started = Instant::now();
        if self.on_plan(measured) {
            return self.answer(ReplanStatus::Followed, 0, started);
        }
        if self.at_target(measured) {
            let mut held = Trajectory::with_capacity(1, self.problem.limits.jerk.is_some());
            let state = crate::crane::closed_form::CraneState {
                x: measured.position,
                v: measured.velocity,
                ..Default::default()
            };
            held.push(0.0, &state, 0.0);
            self.followed = Some(Followed {
                trajectory: held,
                inputs: Vec::new(),
                done: 0,
                period: self.problem.planner.sample_period,
                multipliers: None,
            });
            return self.answer(ReplanStatus::AtTarget, 0, started);
        }
        let mut problem = match self.problem_at(measured) {
            Ok(problem) => problem,
            Err(reason) => return self.answer(ReplanStatus::Kept { reason }, 0, started),
        };
        let mut loosened = relax_to_start(&mut problem);
        let mut settings = self.settings.clone();
        let hint = self.followed.as_ref().map(Followed::remaining);
        settings.horizon_hint = hint;
        if let Some(n) = hint {
            let t = problem.planner.sample_period;
            let period = std::f64::consts::TAU / problem.swing_frequency();
            let cap = CAP_FACTOR * n as f64 * t + CAP_PERIODS * period;
            problem.planner.max_duration = Some(cap.min(problem.max_duration()));
        }
        let warm = self.followed.as_ref().map(|f| WarmStart {
            stages: self.stages.as_ref().map(|m| m.from_sample(self.elapsed)),
            ..f.warm_start()
        });
        let mut planned = match &warm {
            Some(warm) => plan_warm(&problem, &settings, warm),
            None => plan_with(&problem, &settings),
        };
        let mut lp_solves = planned.as_ref().map_or(0, |p| p.stats.lp_solves);
        let warm_started = planned.as_ref().map_or(0, |p| {
            let warm = |s: &&Solve| s.backend == WARM_START && s.feasible.is_some();
            p.stats.solves.iter().filter(warm).count()
        });
        let no_plan = matches!(&planned, Ok(plan) if plan.status() == Status::Infeasible);
        if let (true, Some(n)) = (no_plan, hint.filter(|&n| n > 0)) {
            if let Some((relaxed, shortfall)) = relax_by_shortfall(&problem, &settings, n) {
                lp_solves += 1;
                planned = plan_with(&relaxed, &settings);
                lp_solves += planned.as_ref().map_or(0, |p| p.stats.lp_solves);
                loosened = vec![("every limit", 1.0 + shortfall)];
            }
        }
        let status = match Unplanned::optimal(&planned) {
            Ok(optimal) => {
                self.followed = Some(Followed {
                    trajectory: optimal.trajectory.clone(),
                    inputs: optimal.inputs.clone(),
                    done: 0,
                    period: problem.planner.sample_period,
                    multipliers: optimal
                        .certificate
                        .infeasibility
                        .as_ref()
                        .and_then(|evidence| evidence.multipliers.clone()),
                });
                match loosened.is_empty() {
                    true => ReplanStatus::Planned,
                    false => ReplanStatus::Relaxed { loosened },
                }
            }
            Err(why) => ReplanStatus::Kept {
                reason: KeptReason::Unplanned(why),
            },
        };
        let mut answer = self.answer(status, lp_solves, started);
        answer.warm_started = warm_started;
        answer
    }

    /// This cycle's answer: `status`, the next set-point of the plan now followed, and what
    /// the replan cost since `started`.
    fn answer(&mut self, status: ReplanStatus, lp_solves: usize, started: Instant) -> Replan {
        let setpoint = self.follow();
        Replan {
            status,
            setpoint,
            remaining_samples: self.followed.as_ref().map_or(0, Followed::remaining),
            lp_solves,
            warm_started: 0,
            solve_time: started.elapsed(),
        }
    }
}

/// `problem` with every limit loosened by the shortfall `t*` of its margin LP at `samples`
/// (module docs), and `t* (1 + RELAXATION_ROOM)`; `None` when that LP gives none.
fn relax_by_shortfall(
    problem: &Problem,
    settings: &PlanSettings,
    samples: usize,
) -> Option<(Problem, f64)> {
    let answer = decide_horizon(problem, settings, samples).ok()?.ok()?;
    let HorizonAnswer::Infeasible(evidence) = answer else {
        return None;
    };
    let shortfall = evidence.limit_shortfall? * (1.0 + RELAXATION_ROOM);
    let scale = 1.0 + shortfall;
    let mut relaxed = problem.clone();
    let l = &mut relaxed.limits;
    l.swing_angle = (l.swing_angle * scale).min(MAX_RELAXED_SWING);
    l.velocity *= scale;
    l.acceleration *= scale;
    l.jerk = l.jerk.map(|j| j * scale);
    relaxed.planner.max_duration = Some(samples as f64 * problem.planner.sample_period);
    Some((relaxed, shortfall))
}

/// Loosens every limit `problem`'s start breaks to the start's value plus
/// [`RELAXATION_ROOM`]; returns the limits loosened, with their new values.
fn relax_to_start(problem: &mut Problem) -> Vec<(&'static str, f64)> {
    let s = problem.start;
    let l = &mut problem.limits;
    let mut loosened = Vec::new();
    let swing = s.swing_angle.abs().max(s.swing_angle2.abs());
    let widen = |value: f64| value * (1.0 + RELAXATION_ROOM);
    if swing > l.swing_angle {
        l.swing_angle = widen(swing).min(MAX_RELAXED_SWING);
        loosened.push(("limits.swing_angle", l.swing_angle));
    }
    let speed = s.velocity.abs().max(problem.target.end_velocity().abs());
    if speed > l.velocity {
        l.velocity = widen(speed);
        loosened.push(("limits.velocity", l.velocity));
    }
    if l.jerk.is_some() && s.acceleration.abs() > l.acceleration {
        l.acceleration = widen(s.acceleration.abs());
        loosened.push(("limits.acceleration", l.acceleration));
    }
    loosened
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::paper_simulation;

    fn at_start(p: &Problem) -> Measured {
        Measured {
            position: p.start.position,
            ..Measured::default()
        }
    }

    #[test]
    fn a_crane_where_the_plan_said_is_replanned_in_the_two_lps_of_the_hint() {
        let p = paper_simulation();
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        let first = r.replan(&at_start(&p));
        assert_eq!(first.status, ReplanStatus::Planned);
        assert_eq!(first.remaining_samples, 383);
        // Ten samples on, exactly where the plan said: N* is the rest of the plan.
        for _ in 0..9 {
            r.follow();
        }
        let tr = r.plan().unwrap().clone();
        let k = r.progress();
        assert_eq!(k, 10);
        let there = Measured::at_sample(&tr, k);
        let again = r.replan(&there);
        assert_eq!(again.status, ReplanStatus::Planned);
        assert_eq!(again.remaining_samples + 1, 384 - 10);
        assert_eq!(again.lp_solves, 2, "the hint and the one below it");
        assert_eq!(
            again.warm_started, 2,
            "both by the plan and certificate moved on"
        );
        // Pushed off the plan, the moved plan breaks the swing limit and an LP answers; the
        // moved certificate still proves the horizon below.
        for _ in 0..9 {
            r.follow();
        }
        let tr = r.plan().unwrap().clone();
        let mut pushed = Measured::at_sample(&tr, r.progress());
        pushed.swing_angle += 0.005;
        let cold = {
            let mut p = p.clone();
            p.start.position = pushed.position;
            p.start.velocity = pushed.velocity;
            p.start.swing_angle = pushed.swing_angle;
            p.start.swing_rate = pushed.swing_rate;
            plan_with(&p, &PlanSettings::default()).unwrap()
        };
        let replanned = r.replan(&pushed);
        assert_eq!(replanned.status, ReplanStatus::Planned);
        let n_star = cold.optimal().unwrap().certificate.samples;
        assert_eq!(
            replanned.remaining_samples + 1,
            n_star,
            "the cold plan's minimum"
        );
        assert!(
            replanned.warm_started < replanned.lp_solves,
            "{replanned:?}"
        );
    }

    #[test]
    fn a_state_beyond_the_swing_limit_is_planned_within_the_loosened_limit() {
        let p = paper_simulation();
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        let pushed = Measured {
            swing_angle: 0.12,
            ..at_start(&p)
        };
        let answer = r.replan(&pushed);
        match &answer.status {
            ReplanStatus::Relaxed { loosened } => {
                assert_eq!(loosened.len(), 1);
                assert_eq!(loosened[0].0, "limits.swing_angle");
                assert!((loosened[0].1 - 0.1212).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        // Back within the limits, the full limits hold again.
        let calm = r.replan(&at_start(&p));
        assert_eq!(calm.status, ReplanStatus::Planned);
    }

    #[test]
    fn a_new_target_or_new_limits_apply_from_the_next_replan_and_bad_ones_are_refused() {
        let p = paper_simulation();
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        r.replan(&at_start(&p));
        assert!(
            r.set_target(Target::moving_at(3.0)).is_err(),
            "above the 2 m/s limit"
        );
        r.set_target(Target::at(5.0)).unwrap();
        r.replan(&at_start(&p));
        let tr = r.plan().unwrap();
        assert!((tr.x[tr.samples()] - 5.0).abs() < 1e-9);
        let mut slower = p.limits;
        slower.velocity = 1.0;
        r.set_limits(slower).unwrap();
        r.replan(&at_start(&p));
        assert!(r.plan().unwrap().v.iter().all(|v| v.abs() <= 1.0 + 1e-9));
        let mut broken = p.limits;
        broken.acceleration = -1.0;
        assert!(r.set_limits(broken).is_err());
    }

    #[test]
    fn a_deadline_that_passes_keeps_the_previous_plan() {
        let p = paper_simulation();
        let mut r = Replanner::new(&p, &PlanSettings::default()).unwrap();
        r.replan(&at_start(&p));
        let before = r.plan().unwrap().clone();
        let mut late = r.with_deadline(Duration::from_nanos(1));
        let answer = late.replan(&Measured {
            position: 0.5,
            ..Measured::default()
        });
        match &answer.status {
            ReplanStatus::Kept {
                reason: KeptReason::Unplanned(Unplanned::SolverFailure(failure)),
            } => assert!(
                matches!(
                    failure.cause,
                    crate::planner::search::FailureCause::TimeLimit(_)
                ),
                "{failure}"
            ),
            other => panic!("{other:?}"),
        }
        assert_eq!(late.plan(), Some(&before));
        // The previous plan's second sample: one was handed out before.
        let sp = answer.setpoint.unwrap();
        assert_eq!(sp.position, before.x[2]);
        assert_eq!(answer.remaining_samples, 384 - 2);
    }
}
