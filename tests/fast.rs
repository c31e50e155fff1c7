//! The structured interior-point backend against Clarabel on the same LPs.

mod common;

use common::example_at as example;
use craneplan::crane::discretize::zero_order_hold;
use craneplan::crane::model::ContinuousModel;
use craneplan::planner::lp::certificate::check;
use craneplan::planner::lp::formulation::Dynamics;
use craneplan::planner::lp::intersample::Intersample;
use craneplan::planner::lp::structured::MARGIN_ACCURACY;
use craneplan::planner::lp::{
    ClarabelBackend, FarkasCertificate, HorizonLp, LpAnswer, LpBackend, SolveContext,
    StructuredBackend,
};
use craneplan::planner::plan::plan_with_backends;
use craneplan::planner::search::Strategy;
use craneplan::planner::settings::PlanSettings;
use craneplan::Problem;

/// Clarabel's answer to `lp`, with no observer and no deadline.
fn clarabel(lp: &HorizonLp) -> LpAnswer {
    ClarabelBackend::default().solve(&lp.lp, &SolveContext::default())
}

fn lp(p: &Problem, horizon: usize) -> HorizonLp {
    let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
    let model = zero_order_hold(&c, p.planner.sample_period);
    let checks = p.planner.between_samples.then(|| Intersample::new(p, &c));
    HorizonLp::build_with(p, Dynamics::Invariant(&model), horizon, checks.as_ref())
}

/// Clarabel's `t*` at `horizon`, and the structured backend's answer (solved for the sign
/// only when `sign`).
fn answers(lp: &HorizonLp, sign: bool) -> (f64, f64, Vec<f64>, FarkasCertificate) {
    let horizon = lp.horizon;
    let LpAnswer::Margin { margin: t_star, .. } = clarabel(lp) else {
        panic!("clarabel answers N = {horizon}");
    };
    let context = SolveContext::default();
    let fast = match sign {
        true => StructuredBackend.solve_for_sign(&lp.lp, &context),
        false => StructuredBackend.solve(&lp.lp, &context),
    };
    let LpAnswer::Margin { margin, z, dual } = fast else {
        panic!("structured answers N = {horizon}");
    };
    (t_star, margin, z, dual)
}

/// `z` meets the dynamics and every row relaxed by `margin`; when `margin > 0`, `dual` is a
/// certificate the independent check proves.
fn assert_evidence(lp: &HorizonLp, margin: f64, z: &[f64], dual: &FarkasCertificate) {
    let horizon = lp.horizon;
    assert!(
        lp.lp.equalities.max_violation(z, true) < 1e-7,
        "N = {horizon}"
    );
    let mut relaxed = lp.lp.inequalities.clone();
    for (rhs, w) in relaxed.rhs.iter_mut().zip(&lp.lp.relaxation_weights) {
        *rhs += margin * w;
    }
    assert!(relaxed.max_violation(z, false) < 1e-7, "N = {horizon}");
    if margin > 0.0 {
        let proof = check(&lp.lp, &lp.variable_bounds, &lp.rebuild_certificate(dual));
        assert!(proof.proven, "N = {horizon}: {proof:?}");
    }
}

/// Both backends at `horizon`: the margins agree, and the fast answer has its evidence.
fn cross_check(p: &Problem, horizon: usize) {
    let lp = lp(p, horizon);
    let (t_star, margin, z, dual) = answers(&lp, false);
    let allowed = (MARGIN_ACCURACY * t_star.abs()).max(1e-7);
    assert!(
        (margin - t_star).abs() <= allowed,
        "N = {horizon}: {margin} vs clarabel {t_star}"
    );
    assert_evidence(&lp, margin, &z, &dual);
}

/// `solve_for_sign` at `horizon`: the sign of Clarabel's `t*`, a bound on the right side of
/// it (the margin its point attains, or the dual's lower bound), and the evidence.
fn sign_check(p: &Problem, horizon: usize) {
    let lp = lp(p, horizon);
    let (t_star, margin, z, dual) = answers(&lp, true);
    assert_eq!(
        margin > 0.0,
        t_star > 0.0,
        "N = {horizon}: {margin} vs {t_star}"
    );
    if margin <= 0.0 {
        assert!(
            margin >= t_star - 1e-7,
            "N = {horizon}: attained {margin} < t* {t_star}"
        );
        assert_evidence(&lp, margin, &z, &dual);
    } else {
        assert!(
            margin <= t_star + 1e-7,
            "N = {horizon}: bound {margin} > t* {t_star}"
        );
        let proof = check(&lp.lp, &lp.variable_bounds, &lp.rebuild_certificate(&dual));
        assert!(proof.proven, "N = {horizon}: {proof:?}");
    }
}

#[test]
fn solving_for_the_sign_decides_it_with_evidence() {
    for (name, t, minimum) in [
        ("paper-simulation", 0.02, 384),
        ("paper-simulation-jerk", 0.02, 410),
        ("paper-experiment", 0.005, 1384),
    ] {
        let p = example(name, t);
        for horizon in [minimum - 10, minimum - 1, minimum, minimum + 5] {
            sign_check(&p, horizon);
        }
    }
}

#[test]
fn agrees_on_the_paper_cases_around_the_minimum() {
    let cases = [
        ("paper-simulation", 0.02, 384),
        ("paper-simulation-jerk", 0.02, 410),
        ("paper-experiment", 0.02, 346),
        ("paper-experiment-jerk", 0.02, 352),
        ("paper-moving-start", 0.02, 348),
        ("paper-simulation", 0.005, 1536),
    ];
    for (name, t, minimum) in cases {
        let p = example(name, t);
        for horizon in [minimum - 30, minimum - 1, minimum, minimum + 10] {
            cross_check(&p, horizon);
        }
    }
}

#[test]
fn agrees_with_limits_between_samples_and_without_overshoot() {
    let mut p = example("paper-simulation-jerk", 0.1);
    p.planner.between_samples = true;
    for horizon in [70, 81, 82] {
        cross_check(&p, horizon);
    }
    let mut p = example("paper-simulation", 0.1);
    p.planner.no_overshoot = true;
    for horizon in [70, 76, 77] {
        cross_check(&p, horizon);
    }
}

#[test]
fn short_horizons_are_decided_by_the_dynamics_alone() {
    // Fewer samples than states: the terminal state cannot be reached whatever the limits.
    let p = example("paper-simulation", 0.1);
    for horizon in 1..4 {
        let lp = lp(&p, horizon);
        assert!(
            matches!(
                StructuredBackend.solve(&lp.lp, &SolveContext::default()),
                LpAnswer::Failed(_)
            ),
            "N = {horizon}"
        );
    }
    // A nanometre move needs 4 samples; bisection from N = 1 asks N = 1 and 3 on the way.
    // No LP backend is asked there: the dynamics alone are decided exactly, with a checked
    // certificate, whatever the backends.
    let mut p = p;
    p.target.position = Some(1e-9);
    let settings = PlanSettings::default();
    let clarabel = ClarabelBackend::default();
    let both = plan_with_backends(
        &p,
        &[&StructuredBackend, &clarabel],
        Strategy::Bisection,
        &settings,
    )
    .unwrap();
    let alone = plan_with_backends(&p, &[&clarabel], Strategy::Bisection, &settings).unwrap();
    let (with_both, reference) = (both.optimal(), alone.optimal());
    let (with_both, reference) = (with_both.expect("optimal"), reference.expect("optimal"));
    assert_eq!(with_both.certificate.samples, 4);
    assert_eq!(
        with_both.certificate.infeasibility,
        reference.certificate.infeasibility
    );
    let below = with_both
        .certificate
        .infeasibility
        .as_ref()
        .expect("N = 3 has evidence");
    assert!(below.farkas.proven, "{below:?}");
    assert_eq!(below.limit_shortfall, None);
    let solves = &both.stats.solves;
    let short: Vec<_> = solves.iter().filter(|s| s.samples < 4).collect();
    assert!(!short.is_empty(), "{solves:?}");
    for solve in short {
        assert_eq!(
            (solve.backend, solve.feasible),
            ("dynamics-only", Some(false)),
            "{solves:?}"
        );
    }
}
