//! Why a horizon cannot work, limit by limit: the multipliers of a Farkas certificate grouped
//! by the limit of their rows.
//!
//! In the margin LP `min t  s.t.  A_eq z = b_eq,  A_le z ≤ b_le + t w` (see [`super`]) the
//! dual's `t` column reads `Σ_r w_r y_r = 1`: the products `s_r = w_r y_r ≥ 0` split one
//! whole among the inequality rows. Since `∂t*/∂b_r = −y_r`, and loosening a limit by the
//! fraction `ε` moves the bound of each of its rows by `ε w_r` (a row's weight is its bound),
//! `s_r` is how much loosening row `r`'s limit lowers the shortfall `t*`: the share of a limit,
//! `Σ_{r of the limit} s_r`, says how much of the reason the limit is. (A certificate without
//! the margin's `t` column is scaled to `Σ s_r = 1` the same way.) A limit binds at the
//! samples whose `s_r` is at least [`BINDING_FRACTION`] of its largest.
//!
//! The shares are those of the certificate craneplan proved. Where several limits can each
//! explain the infeasibility, another certificate may split the whole differently.

use crate::numbers::grid_time;
use crate::problem::Limit;
use serde::ser::Serializer;
use serde::Serialize;

/// The limits that take a share, in report order.
const SHARED: [Limit; 6] = [
    Limit::Swing,
    Limit::Velocity,
    Limit::Acceleration,
    Limit::Jerk,
    Limit::Overshoot,
    Limit::ResidualSwing,
];

/// What an inequality row holds, and at which sample (`k` of the state `q_k`, or of the input
/// `u_k` held on `[k T, (k + 1) T)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowLimit {
    /// The limit; `None` for a row that holds none (the nonlinear refinement's trust region,
    /// whose weight is 0).
    pub limit: Option<Limit>,
    /// The sample.
    pub sample: usize,
}

/// A samples' multiplier below this fraction of its limit's largest does not count as
/// binding there.
pub const BINDING_FRACTION: f64 = 0.01;

/// One limit's part in a certificate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Share {
    /// The limit.
    pub limit: Limit,
    /// Its share of the whole, in `(0, 1]`.
    pub share: f64,
    /// The first time it binds (s).
    pub first_time: f64,
    /// The last time it binds (s).
    pub last_time: f64,
    /// When it binds most (s).
    pub peak_time: f64,
}

/// The shares of every limit that takes one, largest first (their shares sum to 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    shares: Vec<Share>,
}

impl Binding {
    /// The shares of the rows `rows` (one per inequality row), with weights `weights` and
    /// multipliers `y_le` (clipped at 0), at sample period `period` (s); `None` when no
    /// weighted row has a multiplier (the dynamics alone are the reason).
    pub fn of(rows: &[RowLimit], weights: &[f64], y_le: &[f64], period: f64) -> Option<Self> {
        let part = |r: usize| weights[r] * y_le[r].max(0.0);
        let whole: f64 = (0..rows.len()).map(part).sum();
        if !(whole > 0.0 && whole.is_finite()) {
            return None;
        }
        // Per shared limit, in one pass: its total, and its largest part with its sample.
        let slot = |row: &RowLimit| SHARED.iter().position(|&l| row.limit == Some(l));
        let mut sums = [(0.0, 0, 0.0); SHARED.len()];
        for (r, row) in rows.iter().enumerate() {
            let (Some(i), s) = (slot(row), part(r)) else {
                continue;
            };
            if s > 0.0 {
                let (total, peak, largest) = &mut sums[i];
                *total += s;
                if s >= *largest {
                    (*peak, *largest) = (row.sample, s);
                }
            }
        }
        // Where each binds: its parts of at least BINDING_FRACTION of its largest.
        let mut spans = [(usize::MAX, 0); SHARED.len()];
        for (r, row) in rows.iter().enumerate() {
            if let Some(i) = slot(row) {
                if part(r) > 0.0 && part(r) >= BINDING_FRACTION * sums[i].2 {
                    let (first, last) = &mut spans[i];
                    (*first, *last) = ((*first).min(row.sample), (*last).max(row.sample));
                }
            }
        }
        let mut shares: Vec<Share> = (0..SHARED.len())
            .filter(|&i| sums[i].2 > 0.0)
            .map(|i| {
                let ((total, peak, _), (first, last)) = (sums[i], spans[i]);
                Share {
                    limit: SHARED[i],
                    share: total / whole,
                    first_time: grid_time(first, period),
                    last_time: grid_time(last, period),
                    peak_time: grid_time(peak, period),
                }
            })
            .collect();
        shares.sort_by(|a, b| b.share.total_cmp(&a.share));
        Some(Binding { shares })
    }

    /// The shares, largest first.
    pub fn shares(&self) -> impl Iterator<Item = &Share> {
        self.shares.iter()
    }
}

impl Serialize for Binding {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.shares.serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(limit: Limit, sample: usize) -> RowLimit {
        RowLimit {
            limit: Some(limit),
            sample,
        }
    }

    #[test]
    fn shares_are_the_weighted_multipliers_of_each_limit_and_sum_to_one() {
        let rows = [
            row(Limit::Velocity, 1),
            row(Limit::Velocity, 2),
            row(Limit::Swing, 3),
            row(Limit::Swing, 5),
            RowLimit {
                limit: None,
                sample: 1,
            },
            row(Limit::Acceleration, 0),
        ];
        let weights = [2.0, 2.0, 1.0, 1.0, 0.0, 1.0];
        let y = [0.1, 0.2, 0.3, 0.001, 5.0, -0.4];
        let binding = Binding::of(&rows, &weights, &y, 0.5).unwrap();
        let shares: Vec<_> = binding.shares().collect();
        // s = 0.2, 0.4 (velocity: 0.6), 0.3, 0.001 (swing: 0.301); acceleration clipped to 0.
        assert_eq!(shares.len(), 2);
        let whole = 0.901;
        assert_eq!(shares[0].limit, Limit::Velocity);
        assert!((shares[0].share - 0.6 / whole).abs() < 1e-15);
        assert_eq!(
            (
                shares[0].first_time,
                shares[0].last_time,
                shares[0].peak_time
            ),
            (0.5, 1.0, 1.0)
        );
        assert_eq!(shares[1].limit, Limit::Swing);
        // The multiplier at sample 5 is under 1 % of the peak: the swing binds at 1.5 s only.
        assert_eq!((shares[1].first_time, shares[1].last_time), (1.5, 1.5));
        let sum: f64 = binding.shares().map(|s| s.share).sum();
        assert!((sum - 1.0).abs() < 1e-15);
        let json = serde_json::to_value(&binding).unwrap();
        assert_eq!(json[0]["limit"], "velocity");
        assert_eq!(json.as_array().unwrap().len(), 2);
    }

    #[test]
    fn no_weighted_multiplier_is_no_binding() {
        let none = RowLimit {
            limit: None,
            sample: 1,
        };
        let rows = [row(Limit::Swing, 1), none];
        assert!(Binding::of(&rows, &[1.0, 0.0], &[0.0, 3.0], 0.1).is_none());
    }
}
