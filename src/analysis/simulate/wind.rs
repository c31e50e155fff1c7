//! The wind on the payload (`[disturbance] kind = "wind"`): its mean force `F` (`force`) plus
//! turbulence, a first-order (Ornstein–Uhlenbeck) random process of standard deviation `σ`
//! (`turbulence`) and correlation time `τ` (`correlation_time`), drawn from a seeded
//! generator, from `time` for `duration` seconds.
//!
//! The force is held over cells of `Δ = τ /` [`CELLS_PER_CORRELATION`]. Cell `i` has the force
//! `F + σ z_i`, with `z_0` a standard normal draw and
//!
//! ```text
//! z_{i+1} = ρ z_i + √(1 − ρ²) ξ_i,   ρ = exp(−Δ/τ),
//! ```
//!
//! `ξ_i` independent standard normal draws: the exact discretization of
//! `dz = −z/τ dt + √(2/τ) dW`. So `z` is stationary with unit variance and
//! `E[z_i z_{i+j}] = exp(−jΔ/τ)`, the process's own correlation at lag `jΔ`, whatever `Δ`.
//! The last cell ends at `time + duration`.

use super::random::{generator, standard_normal};
use super::setup::Disturbance;
use crate::error::Error;
use crate::numbers::approx;
use crate::schema::DEFAULT_CORRELATION_TIME;

/// Cells of constant force per correlation time.
pub const CELLS_PER_CORRELATION: f64 = 10.0;
/// Most cells one wind may have (8 MB of forces).
pub const MAX_CELLS: usize = 1_000_000;

/// A drawn wind: the force of every cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    /// When it starts (s).
    start: f64,
    /// When it stops (s).
    end: f64,
    /// A cell's length `Δ` (s).
    cell: f64,
    /// The force of each cell (N).
    forces: Vec<f64>,
}

impl Wind {
    /// The wind of `d` (its kind is not checked), drawn from its seed. Errors when it would
    /// have more than [`MAX_CELLS`] cells.
    pub fn draw(d: &Disturbance) -> Result<Self, Error> {
        let tau = d.correlation_time.unwrap_or(DEFAULT_CORRELATION_TIME);
        let cell = tau / CELLS_PER_CORRELATION;
        let cells = (d.duration / cell * (1.0 - 1e-12)).ceil().max(1.0);
        if cells > MAX_CELLS as f64 {
            return Err(Error::invalid(
                "disturbance.correlation_time",
                approx(tau),
                format!(
                    "the wind would have {} cells of {} s (a tenth of the correlation time) over \
                     disturbance.duration = {} s, more than {MAX_CELLS}: lengthen the \
                     correlation time or shorten the wind",
                    approx(cells),
                    approx(cell),
                    approx(d.duration)
                ),
            ));
        }
        let sigma = d.turbulence.unwrap_or(0.0);
        let rho = (-cell / tau).exp();
        let innovation = (1.0 - rho * rho).sqrt();
        let mut rng = generator(d.seed.unwrap_or(0.0));
        let mut z = standard_normal(&mut rng);
        let mut forces = Vec::with_capacity(cells as usize);
        for _ in 0..cells as usize {
            forces.push(d.force + sigma * z);
            z = rho * z + innovation * standard_normal(&mut rng);
        }
        Ok(Wind {
            start: d.time,
            end: d.time + d.duration,
            cell,
            forces,
        })
    }

    /// The force on the payload (N) just after `t`: 0 outside `[time, time + duration)`.
    pub fn at(&self, t: f64) -> f64 {
        if t < self.start || t >= self.end {
            return 0.0;
        }
        let i = ((t - self.start) / self.cell) as usize;
        self.forces[i.min(self.forces.len() - 1)]
    }

    /// The instants where the force changes, in increasing order: every cell's start, and the
    /// end.
    pub fn switches(&self) -> impl Iterator<Item = f64> + '_ {
        let cells = (0..self.forces.len()).map(|i| self.start + i as f64 * self.cell);
        cells.chain(std::iter::once(self.end))
    }

    /// The force of each cell (N), `Δ` apart.
    pub fn forces(&self) -> &[f64] {
        &self.forces
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::simulate::setup::DisturbanceKind;

    fn wind(force: f64, sigma: f64, tau: f64, duration: f64, seed: f64) -> Disturbance {
        Disturbance {
            turbulence: Some(sigma),
            correlation_time: Some(tau),
            seed: Some(seed),
            ..Disturbance::new(DisturbanceKind::Wind, 2.0, force, duration)
        }
    }

    #[test]
    fn the_turbulence_has_its_mean_deviation_and_correlation_time() {
        // 20 000 correlation times: the estimates are within a few per cent.
        let (force, sigma, tau) = (0.3, 0.2, 0.5);
        let w = Wind::draw(&wind(force, sigma, tau, 10_000.0, 7.0)).unwrap();
        let f = w.forces();
        assert_eq!(f.len(), 200_000);
        let n = f.len() as f64;
        let mean = f.iter().sum::<f64>() / n;
        let var = f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        // The mean of a correlated series: its standard error is σ √(2τ/duration) ≈ 0.0028.
        assert!((mean - force).abs() < 0.01, "{mean}");
        assert!((var.sqrt() - sigma).abs() < 0.02 * sigma, "{}", var.sqrt());
        // The correlation at lag τ (ten cells) is e^{-1}, at 3τ e^{-3}.
        let corr = |lag: usize| {
            let c = (0..f.len() - lag)
                .map(|i| (f[i] - mean) * (f[i + lag] - mean))
                .sum::<f64>()
                / (n - lag as f64);
            c / var
        };
        assert!((corr(10) - (-1.0f64).exp()).abs() < 0.03, "{}", corr(10));
        assert!((corr(30) - (-3.0f64).exp()).abs() < 0.03, "{}", corr(30));
    }

    #[test]
    fn the_wind_blows_from_its_time_for_its_duration_and_its_seed_fixes_it() {
        let d = wind(0.3, 0.2, 1.0, 0.95, 1.0);
        let w = Wind::draw(&d).unwrap();
        // Ten cells of 0.1 s, the last one cut at 2.95 s.
        assert_eq!(w.forces().len(), 10);
        let switches: Vec<f64> = w.switches().collect();
        assert_eq!(switches.len(), 11);
        assert_eq!(switches[10], 2.95);
        assert!(switches.windows(2).all(|p| p[0] < p[1]));
        assert_eq!([w.at(1.999), w.at(2.95)], [0.0, 0.0]);
        assert_eq!(w.at(2.0), w.forces()[0]);
        assert_eq!(w.at(2.94), w.forces()[9]);
        assert_eq!(w, Wind::draw(&d).unwrap());
        assert_ne!(w, Wind::draw(&wind(0.3, 0.2, 1.0, 0.95, 2.0)).unwrap());
        // No turbulence: the mean force throughout.
        let calm = Wind::draw(&wind(0.3, 0.0, 1.0, 0.95, 1.0)).unwrap();
        assert!(calm.forces().iter().all(|&f| f == 0.3));
    }

    #[test]
    fn a_wind_of_too_many_cells_is_refused_by_its_correlation_time() {
        let msg = Wind::draw(&wind(0.3, 0.2, 1e-3, 1e3, 1.0))
            .unwrap_err()
            .to_string();
        assert!(
            msg.starts_with(
                "disturbance.correlation_time = 0.001: the wind would have 10000000 cells"
            ),
            "{msg}"
        );
    }
}
