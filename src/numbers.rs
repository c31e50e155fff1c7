//! How numbers print, the same way everywhere: in files for programs (CSV), in tables and
//! messages for people, and on the time grid.
//!
//! * [`exact`]: the shortest text that reads back as the same `f64` (for CSV cells), as a
//!   plain decimal between 1e-5 and 1e15 in magnitude and in exponent form outside, so that
//!   a tiny value is `-8.396061623727746e-16`, not sixteen zeros;
//! * [`approx`]: a value for a person, rounded to [`APPROX_DIGITS`] significant digits first
//!   (`9.2`, not `9.200000000000001`), in the same forms;
//! * [`fixed`]: a fixed number of decimals for a column of a table;
//! * [`sci`]: a few significant digits in exponent form for small errors (`7.76e-4`, `0` for
//!   zero, never `0.000e0`).
//!
//! None of them prints a negative zero: a value that is, or rounds to, zero prints without a
//! sign.

/// Significant digits [`approx`] keeps.
pub const APPROX_DIGITS: usize = 10;

/// The shortest text that reads back as `value`, without a negative zero.
pub fn exact(value: f64) -> String {
    if value == 0.0 {
        return "0".to_string();
    }
    let magnitude = value.abs();
    if value.is_finite() && !(1e-5..1e15).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// `value` rounded to [`APPROX_DIGITS`] significant digits, printed as [`exact`] prints.
pub fn approx(value: f64) -> String {
    significant(value, APPROX_DIGITS)
}

/// `value` rounded to `digits` significant digits, printed as [`exact`] prints
/// (`0.002007`, `2.199`).
pub fn significant(value: f64, digits: usize) -> String {
    if !value.is_finite() || value == 0.0 {
        return exact(value);
    }
    let rounded: f64 = format!("{:.*e}", digits.saturating_sub(1), value)
        .parse()
        .unwrap_or(value);
    exact(rounded)
}

/// `value` with `decimals` decimals, without a negative zero (`-0.00001` at 4 decimals prints
/// `0.0000`).
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// `value` in exponent form with `digits` significant digits (`7.76e-4`); `0` for zero, and
/// without the exponent when it is 0 (`5.00`, not `5.00e0`).
pub fn sci(value: f64, digits: usize) -> String {
    if value == 0.0 {
        return "0".to_string();
    }
    let text = format!("{:.*e}", digits.saturating_sub(1), value);
    match text.strip_suffix("e0") {
        Some(mantissa) => mantissa.to_string(),
        None => text,
    }
}

/// The time of sample `k` on a grid of period `period` (s): `k · period`, rounded to the
/// nearest double of its 12-significant-digit decimal, so that a grid of 0.2 s reads
/// `9.2`, not `9.200000000000001`. The change is below 1e-12 relative: nothing else moves.
pub fn grid_time(k: usize, period: f64) -> f64 {
    let t = k as f64 * period;
    format!("{t:.11e}").parse().unwrap_or(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_reads_back_and_switches_to_exponents_outside_the_plain_range() {
        for v in [
            0.1,
            -2.5,
            9.200000000000001,
            1e-5,
            123456.789,
            -8.396061623727746e-16,
        ] {
            assert_eq!(exact(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(exact(-8.396061623727746e-16), "-8.396061623727746e-16");
        assert_eq!(exact(1e300), "1e300");
        assert_eq!(exact(-0.0), "0");
        assert_eq!(exact(0.25), "0.25");
    }

    #[test]
    fn approx_rounds_away_the_last_bits() {
        assert_eq!(approx(9.200000000000001), "9.2");
        assert_eq!(approx(0.1 + 0.2), "0.3");
        assert_eq!(approx(-1e-20), "-1e-20");
        assert_eq!(approx(1e7), "10000000");
    }

    #[test]
    fn fixed_and_sci_have_no_negative_zero() {
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(-0.5, 2), "-0.50");
        assert_eq!(sci(0.0, 3), "0");
        assert_eq!(sci(7.7612e-4, 3), "7.76e-4");
    }

    #[test]
    fn sci_leaves_out_an_exponent_of_zero() {
        assert_eq!(sci(5.0, 3), "5.00");
        assert_eq!(sci(-9.996, 2), "-1.0e1");
        assert_eq!(sci(12.5, 3), "1.25e1");
    }

    #[test]
    fn grid_times_are_the_decimals_people_write() {
        assert_eq!(grid_time(46, 0.2), 9.2);
        assert_eq!(grid_time(3, 0.02), 0.06);
        assert_eq!(grid_time(384, 0.02), 7.68);
        assert_eq!(grid_time(0, 0.02), 0.0);
    }
}
