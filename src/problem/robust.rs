//! An uncertain rope length (`[robust]`): the plan must hold for every true length in
//! `[rope_length_min, rope_length_max]`, not only for `crane.rope_length`.

use crate::error::Error;
use crate::numbers::approx;
use serde::{Deserialize, Serialize};

/// The range of rope lengths a plan must hold on, and the residual swing it may leave.
///
/// For every true length `l` in the range the plan keeps `|θ| ≤ limits.swing_angle` at every
/// sample and leaves a residual swing amplitude `√(θ² + (l/g) ω²) ≤ residual_swing` at
/// arrival (on the linearized pendulum); at `crane.rope_length` it still arrives exactly at
/// rest. How the planner holds and proves it: `planner::robust`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Robust {
    /// The shortest true rope length (m), at most `crane.rope_length`.
    pub rope_length_min: f64,
    /// The longest true rope length (m), at least `crane.rope_length`.
    pub rope_length_max: f64,
    /// The largest residual swing amplitude allowed at arrival (rad), > 0 and at most
    /// `limits.swing_angle`.
    pub residual_swing: f64,
    /// Rope lengths (m) the planner's LP holds besides `crane.rope_length`, in the order they
    /// were added. The planner fills it (the range's ends first, then the worst length the
    /// interval check finds, until the whole range is proven); lengths given here are kept.
    /// Not a file key.
    #[serde(skip)]
    pub model_lengths: Vec<f64>,
}

impl Robust {
    /// The range `[min, max]` (m) with the residual swing `residual` (rad).
    pub fn new(rope_length_min: f64, rope_length_max: f64, residual_swing: f64) -> Self {
        Robust {
            rope_length_min,
            rope_length_max,
            residual_swing,
            model_lengths: Vec::new(),
        }
    }

    /// `points ≥ 2` lengths (m) evenly across the range, its ends included.
    pub fn lengths(&self, points: usize) -> Vec<f64> {
        let (lo, hi) = (self.rope_length_min, self.rope_length_max);
        (0..points)
            .map(|i| lo + (hi - lo) * i as f64 / (points - 1) as f64)
            .collect()
    }

    /// The rules across keys: the nominal length inside the range, the residual swing within
    /// the swing limit, the model lengths inside the range.
    pub(crate) fn validate(&self, rope_length: f64, swing_limit: f64) -> Result<(), Error> {
        if self.rope_length_min > rope_length {
            return Err(Error::invalid(
                "robust.rope_length_min",
                approx(self.rope_length_min),
                format!(
                    "must be at most crane.rope_length = {} m: the nominal length lies in the \
                     range (m)",
                    approx(rope_length)
                ),
            ));
        }
        if self.rope_length_max < rope_length {
            return Err(Error::invalid(
                "robust.rope_length_max",
                approx(self.rope_length_max),
                format!(
                    "must be at least crane.rope_length = {} m: the nominal length lies in the \
                     range (m)",
                    approx(rope_length)
                ),
            ));
        }
        if self.residual_swing > swing_limit {
            return Err(Error::invalid(
                "robust.residual_swing",
                approx(self.residual_swing),
                format!(
                    "must be at most limits.swing_angle = {} rad: the swing left at arrival is \
                     no larger than the swing allowed during the move (rad)",
                    approx(swing_limit)
                ),
            ));
        }
        match self
            .model_lengths
            .iter()
            .find(|l| !(self.rope_length_min..=self.rope_length_max).contains(*l))
        {
            Some(l) => Err(Error::invalid_option(
                "Robust::model_lengths",
                approx(*l),
                format!(
                    "must lie in [robust.rope_length_min, robust.rope_length_max] = [{}, {}] m",
                    approx(self.rope_length_min),
                    approx(self.rope_length_max)
                ),
            )),
            None => Ok(()),
        }
    }
}
