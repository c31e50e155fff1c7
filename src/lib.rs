//! # craneplan
//!
//! Minimum-time trajectory planning for overhead cranes under swing, velocity, acceleration
//! and jerk limits, after Zhang, Fang and Sun (IEEE TIE 2014). The folders show the pipeline,
//! from the ground up, every import running downwards:
//!
//! * [`crane`]: the physics. The linearized crane ([`crane::model`], eq. 2, 7-9, 41-43), its
//!   exact zero-order-hold discretization ([`crane::discretize`], eq. 10-11), the closed form
//!   of one interval ([`crane::closed_form`]), the nonlinear crane of eq. (1)
//!   ([`crane::nonlinear`]), the double pendulum of a swinging hook
//!   ([`crane::double_pendulum`]) and the sampled motion ([`crane::trajectory`]).
//! * [`planner`]: the feasibility LP for a horizon ([`planner::lp`], eq. 33-39), the search
//!   for the least horizon ([`planner::search`], Algorithm 1), the independent re-simulation
//!   of every answer ([`planner::verify`]), plans that hold on eq. (1) ([`planner::refine`])
//!   and the verified answer ([`planner::plan`]); moves of two axes that arrive together
//!   ([`planner::two_axes`]).
//! * [`analysis`]: rooms beside the planner that use it: continuous motions and their exact
//!   extremes, the baselines (bang-bang, ZV/ZVD input shaping), the comparison, judging
//!   recorded motions, simulating a plan on the nonlinear crane, what each limit costs and
//!   whether a required time can be met.
//! * [`io`]: problem files, reports (table, JSON, CSV), plots, whole-or-nothing writes and
//!   batches of problems.
//!
//! [`problem`] (the planning problem), [`schema`] (the problem-file format, defined once),
//! [`numbers`] (how numbers print) and [`error`] are used by every layer.
//!
//! ```no_run
//! let problem = craneplan::io::problem_file::load("examples/paper-simulation.toml".as_ref())?;
//! let plan = craneplan::plan(&problem)?;
//! println!("arrives in {:?} s", plan.arrival_time());
//! # Ok::<(), craneplan::Error>(())
//! ```

#![warn(missing_docs)]

pub mod analysis;
pub mod crane;
pub mod error;
pub mod io;
pub mod numbers;
pub mod planner;
pub mod problem;
pub mod schema;

pub use crane::model::ModelKind;
pub use crane::trajectory::Trajectory;
pub use error::Error;
pub use planner::plan::{
    decide_horizon, plan, plan_by, plan_with, HorizonAnswer, Optimal, Outcome, Plan, Stats, Status,
};
pub use planner::settings::{Method, PlanSettings};
pub use planner::two_axes::{plan_two_axes, TwoAxisPlan};
pub use problem::{Problem, TwoAxisProblem};

/// The crate's version, as reports carry it (`craneplan_version`).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
