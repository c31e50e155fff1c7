//! Continuous-time linearized crane models.
//!
//! Linearizing the pendulum `l θ'' + cos θ x'' + g sin θ = 0` (paper eq. 1) about θ = 0 gives
//! `θ'' + (g/l) θ = -x''/l` (eq. 2). Two state-space forms `q' = A q + B u` follow:
//!
//! * **acceleration-driven** (eq. 7-9): `q = [x, v, θ, ω]`, input `u = a = x''`,
//!   `A = [[0,1,0,0],[0,0,0,0],[0,0,0,1],[0,0,-g/l,0]]`, `B = [0, 1, 0, -1/l]ᵀ`;
//! * **jerk-driven** (eq. 41-43): `q' = [x, v, θ, ω, a]`, input `u' = j = a'`,
//!   `A' = [[0,1,0,0,0],[0,0,0,0,1],[0,0,0,1,0],[0,0,-g/l,0,-1/l],[0,0,0,0,0]]`,
//!   `B' = [0, 0, 0, 0, 1]ᵀ`.
//!
//! Reference: X. Zhang, Y. Fang, N. Sun, "Minimum-time trajectory planning for underactuated
//! overhead crane systems with state and control constraints", IEEE TIE, 2014, sec. II-IV.

use nalgebra::{DMatrix, DVector};

/// Index of the trolley position `x` (m) in the state vector.
pub const X: usize = 0;
/// Index of the trolley velocity `v` (m/s).
pub const V: usize = 1;
/// Index of the swing angle `θ` (rad).
pub const THETA: usize = 2;
/// Index of the swing rate `ω = θ'` (rad/s).
pub const OMEGA: usize = 3;
/// Index of the trolley acceleration `a` (m/s²); present in the jerk-driven model only.
pub const ACC: usize = 4;

pub use crate::problem::ModelKind;

/// A continuous-time linear model `q' = A q + B u` with a scalar input.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousModel {
    /// Which model this is.
    pub kind: ModelKind,
    /// State matrix `A`.
    pub a: DMatrix<f64>,
    /// Input matrix `B` (one column).
    pub b: DVector<f64>,
}

impl ContinuousModel {
    /// The linearized crane with rope length `l` (m) and gravity `g` (m/s²), eq. (9) or (43).
    pub fn crane(kind: ModelKind, rope_length: f64, gravity: f64) -> Self {
        let n = kind.state_dim();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        a[(X, V)] = 1.0;
        a[(THETA, OMEGA)] = 1.0;
        a[(OMEGA, THETA)] = -gravity / rope_length;
        match kind {
            ModelKind::Acceleration => {
                b[V] = 1.0;
                b[OMEGA] = -1.0 / rope_length;
            }
            ModelKind::Jerk => {
                a[(V, ACC)] = 1.0;
                a[(OMEGA, ACC)] = -1.0 / rope_length;
                b[ACC] = 1.0;
            }
        }
        ContinuousModel { kind, a, b }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jerk_model_embeds_the_acceleration_model() {
        let acc = ContinuousModel::crane(ModelKind::Acceleration, 1.2, 9.8);
        let jerk = ContinuousModel::crane(ModelKind::Jerk, 1.2, 9.8);
        // The acceleration state of the jerk model enters exactly where the input of the
        // acceleration model does.
        assert_eq!(jerk.a.view((0, 0), (4, 4)), acc.a);
        assert_eq!(jerk.a.view((0, ACC), (4, 1)).column(0), acc.b);
        assert_eq!(jerk.b[ACC], 1.0);
        assert!((acc.a[(OMEGA, THETA)] + 9.8 / 1.2).abs() < 1e-15);
    }
}
