//! Warm starts for a replan: the plan being followed and its certificate, moved on by the `m`
//! samples since it began, as candidate answers for the two horizons a replan decides first.
//!
//! A replanner `m` samples into a plan of `N*` samples, whose LP at `N* − 1` a Farkas
//! certificate proved infeasible, decides `N* − m` and `N* − m − 1` from the state it measures
//! (`crate::planner::replan`). Both have a candidate answer before any LP is solved:
//!
//! * the plan's remaining inputs `u_m … u_{N*−1}`: from the state the plan predicted they
//!   arrive in `N* − m` samples within every limit; from a measured state near it they are
//!   landed on the target (`super::landing`) and re-simulated, like any solver's plan, and
//!   held to the LP's own rows (`HorizonLp::margin_at` at most 0), as a solver's plan is:
//!   between samples those are the limits tightened at check points, and a moved plan that
//!   keeps the limits themselves but not the rows would answer a horizon whose LP is proven
//!   infeasible from the same state;
//! * the certificate's multipliers after sample `m`. Split `y = (y_P, y_Q)` into the rows of
//!   the first `m` steps (with the limit rows at samples `≤ m`) and the rest, and the
//!   variables into the prefix `z_P` (up to `q_m`) and the tail. The tail's columns appear only
//!   in the rows of `Q`, so `A_Qᵀ y_Q = 0` there: `y_Q` is a certificate for the LP from `q_m`
//!   held constant, whose right-hand side is `b_Q − A_{Q,q_m} q_m`. Its value is
//!   `b_Qᵀy_Q − y_Qᵀ A_{Q,q_m} q_m = b_Qᵀy_Q + y_Pᵀ A_P z_P ≤ b_Qᵀy_Q + y_Pᵀ b_P = bᵀy < 0`
//!   (the columns of `z_P` give `A_Pᵀ y_P + A_{Q,q_m}ᵀ y_Q = 0` on `q_m` and `A_Pᵀ y_P = 0`
//!   before it, and any prefix within the limits, the plan's, has `A_P z_P ≤ b_P`). So from
//!   any state a plan within the limits reaches in `m` samples, `N* − m − 1` is infeasible by
//!   the old multipliers; from a measured state near it the value moves linearly and the
//!   check decides. (It is the plain fact in multipliers: a shorter plan from `q_m` would
//!   make, after the prefix, a plan of `N* − 1` samples.)
//!
//! The LPs scale their variables by the move (`super::formulation::Scales`), which changes as
//! the crane moves, so the multipliers are kept in physical units ([`StageMultipliers`]): a
//! row on state `i` of an LP is its physical row times `|a| / s_i` (`a` its coefficient, `s_i`
//! the state's scale), a dynamics row its physical row over `s_i`. Only the multipliers the
//! rebuild cannot recompute are kept: those of the one-entry rows on states (the limits at
//! the samples, no overshoot) and of the last step's dynamics rows; the rebuild
//! (`super::costate`) recomputes the costates and the input bounds' from them, and a
//! row of several entries (a check point between samples) starts at 0. A candidate is trusted
//! no more than a solver's answer: the plan is verified, the certificate rebuilt and checked.

use super::{FarkasCertificate, HorizonLp};
use crate::crane::hoisting::StageMaps;

/// What a replan starts from: the plan being followed, from the sample the crane is at on,
/// and its certificate moved on as far (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WarmStart {
    /// The plan's remaining inputs: the candidate plan of `inputs.len()` samples.
    pub inputs: Vec<f64>,
    /// The candidate certificate, for the horizon one sample shorter.
    pub multipliers: Option<StageMultipliers>,
    /// With hoisting, the rope's stage maps from the crane's sample on
    /// ([`StageMaps::from_sample`]): the problem's own, without discretizing the rope again.
    pub stages: Option<StageMaps>,
}

/// The multiplier of one limit row on a state, in physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StateRow {
    sample: usize,
    component: usize,
    /// The sign of the row's coefficient: `+1` bounds the state from above, `−1` from below.
    sign: f64,
    multiplier: f64,
}

/// The multipliers of a Farkas certificate that a later LP of the same crane can take as its
/// own (module docs), in physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct StageMultipliers {
    horizon: usize,
    /// The nonzero multipliers of the one-entry rows on states, in sample order.
    rows: Vec<StateRow>,
    /// The multipliers of the last step's dynamics rows: `(component, λ / s_i)`.
    terminal: Vec<(usize, f64)>,
}

impl StageMultipliers {
    /// The multipliers of `certificate`, a certificate of `lp`, in physical units.
    pub fn of(lp: &HorizonLp, certificate: &FarkasCertificate) -> Self {
        let mut rows: Vec<StateRow> = single_entry_state_rows(lp)
            .filter_map(|(r, sample, component, value)| {
                let multiplier =
                    certificate.y_le[r].max(0.0) * value.abs() / lp.state_scale[component];
                (multiplier > 0.0).then_some(StateRow {
                    sample,
                    component,
                    sign: value.signum(),
                    multiplier,
                })
            })
            .collect();
        rows.sort_by_key(|row| row.sample);
        let last = last_step_rows(lp);
        let terminal = match &last {
            Some((first, held)) => held
                .iter()
                .enumerate()
                .map(|(j, &i)| (i, certificate.y_eq[first + j] / lp.state_scale[i]))
                .collect(),
            None => Vec::new(),
        };
        StageMultipliers {
            horizon: lp.horizon,
            rows,
            terminal,
        }
    }

    /// The horizon of the LP they prove infeasible.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The multipliers for the LP from sample `m` of this one's plan on (module docs):
    /// `horizon − m` samples. `None` when `m` leaves no sample.
    pub fn shifted(&self, m: usize) -> Option<Self> {
        (m < self.horizon).then(|| StageMultipliers {
            horizon: self.horizon - m,
            rows: self
                .rows
                .iter()
                .filter(|row| row.sample > m)
                .map(|row| StateRow {
                    sample: row.sample - m,
                    ..*row
                })
                .collect(),
            terminal: self.terminal.clone(),
        })
    }

    /// The candidate certificate for `lp` (of this horizon), in its scaled units, before the
    /// rebuild; `None` when `lp` is not of this horizon or its last step holds other states.
    pub fn certificate_for(&self, lp: &HorizonLp) -> Option<FarkasCertificate> {
        let (first, held) = last_step_rows(lp)?;
        let same_terminal = held.len() == self.terminal.len()
            && held.iter().zip(&self.terminal).all(|(&i, &(c, _))| i == c);
        if lp.horizon != self.horizon || !same_terminal {
            return None;
        }
        let mut y_eq = vec![0.0; lp.lp.equalities.len()];
        for (j, &(i, lambda)) in self.terminal.iter().enumerate() {
            y_eq[first + j] = lambda * lp.state_scale[i];
        }
        // Where each sample's rows start in `rows`, which is in sample order.
        let mut start = vec![0usize; self.horizon + 1];
        for row in &self.rows {
            start[row.sample] += 1;
        }
        let mut total = 0;
        for s in start.iter_mut() {
            let count = *s;
            *s = total;
            total += count;
        }
        let mut used = vec![false; self.rows.len()];
        let mut y_le = vec![0.0; lp.lp.inequalities.len()];
        for (r, sample, component, value) in single_entry_state_rows(lp) {
            let (from, to) = (
                start[sample],
                start.get(sample + 1).copied().unwrap_or(total),
            );
            let matching = (from..to).find(|&j| {
                let row = &self.rows[j];
                !used[j] && row.component == component && row.sign == value.signum()
            });
            if let Some(j) = matching {
                used[j] = true;
                y_le[r] = self.rows[j].multiplier * lp.state_scale[component] / value.abs();
            }
        }
        Some(FarkasCertificate { y_eq, y_le })
    }
}

/// The inequality rows of `lp` with one entry, on a state: `(row, sample, component, value)`.
fn single_entry_state_rows(
    lp: &HorizonLp,
) -> impl Iterator<Item = (usize, usize, usize, f64)> + '_ {
    let rows = &lp.lp.inequalities;
    let mut entries = vec![0usize; rows.len()];
    for &r in &rows.row {
        entries[r] += 1;
    }
    (0..rows.col.len()).filter_map(move |e| {
        let r = rows.row[e];
        let (sample, component) = lp.state_of_variable(rows.col[e])?;
        (entries[r] == 1).then_some((r, sample, component, rows.val[e]))
    })
}

/// Where the last step's dynamics rows start among `lp`'s equality rows, and the state
/// component each holds; `None` when the equality rows are not the dynamics alone.
fn last_step_rows(lp: &HorizonLp) -> Option<(usize, Vec<usize>)> {
    let free = lp.layout.free_at_arrival();
    let held: Vec<usize> = (0..lp.state_dim).filter(|&i| !free.contains(i)).collect();
    let rows = lp.lp.equalities.len();
    let first = (lp.horizon - 1) * lp.state_dim;
    (rows == first + held.len()).then_some((first, held))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::linear_model;
    use crate::planner::lp::certificate;
    use crate::planner::lp::formulation::Dynamics;
    use crate::planner::lp::{LpAnswer, LpBackend, SolveContext, StructuredBackend};
    use crate::problem::paper_simulation;
    use crate::Problem;

    fn lp_of(problem: &Problem, samples: usize) -> HorizonLp {
        let model = zero_order_hold(&linear_model(problem), problem.planner.sample_period);
        HorizonLp::build_with(problem, Dynamics::Invariant(&model), samples, None)
    }

    fn certificate_of(lp: &HorizonLp) -> FarkasCertificate {
        match StructuredBackend.solve_for_sign(&lp.lp, &SolveContext::default()) {
            LpAnswer::Margin { margin, dual, .. } if margin > 0.0 => lp.rebuild_certificate(&dual),
            other => panic!("not infeasible: {other:?}"),
        }
    }

    fn proven(lp: &HorizonLp, candidate: &FarkasCertificate) -> bool {
        let rebuilt = lp.rebuild_certificate(candidate);
        certificate::check(&lp.lp, &lp.variable_bounds, &rebuilt).proven
    }

    #[test]
    fn a_certificate_moved_on_proves_the_shorter_horizon_from_where_the_plan_is() {
        // N* = 384 on the paper's case: 383 is infeasible, and so is 373 from sample 10 of
        // the plan (its state there), by the same multipliers.
        let p = paper_simulation();
        let plan = crate::plan(&p).unwrap();
        let optimal = plan.optimal().unwrap();
        assert_eq!(optimal.certificate.samples, 384);
        let below = lp_of(&p, 383);
        let multipliers = StageMultipliers::of(&below, &certificate_of(&below));
        let mut later = p.clone();
        let tr = &optimal.trajectory;
        later.start.position = tr.x[10];
        later.start.velocity = tr.v[10];
        later.start.swing_angle = tr.theta[10];
        later.start.swing_rate = tr.omega[10];
        let shifted = multipliers.shifted(10).unwrap();
        assert_eq!(shifted.horizon(), 373);
        let lp = lp_of(&later, 373);
        let candidate = shifted.certificate_for(&lp).unwrap();
        assert!(proven(&lp, &candidate));
        // Not a certificate for a horizon it was not made for, nor from far off the plan:
        // 10 cm further on, 373 samples may well be enough.
        assert!(shifted.certificate_for(&lp_of(&later, 372)).is_none());
        let mut ahead = later.clone();
        ahead.start.position += 0.1;
        let lp = lp_of(&ahead, 373);
        assert!(!proven(&lp, &shifted.certificate_for(&lp).unwrap()));
    }

    #[test]
    fn the_multipliers_survive_a_change_of_scales() {
        // The same LP built at scales ten times larger: the candidate for it is the
        // certificate in its units, and proves it.
        let p = paper_simulation();
        let lp = lp_of(&p, 383);
        let multipliers = StageMultipliers::of(&lp, &certificate_of(&lp));
        let model = zero_order_hold(&linear_model(&p), p.planner.sample_period);
        let layout = lp.layout;
        let mut scales = crate::planner::lp::formulation::Scales::of(&p, layout);
        scales.state.iter_mut().for_each(|s| *s *= 10.0);
        scales.input *= 10.0;
        let wide =
            HorizonLp::build_scaled(&p, Dynamics::Invariant(&model), 383, None, Some(scales));
        assert!(proven(&wide, &multipliers.certificate_for(&wide).unwrap()));
    }
}
