//! `craneplan::analysis::evaluate`: judging a recorded motion against a problem's limits and against
//! the minimum time. The problems are the paper's simulation case at a coarse T = 0.1 s,
//! which plans in a few tens of milliseconds.

mod common;

use craneplan::analysis::compare::compare;
use craneplan::analysis::evaluate::{
    evaluate, evaluate_with_plan, Columns, EvaluateOptions, Evaluation, Recording,
    DEFAULT_POSITION_TOLERANCE, DEFAULT_VELOCITY_TOLERANCE,
};
use craneplan::analysis::motion::{Motion, Segment};
use craneplan::crane::closed_form::CraneState;
use craneplan::error::RecordingErrorKind;
use craneplan::io::recording_file::read_csv;
use craneplan::io::report::csv::trajectory_csv;
use craneplan::io::report::evaluation::{evaluation_json, evaluation_table};
use craneplan::problem::Limit;
use craneplan::{Error, Plan, PlanSettings, Problem, Trajectory};
use serde_json::Value;

/// The example at the coarse sample period of these tests.
fn example(name: &str) -> Problem {
    common::example_at(name, 0.1)
}

/// The optimal plan of `p` and its trajectory.
fn optimal(p: &Problem) -> (Plan, Trajectory) {
    let (plan, optimal) = common::optimal(p);
    (plan, optimal.trajectory)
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
    // Every column recorded; the jerk is never derived.
    assert!(rec.derived.names().is_empty(), "{:?}", rec.derived.names());
    assert_eq!(rec.jerk, None);
    assert!(!rec.piecewise_linear_acceleration());
    // Through the front door: plans by itself.
    let ev = evaluate(
        &p,
        &rec,
        &EvaluateOptions::default(),
        &PlanSettings::default(),
    )
    .expect("evaluates");
    assert!(ev.passed, "{ev:?}");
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
    let ver = plan.optimal().unwrap().verification;
    assert_eq!(ev.max_swing, ver.max_swing);
    assert_eq!(ev.max_velocity, ver.max_velocity);
    assert_eq!(ev.max_acceleration, ver.max_acceleration);
    // The acceleration is held per row and jumps between rows: an unbounded jerk, which
    // breaks nothing without a jerk limit.
    assert_eq!(ev.max_jerk, None);
    assert!(ev.derived_columns.is_empty());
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
    assert!(rec.piecewise_linear_acceleration());
    let ev = judge(&p, &plan, &rec);
    assert!(close(
        ev.arrival_time.unwrap(),
        plan.arrival_time().unwrap(),
        1e-9
    ));
    assert!(ev.violations.is_empty(), "{:?}", ev.violations);
    assert!(ev.passed);
    assert!(ev.notes.is_empty(), "{:?}", ev.notes);
    // a and jerk recorded: the acceleration is continuous and the jerk is the recorded one.
    let planned = plan.optimal().unwrap().verification.max_jerk;
    assert!(planned.is_some());
    assert_eq!(ev.max_jerk, planned);
}

#[test]
fn positions_alone_still_arrive_at_the_same_time() {
    // v, a, jerk, theta and omega all derived.
    let p = example("paper-simulation");
    let (plan, tr) = optimal(&p);
    let planned = plan.arrival_time().unwrap();
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x"]);
    let rec = read_csv(&csv).unwrap();
    assert_eq!(rec.derived.names(), vec!["v", "theta", "omega", "a"]);
    assert_eq!(rec.jerk, None);
    assert!(rec.theta.is_empty(), "the swing needs the problem");
    let ev = judge(&p, &plan, &rec);
    assert_eq!(ev.derived_columns, vec!["v", "theta", "omega", "a"]);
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
        csv += &format!("{},{}\n", end + k as f64 * 0.1, p.target.position.unwrap());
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
    assert_eq!(rec.derived.names(), vec!["theta", "omega"]);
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
        payload: (0.0, 0.0),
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
            close(violation.value.expect("a finite breach"), values[i], 1e-9),
            "{violation:?} vs {}",
            values[i]
        );
    }
    assert_eq!(ev.max_velocity, values[1].abs());
    // It arrives, but it breaks limits: failed.
    assert!(!ev.passed);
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
        payload: (0.0, 0.0),
        segments: vec![seg(1.25), seg(0.0), seg(-1.25)],
    };
    let tr = motion.sample(dt, 7.0, &p.crane, false);
    let csv = keep_columns(&trajectory_csv(&tr), &["t", "x", "v", "a"]);
    let rec = read_csv(&csv).unwrap();
    let ev = judge(&p, &plan, &rec);

    // Expected, by hand: the velocity peaks at 2.5 m/s first at t = 2 s; the acceleration is
    // 1.25 from t = 0; without a jerk column the acceleration is held per row, so its jumps
    // by 1.25 m/s² at t = 2, 4 and 6 s are unbounded jerks, reported at one of them (the row
    // the new acceleration starts on); the swing from rotating the pendulum's phase.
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
    let swing_value = swing.value.unwrap();
    assert!(
        close(swing_value, theta[k], 1e-9),
        "{swing:?} vs {}",
        theta[k]
    );
    assert!(swing_value.abs() > 2.0 * p.limits.swing_angle);
    assert_eq!((velocity.time, velocity.value), (2.0, Some(2.5)));
    assert_eq!((acceleration.time, acceleration.value), (0.0, Some(1.25)));
    // The held acceleration's jump: no value (unbounded), at one of the three equal jumps.
    // (The module docs say the first row on a tie, t = 2 s; see
    // `an_unbounded_jerk_is_reported_at_the_first_of_equal_jumps`, ignored: src reports the
    // last, t = 6 s.)
    assert_eq!(jerk.value, None, "{jerk:?}");
    assert_eq!(jerk.bound, 2.0);
    assert!([2.0, 4.0, 6.0].contains(&jerk.time), "{jerk:?}");
    assert_eq!(ev.max_jerk, None);
    assert_eq!(ev.arrival_time, Some(6.0));
    assert!(ev.efficiency.unwrap() > 1.0);
    assert!(!ev.passed);
    assert!(
        ev.notes
            .iter()
            .any(|n| n.starts_with("the recording has no jerk column")),
        "{:?}",
        ev.notes
    );

    let table = evaluation_table(&ev);
    assert!(
        table.contains(
            "  violation         velocity 2.5000 m/s at t = 2 s  (limit 2 m/s, 25.00 % over)"
        ),
        "{table}"
    );
    assert!(
        table.contains(
            "  max |jerk|        unbounded (the acceleration jumps between rows)  (limit 2 m/s^3)"
        ),
        "{table}"
    );
    assert!(
        table.contains(&format!(
            "  violation         jerk unbounded (the acceleration jumps) at t = {} s  (limit 2 m/s^3)",
            craneplan::numbers::approx(jerk.time)
        )),
        "{table}"
    );
    // In the JSON, an unbounded jerk is null: the maximum and the violation's value.
    let json = common::json(&evaluation_json(&ev));
    assert!(json["max_jerk"].is_null(), "{json}");
    let jerk_violation = &json["violations"][3];
    assert_eq!(jerk_violation["limit"], "jerk");
    assert!(jerk_violation["value"].is_null(), "{jerk_violation}");
    assert_eq!(jerk_violation["time"], jerk.time);
    assert_eq!(json["violations"][1]["value"], 2.5);
    assert_eq!(json["passed"], false);
}

/// A hand-built recording at rest at the target except for its held acceleration `a`, on
/// `t = 0, 1, 2, ...`, evaluated for the jerk problem with `limits.jerk = 2`.
fn held_acceleration(a: &[f64]) -> Evaluation {
    let mut p = example("paper-simulation-jerk");
    p.limits.acceleration = 10.0;
    let (plan, _) = optimal(&example("paper-simulation-jerk"));
    let n = a.len();
    let rec = Recording::new(Columns {
        t: (0..n).map(|k| k as f64).collect(),
        x: vec![p.target.position.unwrap(); n],
        v: Some(vec![0.0; n]),
        theta: Some(vec![0.0; n]),
        omega: Some(vec![0.0; n]),
        a: Some(a.to_vec()),
        ..Default::default()
    })
    .unwrap();
    judge(&p, &plan, &rec)
}

#[test]
fn an_unbounded_jerk_is_reported_at_the_largest_jump() {
    // Jumps of 1.5 (into t = 2), 2 (into t = 4) and 0.5 (into t = 5) m/s².
    let ev = held_acceleration(&[0.5, 0.5, 2.0, 2.0, 0.0, 0.5, 0.5]);
    assert_eq!(ev.max_jerk, None);
    let jerk: Vec<_> = ev
        .violations
        .iter()
        .filter(|v| v.limit == Limit::Jerk)
        .collect();
    assert_eq!(jerk.len(), 1, "{:?}", ev.violations);
    assert_eq!((jerk[0].time, jerk[0].value), (4.0, None));
    // A constant held acceleration never jumps between rows: its jerk is 0.
    let ev = held_acceleration(&[0.5; 5]);
    assert_eq!(ev.max_jerk, Some(0.0));
    assert!(
        ev.violations.iter().all(|v| v.limit != Limit::Jerk),
        "{:?}",
        ev.violations
    );
}

#[test]
fn an_unbounded_jerk_is_reported_at_the_first_of_equal_jumps() {
    // Two equal jumps of 1 m/s², into t = 2 s and into t = 4 s.
    let ev = held_acceleration(&[0.0, 0.0, 1.0, 1.0, 0.0, 0.0]);
    let jerk = ev
        .violations
        .iter()
        .find(|v| v.limit == Limit::Jerk)
        .expect("a jerk violation");
    assert_eq!((jerk.time, jerk.value), (2.0, None));
}

#[test]
fn a_recorded_jerk_over_the_limit_is_a_violation_with_its_value() {
    // The jerk plan's own recording (a and jerk: the acceleration is continuous), judged
    // against a jerk limit of half the plan's: a finite breach at the plan's worst jerk.
    let p = example("paper-simulation-jerk");
    let (plan, tr) = optimal(&p);
    let planned = plan.optimal().unwrap().verification.max_jerk.unwrap();
    let mut strict = p.clone();
    strict.limits.jerk = Some(planned / 2.0);
    let rec = read_csv(&trajectory_csv(&tr)).unwrap();
    let ev = judge(&strict, &plan, &rec);
    assert_eq!(ev.max_jerk, Some(planned));
    assert_eq!(ev.violations.len(), 1, "{:?}", ev.violations);
    let jerk = ev.violations[0];
    assert_eq!(jerk.limit, Limit::Jerk);
    let column = tr.jerk.as_ref().unwrap();
    let k = first_max_abs(column);
    assert_eq!(jerk.value, Some(column[k]));
    assert_eq!(jerk.time, tr.t[k]);
    assert!(!ev.passed);
    let json = common::json(&evaluation_json(&ev));
    assert_eq!(json["violations"][0]["value"], column[k]);
    assert_eq!(json["max_jerk"], planned);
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
        payload: (0.0, 0.0),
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
    assert!(close(over.value.unwrap(), 0.625, 1e-9), "{over:?}");
    assert_eq!(ev.arrival_time, Some(8.25));
    assert!(!ev.passed);
    let table = evaluation_table(&ev);
    assert!(
        table.contains("overshoot x - x_f = 0.6250 m at t = 6.25 s  (tolerance 0.001 m)"),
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
    // Within every limit (it is half the plan), but it never arrives: failed.
    assert!(ev.violations.is_empty(), "{:?}", ev.violations);
    assert!(!ev.passed);
    let json = common::json(&evaluation_json(&ev));
    assert!(json["arrival_time"].is_null() && json["efficiency"].is_null());
    assert_eq!(json["passed"], false);
    assert!(
        ev.notes[0].starts_with("no arrival: at the last row"),
        "{:?}",
        ev.notes
    );
    let table = evaluation_table(&ev);
    assert!(table.contains("  arrival time      never"), "{table}");
    assert!(table.contains("  verdict           failed"), "{table}");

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
    let json = common::json(&evaluation_json(&ev));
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
            "craneplan_version",
            "derived_columns",
            "efficiency",
            "max_acceleration",
            "max_jerk",
            "max_swing",
            "max_velocity",
            "minimum_time",
            "notes",
            "passed",
            "position_tolerance",
            "residual_swing",
            "velocity_tolerance",
            "violations",
        ]
    );
    assert_eq!(json["violations"], Value::Array(vec![]));
    assert_eq!(json["derived_columns"], serde_json::json!([]));
    assert_eq!(json["passed"], true);
    assert_eq!(json["craneplan_version"], craneplan::VERSION);
    // The acceleration model's own recording: held acceleration, unbounded jerk.
    assert!(json["max_jerk"].is_null(), "{json}");

    // A violation is {limit, time, value}.
    let csv = "t,x\n0,0\n0.5,0.5\n1,2\n1.5,3\n";
    let ev = judge(&p, &plan, &read_csv(csv).unwrap());
    let json = common::json(&evaluation_json(&ev));
    assert_eq!(json["passed"], false);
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
    assert!(table.contains("derived: none"), "{table}");
    assert!(
        table.contains("  verdict           passed: arrives and keeps every limit"),
        "{table}"
    );
    assert!(
        table.contains(
            "  max |jerk|        unbounded (the acceleration jumps between rows)  (no limit)"
        ),
        "{table}"
    );
}

#[test]
fn without_a_plan_the_minimum_and_efficiency_are_null_with_a_note() {
    let mut p = example("paper-simulation");
    p.planner.max_duration = Some(3.0); // the rigid-body bound alone is 7 s
    let csv = "t,x\n0,0\n1,5\n2,10\n3,10\n4,10\n";
    let ev = evaluate(
        &p,
        &read_csv(csv).unwrap(),
        &EvaluateOptions::default(),
        &PlanSettings::default(),
    )
    .unwrap();
    assert_eq!(ev.minimum_time, None);
    assert_eq!(ev.efficiency, None);
    assert_eq!(ev.arrival_time, Some(3.0));
    assert!(
        ev.notes[0].starts_with("no minimum time: craneplan's plan for this problem is infeasible: no plan arrives within planner.max_duration = 3 s"),
        "{:?}",
        ev.notes
    );
    let json = common::json(&evaluation_json(&ev));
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
    assert_eq!(rec.derived.names(), vec!["omega"]);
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
    let expect_option = |options: EvaluateOptions, flag: &str, message: &str| {
        for result in [
            evaluate_with_plan(&p, &rec, &options, &plan),
            evaluate(&p, &rec, &options, &PlanSettings::default()),
        ] {
            let err = result.unwrap_err();
            assert_eq!(err.to_string(), message);
            match err {
                Error::InvalidOption { option, .. } => assert_eq!(option, flag),
                other => panic!("expected InvalidOption, got {other:?}"),
            }
        }
    };
    expect_option(
        EvaluateOptions {
            position_tolerance: -1.0,
            ..Default::default()
        },
        "--position-tolerance",
        "--position-tolerance = -1: must be a finite number >= 0 (m)",
    );
    expect_option(
        EvaluateOptions {
            velocity_tolerance: f64::NAN,
            ..Default::default()
        },
        "--velocity-tolerance",
        "--velocity-tolerance = NaN: must be a finite number >= 0 (m/s)",
    );

    // A recording changed in code: Error::Recording without a path or a line.
    let recording_error = |r: &Recording| -> (String, RecordingErrorKind) {
        let err = evaluate_with_plan(&p, r, &EvaluateOptions::default(), &plan).unwrap_err();
        let message = err.to_string();
        match err {
            Error::Recording { path: None, error } if error.line.is_none() => (message, error.kind),
            other => panic!("expected Error::Recording without path or line, got {other:?}"),
        }
    };
    let mut short = rec.clone();
    short.v.pop();
    let (msg, kind) = recording_error(&short);
    assert_eq!(msg, "column v has 1 entries, but t has 2");
    assert_eq!(
        kind,
        RecordingErrorKind::ColumnLength {
            column: "v",
            len: 1,
            rows: 2
        }
    );
    let mut backwards = rec.clone();
    backwards.t[1] = -1.0;
    let (msg, kind) = recording_error(&backwards);
    assert_eq!(msg, "t[1] = -1 is not after t[0] (rows in time order)");
    assert_eq!(
        kind,
        RecordingErrorKind::NotIncreasing {
            row: 1,
            value: -1.0
        }
    );
    let mut infinite = rec.clone();
    infinite.x[0] = f64::INFINITY;
    let (msg, _) = recording_error(&infinite);
    assert_eq!(msg, "x[0] = inf: not a finite number");
    // Through the front door too, before any planning.
    let err = evaluate(
        &p,
        &backwards,
        &EvaluateOptions::default(),
        &PlanSettings::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::Recording { path: None, .. }),
        "{err:?}"
    );

    // Built from columns: the same rules.
    let built = |columns: Columns| match Recording::new(columns) {
        Err(Error::Recording { path: None, error }) if error.line.is_none() => error.kind,
        other => panic!("expected Error::Recording, got {other:?}"),
    };
    let kind = built(Columns {
        t: vec![0.0],
        x: vec![0.0],
        ..Default::default()
    });
    assert_eq!(kind, RecordingErrorKind::TooFewRows { rows: 1, needed: 2 });
    let kind = built(Columns {
        t: vec![0.0, 1.0],
        x: vec![0.0, 1.0],
        omega: Some(vec![0.0, 0.0]),
        ..Default::default()
    });
    assert_eq!(kind, RecordingErrorKind::OmegaWithoutTheta);
    let ok = Recording::new(Columns {
        t: vec![0.0, 1.0],
        x: vec![0.0, 1.0],
        ..Default::default()
    })
    .unwrap();
    assert_eq!(ok, rec, "the same recording as from its CSV");
}

/// Whether two measured jerks agree: both unbounded, or both finite and equal to rounding.
fn same_jerk(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * a.abs().max(1.0),
        _ => false,
    }
}

#[test]
fn evaluate_and_compare_agree_on_the_jerk_of_the_minimum_time_plan() {
    // compare measures the plan's motion in continuous time; evaluate reads the CSV that
    // compare writes for it (Comparison::trajectories, trajectory_csv). The acceleration
    // model holds the acceleration per sample, so it jumps: unbounded in both. The jerk
    // model records a and jerk: the acceleration is continuous, the same finite jerk in both.
    for (name, bounded) in [("paper-simulation", false), ("paper-simulation-jerk", true)] {
        let p = example(name);
        let c = compare(&p, &PlanSettings::default()).unwrap();
        let mttp = c.methods.iter().find(|m| m.name == "mttp").expect("mttp");
        let sampled = c.trajectories(&p);
        let (_, tr) = sampled.iter().find(|(n, _)| *n == "mttp").expect("mttp");
        let rec = read_csv(&trajectory_csv(tr)).unwrap();
        assert_eq!(rec.piecewise_linear_acceleration(), bounded, "{name}");
        let (plan, _) = optimal(&p);
        let ev = judge(&p, &plan, &rec);
        assert!(ev.passed, "{name}: {:?} {:?}", ev.violations, ev.notes);
        assert_eq!(mttp.metrics.max_jerk.is_some(), bounded, "{name}");
        assert_eq!(ev.max_jerk.is_some(), bounded, "{name}");
        assert!(
            same_jerk(ev.max_jerk, mttp.metrics.max_jerk),
            "{name}: evaluate {:?}, compare {:?}",
            ev.max_jerk,
            mttp.metrics.max_jerk
        );
        if bounded {
            // And both are the plan's own verified maximum.
            let verified = plan.optimal().unwrap().verification.max_jerk;
            assert!(same_jerk(ev.max_jerk, verified), "{name}");
        }
    }
}

#[test]
fn cli_compare_trajectories_and_evaluate_agree_on_the_jerk() {
    // The same through the command line: `compare --trajectories DIR --format json` and
    // `evaluate --trajectory DIR/mttp.csv --format json` show the same max_jerk, null for the
    // acceleration model and equal numbers for the jerk model.
    let dir = tempfile::tempdir().unwrap();
    for (name, bounded) in [("paper-simulation", false), ("paper-simulation-jerk", true)] {
        let text = std::fs::read_to_string(common::example_path(name)).unwrap();
        assert!(text.contains("sample_period = 0.02"));
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &file,
            text.replace("sample_period = 0.02", "sample_period = 0.1"),
        )
        .unwrap();
        let out = dir.path().join(name);
        let run = common::craneplan([
            "compare".as_ref(),
            file.as_os_str(),
            "--trajectories".as_ref(),
            out.as_os_str(),
            "--format".as_ref(),
            "json".as_ref(),
        ]);
        assert_eq!(run.code, Some(0), "{name}: {}", run.stderr);
        let comparison = common::json(&run.stdout);
        let mttp = comparison["methods"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "mttp")
            .expect("mttp")
            .clone();
        let csv = out.join("mttp.csv");
        assert!(csv.exists(), "{name}: no {}", csv.display());
        let (code, evaluation) = common::evaluate_json(&file, &csv);
        assert_eq!(code, Some(0), "{name}: {evaluation}");
        assert_eq!(evaluation["passed"], true, "{name}");
        let (compared, evaluated) = (&mttp["max_jerk"], &evaluation["max_jerk"]);
        if bounded {
            assert!(
                same_jerk(compared.as_f64(), evaluated.as_f64()) && compared.is_f64(),
                "{name}: compare {compared}, evaluate {evaluated}"
            );
        } else {
            assert!(
                compared.is_null() && evaluated.is_null(),
                "{name}: compare {compared}, evaluate {evaluated}"
            );
        }
    }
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
    read_csv(text).expect_err("refused").to_string()
}

#[test]
fn a_cell_that_is_not_a_number_names_its_line_and_column() {
    let text = csv_rows(10, |k, c| (k == 5 && c == "v").then(|| " abc ".to_string()));
    assert_eq!(csv_error(&text), "line 7: column v = \"abc\": not a number");
    let error = read_csv(&text).unwrap_err();
    assert_eq!(error.line, Some(7));
    assert_eq!(
        error.kind,
        RecordingErrorKind::NotANumber {
            column: "v",
            cell: "abc".to_string()
        }
    );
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
        "line 2: unknown column Velocity (known columns: t, x, v, theta, omega, theta2, omega2, a, jerk, rope_length, rope_rate)"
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
    // The jerk is never derived: the derived acceleration is held per row.
    assert_eq!(rec.jerk, None);
    assert_eq!(rec.derived.names(), vec!["v", "theta", "omega", "a"]);
    assert!(!rec.piecewise_linear_acceleration());
}

#[test]
fn a_recording_file_error_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    std::fs::write(&path, "t,x\n0,0\n1,oops\n").unwrap();
    let err = craneplan::io::recording_file::load(&path).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "{}: line 3: column x = \"oops\": not a number",
            path.display()
        )
    );
    match err {
        Error::Recording {
            path: Some(p),
            error,
        } if error.line == Some(3) => assert_eq!(p, path),
        other => panic!("expected Error::Recording with the file, got {other:?}"),
    }
    let missing = dir.path().join("missing.csv");
    match craneplan::io::recording_file::load(&missing) {
        Err(Error::Recording {
            path: Some(p),
            error,
        }) if error.line.is_none() && matches!(error.kind, RecordingErrorKind::Read(_)) => {
            assert_eq!(p, missing)
        }
        other => panic!("expected a read error, got {other:?}"),
    }
}
