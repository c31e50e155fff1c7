//! What a simulation reports, measured as it runs, from the state at the end of every
//! integration step.
//!
//! * **Max swing**: `max |θ(t)|`. Between two steps `θ` is the cubic Hermite interpolant of
//!   `(θ, ω)` at both ends (error `O(h⁴)`); its extremes inside the step, where its
//!   derivative (a quadratic) vanishes, count as well as the ends.
//! * **Arrival**: the first step end from which on, to the end of the simulation,
//!   `|x − x_f| ≤ POSITION_TOLERANCE` and `|v| ≤ VELOCITY_TOLERANCE`
//!   ([`super::POSITION_TOLERANCE`], [`super::VELOCITY_TOLERANCE`]). The swing is not part of
//!   arrival; it is the residual swing.
//! * **Tracking error**: `max |x − x_d|`.

/// The largest `|θ|` of the cubic Hermite interpolant on a step of length `h` with
/// `(θ0, ω0)` at its start and `(θ1, ω1)` at its end.
pub fn hermite_peak(theta0: f64, omega0: f64, theta1: f64, omega1: f64, h: f64) -> f64 {
    let mut best = theta0.abs().max(theta1.abs());
    let (d0, d1) = (h * omega0, h * omega1);
    // p(s) = h00 θ0 + h10 d0 + h01 θ1 + h11 d1 on s ∈ [0, 1]; p'(s) = A s² + B s + C.
    let a = 6.0 * theta0 + 3.0 * d0 - 6.0 * theta1 + 3.0 * d1;
    let b = -6.0 * theta0 - 4.0 * d0 + 6.0 * theta1 - 2.0 * d1;
    let c = d0;
    let p = |s: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * theta0
            + (s3 - 2.0 * s2 + s) * d0
            + (-2.0 * s3 + 3.0 * s2) * theta1
            + (s3 - s2) * d1
    };
    let mut roots = Vec::with_capacity(2);
    if a.abs() > 1e-300 {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            // The stable pair of roots.
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q != 0.0 {
                roots.push(q / a);
                roots.push(c / q);
            } else {
                roots.push(0.0);
            }
        }
    } else if b != 0.0 {
        roots.push(-c / b);
    }
    for s in roots {
        if s > 0.0 && s < 1.0 {
            best = best.max(p(s).abs());
        }
    }
    best
}

/// The first time from which on a condition holds to the end of the record.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Arrival {
    since: Option<f64>,
}

impl Arrival {
    /// Records whether the condition holds at time `t` (times in increasing order).
    pub fn record(&mut self, t: f64, holds: bool) {
        match (holds, self.since) {
            (true, None) => self.since = Some(t),
            (false, _) => self.since = None,
            (true, Some(_)) => {}
        }
    }

    /// The time the condition has held since, if it holds at the last record.
    pub fn time(&self) -> Option<f64> {
        self.since
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hermite_peak_finds_a_cosine_crest_inside_the_step() {
        // θ = cos(w(t − 0.3)), step [0.29, 0.32]: the crest 1 at t = 0.3.
        let w = 3.0_f64;
        let th = |t: f64| (w * (t - 0.3)).cos();
        let om = |t: f64| -w * (w * (t - 0.3)).sin();
        let (t0, t1) = (0.29, 0.32);
        let peak = hermite_peak(th(t0), om(t0), th(t1), om(t1), t1 - t0);
        assert!((peak - 1.0).abs() < 1e-6, "{peak}");
        assert!(peak > th(t0).max(th(t1)));
        // A monotone step has its peak at an end.
        let peak = hermite_peak(0.1, 1.0, 0.2, 1.0, 0.1);
        assert_eq!(peak, 0.2);
    }

    #[test]
    fn arrival_is_the_start_of_the_last_run_of_holding_records() {
        let mut a = Arrival::default();
        for (t, holds) in [
            (0.0, false),
            (1.0, true),
            (2.0, false),
            (3.0, true),
            (4.0, true),
        ] {
            a.record(t, holds);
        }
        assert_eq!(a.time(), Some(3.0));
        a.record(5.0, false);
        assert_eq!(a.time(), None);
    }
}
