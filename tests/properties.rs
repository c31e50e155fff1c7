//! Property tests over random problems. Case count: `PROPTEST_CASES` (default 24 per test).

use craneplan::io::problem_file;
use craneplan::planner::lp::certificate::check;
use craneplan::planner::lp::{FarkasCertificate, HorizonLp};
use craneplan::planner::search::bounds::lower_bound_samples;
use craneplan::problem::{Crane, Limits, Planner, Start, Target};
use craneplan::{plan, plan_by, Method, Problem, Status, Trajectory};
use proptest::prelude::*;

/// A small valid problem for the evaluate property.
const PROBLEM: &str = "[crane]\nrope_length = 1.2\n[target]\nposition = 1.0\n[limits]\nswing_angle = 0.1\nvelocity = 1.0\nacceleration = 1.0\n[planner]\nsample_period = 0.1\n";

/// A header and rows of its width: mostly increasing times and plausible values, sometimes
/// NaN, empty, non-numeric or huge cells, or a row out of time order.
fn recording_text() -> impl Strategy<Value = (String, Vec<Vec<String>>)> {
    let headers = vec![
        "t,x",
        "t,x,v",
        "t,x,theta",
        "t,x,v,a,theta,omega,jerk",
        "x,t",
        "t,x,x",
    ];
    prop::sample::select(headers).prop_flat_map(|header| {
        let width = header.split(',').count();
        let cell = prop_oneof![
            60 => (-2.0f64..2.0).prop_map(|v| format!("{v}")),
            1 => prop::sample::select(vec!["nan", "", "x", "1e400", "inf"]).prop_map(String::from),
        ];
        let row = prop::collection::vec(cell, width);
        (Just(header.to_string()), prop::collection::vec(row, 0..30)).prop_map(|(h, mut rows)| {
            // Times in order unless the row count is a multiple of 5.
            let shuffled = rows.len() % 5 == 0;
            for (k, row) in rows.iter_mut().enumerate() {
                if !(shuffled && k % 7 == 3) {
                    row[0] = format!("{}", k as f64 * 0.1);
                }
            }
            (h, rows)
        })
    })
}

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(24);
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

/// Random problems that have a plan: a moderate start state, horizons of tens to a few
/// hundred samples.
fn feasible_problem() -> impl Strategy<Value = Problem> {
    (
        (0.3f64..4.0, 9.7f64..9.9),
        (-3.0f64..3.0, 0.05f64..6.0, any::<bool>()),
        (
            0.02f64..0.2,
            0.2f64..3.0,
            0.1f64..2.0,
            prop::option::of(0.5f64..5.0),
        ),
        (-0.5f64..0.5, -0.5f64..0.5, -0.3f64..0.3, -0.5f64..0.5),
        (0.04f64..0.2, any::<bool>(), any::<bool>()),
    )
        .prop_map(
            |((l, g), (x0, d, backwards), lim, st, (t, no_overshoot, between))| {
                let (swing, v_max, a_max, jerk) = lim;
                let w = (g / l).sqrt();
                let quarter = std::f64::consts::FRAC_PI_2 / w;
                Problem {
                    crane: Crane::new(l, g),
                    start: Start {
                        position: x0,
                        velocity: st.0 * v_max,
                        swing_angle: st.1 * swing,
                        swing_rate: st.2 * swing * w,
                        acceleration: if jerk.is_some() { st.3 * a_max } else { 0.0 },
                    },
                    target: Target {
                        position: if backwards { x0 - d } else { x0 + d },
                    },
                    limits: Limits {
                        swing_angle: swing,
                        velocity: v_max,
                        acceleration: a_max,
                        jerk,
                    },
                    planner: Planner {
                        sample_period: t.min(quarter),
                        no_overshoot: no_overshoot && st.0 == 0.0,
                        max_duration: 200.0,
                        between_samples: between,
                        model: craneplan::problem::SwingModel::Linear,
                    },
                    controller: None,
                    disturbance: None,
                }
            },
        )
}

/// The continuous linearized crane `q' = A q + B u` written out here, apart from the library,
/// and integrated with classical RK4 over 40 substeps per sample.
fn rk4_resimulate(p: &Problem, tr: &Trajectory) -> Vec<[f64; 5]> {
    let (l, g) = (p.crane.rope_length, p.crane.gravity);
    let jerk_model = tr.jerk.is_some();
    let f = |q: [f64; 5], u: f64| -> [f64; 5] {
        let a = if jerk_model { q[4] } else { u };
        let j = if jerk_model { u } else { 0.0 };
        [q[1], a, q[3], -(g / l) * q[2] - a / l, j]
    };
    let s = &p.start;
    let mut q = [
        s.position,
        s.velocity,
        s.swing_angle,
        s.swing_rate,
        s.acceleration,
    ];
    let input = |k: usize| {
        if jerk_model {
            tr.jerk.as_ref().unwrap()[k]
        } else {
            tr.a[k]
        }
    };
    let substeps = 40;
    let h = p.planner.sample_period / substeps as f64;
    let mut out = vec![q];
    for k in 0..tr.samples() {
        let u = input(k);
        for _ in 0..substeps {
            let add = |q: [f64; 5], d: [f64; 5], c: f64| std::array::from_fn(|i| q[i] + c * d[i]);
            let k1 = f(q, u);
            let k2 = f(add(q, k1, h / 2.0), u);
            let k3 = f(add(q, k2, h / 2.0), u);
            let k4 = f(add(q, k3, h), u);
            q = std::array::from_fn(|i| {
                q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        out.push(q);
    }
    out
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_plan_verifies_and_one_sample_less_is_infeasible(p in feasible_problem()) {
        let result = plan(&p).expect("valid by construction");
        prop_assert_ne!(result.status, Status::SolverFailure, "{:?}", result.message);
        if result.status == Status::Infeasible {
            // Possible with a swinging start; nothing more to check.
            return Ok(());
        }
        let cert = result.certificate.unwrap();
        let tr = result.trajectory.as_ref().unwrap();
        // N* is at least the rigid-body bound and N* - 1 is shown infeasible.
        prop_assert!(cert.samples >= lower_bound_samples(&p));
        prop_assert_eq!(cert.infeasible_samples, Some(cert.samples - 1));
        if cert.samples > 1 {
            let check = cert.infeasibility.expect("an LP at N* - 1");
            prop_assert!(check.farkas.proven, "{:?}", check);
        }
        // Limits at every sample, checked here on the returned trajectory.
        let ok = |v: &[f64], lim: f64| v.iter().all(|x| x.abs() <= lim * (1.0 + 1e-6));
        prop_assert!(ok(&tr.theta, p.limits.swing_angle));
        prop_assert!(ok(&tr.v, p.limits.velocity));
        prop_assert!(ok(&tr.a, p.limits.acceleration));
        if let (Some(j), Some(jl)) = (&tr.jerk, p.limits.jerk) {
            prop_assert!(ok(j, jl));
        }
        if p.planner.between_samples {
            // Exact maxima over continuous time; a start already at the limit may touch it.
            let ver = result.verification.unwrap();
            let start_swing = p.start.swing_angle.abs();
            prop_assert!(ver.max_swing_continuous <= p.limits.swing_angle.max(start_swing) * (1.0 + 1e-6), "{:?}", ver);
            prop_assert!(ver.max_velocity_continuous <= p.limits.velocity * (1.0 + 1e-6), "{:?}", ver);
        }
        if p.planner.no_overshoot {
            let s = (p.target.position - p.start.position).signum();
            prop_assert!(tr.x.iter().all(|x| s * (x - p.target.position) <= 1e-6));
        }
        // An independent RK4 integration of the continuous model under the held inputs
        // reproduces the trajectory and ends at rest at the target.
        let sim = rk4_resimulate(&p, tr);
        for (k, q) in sim.iter().enumerate() {
            let got = [tr.x[k], tr.v[k], tr.theta[k], tr.omega[k], tr.a[k]];
            // In the acceleration model `a` is the input, not a state of the integration.
            let states = if tr.jerk.is_some() { 5 } else { 4 };
            for i in 0..states {
                prop_assert!((q[i] - got[i]).abs() < 1e-7 * (1.0 + got[i].abs()), "k={} i={} {} vs {}", k, i, q[i], got[i]);
            }
        }
        let end = sim.last().unwrap();
        prop_assert!((end[0] - p.target.position).abs() < 1e-6);
        prop_assert!(end[1].abs() < 1e-6 && end[2].abs() < 1e-6 && end[3].abs() < 1e-6);
    }

    #[test]
    fn the_fast_path_finds_the_reference_horizon(p in feasible_problem()) {
        // The structured IPM with the secant search against Clarabel with bisection.
        let fast = plan_by(&p, Method::Fast).expect("valid");
        let reference = plan_by(&p, Method::Reference).expect("valid");
        prop_assert_ne!(fast.status, Status::SolverFailure, "{:?}", fast.message);
        // Clarabel's plan can miss the target by just over the 1e-6 m the verification allows
        // (seen once: 1.3e-6 m, jerk model between samples); then there is nothing to compare.
        prop_assume!(reference.status != Status::SolverFailure, "{:?}", reference.message);
        prop_assert_eq!(fast.status, reference.status, "{:?} / {:?}", fast.message, reference.message);
        if let (Some(f), Some(r)) = (fast.certificate, reference.certificate) {
            prop_assert_eq!(f.samples, r.samples);
            let proven = |c: craneplan::planner::search::Certificate| c.infeasibility.is_none_or(|i| i.farkas.proven);
            prop_assert!(proven(f) && proven(r), "{:?} / {:?}", f, r);
        }
    }

    #[test]
    fn no_multipliers_prove_a_feasible_horizon_infeasible(
        p in feasible_problem(),
        seed in prop::collection::vec(-1.0f64..1.0, 64),
    ) {
        // Soundness of the certificate check: at a horizon with a plan, any y must fail.
        let result = plan(&p).expect("valid");
        prop_assume!(result.status == Status::Optimal);
        let n = result.certificate.unwrap().samples;
        prop_assume!(n >= 1);
        let continuous = craneplan::crane::model::ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
        let model = craneplan::crane::discretize::zero_order_hold(&continuous, p.planner.sample_period);
        let lp = HorizonLp::build(&p, &model, n);
        let pick = |i: usize| seed[i % seed.len()] * 10f64.powi((i % 7) as i32 - 3);
        let raw = FarkasCertificate {
            y_eq: (0..lp.lp.equalities.len()).map(pick).collect(),
            y_le: (0..lp.lp.inequalities.len()).map(|i| pick(i + 13).abs()).collect(),
        };
        prop_assert!(!check(&lp.lp, &lp.variable_bounds, &raw).proven);
        let rebuilt = lp.rebuild_certificate(&raw);
        prop_assert!(!check(&lp.lp, &lp.variable_bounds, &rebuilt).proven);
    }

    #[test]
    fn no_recording_makes_evaluate_panic((header, rows) in recording_text()) {
        let mut text = format!("{header}\n");
        for row in &rows {
            text.push_str(&row.join(","));
            text.push('\n');
        }
        if let Ok(recording) = craneplan::analysis::evaluate::read_csv(&text) {
            let p = problem_file::parse(PROBLEM).unwrap();
            let _ = craneplan::analysis::evaluate::evaluate(&p, &recording, &Default::default());
        }
    }

    #[test]
    fn no_problem_file_makes_it_panic(
        values in prop::collection::vec(
            prop_oneof![
                Just("nan".to_string()), Just("inf".to_string()), Just("-inf".to_string()),
                Just("0".to_string()), Just("-1".to_string()), Just("1e308".to_string()),
                Just("\"x\"".to_string()), Just("true".to_string()), Just("[1]".to_string()),
                (-1e3f64..1e3).prop_map(|v| format!("{v:?}")),
                (1e-4f64..1.0).prop_map(|v| format!("{v:?}")),
            ],
            14,
        ),
        drop in 0usize..20,
    ) {
        let keys = [
            ("crane", "rope_length"), ("crane", "gravity"), ("start", "position"),
            ("start", "velocity"), ("start", "swing_angle"), ("start", "swing_rate"),
            ("start", "acceleration"), ("target", "position"), ("limits", "swing_angle"),
            ("limits", "velocity"), ("limits", "acceleration"), ("limits", "jerk"),
            ("planner", "sample_period"), ("planner", "max_duration"),
        ];
        let mut text = String::new();
        let mut table = "";
        for (i, ((t, k), v)) in keys.iter().zip(&values).enumerate() {
            if i == drop {
                continue;
            }
            if *t != table {
                text.push_str(&format!("[{t}]\n"));
                table = t;
            }
            text.push_str(&format!("{k} = {v}\n"));
        }
        if let Ok(mut problem) = problem_file::parse(&text) {
            // Keep the run short: a capped horizon still exercises every path.
            problem.planner.max_duration = problem.planner.max_duration.min(20.0);
            problem.planner.sample_period = problem.planner.sample_period.max(0.05);
            let _ = plan(&problem);
        }
    }
}
