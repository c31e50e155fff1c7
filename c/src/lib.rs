//! craneplan for C and C++: `libcraneplan_c.so` / `libcraneplan_c.a` and the header
//! `include/craneplan.h` that cbindgen writes from this file.
//!
//! A C program reads a problem (a file, or TOML text), plans it, and reads the plan: its
//! status, arrival time, samples, certificate, any trajectory column, or the whole of
//! `craneplan plan --format json`. Calls that can fail return a `CraneplanResult` (the
//! command line's exit codes) and, when the caller passes `error`, a message it frees with
//! `craneplan_string_free`. No call unwinds into C: a panic becomes
//! `CraneplanResult::InternalError`. Problems and plans are immutable once made, so any
//! thread may read them, and planning on several threads at once is safe.

use craneplan::analysis::requirement::{self, RequirementCheck};
use craneplan::error::ProblemFileError;
use craneplan::io::problem_file::{self, ProblemFile};
use craneplan::io::report::comparison::comparison_json;
use craneplan::io::report::plan_json::{plan_json_with, Answers};
use craneplan::problem::Limits;
use craneplan::{Error, Method, Plan, PlanSettings, Status};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::OnceLock;

/// What a call that can fail returns: the command line's exit codes, and one more.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CraneplanResult {
    /// Done: a problem read, or a minimum-time plan.
    Ok = 0,
    /// Planned, but no plan: nothing arrives within `planner.max_duration`, or the solvers
    /// gave no usable answer (the plan's status says which).
    NoPlan = 1,
    /// The problem, an argument or a pointer cannot be used (the message says which).
    InvalidInput = 2,
    /// A bug in craneplan, caught before it reached C.
    InternalError = 3,
}

/// How planning ended (`craneplan_plan_status`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CraneplanStatus {
    /// A minimum-time plan, verified, with its certificate.
    Optimal = 0,
    /// Nothing arrives within `planner.max_duration`.
    Infeasible = 1,
    /// No usable answer from the solvers.
    SolverFailure = 2,
}

/// The fast method (structured interior point, secant search): the default.
pub const CRANEPLAN_METHOD_FAST: u32 = 0;
/// The reference method (Clarabel on every LP, plain bisection): slower, the cross-check.
pub const CRANEPLAN_METHOD_REFERENCE: u32 = 1;

/// A single-pendulum problem as a C struct: the problem file's keys, `table_key` for
/// `table.key`, in the file's units (m, s, rad). A number that is NaN is not given: the
/// file's default applies, and a required one (`crane_rope_length`, `limits_swing_angle`,
/// `limits_velocity`, `limits_acceleration`, `planner_sample_period`, and exactly one of
/// `target_position` and `target_velocity`) is reported missing. Start from `craneplan_fields_default()`. Hoisting, `[robust]`, the
/// double pendulum and the simulation's masses are read from TOML text only.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraneplanFields {
    /// `crane.rope_length` (m).
    pub crane_rope_length: f64,
    /// `crane.gravity` (m/s²).
    pub crane_gravity: f64,
    /// `start.position` (m).
    pub start_position: f64,
    /// `start.velocity` (m/s).
    pub start_velocity: f64,
    /// `start.swing_angle` (rad).
    pub start_swing_angle: f64,
    /// `start.swing_rate` (rad/s).
    pub start_swing_rate: f64,
    /// `start.acceleration` (m/s², the jerk model).
    pub start_acceleration: f64,
    /// `target.position` (m).
    pub target_position: f64,
    /// `target.velocity` (m/s): the joystick, instead of `target_position`.
    pub target_velocity: f64,
    /// `limits.swing_angle` (rad).
    pub limits_swing_angle: f64,
    /// `limits.velocity` (m/s).
    pub limits_velocity: f64,
    /// `limits.acceleration` (m/s²).
    pub limits_acceleration: f64,
    /// `limits.jerk` (m/s³); given, the plan is in the jerk model.
    pub limits_jerk: f64,
    /// `planner.sample_period` (s).
    pub planner_sample_period: f64,
    /// `planner.max_duration` (s).
    pub planner_max_duration: f64,
    /// `planner.model = "nonlinear"` when true, `"linear"` when false.
    pub planner_nonlinear: bool,
    /// `planner.between_samples`.
    pub planner_between_samples: bool,
    /// `planner.no_overshoot`.
    pub planner_no_overshoot: bool,
}

impl CraneplanFields {
    /// The problem's tables and keys, NaN numbers left out.
    fn tree(&self) -> serde_json::Value {
        let numbers = [
            ("crane", "rope_length", self.crane_rope_length),
            ("crane", "gravity", self.crane_gravity),
            ("start", "position", self.start_position),
            ("start", "velocity", self.start_velocity),
            ("start", "swing_angle", self.start_swing_angle),
            ("start", "swing_rate", self.start_swing_rate),
            ("start", "acceleration", self.start_acceleration),
            ("target", "position", self.target_position),
            ("target", "velocity", self.target_velocity),
            ("limits", "swing_angle", self.limits_swing_angle),
            ("limits", "velocity", self.limits_velocity),
            ("limits", "acceleration", self.limits_acceleration),
            ("limits", "jerk", self.limits_jerk),
            ("planner", "sample_period", self.planner_sample_period),
            ("planner", "max_duration", self.planner_max_duration),
        ];
        let mut tree = serde_json::json!({
            "planner": {
                "model": if self.planner_nonlinear { "nonlinear" } else { "linear" },
                "between_samples": self.planner_between_samples,
                "no_overshoot": self.planner_no_overshoot,
            }
        });
        for (table, key, value) in numbers.into_iter().filter(|(.., v)| !v.is_nan()) {
            // JSON has no infinity: write it as the largest float, which the range rule
            // refuses as it would `inf`.
            let finite = value.clamp(f64::MIN, f64::MAX);
            tree[table][key] = serde_json::json!(finite);
        }
        tree
    }
}

/// Fields with nothing given: every number NaN, every switch false.
#[no_mangle]
pub extern "C" fn craneplan_fields_default() -> CraneplanFields {
    CraneplanFields {
        crane_rope_length: f64::NAN,
        crane_gravity: f64::NAN,
        start_position: f64::NAN,
        start_velocity: f64::NAN,
        start_swing_angle: f64::NAN,
        start_swing_rate: f64::NAN,
        start_acceleration: f64::NAN,
        target_position: f64::NAN,
        target_velocity: f64::NAN,
        limits_swing_angle: f64::NAN,
        limits_velocity: f64::NAN,
        limits_acceleration: f64::NAN,
        limits_jerk: f64::NAN,
        planner_sample_period: f64::NAN,
        planner_max_duration: f64::NAN,
        planner_nonlinear: false,
        planner_between_samples: false,
        planner_no_overshoot: false,
    }
}

/// A planning problem, read and validated (opaque).
pub struct CraneplanProblem {
    file: ProblemFile,
}

/// The answer to a problem (opaque): a plan, or why there is none.
pub struct CraneplanPlan {
    plan: Plan,
    limits: Limits,
    requirement: Option<RequirementCheck>,
}

/// Hands `message` to C through `error` (when not null).
fn report(error: *mut *mut c_char, message: &str) {
    if error.is_null() {
        return;
    }
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the caller passes null or a pointer to a writable `char *`.
    unsafe { *error = text.into_raw() };
}

/// Clears `error` (when not null) before a call starts.
fn clear(error: *mut *mut c_char) {
    if !error.is_null() {
        // SAFETY: as in `report`.
        unsafe { *error = ptr::null_mut() };
    }
}

/// Runs `body`, turning a panic into `CraneplanResult::InternalError` with a message.
fn guarded(
    error: *mut *mut c_char,
    body: impl FnOnce() -> Result<CraneplanResult, String>,
) -> CraneplanResult {
    clear(error);
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(result)) => result,
        Ok(Err(message)) => {
            report(error, &message);
            CraneplanResult::InvalidInput
        }
        Err(_) => {
            report(
                error,
                "craneplan: internal error (a panic); please report it",
            );
            CraneplanResult::InternalError
        }
    }
}

/// The text of a C string, or a message naming `what` when it is null or not UTF-8.
///
/// # Safety
/// `text` is null or a NUL-terminated string.
unsafe fn text<'a>(text: *const c_char, what: &str) -> Result<&'a str, String> {
    if text.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(text) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// Reads a problem through `read`, handing it to `*out`.
fn read_problem(
    out: *mut *mut CraneplanProblem,
    error: *mut *mut c_char,
    read: impl FnOnce() -> Result<ProblemFile, String>,
) -> CraneplanResult {
    if !out.is_null() {
        // SAFETY: the caller passes null or a pointer to a writable `CraneplanProblem *`.
        unsafe { *out = ptr::null_mut() };
    }
    guarded(error, || {
        if out.is_null() {
            return Err("craneplan: the problem's destination (out) is NULL".into());
        }
        let file = read()?;
        let problem = Box::into_raw(Box::new(CraneplanProblem { file }));
        // SAFETY: checked not null above.
        unsafe { *out = problem };
        Ok(CraneplanResult::Ok)
    })
}

/// The version of craneplan, e.g. `"0.1.0"` (static; do not free).
#[no_mangle]
pub extern "C" fn craneplan_version() -> *const c_char {
    static VERSION: OnceLock<CString> = OnceLock::new();
    VERSION
        .get_or_init(|| CString::new(craneplan::VERSION).unwrap_or_default())
        .as_ptr()
}

/// Reads and validates the problem file (TOML) at `path` into `*out`.
///
/// Returns `CRANEPLAN_RESULT_OK`, or `CRANEPLAN_RESULT_INVALID_INPUT` with `*out` NULL and,
/// when `error` is not NULL, `*error` the message the command line prints (free it).
///
/// # Safety
/// `path` is a NUL-terminated string; `out` points to a writable `CraneplanProblem *`;
/// `error` is NULL or points to a writable `char *`.
#[no_mangle]
pub unsafe extern "C" fn craneplan_problem_from_file(
    path: *const c_char,
    out: *mut *mut CraneplanProblem,
    error: *mut *mut c_char,
) -> CraneplanResult {
    read_problem(out, error, || {
        // SAFETY: the caller's contract.
        let path = unsafe { text(path, "craneplan: the problem file's path") }?;
        problem_file::load_with_setup(Path::new(path)).map_err(|e| e.to_string())
    })
}

/// Reads and validates a problem given as TOML text (the file's content) into `*out`; as
/// `craneplan_problem_from_file`, messages naming "problem" instead of a file.
///
/// # Safety
/// As `craneplan_problem_from_file`, with `toml` a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn craneplan_problem_from_toml(
    toml: *const c_char,
    out: *mut *mut CraneplanProblem,
    error: *mut *mut c_char,
) -> CraneplanResult {
    read_problem(out, error, || {
        // SAFETY: the caller's contract.
        let toml = unsafe { text(toml, "craneplan: the problem's TOML text") }?;
        problem_file::parse(toml).map_err(|e| in_problem(e).to_string())
    })
}

/// Reads and validates a problem given as `fields` into `*out`, with the rules and messages of
/// a problem file (naming "problem" and the key, without a line).
///
/// # Safety
/// `fields` points to a `CraneplanFields`; `out` and `error` as in
/// `craneplan_problem_from_file`.
#[no_mangle]
pub unsafe extern "C" fn craneplan_problem_from_fields(
    fields: *const CraneplanFields,
    out: *mut *mut CraneplanProblem,
    error: *mut *mut c_char,
) -> CraneplanResult {
    read_problem(out, error, || {
        // SAFETY: the caller's contract: null or a valid struct.
        let fields = unsafe { fields.as_ref() }.ok_or("craneplan: the fields are NULL")?;
        problem_file::from_tree(&fields.tree()).map_err(|e| in_problem(e).to_string())
    })
}

/// An error of a problem given as text or fields, named "problem".
fn in_problem(error: ProblemFileError) -> Error {
    Error::ProblemFile {
        path: PathBuf::from("problem"),
        error: Box::new(error),
    }
}

/// Frees a problem (NULL is allowed).
///
/// # Safety
/// `problem` is NULL or was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn craneplan_problem_free(problem: *mut CraneplanProblem) {
    if !problem.is_null() {
        // SAFETY: made by `Box::into_raw` in `read_problem`, freed once.
        drop(unsafe { Box::from_raw(problem) });
    }
}

/// Plans `problem` with `method_number` (`CRANEPLAN_METHOD_FAST` or
/// `CRANEPLAN_METHOD_REFERENCE`)
/// into `*out`.
///
/// Returns `CRANEPLAN_RESULT_OK` with a minimum-time plan, `CRANEPLAN_RESULT_NO_PLAN` with a
/// plan whose status says why there is none (both set `*out`, to free), or
/// `CRANEPLAN_RESULT_INVALID_INPUT` with `*out` NULL and the message in `*error`.
///
/// # Safety
/// `problem` was made by this library and not freed; `out` points to a writable
/// `CraneplanPlan *`; `error` is NULL or points to a writable `char *`.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan(
    problem: *const CraneplanProblem,
    method_number: u32,
    out: *mut *mut CraneplanPlan,
    error: *mut *mut c_char,
) -> CraneplanResult {
    if !out.is_null() {
        // SAFETY: the caller passes null or a pointer to a writable `CraneplanPlan *`.
        unsafe { *out = ptr::null_mut() };
    }
    guarded(error, || {
        if out.is_null() {
            return Err("craneplan: the plan's destination (out) is NULL".into());
        }
        // SAFETY: the caller's contract: null or a live problem.
        let Some(problem) = (unsafe { problem.as_ref() }) else {
            return Err("craneplan: the problem is NULL".into());
        };
        let p = &problem.file.problem;
        let settings = PlanSettings::with_method(method(method_number)?);
        let plan = craneplan::plan_with(p, &settings).map_err(|e| e.to_string())?;
        let requirement = requirement::check(p, &settings, &plan).map_err(|e| e.to_string())?;
        let result = match plan.status() {
            Status::Optimal => CraneplanResult::Ok,
            _ => CraneplanResult::NoPlan,
        };
        let plan = Box::into_raw(Box::new(CraneplanPlan {
            plan,
            limits: p.limits,
            requirement,
        }));
        // SAFETY: checked not null above.
        unsafe { *out = plan };
        Ok(result)
    })
}

/// The method of a `CRANEPLAN_METHOD_*` number.
fn method(number: u32) -> Result<Method, String> {
    match number {
        CRANEPLAN_METHOD_FAST => Ok(Method::Fast),
        CRANEPLAN_METHOD_REFERENCE => Ok(Method::Reference),
        other => Err(format!(
            "craneplan: method = {other}: must be CRANEPLAN_METHOD_FAST (0) or \
             CRANEPLAN_METHOD_REFERENCE (1)"
        )),
    }
}

/// Compares the minimum-time plan of `problem` with bang-bang control and input shaping, as
/// `craneplan compare --format json` does, into `*json` (free it with
/// `craneplan_string_free`).
///
/// Returns `CRANEPLAN_RESULT_OK`, `CRANEPLAN_RESULT_NO_PLAN` when there is no minimum-time
/// plan (`*json` still set), or `CRANEPLAN_RESULT_INVALID_INPUT` with `*json` NULL.
///
/// # Safety
/// `problem` was made by this library and not freed; `json` points to a writable `char *`;
/// `error` is NULL or points to a writable `char *`.
#[no_mangle]
pub unsafe extern "C" fn craneplan_compare(
    problem: *const CraneplanProblem,
    method_number: u32,
    json: *mut *mut c_char,
    error: *mut *mut c_char,
) -> CraneplanResult {
    if !json.is_null() {
        // SAFETY: the caller passes null or a pointer to a writable `char *`.
        unsafe { *json = ptr::null_mut() };
    }
    guarded(error, || {
        if json.is_null() {
            return Err("craneplan: the report's destination (json) is NULL".into());
        }
        // SAFETY: the caller's contract: null or a live problem.
        let problem = unsafe { problem.as_ref() }.ok_or("craneplan: the problem is NULL")?;
        let settings = PlanSettings::with_method(method(method_number)?);
        let comparison = craneplan::analysis::compare::compare(&problem.file.problem, &settings)
            .map_err(|e| e.to_string())?;
        let planned = comparison.methods.iter().any(|m| m.name == "mttp");
        let text = CString::new(comparison_json(&comparison)).map_err(|e| e.to_string())?;
        // SAFETY: checked not null above.
        unsafe { *json = text.into_raw() };
        Ok(match planned {
            true => CraneplanResult::Ok,
            false => CraneplanResult::NoPlan,
        })
    })
}

/// The plan behind a pointer, or `None` for NULL.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
unsafe fn plan_ref<'a>(plan: *const CraneplanPlan) -> Option<&'a CraneplanPlan> {
    // SAFETY: the caller's contract.
    unsafe { plan.as_ref() }
}

/// How planning ended (`CRANEPLAN_STATUS_SOLVER_FAILURE` for NULL).
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_status(plan: *const CraneplanPlan) -> CraneplanStatus {
    // SAFETY: the caller's contract.
    match unsafe { plan_ref(plan) }.map(|p| p.plan.status()) {
        Some(Status::Optimal) => CraneplanStatus::Optimal,
        Some(Status::Infeasible) => CraneplanStatus::Infeasible,
        _ => CraneplanStatus::SolverFailure,
    }
}

/// The minimum time (s), `samples * sample_period`; NaN without a plan.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_arrival_time(plan: *const CraneplanPlan) -> f64 {
    // SAFETY: the caller's contract.
    unsafe { plan_ref(plan) }
        .and_then(|p| p.plan.arrival_time())
        .unwrap_or(f64::NAN)
}

/// The least number of samples N*; 0 without a plan.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_samples(plan: *const CraneplanPlan) -> usize {
    // SAFETY: the caller's contract.
    unsafe { plan_ref(plan) }
        .and_then(|p| p.plan.optimal())
        .map_or(0, |o| o.certificate.samples)
}

/// The sample period T (s); NaN for NULL.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_sample_period(plan: *const CraneplanPlan) -> f64 {
    // SAFETY: the caller's contract.
    unsafe { plan_ref(plan) }.map_or(f64::NAN, |p| p.plan.stats.sample_period)
}

/// Whether N* − 1 samples are proven not to work (the Farkas certificate, checked
/// independently): the plan is the minimum. False without a plan.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_certified(plan: *const CraneplanPlan) -> bool {
    // SAFETY: the caller's contract.
    unsafe { plan_ref(plan) }
        .and_then(|p| p.plan.optimal())
        .and_then(|o| o.certificate.infeasibility.as_ref())
        .is_some_and(|i| i.farkas.proven)
}

/// Copies the trajectory column `name` (the JSON's names: `t`, `x`, `v`, `theta`, `omega`,
/// `a`, and `jerk`, `theta2`, `omega2`, `rope_length`, `rope_rate` where the model has them)
/// into `out`, at most `capacity` values, and returns the column's length (N* + 1). Returns
/// 0 for an unknown name, a column the plan does not have, or no plan; with `out` NULL or
/// `capacity` 0 it only returns the length.
///
/// # Safety
/// `plan` is NULL or a live plan; `name` is NULL or a NUL-terminated string; `out` is NULL
/// or points to `capacity` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_column(
    plan: *const CraneplanPlan,
    name: *const c_char,
    out: *mut f64,
    capacity: usize,
) -> usize {
    let found = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the caller's contract.
        let optimal = unsafe { plan_ref(plan) }?.plan.optimal()?;
        // SAFETY: the caller's contract.
        let name = unsafe { text(name, "name") }.ok()?;
        let tr = &optimal.trajectory;
        let column: &[f64] = match name {
            "t" => &tr.t,
            "x" => &tr.x,
            "v" => &tr.v,
            "theta" => &tr.theta,
            "omega" => &tr.omega,
            "a" => &tr.a,
            "jerk" => tr.jerk.as_deref()?,
            "theta2" => tr.theta2.as_deref()?,
            "omega2" => tr.omega2.as_deref()?,
            "rope_length" => tr.rope_length.as_deref()?,
            "rope_rate" => tr.rope_rate.as_deref()?,
            _ => return None,
        };
        if !out.is_null() && capacity > 0 {
            let n = column.len().min(capacity);
            // SAFETY: `out` holds `capacity ≥ n` doubles, by the caller's contract.
            unsafe { ptr::copy_nonoverlapping(column.as_ptr(), out, n) };
        }
        Some(column.len())
    }));
    found.ok().flatten().unwrap_or(0)
}

/// The plan as `craneplan plan --format json` writes it (free it with
/// `craneplan_string_free`); NULL for NULL.
///
/// # Safety
/// `plan` is NULL or a live plan of this library.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_json(plan: *const CraneplanPlan) -> *mut c_char {
    let json = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the caller's contract.
        let p = unsafe { plan_ref(plan) }?;
        let answers = Answers {
            requirement: p.requirement.as_ref(),
            sensitivity: None,
        };
        CString::new(plan_json_with(&p.plan, &p.limits, answers)).ok()
    }));
    json.ok()
        .flatten()
        .map_or(ptr::null_mut(), CString::into_raw)
}

/// Frees a plan (NULL is allowed).
///
/// # Safety
/// `plan` is NULL or was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn craneplan_plan_free(plan: *mut CraneplanPlan) {
    if !plan.is_null() {
        // SAFETY: made by `Box::into_raw` in `craneplan_plan`, freed once.
        drop(unsafe { Box::from_raw(plan) });
    }
}

/// Frees a string this library returned (NULL is allowed).
///
/// # Safety
/// `text` is NULL or a string of this library, not yet freed.
#[no_mangle]
pub unsafe extern "C" fn craneplan_string_free(text: *mut c_char) {
    if !text.is_null() {
        // SAFETY: made by `CString::into_raw` here, freed once.
        drop(unsafe { CString::from_raw(text) });
    }
}
