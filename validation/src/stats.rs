//! Order statistics over Monte Carlo seeds: median, quantiles and a spread summary.
//!
//! Quantiles use linear interpolation between order statistics (Hyndman–Fan type 7, the default
//! of R and NumPy): for sorted x₀ ≤ … ≤ x_{n−1} and p ∈ [0, 1], h = (n−1)p and
//! Q(p) = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋₊₁ − x_⌊h⌋). With one sample every quantile is that sample.

use crate::error::{Result, ValidationError};
use serde::Serialize;

fn sorted_finite(what: &str, xs: &[f64]) -> Result<Vec<f64>> {
    if xs.is_empty() {
        return Err(ValidationError::EmptySignal { what: what.into() });
    }
    if let Some((index, &value)) = xs.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ValidationError::NonFinite {
            what: what.into(),
            index,
            value,
        });
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    Ok(v)
}

fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

fn check_p(p: f64) -> Result<()> {
    if !(0.0..=1.0).contains(&p) {
        return Err(ValidationError::BadParameter {
            name: "quantile p".into(),
            value: p,
            allowed: "0 <= p <= 1".into(),
        });
    }
    Ok(())
}

/// The p-quantile (type 7) of finite samples. Errors on an empty input, a non-finite sample or
/// p outside [0, 1].
pub fn quantile(xs: &[f64], p: f64) -> Result<f64> {
    check_p(p)?;
    let s = sorted_finite("quantile input", xs)?;
    Ok(quantile_sorted(&s, p))
}

/// The median (the 0.5-quantile, type 7: the mean of the two middle samples for even n).
pub fn median(xs: &[f64]) -> Result<f64> {
    quantile(xs, 0.5)
}

/// Arithmetic mean of finite samples.
pub fn mean(xs: &[f64]) -> Result<f64> {
    let s = sorted_finite("mean input", xs)?;
    Ok(s.iter().sum::<f64>() / s.len() as f64)
}

/// Sample standard deviation (n − 1 denominator); 0 for a single sample.
pub fn std_dev(xs: &[f64]) -> Result<f64> {
    let m = mean(xs)?;
    if xs.len() < 2 {
        return Ok(0.0);
    }
    let ss: f64 = xs.iter().map(|x| (x - m).powi(2)).sum();
    Ok((ss / (xs.len() - 1) as f64).sqrt())
}

/// Spread of a Monte Carlo sample: median, the 10/25/75/90 % quantiles, extremes, mean and
/// standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Number of samples.
    pub n: usize,
    /// Smallest sample.
    pub min: f64,
    /// 10 % quantile.
    pub q10: f64,
    /// 25 % quantile.
    pub q25: f64,
    /// Median.
    pub median: f64,
    /// 75 % quantile.
    pub q75: f64,
    /// 90 % quantile.
    pub q90: f64,
    /// Largest sample.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std_dev: f64,
}

impl Spread {
    /// Summarises finite samples (errors on an empty input or a non-finite sample).
    pub fn of(xs: &[f64]) -> Result<Self> {
        let s = sorted_finite("spread input", xs)?;
        Ok(Self {
            n: s.len(),
            min: s[0],
            q10: quantile_sorted(&s, 0.10),
            q25: quantile_sorted(&s, 0.25),
            median: quantile_sorted(&s, 0.5),
            q75: quantile_sorted(&s, 0.75),
            q90: quantile_sorted(&s, 0.90),
            max: s[s.len() - 1],
            mean: mean(&s)?,
            std_dev: std_dev(&s)?,
        })
    }

    /// Interquartile range q75 − q25.
    pub fn iqr(&self) -> f64 {
        self.q75 - self.q25
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn median_odd_even_and_single() {
        assert_eq!(median(&[3.0, 1.0, 2.0]).unwrap(), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]).unwrap(), 2.5);
        assert_eq!(median(&[7.0]).unwrap(), 7.0);
    }

    #[test]
    fn quantile_matches_type7_reference() {
        // numpy.quantile([1, 2, 3, 4, 10], [0.1, 0.9]) = [1.4, 7.6]
        let xs = [10.0, 1.0, 3.0, 2.0, 4.0];
        assert!((quantile(&xs, 0.1).unwrap() - 1.4).abs() < 1e-12);
        assert!((quantile(&xs, 0.9).unwrap() - 7.6).abs() < 1e-12);
        assert_eq!(quantile(&xs, 0.0).unwrap(), 1.0);
        assert_eq!(quantile(&xs, 1.0).unwrap(), 10.0);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        assert!(median(&[]).is_err());
        assert!(median(&[1.0, f64::NAN]).is_err());
        assert!(quantile(&[1.0], 1.5).is_err());
        assert!(quantile(&[1.0], f64::NAN).is_err());
        assert!(Spread::of(&[]).is_err());
    }

    #[test]
    fn spread_of_known_sample() {
        let s = Spread::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!((s.n, s.min, s.median, s.max), (5, 1.0, 3.0, 5.0));
        assert_eq!((s.q25, s.q75, s.iqr()), (2.0, 4.0, 2.0));
        assert!((s.std_dev - 2.5_f64.sqrt()).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn quantiles_are_monotone_and_bracketed(
            xs in proptest::collection::vec(-1e6f64..1e6, 1..40),
            p in 0.0f64..1.0, dp in 0.0f64..1.0,
        ) {
            let q2 = (p + dp).min(1.0);
            let a = quantile(&xs, p).unwrap();
            let b = quantile(&xs, q2).unwrap();
            prop_assert!(a <= b);
            let s = Spread::of(&xs).unwrap();
            prop_assert!(s.min <= a && b <= s.max);
            prop_assert!(s.q10 <= s.q25 && s.q25 <= s.median && s.median <= s.q75 && s.q75 <= s.q90);
        }
    }
}
