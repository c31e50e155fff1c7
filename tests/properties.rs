//! Property tests over random problems. Case count: `PROPTEST_CASES` (default 24 per test).

mod common;

use craneplan::io::{problem_file, recording_file};
use craneplan::planner::lp::certificate::check;
use craneplan::planner::lp::{FarkasCertificate, HorizonLp};
use craneplan::planner::search::bounds::lower_bound_samples;
use craneplan::problem::{Crane, Limits, Start};
use craneplan::{plan, plan_by, Method, PlanSettings, Problem, Status, Trajectory};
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
        rng_seed: common::proptest_seed(),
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
                let mut limits = Limits::new(swing, v_max, a_max);
                limits.jerk = jerk;
                let target = if backwards { x0 - d } else { x0 + d };
                let mut p = Problem::new(Crane::new(l, g), target, limits, t.min(quarter));
                p.start = Start {
                    position: x0,
                    velocity: st.0 * v_max,
                    swing_angle: st.1 * swing,
                    swing_rate: st.2 * swing * w,
                    acceleration: if jerk.is_some() { st.3 * a_max } else { 0.0 },
                    ..Start::default()
                };
                p.planner.no_overshoot = no_overshoot && st.0 == 0.0;
                p.planner.max_duration = Some(200.0);
                p.planner.between_samples = between;
                p
            },
        )
}

/// Random moves far smaller than the limits, from rest: 1e-9 to 1e-3 m (log-uniform), with
/// the limits, the rope, the sampling and the options of [`feasible_problem`].
fn tiny_move_problem() -> impl Strategy<Value = Problem> {
    (
        feasible_problem(),
        -9.0f64..-3.0,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(mut p, exponent, backwards, no_overshoot)| {
            let d = 10f64.powf(exponent);
            p.start = Start {
                position: p.start.position,
                ..Start::default()
            };
            p.target.position = Some(if backwards {
                p.start.position - d
            } else {
                p.start.position + d
            });
            p.planner.no_overshoot = no_overshoot;
            p
        })
}

/// The random problems of the planning properties: mostly moderate moves, one in four tiny.
fn any_problem() -> impl Strategy<Value = Problem> {
    prop_oneof![3 => feasible_problem(), 1 => tiny_move_problem()]
}

/// The length of the move `|x_f − x_0|` (m).
fn move_length(p: &Problem) -> f64 {
    (p.target.position.unwrap() - p.start.position).abs()
}

/// Whether `p` is a move far smaller than its limits, from rest ([`tiny_move_problem`]).
fn is_tiny(p: &Problem) -> bool {
    move_length(p) <= 1e-3 && p.start.is_at_rest()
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

/// A move of `d` m from rest at 0 on a rope of `l` m under gravity `g`, within `swing` rad,
/// `v` m/s, `a` m/s² and, when given, `jerk` m/s³, sampled every `t` s.
fn tiny_move(
    (l, g): (f64, f64),
    (swing, v, a, jerk): (f64, f64, f64, Option<f64>),
    t: f64,
    d: f64,
    between_samples: bool,
    no_overshoot: bool,
) -> Problem {
    let mut limits = Limits::new(swing, v, a);
    limits.jerk = jerk;
    let mut p = Problem::new(Crane::new(l, g), d, limits, t);
    p.planner.max_duration = Some(200.0);
    p.planner.between_samples = between_samples;
    p.planner.no_overshoot = no_overshoot;
    p
}

/// `p` plans in `samples` on both methods, with `N* − 1` proven infeasible and an arrival
/// error within 1e-6 of the move.
fn assert_plans_on_both_methods(p: &Problem, samples: usize) {
    let d = move_length(p);
    for method in [Method::Fast, Method::Reference] {
        let result = plan_by(p, method).expect("a valid problem");
        let optimal = result
            .optimal()
            .unwrap_or_else(|| panic!("{method:?}: {:?}", result.message()));
        let cert = &optimal.certificate;
        assert_eq!(cert.samples, samples, "{method:?}");
        let below = cert.infeasibility.as_ref().expect("an LP at N* - 1");
        assert!(below.farkas.proven, "{method:?}: {below:?}");
        let tr = &optimal.trajectory;
        let miss = (tr.x[tr.samples()] - p.target.position.unwrap()).abs();
        assert!(
            miss <= 1e-6 * d,
            "{method:?}: missed a {d} m move by {miss} m"
        );
    }
}

// Tiny moves the properties below found. Each plans on the same problem with the move 3 to
// 1000 times longer (the limits are far away: the LP is the same up to scale), in the N*
// given.

#[test]
fn a_nanometre_move_on_a_short_rope_plans_in_the_4_samples_of_its_states() {
    // Found: both methods end in a solver failure at N = 1 (Clarabel: InsufficientProgress;
    // at 10x the move Clarabel claims a plan at N = 1 that misses the target).
    let p = tiny_move(
        (0.7653725464689715, 9.719559731441056),
        (
            0.191106956901451,
            0.9871598920376341,
            0.2540873277318926,
            None,
        ),
        0.14798670690426433,
        1.1830869157559474e-9,
        false,
        false,
    );
    assert_plans_on_both_methods(&p, 4);
}

#[test]
fn a_nanometre_jerk_move_held_between_samples_plans_in_the_5_samples_of_its_states() {
    // Found: both methods end in a solver failure at N = 7 (Clarabel: NumericalError).
    let p = tiny_move(
        (3.168421062075528, 9.787341570717599),
        (0.02, 2.772101892480994, 0.1, Some(0.7706435426038354)),
        0.16144300243782053,
        1.380311632951143e-9,
        true,
        false,
    );
    assert_plans_on_both_methods(&p, 5);
}

#[test]
#[ignore = "known failure class: moves below about 1e-7 m in the jerk model with limits between \
            samples; both backends stall on the LP at N = 15 (about 1 % of such moves, see the \
            README's soak section)"]
fn a_nanometre_jerk_move_without_overshoot_held_between_samples_plans_in_9_samples() {
    // Found: both methods end in a solver failure at N = 1 (Clarabel claims a plan that
    // misses the target; verification refuses it).
    let p = tiny_move(
        (3.567427840730093, 9.87092919732875),
        (
            0.040389831013969556,
            2.341068113455308,
            1.5234631859079761,
            Some(3.5064341039667974),
        ),
        0.1793810301903854,
        1.0094451471608493e-9,
        true,
        true,
    );
    assert_plans_on_both_methods(&p, 9);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn the_jerk_bound_is_the_rigid_body_s_curve(
        d in 1e-6f64..100.0, v in 0.05f64..5.0, a in 0.05f64..5.0, j in 0.05f64..50.0,
    ) {
        // Two independent constructions of the same time: the search's closed form and the
        // baseline's S-curve (peak velocity by bisection, built segment by segment).
        let mut p = Problem::new(Crane::new(1.2, 9.8), d, Limits::new(0.1, v, a), 0.01);
        p.limits.jerk = Some(j);
        let baseline = craneplan::analysis::baselines::rigid_body::rigid_body_motion(&p).unwrap();
        let bound = craneplan::planner::search::bounds::jerk_limited_time(d, v, a, j);
        prop_assert!((bound - baseline.duration()).abs() <= 1e-9 * bound, "{} vs {}", bound, baseline.duration());
    }

    #[test]
    fn every_plan_verifies_and_one_sample_less_is_infeasible(p in any_problem()) {
        let result = plan(&p).expect("valid by construction");
        prop_assert_ne!(result.status(), Status::SolverFailure, "{:?}", result.message());
        if result.status() == Status::Infeasible {
            // Possible with a swinging start; nothing more to check.
            prop_assert!(!is_tiny(&p), "a tiny move from rest has a plan: {:?}", result.message());
            return Ok(());
        }
        let optimal = result.optimal().unwrap();
        let cert = &optimal.certificate;
        let tr = &optimal.trajectory;
        // N* is at least the rigid-body bound and N* - 1 is shown infeasible.
        prop_assert!(cert.samples >= lower_bound_samples(&p));
        prop_assert_eq!(cert.infeasible_samples, Some(cert.samples - 1));
        if cert.samples > 1 {
            let check = cert.infeasibility.as_ref().expect("an LP at N* - 1");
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
            let ver = optimal.verification;
            let start_swing = p.start.swing_angle.abs();
            prop_assert!(ver.max_swing_continuous <= p.limits.swing_angle.max(start_swing) * (1.0 + 1e-6), "{:?}", ver);
            prop_assert!(ver.max_velocity_continuous <= p.limits.velocity * (1.0 + 1e-6), "{:?}", ver);
        }
        if p.planner.no_overshoot {
            let s = (p.target.position.unwrap() - p.start.position).signum();
            prop_assert!(tr.x.iter().all(|x| s * (x - p.target.position.unwrap()) <= 1e-6));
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
        prop_assert!((end[0] - p.target.position.unwrap()).abs() < 1e-6);
        prop_assert!(end[1].abs() < 1e-6 && end[2].abs() < 1e-6 && end[3].abs() < 1e-6);
        if is_tiny(&p) {
            // The arrival is exact relative to the move, not only to the 1e-6 m above: the
            // returned plan and the independent integration both end within 1e-6 of the move
            // (plus the rounding of positions of the size of x_0 and x_f, 1e-12 of them).
            let d = move_length(&p);
            let allowed = 1e-6 * d + 1e-12 * (p.start.position.abs() + p.target.position.unwrap().abs());
            let last = tr.samples();
            let miss = (tr.x[last] - p.target.position.unwrap()).abs();
            prop_assert!(miss <= allowed, "plan misses a {} m move by {} m", d, miss);
            let miss = (end[0] - p.target.position.unwrap()).abs();
            prop_assert!(miss <= allowed, "RK4 misses a {} m move by {} m", d, miss);
        }
    }

    #[test]
    fn the_fast_path_finds_the_reference_horizon(p in any_problem()) {
        // The structured IPM with the secant search against Clarabel with bisection.
        let fast = plan_by(&p, Method::Fast).expect("valid");
        let reference = plan_by(&p, Method::Reference).expect("valid");
        prop_assert_ne!(fast.status(), Status::SolverFailure, "{:?}", fast.message());
        // Clarabel's plan can miss the target by just over the 1e-6 m the verification allows
        // (seen once: 1.3e-6 m, jerk model between samples); then there is nothing to compare.
        prop_assume!(reference.status() != Status::SolverFailure, "{:?}", reference.message());
        prop_assert_eq!(fast.status(), reference.status(), "{:?} / {:?}", fast.message(), reference.message());
        if let (Some(f), Some(r)) = (fast.optimal(), reference.optimal()) {
            let (f, r) = (&f.certificate, &r.certificate);
            prop_assert_eq!(f.samples, r.samples);
            let proven = |c: &craneplan::planner::search::Certificate| c.infeasibility.as_ref().is_none_or(|i| i.farkas.proven);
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
        prop_assume!(result.status() == Status::Optimal);
        let n = result.optimal().unwrap().certificate.samples;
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
        if let Ok(recording) = recording_file::read_csv(&text) {
            let p = problem_file::parse(PROBLEM).unwrap().problem;
            let _ = craneplan::analysis::evaluate::evaluate(
                &p,
                &recording,
                &Default::default(),
                &PlanSettings::default(),
            );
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
        if let Ok(file) = problem_file::parse(&text) {
            let mut problem = file.problem;
            // Keep the run short: a capped horizon still exercises every path.
            problem.planner.max_duration = Some(problem.max_duration().min(20.0));
            problem.planner.sample_period = problem.planner.sample_period.max(0.05);
            let _ = plan(&problem);
        }
    }
}
