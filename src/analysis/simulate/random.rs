//! Seeded random draws for simulation: the sensor noise of `[noise]` and the wind's
//! turbulence. The same seed gives the same draws (the generator is `rand`'s `StdRng`, pinned
//! by `Cargo.lock`).

use rand::rngs::StdRng;
use rand::SeedableRng;

/// The generator for `seed`, a whole number from 0 to 1e6 ([`super::setup::Setup::validate`]).
pub fn generator(seed: f64) -> StdRng {
    StdRng::seed_from_u64(seed as u64)
}

/// A standard normal draw from `rng` (Box–Muller: `√(−2 ln u₁) cos(2π u₂)`, `u₁` in `(0, 1]`).
pub fn standard_normal(rng: &mut impl rand::RngExt) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_draws_have_zero_mean_and_unit_variance() {
        let mut rng = generator(3.0);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let variance = draws.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / n as f64;
        // Five standard errors: 5/√n of the mean, 5 √(2/n) of the variance.
        assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "{mean}");
        assert!(
            (variance - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(),
            "{variance}"
        );
        let beyond_two = draws.iter().filter(|z| z.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_two - 0.0455).abs() < 0.003, "{beyond_two}");
    }
}
