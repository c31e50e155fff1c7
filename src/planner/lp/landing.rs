//! Landing exactly: the least-norm change of a solver's inputs that makes the discrete
//! dynamics end exactly at the target.
//!
//! An LP solver meets each dynamics row to its tolerance, and over a long horizon the
//! inputs' own trajectory drifts from the solver's states: a residual `ε` per velocity row
//! grows into `~N² T ε` of position. Re-simulating the inputs then misses the target by more
//! than the move's arrival tolerance, although a plan a hair away exists. With
//! `q_N(u) = G^N q_0 + Σ_k G^{N−1−k} H u_k` (eq. 12) the miss `δ = q_N(u) − q_f` is linear in
//! the inputs, so in the LP's scaled units (`S` the state scales, `s_u` the input scale)
//!
//! ```text
//! r_k = S⁻¹ G^{N−1−k} H s_u,   W = Σ_k r_k r_kᵀ,   Δu_k = −s_u r_kᵀ W⁻¹ S⁻¹ δ
//! ```
//!
//! is the smallest change (in scaled inputs) that removes it. It is spread over the whole
//! horizon, so on a solver's near-solution it moves each input by far less than the limits'
//! tolerance. With maps that differ from step to step (hoisting) the same holds with
//! `G^{N−1−k}` the product `G_{N−1} ⋯ G_{k+1}`. Nothing is trusted: the corrected inputs go through the same independent
//! verification ([`crate::planner::verify`]).

use super::formulation::Dynamics;
use crate::crane::layout::Components;
use nalgebra::{DMatrix, DVector};

/// `W` counts as singular when its singular values span more than `1 / STEERABLE`.
pub const STEERABLE: f64 = 1e-13;

/// Changes `inputs` so that `dynamics` (its maps `G_k`, `H_k`; the constants are not read)
/// from `start` ends at `target` (module docs) in every component outside `free` (the robust
/// model lengths, which end inside their residual swing, not at rest: `δ`, `r_k` and `W` are
/// restricted to the others). Leaves them as they are when the horizon is too short to steer
/// every held state (`W` singular).
pub fn land(
    dynamics: Dynamics,
    start: &DVector<f64>,
    target: &DVector<f64>,
    state_scale: &[f64],
    input_scale: f64,
    inputs: &mut [f64],
    free: Components,
) {
    let held: Vec<usize> = (0..start.len()).filter(|&i| !free.contains(i)).collect();
    let (dim, n) = (start.len(), held.len());
    let horizon = inputs.len();
    let unscale = DVector::from_iterator(n, held.iter().map(|&i| 1.0 / state_scale[i]));
    // r_k for every k, one after the other in one buffer (no allocation per sample).
    let mut columns = vec![0.0; horizon * n];
    let mut store = |k: usize, effect: &DVector<f64>| {
        for (c, &i) in held.iter().enumerate() {
            columns[k * n + c] = effect[i] * unscale[c] * input_scale;
        }
    };
    match dynamics {
        // One map: `r_k ∝ G^{N−1−k} H`, one matrix-vector product per sample.
        Dynamics::Invariant(model) => {
            let (mut effect, mut next) = (model.h.clone(), DVector::zeros(dim));
            for k in (0..horizon).rev() {
                store(k, &effect);
                next.gemv(1.0, &model.g, &effect, 0.0);
                std::mem::swap(&mut effect, &mut next);
            }
        }
        // Maps that vary: `r_k ∝ P_k H_k` with the product `P_k = G_{N−1} ⋯ G_{k+1}`.
        _ => {
            let (mut after, mut next) = (DMatrix::identity(dim, dim), DMatrix::zeros(dim, dim));
            let mut effect = DVector::zeros(dim);
            for k in (0..horizon).rev() {
                effect.gemv(1.0, &after, dynamics.h(k), 0.0);
                store(k, &effect);
                next.gemm(1.0, &after, dynamics.g(k), 0.0);
                std::mem::swap(&mut after, &mut next);
            }
        }
    }
    let column = |k: usize| &columns[k * n..(k + 1) * n];
    let mut w = DMatrix::zeros(n, n);
    for k in 0..horizon {
        let r = column(k);
        for a in 0..n {
            for b in 0..n {
                w[(a, b)] += r[a] * r[b];
            }
        }
    }
    let svd = w.svd(true, true);
    let steerable = svd.singular_values.min() > STEERABLE * svd.singular_values.max();
    if !steerable {
        return;
    }
    // Two passes: the second removes what rounding left of the first.
    let (mut q, mut stepped) = (DVector::zeros(dim), DVector::zeros(dim));
    for _ in 0..2 {
        q.copy_from(start);
        for (k, &u) in inputs.iter().enumerate() {
            stepped.gemv(1.0, dynamics.g(k), &q, 0.0);
            stepped.axpy(u, dynamics.h(k), 1.0);
            std::mem::swap(&mut q, &mut stepped);
        }
        let miss = DVector::from_iterator(
            n,
            held.iter()
                .zip(unscale.iter())
                .map(|(&i, u)| (q[i] - target[i]) * u),
        );
        if miss.amax() == 0.0 || !miss.iter().all(|m| m.is_finite()) {
            return;
        }
        let Ok(lambda) = svd.solve(&miss, 0.0) else {
            return;
        };
        for (k, u) in inputs.iter_mut().enumerate() {
            let r = column(k);
            *u -= input_scale * (0..n).map(|i| r[i] * lambda[i]).sum::<f64>();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::model::{ContinuousModel, ModelKind};

    #[test]
    fn a_perturbed_plan_lands_exactly_with_a_tiny_change() {
        // A rest-to-rest bang-coast-bang of the double integrator part lands off target once
        // the inputs are disturbed; the correction brings every state back to rounding.
        let model = zero_order_hold(
            &ContinuousModel::crane(ModelKind::Acceleration, 1.2, 9.8),
            0.05,
        );
        let n = 200;
        let mut inputs: Vec<f64> = (0..n).map(|k| 0.3 * ((k as f64) * 0.1).sin()).collect();
        let start = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0]);
        let mut q = start.clone();
        for &u in &inputs {
            q = model.step(&q, u);
        }
        let target = q.clone() + DVector::from_vec(vec![1e-3, -2e-4, 1e-5, 3e-5]);
        let before = inputs.clone();
        let scales = [1.0, 1.0, 0.1, 0.3];
        land(
            Dynamics::Invariant(&model),
            &start,
            &target,
            &scales,
            1.0,
            &mut inputs,
            Components::none(),
        );
        let mut q = start.clone();
        for &u in &inputs {
            q = model.step(&q, u);
        }
        assert!((q - &target).amax() < 1e-12);
        let change = inputs
            .iter()
            .zip(&before)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(change < 1e-3, "{change}");
    }

    #[test]
    fn maps_that_vary_land_exactly_too() {
        // A lift from 3 m to 1 m: each sample interval its own map.
        use crate::crane::hoisting::StageMaps;
        use crate::problem::{Crane, HoistMove, Limits, Problem};
        let mut p = Problem::new(Crane::new(3.0, 9.8), 1.0, Limits::new(0.1, 2.0, 1.0), 0.05);
        p.hoist = vec![HoistMove::new(1.0, 0.5, 0.5)];
        let maps = StageMaps::of(&p);
        let dynamics = Dynamics::Staged(&maps);
        let n = 120;
        let mut inputs: Vec<f64> = (0..n).map(|k| 0.2 * ((k as f64) * 0.13).cos()).collect();
        let start = DVector::from_vec(vec![0.0, 0.0, 0.01, 0.0]);
        let run = |inputs: &[f64]| {
            inputs.iter().enumerate().fold(start.clone(), |q, (k, &u)| {
                dynamics.g(k) * q + dynamics.h(k) * u
            })
        };
        let target = run(&inputs) + DVector::from_vec(vec![2e-3, -1e-4, 2e-5, -1e-5]);
        land(
            dynamics,
            &start,
            &target,
            &[1.0, 1.0, 0.1, 0.3],
            1.0,
            &mut inputs,
            Components::none(),
        );
        assert!((run(&inputs) - &target).amax() < 1e-12);
    }

    #[test]
    fn too_short_a_horizon_is_left_alone() {
        let model = zero_order_hold(
            &ContinuousModel::crane(ModelKind::Acceleration, 1.2, 9.8),
            0.05,
        );
        let mut inputs = vec![0.5, -0.5];
        let start = DVector::zeros(4);
        let target = DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0]);
        land(
            Dynamics::Invariant(&model),
            &start,
            &target,
            &[1.0; 4],
            1.0,
            &mut inputs,
            Components::none(),
        );
        assert_eq!(inputs, vec![0.5, -0.5]);
    }
}
