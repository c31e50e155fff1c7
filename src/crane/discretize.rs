//! Exact zero-order-hold discretization, paper eq. (10)-(11).
//!
//! With the input held on `[kT, (k+1)T)`, `q(k+1) = G q(k) + H u(k)` where `G = e^{AT}` and
//! `H = ∫₀ᵀ e^{At} dt B`. Both come from one matrix exponential of the augmented matrix:
//! `exp([[A, B], [0, 0]] T) = [[G, H], [0, 1]]` (Van Loan's identity).

use crate::crane::layout::StateLayout;
use crate::crane::model::ContinuousModel;
use nalgebra::{DMatrix, DVector};

/// The discrete-time model `q(k+1) = G q(k) + H u(k)` for a sample period `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteModel {
    /// Where each quantity sits in `q` (and which input drives it).
    pub layout: StateLayout,
    /// Sample period `T` (s).
    pub sample_period: f64,
    /// State transition `G = e^{AT}`.
    pub g: DMatrix<f64>,
    /// Input column `H = ∫₀ᵀ e^{At} dt B`.
    pub h: DVector<f64>,
}

/// Discretizes `model` exactly under a zero-order hold of period `sample_period` (s).
pub fn zero_order_hold(model: &ContinuousModel, sample_period: f64) -> DiscreteModel {
    let n = model.a.nrows();
    let mut augmented = DMatrix::zeros(n + 1, n + 1);
    augmented.view_mut((0, 0), (n, n)).copy_from(&model.a);
    augmented.view_mut((0, n), (n, 1)).copy_from(&model.b);
    let phi = (augmented * sample_period).exp();
    DiscreteModel {
        layout: model.layout,
        sample_period,
        g: phi.view((0, 0), (n, n)).into_owned(),
        h: phi.view((0, n), (n, 1)).column(0).into_owned(),
    }
}

impl DiscreteModel {
    /// One step of eq. (10): `G q + H u`.
    pub fn step(&self, q: &DVector<f64>, u: f64) -> DVector<f64> {
        &self.g * q + &self.h * u
    }
}

/// One affine step `q_{k+1} = G q_k + H u_k + c`: a linearization of the nonlinear crane
/// about a trajectory (the linear model is `c = 0` with the same `G`, `H` at every step).
#[derive(Debug, Clone, PartialEq)]
pub struct AffineStep {
    /// `∂q_{k+1}/∂q_k`.
    pub g: DMatrix<f64>,
    /// `∂q_{k+1}/∂u_k`.
    pub h: DVector<f64>,
    /// The constant term.
    pub c: DVector<f64>,
}

impl AffineStep {
    /// `G q + H u + c`.
    pub fn apply(&self, q: &DVector<f64>, u: f64) -> DVector<f64> {
        &self.g * q + &self.h * u + &self.c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::closed_form::{advance, CraneState};
    use crate::crane::model::{ModelKind, ACC, OMEGA, THETA, V, X};

    fn to_vector(kind: ModelKind, s: CraneState) -> DVector<f64> {
        let mut q = DVector::from_vec(vec![s.x, s.v, s.theta, s.omega]);
        if kind == ModelKind::Jerk {
            q = q.push(s.a);
        }
        q
    }

    #[test]
    fn double_integrator_matches_its_closed_form() {
        // x'' = u: G = [[1, T], [0, 1]], H = [T²/2, T].
        // No pendulum block: only the layout's drive indices are read.
        let model = ContinuousModel {
            layout: StateLayout {
                kind: ModelKind::Acceleration,
                blocks: 0,
                free_blocks: 0,
                free_position: false,
            },
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            b: DVector::from_vec(vec![0.0, 1.0]),
        };
        let t = 0.1;
        let d = zero_order_hold(&model, t);
        let g = DMatrix::from_row_slice(2, 2, &[1.0, t, 0.0, 1.0]);
        assert!((d.g - g).abs().max() < 1e-15);
        assert!((d.h[0] - t * t / 2.0).abs() < 1e-15);
        assert!((d.h[1] - t).abs() < 1e-15);
    }

    #[test]
    fn pendulum_block_is_a_rotation() {
        // The free swing block of G is [[cos wT, sin wT / w], [-w sin wT, cos wT]].
        let (l, g, t): (f64, f64, f64) = (1.2, 9.8, 0.3);
        let w = (g / l).sqrt();
        let d = zero_order_hold(&ContinuousModel::crane(ModelKind::Acceleration, l, g), t);
        let (s, c) = (w * t).sin_cos();
        assert!((d.g[(THETA, THETA)] - c).abs() < 1e-14);
        assert!((d.g[(THETA, OMEGA)] - s / w).abs() < 1e-14);
        assert!((d.g[(OMEGA, THETA)] + w * s).abs() < 1e-14);
        assert!((d.g[(OMEGA, OMEGA)] - c).abs() < 1e-14);
        // H for the swing: θ rises as -(1 - cos wT)/g, ω as -sin(wT)/(w l).
        assert!((d.h[THETA] + (1.0 - c) / g).abs() < 1e-14);
        assert!((d.h[OMEGA] + s / (w * l)).abs() < 1e-14);
        assert!((d.h[X] - t * t / 2.0).abs() < 1e-14);
        assert!((d.h[V] - t).abs() < 1e-14);
    }

    #[test]
    fn both_models_match_the_closed_form_step() {
        let (l, g, t) = (0.75, 9.81, 0.02);
        let s0 = CraneState {
            x: 1.0,
            v: 0.3,
            theta: -0.02,
            omega: 0.05,
            a: 0.7,
        };
        for kind in [ModelKind::Acceleration, ModelKind::Jerk] {
            let d = zero_order_hold(&ContinuousModel::crane(kind, l, g), t);
            let u = 1.7;
            let (input_state, jerk) = match kind {
                // In the acceleration model the held input is the acceleration.
                ModelKind::Acceleration => (CraneState { a: u, ..s0 }, 0.0),
                ModelKind::Jerk => (s0, u),
            };
            let expected = to_vector(kind, advance(input_state, jerk, t, l, g));
            let got = d.step(&to_vector(kind, s0), u);
            assert!((got - expected).abs().max() < 1e-14, "{kind:?}");
        }
        assert_eq!(ACC, 4);
    }
}
