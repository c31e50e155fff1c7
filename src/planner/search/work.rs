//! The work one plan may do, and the record of what it did: every LP solved counts against
//! [`PlanSettings::max_lp_solves`] and the time limit, is recorded as a [`Solve`], and is
//! reported to the observer as an [`Event::Lp`].
//!
//! The search may solve two LPs at once, so the count and the record are shared safely.

use super::failure::{Attempt, AttemptProblem, FailureCause};
use crate::planner::lp::SolveContext;
use crate::planner::settings::{Event, PlanSettings};
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// What an LP was solved for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Purpose {
    /// A horizon of the search.
    Search,
    /// The coarse calibration of the secant search.
    Calibration,
    /// A linearization of the nonlinear refinement.
    Refinement,
}

/// One LP solved: its horizon, what for, which backend, and what came of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Solve {
    /// Its horizon (samples of its own grid).
    pub samples: usize,
    /// What for.
    pub purpose: Purpose,
    /// The backend asked.
    pub backend: &'static str,
    /// `Some(true)`: feasible and verified; `Some(false)`: infeasible; `None`: no usable
    /// answer (the backend failed, or its plan failed verification).
    pub feasible: Option<bool>,
    /// Solved for the sign of the margin only.
    pub sign_only: bool,
}

/// The budget and the record.
pub struct Work<'a> {
    settings: &'a PlanSettings,
    started: Instant,
    deadline: Option<Instant>,
    solves: AtomicUsize,
    fallback_size: AtomicUsize,
    record: Mutex<Vec<Solve>>,
}

impl<'a> Work<'a> {
    /// A budget from `settings`, its time counted from now.
    pub fn new(settings: &'a PlanSettings) -> Self {
        let started = Instant::now();
        Work {
            settings,
            started,
            deadline: settings.time_limit.map(|limit| started + limit),
            solves: AtomicUsize::new(0),
            fallback_size: AtomicUsize::new(0),
            record: Mutex::new(Vec::new()),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &PlanSettings {
        self.settings
    }

    /// What a backend may use: the observer and the deadline.
    pub fn context(&self) -> SolveContext<'_> {
        SolveContext {
            observer: self.settings.observer.as_deref(),
            deadline: self.deadline,
        }
    }

    /// Takes one LP solve from the budget; the cause when the budget or the time is spent.
    pub fn spend(&self) -> Result<(), FailureCause> {
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            let limit = self.settings.time_limit.unwrap_or_default();
            return Err(FailureCause::TimeLimit(limit));
        }
        let before = self.solves.fetch_add(1, Ordering::SeqCst);
        if before >= self.settings.max_lp_solves {
            self.solves.fetch_sub(1, Ordering::SeqCst);
            return Err(FailureCause::LpLimit(self.settings.max_lp_solves));
        }
        Ok(())
    }

    /// Whether an LP of `size` nonzeros may be built
    /// ([`PlanSettings::max_lp_size`]).
    pub fn may_build(&self, size: usize) -> Result<(), FailureCause> {
        let limit = self.settings.max_lp_size;
        if size > limit {
            return Err(FailureCause::LpTooLarge { size, limit });
        }
        Ok(())
    }

    /// Whether backend number `position` may be asked about an LP of `size` nonzeros
    /// ([`Work::may_ask`]), taking the solve from the budget ([`Work::spend`]) when it may;
    /// `false` with the refusal added to `attempts` when it may not (the next backend is
    /// asked); the cause when the plan's budget or time is spent.
    pub fn admit(
        &self,
        position: usize,
        backend: &dyn crate::planner::lp::LpBackend,
        size: usize,
        attempts: &mut Vec<Attempt>,
    ) -> Result<bool, FailureCause> {
        if let Err(why) = self.may_ask(position, backend, size) {
            attempts.push(Attempt {
                backend: backend.name(),
                problem: AttemptProblem::Failed(why),
            });
            return Ok(false);
        }
        self.spend()?;
        Ok(true)
    }

    /// Whether backend number `position` (0 the first) may be asked about an LP of `size`
    /// nonzeros: its own limit, and for a fallback the plan's budget (taken when it may).
    pub fn may_ask(
        &self,
        position: usize,
        backend: &dyn crate::planner::lp::LpBackend,
        size: usize,
    ) -> Result<(), crate::planner::lp::LpFailure> {
        use crate::planner::lp::LpFailure;
        if let Some(limit) = backend.max_size().filter(|&limit| size > limit) {
            return Err(LpFailure::TooLarge { size, limit });
        }
        if position == 0 {
            return Ok(());
        }
        let limit = self.settings.max_fallback_size;
        let before = self.fallback_size.fetch_add(size, Ordering::SeqCst);
        if before + size > limit {
            self.fallback_size.fetch_sub(size, Ordering::SeqCst);
            return Err(LpFailure::BudgetSpent { size, limit });
        }
        Ok(())
    }

    /// Records a solve that took `elapsed`, reported `margin` and, when its answer was not
    /// usable, `problem`; tells the observer.
    pub fn record(
        &self,
        solve: Solve,
        margin: Option<f64>,
        problem: Option<String>,
        elapsed: Duration,
    ) {
        self.settings.notify(&Event::Lp {
            samples: solve.samples,
            coarse: solve.purpose == Purpose::Calibration,
            backend: solve.backend,
            feasible: solve.feasible,
            margin,
            problem,
            elapsed,
        });
        self.record
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .push(solve);
    }

    /// LPs solved so far.
    pub fn solves(&self) -> usize {
        self.solves.load(Ordering::SeqCst)
    }

    /// Time since the budget started.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// The record, in the order the solves ended.
    pub fn into_record(self) -> Vec<Solve> {
        self.record
            .into_inner()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}
