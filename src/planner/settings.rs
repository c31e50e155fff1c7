//! How to plan: the method, the limits on the work one plan may take, and who hears about its
//! progress. One struct with a documented default per field and [`PlanSettings::validate`];
//! no constants to edit and no environment variables.
//!
//! Progress is a stream of [`Event`]s to an [`Observer`]: every LP solved (with its horizon,
//! its backend and its answer), every interior-point iteration, every linearization of the
//! nonlinear refinement. The command line prints them with `--verbose` and draws a progress
//! line from them on a terminal; a library user passes a closure.
//!
//! ```
//! use craneplan::planner::settings::{Event, PlanSettings};
//! use std::sync::Arc;
//! let mut settings = PlanSettings::default();
//! settings.observer = Some(Arc::new(|e: &Event| {
//!     if let Event::Lp { samples, feasible, .. } = e {
//!         eprintln!("N = {samples}: {feasible:?}");
//!     }
//! }));
//! assert!(settings.validate().is_ok());
//! ```

use crate::error::Error;
use std::sync::Arc;
use std::time::Duration;

/// Default [`PlanSettings::max_lp_solves`]: far above what any plan needs (4-13 LPs for the
/// search, up to a few hundred linearizations for a nonlinear plan), and a bound on the
/// work of one that would not end otherwise.
pub const DEFAULT_MAX_LP_SOLVES: usize = 600;

/// Default [`PlanSettings::max_fallback_size`]: about 7 s of Clarabel here.
pub const DEFAULT_MAX_FALLBACK_SIZE: usize = 1_600_000;

/// Default [`PlanSettings::max_lp_size`]: the structured interior-point method needed about
/// 80 bytes and 1 µs per nonzero on an LP of 9.2 million (a 10 042-sample jerk-model horizon
/// held at 64 check points per sample: 9 s, 750 MB), so an LP of this size stays within
/// about 650 MB and 8 s. The paper's cases at their 50 000-sample cap have 1-2 million.
pub const DEFAULT_MAX_LP_SIZE: usize = 8_000_000;

/// Which LP solver and which search plan a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Method {
    /// The structured interior-point method ([`crate::planner::lp::structured`]), with
    /// Clarabel answering any LP it fails or whose answer fails its check, and the secant
    /// search (`planner::search::secant`).
    #[default]
    Fast,
    /// Clarabel on every LP (at tighter tolerances for an answer that fails its check) and
    /// plain bisection: the straightforward path, kept as the reference the fast one is
    /// checked against.
    Reference,
}

impl Method {
    /// The name used on the command line and in reports: `fast`, `reference`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Fast => "fast",
            Method::Reference => "reference",
        }
    }
}

/// What happened during planning, as it happens.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Event {
    /// The search starts: the least horizon not ruled out, and the cap.
    Search {
        /// The lower bound on `N*` (samples).
        lower_bound: usize,
        /// The cap `max_duration / T` (samples).
        max_samples: usize,
    },
    /// One LP answered (or failed) and was checked.
    Lp {
        /// Its horizon `N` (samples of its own grid).
        samples: usize,
        /// Whether it was the coarse calibration LP of the secant search.
        coarse: bool,
        /// The backend that answered.
        backend: &'static str,
        /// `Some(true)` feasible (and verified), `Some(false)` infeasible, `None` failed.
        feasible: Option<bool>,
        /// The margin `t` it reported, when it reported one.
        margin: Option<f64>,
        /// Why the answer was not usable, when it was not.
        problem: Option<String>,
        /// Wall time of the solve and its check.
        elapsed: Duration,
    },
    /// One interior-point iteration of the structured backend.
    Iteration {
        /// The LP's horizon (samples).
        samples: usize,
        /// 0-based.
        iteration: usize,
        /// The current margin `t`.
        margin: f64,
        /// The complementarity `μ`.
        mu: f64,
    },
    /// One linearization of the nonlinear refinement.
    Linearization {
        /// Its horizon (samples).
        samples: usize,
        /// The margin of its LP.
        margin: f64,
        /// The largest input change from the previous one, relative to the input limit.
        change: f64,
    },
}

/// Receives [`Event`]s. Any `Fn(&Event) + Send + Sync` closure is one.
pub trait Observer: Send + Sync {
    /// Called for every event, on the thread that has it (the search may solve two LPs at
    /// once).
    fn notify(&self, event: &Event);
}

impl<F: Fn(&Event) + Send + Sync> Observer for F {
    fn notify(&self, event: &Event) {
        self(event)
    }
}

/// How to plan.
#[derive(Clone)]
#[non_exhaustive]
pub struct PlanSettings {
    /// The LP backends and the search; default [`Method::Fast`].
    pub method: Method,
    /// Most LPs one plan may solve, the search's and the refinement's together (each backend
    /// asked counts); beyond it the plan is a solver failure. Default
    /// [`DEFAULT_MAX_LP_SOLVES`]; at least 1.
    pub max_lp_solves: usize,
    /// Wall time one plan may take; past it the plan is a solver failure. Default `None`: the
    /// work is bounded by `max_lp_solves`, `max_lp_size`, `max_fallback_size` and the
    /// horizon cap.
    pub time_limit: Option<Duration>,
    /// The nonzeros of all the LPs one plan may pass to a backend after the first, together;
    /// past it a backend's failure is the plan's. Default [`DEFAULT_MAX_FALLBACK_SIZE`]: the
    /// fallback's time grows with its LPs' size, and this keeps a plan within seconds.
    pub max_fallback_size: usize,
    /// Most nonzeros of any one LP; a horizon whose LP would be larger is not built, and the
    /// plan is a solver failure. Default [`DEFAULT_MAX_LP_SIZE`]: memory and time grow with
    /// the LP's size (a horizon at the cap with limits held at 64 check points per sample
    /// would otherwise need gigabytes).
    pub max_lp_size: usize,
    /// Receives progress events; default `None`.
    pub observer: Option<Arc<dyn Observer>>,
    /// A horizon likely to be `N*` (samples), such as a replanner's previous plan shifted by
    /// the samples since it began: the search decides it and the one below it first (both for
    /// their sign, on two threads), and when they bracket `N*` it is done in those two LPs.
    /// A wrong hint costs those two LPs and changes no answer. Default `None`.
    pub horizon_hint: Option<usize>,
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            method: Method::Fast,
            max_lp_solves: DEFAULT_MAX_LP_SOLVES,
            time_limit: None,
            max_fallback_size: DEFAULT_MAX_FALLBACK_SIZE,
            max_lp_size: DEFAULT_MAX_LP_SIZE,
            observer: None,
            horizon_hint: None,
        }
    }
}

impl std::fmt::Debug for PlanSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanSettings")
            .field("method", &self.method)
            .field("max_lp_solves", &self.max_lp_solves)
            .field("time_limit", &self.time_limit)
            .field("max_fallback_size", &self.max_fallback_size)
            .field("max_lp_size", &self.max_lp_size)
            .field("observer", &self.observer.as_ref().map(|_| "set"))
            .field("horizon_hint", &self.horizon_hint)
            .finish()
    }
}

impl PlanSettings {
    /// The defaults with `method`.
    pub fn with_method(method: Method) -> Self {
        PlanSettings {
            method,
            ..PlanSettings::default()
        }
    }

    /// Checks that `max_lp_solves ≥ 1` and that a time limit is positive.
    pub fn validate(&self) -> Result<(), Error> {
        if self.max_lp_solves == 0 {
            return Err(Error::invalid_option(
                "PlanSettings::max_lp_solves",
                0,
                "must be at least 1",
            ));
        }
        if let Some(limit) = self.time_limit {
            if limit.is_zero() {
                return Err(Error::invalid_option(
                    "--time-limit",
                    "0 s",
                    "must be more than 0 s",
                ));
            }
        }
        Ok(())
    }

    /// Sends `event` to the observer, if there is one.
    pub fn notify(&self, event: &Event) {
        if let Some(o) = &self.observer {
            o.notify(event);
        }
    }
}
