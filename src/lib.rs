//! # craneplan
//!
//! Minimum-time trajectory planning for overhead cranes under swing, velocity, acceleration
//! and jerk limits, after Zhang, Fang and Sun (IEEE TIE 2014). The pipeline, one module each:
//!
//! [`model`] (linearized crane, eq. 2, 7-9, 41-43) → [`discretize`] (exact ZOH, eq. 10-11) →
//! [`lp`] (feasibility LP for a horizon, eq. 33-39) → [`search`] (least horizon, Algorithm 1)
//! → [`verify`] (independent re-simulation) → [`mod@plan`] (the verified answer) →
//! [`output`] (table, JSON, CSV) and [`problem_file`] (TOML input).
//!
//! Rooms of their own, importing the core and never imported by it: [`motion`] (continuous
//! trolley motions) and [`metrics`] (their exact extremes), [`baselines`] (bang-bang, ZV/ZVD
//! input shaping) and [`compare`], [`evaluate`] (judging recorded motions), [`plot`], and
//! [`simulate`] (the nonlinear crane, open loop or under PD control).
//!
//! Beyond the paper: [`nonlinear`] (eq. 1 with [`rk4`]) and [`refine`] (plans that hold on the
//! nonlinear crane, by successive linearization); [`lp::intersample`] (limits between samples).
//!
//! ```no_run
//! let problem = craneplan::problem_file::load("examples/paper-simulation.toml".as_ref())?;
//! let plan = craneplan::plan(&problem)?;
//! println!("arrives in {:?} s", plan.arrival_time());
//! # Ok::<(), craneplan::Error>(())
//! ```

pub mod baselines;
pub mod closed_form;
pub mod compare;
pub mod discretize;
pub mod error;
pub mod evaluate;
pub mod lp;
pub mod metrics;
pub mod model;
pub mod motion;
pub mod nonlinear;
pub mod output;
pub mod plan;
pub mod plot;
pub mod problem;
pub mod problem_file;
pub mod refine;
pub mod rk4;
pub mod search;
pub mod simulate;
pub mod trajectory;
pub mod verify;

pub use error::Error;
pub use model::ModelKind;
pub use plan::{plan, plan_by, plan_with, Method, Plan, Status};
pub use problem::Problem;
pub use trajectory::Trajectory;
