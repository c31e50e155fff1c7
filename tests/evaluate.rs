//! `craneplan::analysis::evaluate`: judging a recorded motion against a problem's limits and against
//! the minimum time. The problems are the paper's simulation case at a coarse T = 0.1 s,
//! which plans in a few tens of milliseconds.

use craneplan::analysis::evaluate::{
    evaluate, evaluate_with_plan, read_csv, EvaluateOptions, Evaluation, Limit, Recording,
    DEFAULT_POSITION_TOLERANCE, DEFAULT_VELOCITY_TOLERANCE,
};
use craneplan::analysis::motion::{Motion, Segment};
use craneplan::crane::closed_form::CraneState;
use craneplan::io::problem_file;
use craneplan::io::report::csv::trajectory_csv;
use craneplan::io::report::evaluation::{evaluation_json, evaluation_table};
use craneplan::{plan, Plan, Problem, Status, Trajectory};
use serde_json::Value;

fn example(name: &str) -> Problem {
    let path = format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut p = problem_file::load(path.as_ref()).expect("example loads");
    p.planner.sample_period = 0.1;
    p
}

fn optimal(p: &Problem) -> (Plan, Trajectory) {
    let result = plan(p).expect("valid problem");
    assert_eq!(result.status, Status::Optimal, "{:?}", result.message);
    let tr = result.trajectory.clone().expect("trajectory");
    (result, tr)
}

/// The CSV text with only the named columns, in their original order.
fn keep_columns(csv: &str, keep: &[&str]) -> String {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let picked: Vec<usize> = (0..header.len())
        .filter(|&i| keep.contains(&header[i]))
        .collect();
    let pick = |line: &str| {
        let cells: Vec<&str> = line.split(',').collect();
        picked
            .iter()
            .map(|&i| cells[i])
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = pick(&header.join(",")) + "\n";
    for line in lines {
        out += &(pick(line) + "\n");
    }
    out
}

fn judge(p: &Problem, plan: &Plan, rec: &Recording) -> Evaluation {
    evaluate_with_plan(p, rec, &EvaluateOptions::default(), plan).expect("evaluates")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn the_plan_itself_arrives_at_its_own_time_with_efficiency_one() {
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let rec = read_csv(&trajectory_csv(&tr)).expect("craneplan's CSV reads");
    assert_eq!(rec.derived.names(), vec!["jerk"]);
    // Through the front door: plans by itself.
    let ev = evaluate(&p, &rec, &EvaluateOptions::default()).expect("evaluates");
    let planned = plan.arrival_time().unwrap();
    let arrival = ev.arrival_time.expect("arrives");
    assert!(
        close(arrival, planned, p.planner.sample_period + 1e-9),
        "{arrival} vs {planned}"
    );
    assert_eq!(ev.minimum_time, Some(planned));
    assert!(
        close(arrival, planned, 1e-9),
        "the plan arrives at its last sample only"
    );
    assert!(close(ev.efficiency.unwrap(), 1.0, 1e-9));
    assert!(ev.violations.is_empty(), "{:?}", ev.violations);
    assert!(ev.notes.is_empty(), "{:?}", ev.notes);
    let ver = plan.verification.unwrap();
    assert_eq!(ev.max_swing, ver.max_swing);
    assert_eq!(ev.max_velocity, ver.max_velocity);
    assert_eq!(ev.max_acceleration, ver.max_acceleration);
    assert!(ev.residual_swing < 1e-6);
    assert_eq!(ev.position_tolerance, DEFAULT_POSITION_TOLERANCE);
    assert_eq!(ev.velocity_tolerance, DEFAULT_VELOCITY_TOLERANCE);
}

#[test]
fn the_jerk_plan_itself_has_no_violations() {
    let p = example("paper-simulation-jerk");
    let (plan, tr) = optimal(&p);
    let rec = read_csv(&trajectory_csv(&tr)).unwrap();
    assert!(rec.derived.names().is_empty());
    let ev = judge(&p, &plan, &rec);
    assert!(close(
        ev.arrival_time.unwrap(),
        plan.arrival_time().unwrap(),
        1e-9
    ));
    assert!(ev.violations.is_empty(), "{:?}", ev.violations);
    assert_eq!(ev.max_jerk, plan.verification.unwrap().max_jerk.unwrap());
}

#[test]
fn positions_alone_still_arrive_at_the_same_time() {
    // v, a, jerk, theta and omega all derived.
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let planned = plan.arrival_time().unwrap();
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x"]);
    let rec = read_csv(&csv).unwrap();
    assert_eq!(
        rec.derived.names(),
        vec!["v", "theta", "omega", "a", "jerk"]
    );
    assert!(rec.theta.is_empty(), "the swing needs the problem");
    let ev = judge(&p, &plan, &rec);
    assert_eq!(ev.derived_columns, vec!["v", "theta", "omega", "a", "jerk"]);
    let arrival = ev.arrival_time.expect("arrives");
    assert!(
        close(arrival, planned, p.planner.sample_period + 1e-9),
        "{arrival} vs {planned}"
    );
    // The one-sided velocity at the last row is off by (a_(N-2) - a_(N-1)) T / 4: within
    // 1 mm/s when the plan brakes evenly over its last two samples, as it does here.
    let n = tr.a.len();
    if (tr.a[n - 3] - tr.a[n - 2]).abs() * p.planner.sample_period / 4.0 < 1e-3 {
        assert!(close(arrival, planned, 1e-9), "{arrival} vs {planned}");
    }
    // Differences smooth the velocity and acceleration: convex combinations of the plan's.
    assert!(ev.max_velocity <= p.limits.velocity * (1.0 + 1e-6));
    assert!(ev.max_acceleration <= p.limits.acceleration * (1.0 + 1e-6));

    // A log that goes on at rest for a second after the move: the central difference at the
    // plan's last row still sees the last interval's motion, one sample later it does not.
    let mut csv = csv;
    let end = *tr.t.last().unwrap();
    for k in 1..=10 {
        csv += &format!("{},{}\n", end + k as f64 * 0.1, p.target.position);
    }
    let ev = judge(&p, &plan, &read_csv(&csv).unwrap());
    let arrival = ev.arrival_time.expect("arrives");
    assert!(
        close(arrival, planned, p.planner.sample_period + 1e-9),
        "{arrival} vs {planned}"
    );
}

#[test]
fn the_simulated_swing_matches_the_plan() {
    let p = example("paper-simulation");
    let (_, tr) = optimal(&p);
    let mut rec = read_csv(&keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a"])).unwrap();
    assert_eq!(rec.derived.names(), vec!["theta", "omega", "jerk"]);
    rec.simulate_swing(&p);
    assert_eq!(rec.theta.len(), tr.theta.len());
    for k in 0..tr.t.len() {
        assert!(close(rec.theta[k], tr.theta[k], 1e-9), "theta at {k}");
        assert!(close(rec.omega[k], tr.omega[k], 1e-9), "omega at {k}");
    }
}

#[test]
fn the_simulated_swing_matches_the_jerk_plan() {
    // With a and jerk recorded, the acceleration is piecewise linear.
    let p = example("paper-simulation-jerk");
    let (_, tr) = optimal(&p);
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a", "jerk"]);
    let mut rec = read_csv(&csv).unwrap();
    assert!(rec.piecewise_linear_acceleration());
    rec.simulate_swing(&p);
    for k in 0..tr.t.len() {
        assert!(close(rec.theta[k], tr.theta[k], 1e-9), "theta at {k}");
        assert!(close(rec.omega[k], tr.omega[k], 1e-9), "omega at {k}");
    }
}

#[test]
fn the_swing_starts_from_the_problems_start_swing() {
    let p = example("paper-moving-start");
    let (_, tr) = optimal(&p);
    assert!(p.start.swing_angle != 0.0);
    let mut rec = read_csv(&keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a"])).unwrap();
    rec.simulate_swing(&p);
    for k in 0..tr.t.len() {
        assert!(close(rec.theta[k], tr.theta[k], 1e-9), "theta at {k}");
    }
}

/// First index of the largest |value|.
fn first_max_abs(values: &[f64]) -> usize {
    let mut best = 0;
    for k in 1..values.len() {
        if values[k].abs() > values[best].abs() {
            best = k;
        }
    }
    best
}

#[test]
fn a_plan_run_faster_breaks_the_limits_it_was_planned_against() {
    // The plan's time axis scaled by 0.8: v / 0.8, a / 0.64; the pendulum does not scale, so
    // its swing is simulated.
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let s = 0.8;
    let t: Vec<f64> = tr.t.iter().map(|t| s * t).collect();
    let v: Vec<f64> = tr.v.iter().map(|v| v / s).collect();
    let a: Vec<f64> = tr.a.iter().map(|a| a / (s * s)).collect();
    let mut csv = "t,x,v,a\n".to_string();
    for k in 0..t.len() {
        csv += &format!("{},{},{},{}\n", t[k], tr.x[k], v[k], a[k]);
    }
    let rec = read_csv(&csv).unwrap();
    let ev = judge(&p, &plan, &rec);

    // The swing, independently: the motion's own sampling.
    let motion = Motion {
        start: CraneState::default(),
        segments: a[..a.len() - 1]
            .iter()
            .map(|&acceleration| Segment {
                duration: s * p.planner.sample_period,
                acceleration,
                jerk: 0.0,
            })
            .collect(),
    };
    let sampled = motion.sample(
        s * p.planner.sample_period,
        *t.last().unwrap(),
        &p.crane,
        false,
    );
    assert_eq!(sampled.t.len(), t.len());
    let ks = [
        first_max_abs(&sampled.theta),
        first_max_abs(&v),
        first_max_abs(&a),
    ];
    let values = [sampled.theta[ks[0]], v[ks[1]], a[ks[2]]];
    let limits = [Limit::Swing, Limit::Velocity, Limit::Acceleration];
    assert!(values[0].abs() > p.limits.swing_angle * (1.0 + 1e-6));
    assert_eq!(ev.violations.len(), 3, "{:?}", ev.violations);
    for (i, violation) in ev.violations.iter().enumerate() {
        assert_eq!(violation.limit, limits[i]);
        assert!(
            close(violation.time, t[ks[i]], 1e-9),
            "{violation:?} vs t = {}",
            t[ks[i]]
        );
        assert!(
            close(violation.value, values[i], 1e-9),
            "{violation:?} vs {}",
            values[i]
        );
    }
    assert_eq!(ev.max_velocity, values[1].abs());
    // Faster than the minimum, and the notes say why.
    let arrival = ev.arrival_time.unwrap();
    assert!(close(arrival, s * plan.arrival_time().unwrap(), 1e-9));
    assert!(close(ev.efficiency.unwrap(), 1.0 / s, 1e-9));
    assert!(
        ev.notes.iter().any(|n| n.contains("breaks limits")),
        "{:?}",
        ev.notes
    );
    assert!(ev.residual_swing > 1e-3);
}

/// Swing angle at `t_k = k dt` under an acceleration held on each `[t_k, t_(k+1))`, from rest:
/// `θ + a/g` and `ω/w` rotate by `w dt` on each interval.
fn swing_by_rotation(accel: &[f64], dt: f64, l: f64, g: f64) -> Vec<f64> {
    let w = (g / l).sqrt();
    let (mut th, mut om) = (0.0_f64, 0.0_f64);
    let mut out = vec![th];
    for &acc in &accel[..accel.len() - 1] {
        let (u, q) = (th + acc / g, om / w);
        let (s, c) = (w * dt).sin_cos();
        let (u, q) = (u * c + q * s, -u * s + q * c);
        th = u - acc / g;
        om = q * w;
        out.push(th);
    }
    out
}

#[test]
fn a_bang_bang_move_reports_each_broken_limit_at_its_worst() {
    // 1.25 m/s² for 2 s to 2.5 m/s, cruise 2 s, brake 2 s: 10 m in 6 s, sampled every 1/64 s
    // (the phase changes fall on samples). Limits 2 m/s, 1 m/s², 2 m/s³, 0.1 rad.
    let mut p = example("paper-simulation-jerk");
    p.limits.jerk = Some(2.0);
    let (plan, _) = optimal(&p);
    let dt = 1.0 / 64.0;
    let seg = |acceleration| Segment {
        duration: 2.0,
        acceleration,
        jerk: 0.0,
    };
    let motion = Motion {
        start: CraneState::default(),
        segments: vec![seg(1.25), seg(0.0), seg(-1.25)],
    };
    let tr = motion.sample(dt, 7.0, &p.crane, false);
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a"]);
    let rec = read_csv(&csv).unwrap();
    let ev = judge(&p, &plan, &rec);

    // Expected, by hand: the velocity peaks at 2.5 m/s first at t = 2 s; the acceleration is
    // 1.25 from t = 0; the forward-difference jerk is -1.25 / dt = -80 first on the sample
    // before the cruise; the swing from rotating the pendulum's phase.
    let accel: Vec<f64> =
        tr.t.iter()
            .map(|&t| {
                if t < 2.0 {
                    1.25
                } else if t < 4.0 {
                    0.0
                } else if t < 6.0 {
                    -1.25
                } else {
                    0.0
                }
            })
            .collect();
    let theta = swing_by_rotation(&accel, dt, p.crane.rope_length, p.crane.gravity);
    let k = first_max_abs(&theta);
    let names: Vec<Limit> = ev.violations.iter().map(|v| v.limit).collect();
    assert_eq!(
        names,
        vec![
            Limit::Swing,
            Limit::Velocity,
            Limit::Acceleration,
            Limit::Jerk
        ]
    );
    let [swing, velocity, acceleration, jerk] = ev.violations[..] else {
        unreachable!()
    };
    assert!(
        close(swing.time, k as f64 * dt, 1e-12),
        "{swing:?} vs {}",
        k as f64 * dt
    );
    assert!(
        close(swing.value, theta[k], 1e-9),
        "{swing:?} vs {}",
        theta[k]
    );
    assert!(swing.value.abs() > 2.0 * p.limits.swing_angle);
    assert_eq!((velocity.time, velocity.value), (2.0, 2.5));
    assert_eq!((acceleration.time, acceleration.value), (0.0, 1.25));
    assert_eq!(jerk.time, 2.0 - dt);
    assert!(close(jerk.value, -80.0, 1e-9), "{jerk:?}");
    assert_eq!(ev.arrival_time, Some(6.0));
    assert!(ev.efficiency.unwrap() > 1.0);

    let table = evaluation_table(&ev);
    assert!(table.contains("  violation         velocity 2.5000 m/s at t = 2.0000 s  (limit 2.0000 m/s, 25.00 % over)"), "{table}");
    assert!(
        table.contains("max |jerk|        80.0000 m/s^3  (limit 2 m/s^3)"),
        "{table}"
    );
}

#[test]
fn passing_the_target_is_an_overshoot_when_the_problem_forbids_it() {
    // To 10.625 m (1.25 m/s² for 2 s, cruise 2.25 s, brake 2 s), then back 0.625 m in 2 s.
    let mut p = example("paper-simulation");
    p.planner.no_overshoot = true;
    let (plan, _) = optimal(&p);
    let seg = |duration, acceleration| Segment {
        duration,
        acceleration,
        jerk: 0.0,
    };
    let motion = Motion {
        start: CraneState::default(),
        segments: vec![
            seg(2.0, 1.25),
            seg(2.25, 0.0),
            seg(2.0, -1.25),
            seg(1.0, -0.625),
            seg(1.0, 0.625),
        ],
    };
    let dt = 1.0 / 64.0;
    let tr = motion.sample(dt, 9.0, &p.crane, false);
    let rec = read_csv(&keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a"])).unwrap();
    let ev = judge(&p, &plan, &rec);
    let over = ev.violations.last().unwrap();
    assert_eq!(over.limit, Limit::Overshoot);
    assert_eq!(over.time, 6.25);
    assert!(close(over.value, 0.625, 1e-9), "{over:?}");
    assert_eq!(ev.arrival_time, Some(8.25));
    let table = evaluation_table(&ev);
    assert!(
        table.contains("overshoot x - x_f = 0.6250 m at t = 6.2500 s  (tolerance 0.001 m)"),
        "{table}"
    );
}

#[test]
fn a_motion_that_stops_short_never_arrives() {
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    // The plan cut off half way: moving at the end.
    let csv = trajectory_csv(&tr);
    let half: String = csv
        .lines()
        .take(tr.t.len() / 2)
        .map(|l| l.to_string() + "\n")
        .collect();
    let ev = judge(&p, &plan, &read_csv(&half).unwrap());
    assert_eq!(ev.arrival_time, None);
    assert_eq!(ev.efficiency, None);
    assert!(ev.minimum_time.is_some());
    let json: Value = serde_json::from_str(&evaluation_json(&ev)).unwrap();
    assert!(json["arrival_time"].is_null() && json["efficiency"].is_null());
    assert!(
        ev.notes[0].starts_with("no arrival: at the last row"),
        "{:?}",
        ev.notes
    );
    assert!(evaluation_table(&ev).contains("  arrival time      never"));

    // At rest 5 cm short of the target: never within 1 mm.
    let csv = "t,x\n0,0\n1,9.95\n2,9.95\n3,9.95\n";
    let ev = judge(&p, &plan, &read_csv(csv).unwrap());
    assert_eq!(ev.arrival_time, None);
    // Within a 10 cm tolerance it has arrived from t = 1 s on... once v is within tolerance.
    let loose = EvaluateOptions {
        position_tolerance: 0.1,
        velocity_tolerance: 0.01,
    };
    let ev = evaluate_with_plan(&p, &read_csv(csv).unwrap(), &loose, &plan).unwrap();
    assert_eq!(
        ev.arrival_time,
        Some(2.0),
        "v at t = 1 s is the central difference 4.975"
    );
    assert_eq!(ev.position_tolerance, 0.1);
}

#[test]
fn the_json_has_the_interface_fields() {
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let ev = judge(&p, &plan, &read_csv(&trajectory_csv(&tr)).unwrap());
    let json: Value = serde_json::from_str(&evaluation_json(&ev)).unwrap();
    let mut keys: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    assert_eq!(
        keys,
        vec![
            "arrival_time",
            "derived_columns",
            "efficiency",
            "max_acceleration",
            "max_jerk",
            "max_swing",
            "max_velocity",
            "minimum_time",
            "notes",
            "position_tolerance",
            "residual_swing",
            "velocity_tolerance",
            "violations",
        ]
    );
    assert_eq!(json["violations"], Value::Array(vec![]));
    assert_eq!(json["derived_columns"], serde_json::json!(["jerk"]));

    // A violation is {limit, time, value}.
    let csv = "t,x\n0,0\n0.5,0.5\n1,2\n1.5,3\n";
    let ev = judge(&p, &plan, &read_csv(csv).unwrap());
    let json: Value = serde_json::from_str(&evaluation_json(&ev)).unwrap();
    let first = &json["violations"][0];
    let mut keys: Vec<&str> = first
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    assert_eq!(keys, vec!["limit", "time", "value"]);
    let limits: Vec<&str> = json["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["limit"].as_str().unwrap())
        .collect();
    assert!(
        limits.contains(&"velocity") && limits.contains(&"acceleration"),
        "{limits:?}"
    );
}

#[test]
fn the_table_labels_degrees_and_lists_each_violation() {
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let ev = judge(&p, &plan, &read_csv(&trajectory_csv(&tr)).unwrap());
    let table = evaluation_table(&ev);
    assert!(table.contains("efficiency        100.00 %"), "{table}");
    assert!(
        table.contains("max |swing|") && table.contains("(limit 5.7296 deg)"),
        "{table}"
    );
    assert!(table.contains("violations        none"), "{table}");
    assert!(table.contains("derived: jerk"), "{table}");
}

#[test]
fn without_a_plan_the_minimum_and_efficiency_are_null_with_a_note() {
    let mut p = example("paper-simulation");
    p.planner.max_duration = 3.0; // the rigid-body bound alone is 7 s
    let csv = "t,x\n0,0\n1,5\n2,10\n3,10\n4,10\n";
    let ev = evaluate(&p, &read_csv(csv).unwrap(), &EvaluateOptions::default()).unwrap();
    assert_eq!(ev.minimum_time, None);
    assert_eq!(ev.efficiency, None);
    assert_eq!(ev.arrival_time, Some(3.0));
    assert!(
        ev.notes[0].starts_with("no minimum time: craneplan's plan for this problem is infeasible: no plan arrives within planner.max_duration = 3 s"),
        "{:?}",
        ev.notes
    );
    let json: Value = serde_json::from_str(&evaluation_json(&ev)).unwrap();
    assert!(json["minimum_time"].is_null() && json["efficiency"].is_null());
    assert!(evaluation_table(&ev).contains("minimum time      unknown"));
}

#[test]
fn a_recording_from_another_start_or_clock_gets_notes() {
    let p = example("paper-simulation");
    let (plan, _) = optimal(&p);
    let csv = "t,x,v\n100,1,0\n101,5,0.5\n102,10,0\n103,10,0\n";
    let ev = judge(&p, &plan, &read_csv(csv).unwrap());
    assert_eq!(ev.arrival_time, Some(2.0), "counted from the first row");
    assert!(ev
        .notes
        .iter()
        .any(|n| n.starts_with("the recording starts at t = 100 s")));
    assert!(ev
        .notes
        .iter()
        .any(|n| n
            .starts_with("the recording starts at x = 1 m, the problem at start.position = 0 m")));
}

#[test]
fn omega_is_differenced_from_a_recorded_theta() {
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "theta", "a"]);
    let rec = read_csv(&csv).unwrap();
    assert_eq!(rec.derived.names(), vec!["omega", "jerk"]);
    assert_eq!(rec.theta, tr.theta);
    // Central differences smooth the kinks of the rate (its slope jumps by Δa / l when the
    // held acceleration does) over a sample either side: off by at most about a_max T / l.
    let bound = p.limits.acceleration * p.planner.sample_period / p.crane.rope_length;
    for k in 1..tr.t.len() - 1 {
        assert!((rec.omega[k] - tr.omega[k]).abs() < bound, "{k}");
    }
    let ev = judge(&p, &plan, &rec);
    assert!(ev.violations.is_empty(), "{:?}", ev.violations);
}

#[test]
fn bad_options_and_bad_hand_built_recordings_are_errors() {
    let p = example("paper-simulation");
    let (plan, _) = optimal(&p);
    let rec = read_csv("t,x\n0,0\n1,1\n").unwrap();
    let bad = EvaluateOptions {
        position_tolerance: -1.0,
        ..Default::default()
    };
    let msg = evaluate_with_plan(&p, &rec, &bad, &plan)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "position_tolerance = -1: must be a finite number >= 0 (m)"
    );
    let mut short = rec.clone();
    short.v.pop();
    let msg = evaluate_with_plan(&p, &short, &EvaluateOptions::default(), &plan)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "recording.v = 1 entries: must have one entry per row of recording.t (2)"
    );
    let mut backwards = rec.clone();
    backwards.t[1] = -1.0;
    let msg = evaluate_with_plan(&p, &backwards, &EvaluateOptions::default(), &plan)
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("recording.t[1] = -1: must be after recording.t[0] = 0"),
        "{msg}"
    );
}

// ---- CSV errors: each class, with its line ----

/// `t,x,v,theta,omega,a` rows at t = k · 0.02 s (line k + 2), the k-th row's cells from
/// `cell(k, column)`.
fn csv_rows(rows: usize, edit: impl Fn(usize, &str) -> Option<String>) -> String {
    let columns = ["t", "x", "v", "theta", "omega", "a"];
    let mut out = columns.join(",") + "\n";
    for k in 0..rows {
        let cells: Vec<String> = columns
            .iter()
            .map(|c| {
                edit(k, c).unwrap_or_else(|| match *c {
                    "t" => format!("{:.2}", k as f64 * 0.02),
                    "x" => format!("{}", k as f64 * 0.01),
                    _ => "0".to_string(),
                })
            })
            .collect();
        out += &(cells.join(",") + "\n");
    }
    out
}

fn csv_error(text: &str) -> String {
    read_csv(text).expect_err("refused")
}

#[test]
fn a_cell_that_is_not_a_number_names_its_line_and_column() {
    let text = csv_rows(10, |k, c| (k == 5 && c == "v").then(|| " abc ".to_string()));
    assert_eq!(csv_error(&text), "line 7: column v = \"abc\": not a number");
}

#[test]
fn rows_out_of_time_order_are_refused() {
    let text = csv_rows(20, |k, c| (k == 10 && c == "t").then(|| "0.30".to_string()));
    // Row 10 (line 12) says 0.30 after row 9's 0.18: fine; row 11 (0.22) is not after it.
    assert_eq!(
        csv_error(&text),
        "line 13: t = 0.22 is not after the previous row's t = 0.30 (rows must be in time order)"
    );
    let text = csv_rows(20, |k, c| (k == 10 && c == "t").then(|| "0.18".to_string()));
    assert_eq!(
        csv_error(&text),
        "line 12: t = 0.18 is not after the previous row's t = 0.18 (rows must be in time order)"
    );
}

#[test]
fn an_empty_cell_is_refused() {
    let text = csv_rows(10, |k, c| (k == 7 && c == "a").then(String::new));
    assert_eq!(csv_error(&text), "line 9: column a is empty");
}

#[test]
fn nan_and_infinity_are_refused() {
    let text = csv_rows(30, |k, c| {
        (k == 18 && c == "theta").then(|| "NaN".to_string())
    });
    assert_eq!(csv_error(&text), "line 20: NaN in column theta");
    let text = csv_rows(30, |k, c| (k == 3 && c == "x").then(|| "-inf".to_string()));
    assert_eq!(
        csv_error(&text),
        "line 5: column x = -inf: not a finite number"
    );
}

#[test]
fn a_gap_in_time_is_refused() {
    // Steps of 0.02 s up to t = 1.20 (line 62), then 1.70.
    let text = csv_rows(80, |k, c| {
        (c == "t" && k > 60).then(|| format!("{:.2}", 1.7 + (k - 61) as f64 * 0.02))
    });
    assert_eq!(
        csv_error(&text),
        "line 63: time gap: 0.5 s after t = 1.20 s, more than 2x the median step 0.02 s"
    );
}

#[test]
fn an_unknown_column_gets_the_nearest_name() {
    assert_eq!(
        csv_error("t,x,thta\n0,0,0\n1,1,0\n"),
        "line 1: unknown column thta, did you mean theta?"
    );
    assert_eq!(
        csv_error("\nt,x,Velocity\n0,0,0\n1,1,0\n"),
        "line 2: unknown column Velocity (known columns: t, x, v, theta, omega, a, jerk)"
    );
}

#[test]
fn the_header_must_name_t_and_x_once_each() {
    assert_eq!(
        csv_error("t,v\n0,0\n1,1\n"),
        "line 1: no column x: a recording needs at least the columns t and x"
    );
    assert_eq!(
        csv_error("x\n0\n1\n"),
        "line 1: no column t: a recording needs at least the columns t and x"
    );
    assert_eq!(
        csv_error("t,x,X\n0,0,0\n1,1,1\n"),
        "line 1: column x appears twice in the header"
    );
    assert_eq!(
        csv_error("t,x,,v\n0,0,0,0\n"),
        "line 1: column 3 of the header has no name"
    );
    assert_eq!(
        csv_error("0,0\n1,1\n"),
        "line 1: the first row must be a header naming the columns (e.g. t,x,v), not data"
    );
    assert!(csv_error("t,x,omega\n0,0,0\n1,1,0\n")
        .starts_with("line 1: column omega without column theta"));
}

#[test]
fn too_few_rows_and_ragged_rows_are_refused() {
    assert_eq!(
        csv_error("t,x\n0,0\n"),
        "1 data row: a recording needs at least 2"
    );
    assert_eq!(
        csv_error("t,x\n"),
        "no data rows after the header: a recording needs at least 2"
    );
    assert_eq!(
        csv_error(""),
        "the file is empty: expected a header row naming the columns, at least t,x"
    );
    assert_eq!(
        csv_error("t,x,v\n0,0,0\n1,1\n"),
        "line 3: 2 cells, but the header names 3 columns (t,x,v)"
    );
}

#[test]
fn whitespace_blank_lines_and_crlf_are_accepted() {
    let rec = read_csv("\u{feff} t , x \r\n 0 , 0 \r\n\r\n 0.5, 0.25\r\n1,1\r\n").unwrap();
    assert_eq!(rec.t, vec![0.0, 0.5, 1.0]);
    assert_eq!(rec.x, vec![0.0, 0.25, 1.0]);
    // x = t²: central differences, one-sided through three rows at the ends, are exact;
    // forward differences are held, last 0.
    assert_eq!(rec.v, vec![0.0, 1.0, 2.0]);
    assert_eq!(rec.a, vec![2.0, 2.0, 0.0]);
    assert_eq!(rec.jerk, vec![0.0, -4.0, 0.0]);
}
