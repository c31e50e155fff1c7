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

use crate::crane::layout::StateLayout;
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

/// The pendulum blocks of a crane, driven by the trolley acceleration `a`: with
/// `p = [θ_1, ω_1, …, θ_M, ω_M]`, `p' = A_p p + B_p a`. They do not depend on `x` or `v`.
#[derive(Debug, Clone, PartialEq)]
pub struct Pendulum {
    /// `A_p` (`2M × 2M`).
    pub a: DMatrix<f64>,
    /// `B_p` (`2M`).
    pub b: DVector<f64>,
}

impl Pendulum {
    /// The paper's single pendulum, eq. (2): `θ'' = −(g/l) θ − a/l`.
    pub fn single(rope_length: f64, gravity: f64) -> Self {
        Pendulum {
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -gravity / rope_length, 0.0]),
            b: DVector::from_vec(vec![0.0, -1.0 / rope_length]),
        }
    }

    /// One uncoupled block per rope length of `lengths` (m), each eq. (2) with its own
    /// length, all driven by the same `a`: `A_p` block-diagonal, `B_p` stacked.
    pub fn uncoupled(lengths: &[f64], gravity: f64) -> Self {
        let m = 2 * lengths.len();
        let mut a = DMatrix::zeros(m, m);
        let mut b = DVector::zeros(m);
        for (i, &l) in lengths.iter().enumerate() {
            let one = Pendulum::single(l, gravity);
            a.view_mut((2 * i, 2 * i), (2, 2)).copy_from(&one.a);
            b.rows_mut(2 * i, 2).copy_from(&one.b);
        }
        Pendulum { a, b }
    }

    /// The number of `(θ, ω)` blocks `M`.
    pub fn blocks(&self) -> usize {
        self.a.nrows() / 2
    }
}

/// A continuous-time linear model `q' = A q + B u` with a scalar input.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousModel {
    /// Where each quantity sits in `q` (and which input drives it).
    pub layout: StateLayout,
    /// State matrix `A`.
    pub a: DMatrix<f64>,
    /// Input matrix `B` (one column).
    pub b: DVector<f64>,
}

impl ContinuousModel {
    /// The linearized crane with rope length `l` (m) and gravity `g` (m/s²), eq. (9) or (43).
    pub fn crane(kind: ModelKind, rope_length: f64, gravity: f64) -> Self {
        Self::driven(kind, &Pendulum::single(rope_length, gravity))
    }

    /// The trolley `x' = v`, `v' = a` carrying `pendulum`: in the acceleration model the
    /// input is `a` (`B` has 1 at `v` and `B_p` on the blocks); in the jerk model `a` is the
    /// last state, `a' = j` the input, and `B_p` becomes the blocks' column of `a` in `A`.
    pub fn driven(kind: ModelKind, pendulum: &Pendulum) -> Self {
        let layout = StateLayout::new(kind, pendulum.blocks());
        let n = layout.dim();
        let (v, first) = (layout.velocity(), layout.swing(0));
        let m = 2 * pendulum.blocks();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        a[(layout.position(), v)] = 1.0;
        a.view_mut((first, first), (m, m)).copy_from(&pendulum.a);
        match layout.acceleration() {
            None => {
                b[v] = 1.0;
                b.rows_mut(first, m).copy_from(&pendulum.b);
            }
            Some(acc) => {
                a[(v, acc)] = 1.0;
                a.view_mut((first, acc), (m, 1)).copy_from(&pendulum.b);
                b[acc] = 1.0;
            }
        }
        ContinuousModel { layout, a, b }
    }

    /// Acceleration- or jerk-driven.
    pub fn kind(&self) -> ModelKind {
        self.layout.kind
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

    #[test]
    fn the_single_pendulum_is_the_papers_matrices_entry_for_entry() {
        // Eq. (9) and (43) written out, against the model built from its pendulum block.
        let (l, g) = (1.2, 9.8);
        let acc = ContinuousModel::crane(ModelKind::Acceleration, l, g);
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, -g / l, 0.0,
        ]);
        assert_eq!(acc.a, a);
        assert_eq!(acc.b, DVector::from_vec(vec![0.0, 1.0, 0.0, -1.0 / l]));
        let jerk = ContinuousModel::crane(ModelKind::Jerk, l, g);
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(5, 5, &[
            0.0, 1.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 1.0,
            0.0, 0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, -g / l, 0.0, -1.0 / l,
            0.0, 0.0, 0.0, 0.0, 0.0,
        ]);
        assert_eq!(jerk.a, a);
        assert_eq!(jerk.b, DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, 1.0]));
    }
}
