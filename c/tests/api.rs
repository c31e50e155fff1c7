//! The C functions, called as a C program calls them, against the Rust library's own answers.

use craneplan_c::*;
use std::ffi::{c_char, CStr, CString};
use std::ptr;

const PAPER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/paper-simulation.toml"
);

fn read(path: &str) -> (CraneplanResult, *mut CraneplanProblem, Option<String>) {
    let path = CString::new(path).unwrap();
    let mut problem = ptr::null_mut();
    let mut error: *mut c_char = ptr::null_mut();
    let result = unsafe { craneplan_problem_from_file(path.as_ptr(), &mut problem, &mut error) };
    (result, problem, take(error))
}

fn take(text: *mut c_char) -> Option<String> {
    if text.is_null() {
        return None;
    }
    let owned = unsafe { CStr::from_ptr(text) }
        .to_string_lossy()
        .into_owned();
    unsafe { craneplan_string_free(text) };
    Some(owned)
}

fn plan(
    problem: *const CraneplanProblem,
    method: u32,
) -> (CraneplanResult, *mut CraneplanPlan, Option<String>) {
    let mut plan = ptr::null_mut();
    let mut error: *mut c_char = ptr::null_mut();
    let result = unsafe { craneplan_plan(problem, method, &mut plan, &mut error) };
    (result, plan, take(error))
}

#[test]
fn the_papers_case_plans_in_7_68_s_certified_with_the_rust_librarys_json() {
    let (result, problem, error) = read(PAPER);
    assert_eq!((result, error), (CraneplanResult::Ok, None));
    for method in [CRANEPLAN_METHOD_FAST, CRANEPLAN_METHOD_REFERENCE] {
        let (result, p, error) = plan(problem, method);
        assert_eq!((result, error), (CraneplanResult::Ok, None));
        unsafe {
            assert_eq!(craneplan_plan_status(p), CraneplanStatus::Optimal);
            assert_eq!(craneplan_plan_samples(p), 384);
            assert!((craneplan_plan_arrival_time(p) - 7.68).abs() < 1e-12);
            assert_eq!(craneplan_plan_sample_period(p), 0.02);
            assert!(craneplan_plan_certified(p));
            let name = CString::new("x").unwrap();
            let len = craneplan_plan_column(p, name.as_ptr(), ptr::null_mut(), 0);
            assert_eq!(len, 385);
            let mut x = vec![0.0; len];
            assert_eq!(
                craneplan_plan_column(p, name.as_ptr(), x.as_mut_ptr(), len),
                len
            );
            assert!((x[len - 1] - 10.0).abs() < 1e-5 && x[0] == 0.0);
            for missing in ["jerk", "theta2", "speed"] {
                let name = CString::new(missing).unwrap();
                assert_eq!(
                    craneplan_plan_column(p, name.as_ptr(), x.as_mut_ptr(), len),
                    0
                );
            }
            let json = take(craneplan_plan_json(p)).unwrap();
            let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
            assert_eq!(doc["samples"], 384);
            assert_eq!(doc["certificate"]["farkas"]["proven"], true);
            craneplan_plan_free(p);
        }
    }
    unsafe { craneplan_problem_free(problem) };
}

#[test]
fn bad_input_is_refused_with_the_command_lines_message_and_no_object() {
    let bad = std::env::temp_dir().join(format!("craneplan-c-bad-{}.toml", std::process::id()));
    let text = std::fs::read_to_string(PAPER)
        .unwrap()
        .replace("rope_length = 1.2", "rope_length = -1.2");
    std::fs::write(&bad, &text).unwrap();
    let (result, problem, error) = read(bad.to_str().unwrap());
    assert_eq!(result, CraneplanResult::InvalidInput);
    assert!(problem.is_null());
    let error = error.unwrap();
    assert!(
        error.contains("crane.rope_length = -1.2: must be > 0 (m)"),
        "{error}"
    );
    assert!(error.starts_with(bad.to_str().unwrap()), "{error}");
    std::fs::remove_file(&bad).unwrap();

    let toml = CString::new(text).unwrap();
    let mut problem = ptr::null_mut();
    let mut error = ptr::null_mut();
    let result = unsafe { craneplan_problem_from_toml(toml.as_ptr(), &mut problem, &mut error) };
    assert_eq!(result, CraneplanResult::InvalidInput);
    assert!(take(error).unwrap().starts_with("problem: line"));

    let (result, problem, _) = read(PAPER);
    assert_eq!(result, CraneplanResult::Ok);
    let (result, p, error) = plan(problem, 7);
    assert_eq!(result, CraneplanResult::InvalidInput);
    assert!(p.is_null() && error.unwrap().contains("method = 7"));
    let (result, p, error) = plan(ptr::null(), CRANEPLAN_METHOD_FAST);
    assert_eq!(result, CraneplanResult::InvalidInput);
    assert!(p.is_null() && error.unwrap().contains("NULL"));
    let result = unsafe { craneplan_plan(problem, 0, ptr::null_mut(), ptr::null_mut()) };
    assert_eq!(result, CraneplanResult::InvalidInput);
    unsafe {
        assert!(craneplan_plan_arrival_time(ptr::null()).is_nan());
        assert_eq!(craneplan_plan_samples(ptr::null()), 0);
        assert!(craneplan_plan_json(ptr::null()).is_null());
        craneplan_plan_free(ptr::null_mut());
        craneplan_problem_free(problem);
        craneplan_problem_free(ptr::null_mut());
    }
}

#[test]
fn no_plan_is_a_plan_whose_status_says_so() {
    let text = std::fs::read_to_string(PAPER)
        .unwrap()
        .replace("[planner]", "[planner]\nmax_duration = 5.0");
    let toml = CString::new(text).unwrap();
    let mut problem = ptr::null_mut();
    let result =
        unsafe { craneplan_problem_from_toml(toml.as_ptr(), &mut problem, ptr::null_mut()) };
    assert_eq!(result, CraneplanResult::Ok);
    let (result, p, error) = plan(problem, CRANEPLAN_METHOD_FAST);
    assert_eq!((result, error), (CraneplanResult::NoPlan, None));
    unsafe {
        assert_eq!(craneplan_plan_status(p), CraneplanStatus::Infeasible);
        assert!(craneplan_plan_arrival_time(p).is_nan());
        assert!(!craneplan_plan_certified(p));
        let json = take(craneplan_plan_json(p)).unwrap();
        assert!(json.contains("\"status\": \"infeasible\""));
        craneplan_plan_free(p);
        craneplan_problem_free(problem);
    }
}

#[test]
fn several_threads_plan_one_problem_at_once() {
    let (_, problem, _) = read(PAPER);
    let shared = problem as usize;
    let times: Vec<f64> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3)
            .map(|_| {
                scope.spawn(move || {
                    let (result, p, _) =
                        plan(shared as *const CraneplanProblem, CRANEPLAN_METHOD_FAST);
                    assert_eq!(result, CraneplanResult::Ok);
                    let t = unsafe { craneplan_plan_arrival_time(p) };
                    unsafe { craneplan_plan_free(p) };
                    t
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(times, vec![7.68; 3]);
    let version = unsafe { CStr::from_ptr(craneplan_version()) }
        .to_str()
        .unwrap();
    assert_eq!(version, craneplan::VERSION);
    unsafe { craneplan_problem_free(problem) };
}

#[test]
fn a_problem_from_fields_plans_as_its_file_does_and_names_a_bad_key() {
    let mut fields = craneplan_fields_default();
    fields.crane_rope_length = 1.2;
    fields.crane_gravity = 9.8;
    fields.target_position = 10.0;
    fields.limits_swing_angle = 0.1;
    fields.limits_velocity = 2.0;
    fields.limits_acceleration = 1.0;
    fields.planner_sample_period = 0.02;
    let mut problem = ptr::null_mut();
    let mut error = ptr::null_mut();
    let result = unsafe { craneplan_problem_from_fields(&fields, &mut problem, &mut error) };
    assert_eq!((result, take(error)), (CraneplanResult::Ok, None));
    let (result, p, _) = plan(problem, CRANEPLAN_METHOD_FAST);
    assert_eq!(result, CraneplanResult::Ok);
    unsafe {
        assert_eq!(craneplan_plan_samples(p), 384);
        assert!(craneplan_plan_certified(p));
        craneplan_plan_free(p);
        craneplan_problem_free(problem);
    }
    // The jerk model, by giving its limit.
    fields.limits_jerk = 2.0;
    let result = unsafe { craneplan_problem_from_fields(&fields, &mut problem, ptr::null_mut()) };
    assert_eq!(result, CraneplanResult::Ok);
    let (_, p, _) = plan(problem, CRANEPLAN_METHOD_FAST);
    unsafe {
        assert_eq!(craneplan_plan_samples(p), 410);
        craneplan_plan_free(p);
        craneplan_problem_free(problem);
    }
    for (change, message) in [
        (
            (|f: &mut CraneplanFields| f.limits_velocity = -2.0) as fn(&mut CraneplanFields),
            "problem: limits.velocity = -2.0: must be > 0 (m/s)",
        ),
        (
            |f| f.crane_rope_length = f64::NAN,
            "problem: missing key crane.rope_length",
        ),
        (
            |f| f.limits_velocity = f64::INFINITY,
            "problem: limits.velocity = ",
        ),
    ] {
        let mut bad = fields;
        change(&mut bad);
        let mut error = ptr::null_mut();
        let result = unsafe { craneplan_problem_from_fields(&bad, &mut problem, &mut error) };
        assert_eq!(result, CraneplanResult::InvalidInput);
        assert!(problem.is_null());
        let error = take(error).unwrap();
        assert!(error.starts_with(message), "{error}");
    }
}

#[test]
fn compare_gives_the_command_lines_report() {
    let (_, problem, _) = read(PAPER);
    let mut json = ptr::null_mut();
    let mut error = ptr::null_mut();
    let result =
        unsafe { craneplan_compare(problem, CRANEPLAN_METHOD_FAST, &mut json, &mut error) };
    assert_eq!((result, take(error)), (CraneplanResult::Ok, None));
    let doc: serde_json::Value = serde_json::from_str(&take(json).unwrap()).unwrap();
    let names: Vec<&str> = doc["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["mttp", "bang-bang", "zv", "zvd"]);
    assert_eq!(doc["methods"][0]["arrival_time"], 7.68);
    let result = unsafe { craneplan_compare(problem, 9, &mut json, ptr::null_mut()) };
    assert_eq!(result, CraneplanResult::InvalidInput);
    assert!(json.is_null());
    unsafe { craneplan_problem_free(problem) };
}
