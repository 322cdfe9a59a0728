//! The paired comparison against the baseline: mean of the paired differences
//! d_s = m(controller, seed s) − m(baseline, seed s) over the seeds where both are defined, with
//! a percentile bootstrap confidence interval (Efron & Tibshirani 1993, §13.3): B resamples of
//! the n differences with replacement, the interval is the type-7 ((1 − level)/2,
//! (1 + level)/2) quantiles of the B resampled means (`crate::stats::quantile`).
//!
//! The resampling RNG is SplitMix64 (Steele, Lea & Flood 2014) seeded from the caller's key, and
//! an index is drawn as ⌊u·n / 2⁶⁴⌋ (Lemire's multiply-shift, bias < n/2⁶⁴): a fixed, documented
//! stream, so a summary is a pure function of its inputs (no dependency on a crate's sampling
//! algorithm). For the mean the percentile interval's coverage error is O(1/n); for normal
//! differences it equals P(|t_{n−1}| ≤ z·√((n−1)/n)), e.g. ≈ 0.94 at n = 50 for level 0.95.

use crate::error::{Result, ValidationError};
use crate::stats;
use serde::Serialize;

/// Resamples per interval in the sweep summary.
pub const RESAMPLES: usize = 2000;
/// Confidence level of the sweep summary's intervals.
pub const LEVEL: f64 = 0.95;

/// SplitMix64: the next state and output.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A stream seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform index in 0..n (n ≥ 1).
    pub fn index(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

/// A paired difference with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairedDiff {
    /// Number of pairs.
    pub n: usize,
    /// Mean of the paired differences (controller − baseline).
    pub mean_diff: f64,
    /// Lower end of the interval (`None` for n < 2: no interval from one pair).
    pub ci_lo: Option<f64>,
    /// Upper end of the interval.
    pub ci_hi: Option<f64>,
}

/// Percentile bootstrap interval of the mean of `d` at confidence `level` with `resamples`
/// resamples, RNG seeded with `seed` (module docs). `None` if `d` is empty.
///
/// # Errors
/// A non-finite difference; `level` outside (0, 1); `resamples` = 0.
pub fn paired_mean_ci(
    d: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
) -> Result<Option<PairedDiff>> {
    // The resample mean sums in draw order (as it always has: summaries stay bit-identical).
    let n = d.len();
    let mut buf = vec![0.0; n];
    paired_ci(d, level, resamples, seed, stats::mean, |rng| {
        for b in buf.iter_mut() {
            *b = d[rng.index(n)];
        }
        buf.iter().sum::<f64>() / n as f64
    })
}

/// Percentile bootstrap interval of the **median** of `d` (same resampling stream and
/// quantile rule as [`paired_mean_ci`]; the field `mean_diff` of the result holds the median).
/// `None` if `d` is empty; no interval for n < 2.
///
/// # Errors
/// A non-finite difference; `level` outside (0, 1); `resamples` = 0.
pub fn paired_median_ci(
    d: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
) -> Result<Option<PairedDiff>> {
    paired_ci(
        d,
        level,
        resamples,
        seed,
        stats::median,
        median_resampler(d),
    )
}

/// One resample's median per call, from ranks: O(n) per resample instead of a sort. With d
/// sorted once (total order), a resample is a multiset of ranks; its k-th order statistic is the
/// value of the first rank whose cumulative count exceeds k. The type-7 formula is then applied
/// to the same two order statistics `stats::median` of the sorted resample would use, so every
/// value is bit-identical to sorting (tested against it, resample by resample).
fn median_resampler(d: &[f64]) -> impl FnMut(&mut SplitMix64) -> f64 + '_ {
    let n = d.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| d[i].total_cmp(&d[j]));
    let sorted: Vec<f64> = order.iter().map(|&i| d[i]).collect();
    let mut rank = vec![0usize; n];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let h = n.saturating_sub(1) as f64 * 0.5;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n.saturating_sub(1));
    let frac = h - lo as f64;
    let mut count = vec![0usize; n];
    move |rng| {
        count.fill(0);
        for _ in 0..n {
            count[rank[rng.index(n)]] += 1;
        }
        let (mut cum, mut x_lo) = (0usize, f64::NAN);
        for (r, &c) in count.iter().enumerate() {
            if c == 0 {
                continue;
            }
            if cum <= lo && lo < cum + c {
                x_lo = sorted[r];
            }
            if cum <= hi && hi < cum + c {
                return x_lo + frac * (sorted[r] - x_lo);
            }
            cum += c;
        }
        f64::NAN // not reached: the counts sum to n > hi
    }
}

/// The shared percentile bootstrap: `point(d)` as the value (it also rejects non-finite
/// differences), `resample(rng)` — the statistic of one resample drawn from the seeded
/// SplitMix64 stream — `resamples` times for the interval.
fn paired_ci(
    d: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
    point: fn(&[f64]) -> Result<f64>,
    mut resample: impl FnMut(&mut SplitMix64) -> f64,
) -> Result<Option<PairedDiff>> {
    if !(level > 0.0 && level < 1.0) {
        return Err(ValidationError::BadParameter {
            name: "bootstrap level".into(),
            value: level,
            allowed: "0 < level < 1".into(),
        });
    }
    if resamples == 0 {
        return Err(ValidationError::BadParameter {
            name: "bootstrap resamples".into(),
            value: 0.0,
            allowed: ">= 1".into(),
        });
    }
    if d.is_empty() {
        return Ok(None);
    }
    let value = point(d)?;
    let n = d.len();
    if n < 2 {
        return Ok(Some(PairedDiff {
            n,
            mean_diff: value,
            ci_lo: None,
            ci_hi: None,
        }));
    }
    let mut rng = SplitMix64::new(seed);
    let mut stats_of = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        stats_of.push(resample(&mut rng));
    }
    let alpha = 1.0 - level;
    Ok(Some(PairedDiff {
        n,
        mean_diff: value,
        ci_lo: Some(stats::quantile(&stats_of, alpha / 2.0)?),
        ci_hi: Some(stats::quantile(&stats_of, 1.0 - alpha / 2.0)?),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_stream() {
        // SplitMix64 seeded with 1234567, from an independent Python transcription of Vigna's
        // splitmix64.c (python3, 64-bit masks), not from this code.
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        assert_eq!(r.next_u64(), 9817491932198370423);
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(paired_mean_ci(&[], 0.95, 100, 1).unwrap(), None);
        let one = paired_mean_ci(&[2.5], 0.95, 100, 1).unwrap().unwrap();
        assert_eq!((one.n, one.mean_diff, one.ci_lo), (1, 2.5, None));
        let same = paired_mean_ci(&[3.0; 5], 0.95, 100, 1).unwrap().unwrap();
        assert_eq!((same.ci_lo, same.ci_hi), (Some(3.0), Some(3.0)));
        assert!(paired_mean_ci(&[1.0, f64::NAN], 0.95, 100, 1).is_err());
        assert!(paired_mean_ci(&[1.0, 2.0], 1.0, 100, 1).is_err());
        assert!(paired_mean_ci(&[1.0, 2.0], 0.95, 0, 1).is_err());
    }

    #[test]
    fn interval_brackets_the_mean_and_is_seed_deterministic() {
        let d: Vec<f64> = (0..20).map(|i| (i as f64 * 0.37).sin()).collect();
        let a = paired_mean_ci(&d, 0.95, 500, 9).unwrap().unwrap();
        let b = paired_mean_ci(&d, 0.95, 500, 9).unwrap().unwrap();
        assert_eq!(a, b);
        assert!(a.ci_lo.unwrap() < a.mean_diff && a.mean_diff < a.ci_hi.unwrap());
    }

    #[test]
    fn rank_median_resamples_are_bit_identical_to_sorting() {
        // The reference is the plain algorithm: draw the resample, sort it, type-7 median
        // (`stats::median`), with the same stream; odd and even n, ties, ±0 and negatives.
        let cases: Vec<Vec<f64>> = vec![
            vec![3.0, -1.0, 2.5],
            vec![0.0, -0.0, 1.0, 1.0],
            (0..20).map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.1).collect(),
            (0..31).map(|i| (i as f64 * 1.3).sin() * 1e-3).collect(),
        ];
        for (c, d) in cases.iter().enumerate() {
            let (n, seed, b) = (d.len(), 77 + c as u64, 500);
            let mut rng = SplitMix64::new(seed);
            let (mut rng2, mut fast) = (SplitMix64::new(seed), median_resampler(d));
            let mut buf = vec![0.0; n];
            let mut reference = Vec::with_capacity(b);
            for k in 0..b {
                for x in buf.iter_mut() {
                    *x = d[rng.index(n)];
                }
                let m = stats::median(&buf).unwrap();
                assert_eq!(
                    fast(&mut rng2).to_bits(),
                    m.to_bits(),
                    "case {c}, resample {k}"
                );
                reference.push(m);
            }
            let lo = stats::quantile(&reference, 0.025).unwrap();
            let hi = stats::quantile(&reference, 0.975).unwrap();
            let r = paired_median_ci(d, 0.95, b, seed).unwrap().unwrap();
            assert_eq!(r.mean_diff.to_bits(), stats::median(d).unwrap().to_bits());
            assert_eq!(r.ci_lo.unwrap().to_bits(), lo.to_bits(), "case {c}");
            assert_eq!(r.ci_hi.unwrap().to_bits(), hi.to_bits(), "case {c}");
        }
    }

    #[test]
    fn median_interval_against_an_independent_enumeration() {
        // n = 3: the bootstrap distribution of the median has 27 equally likely resamples,
        // enumerated here without the RNG: medians of {1,2,10}^3 give P(med=1)=7/27,
        // P(med=2)=13/27, P(med=10)=7/27. The 2.5 % and 97.5 % quantiles of a large resample
        // are therefore 1 and 10, and the point value is the sample median 2.
        let d = [10.0, 1.0, 2.0];
        let r = paired_median_ci(&d, 0.95, 20000, 3).unwrap().unwrap();
        assert_eq!(
            (r.n, r.mean_diff, r.ci_lo, r.ci_hi),
            (3, 2.0, Some(1.0), Some(10.0))
        );
        // 80 % interval: quantiles 0.1 and 0.9 fall inside the 7/27 ≈ 0.259 tails.
        let r = paired_median_ci(&d, 0.80, 20000, 3).unwrap().unwrap();
        assert_eq!((r.ci_lo, r.ci_hi), (Some(1.0), Some(10.0)));
        // 40 % interval: quantiles 0.3 and 0.7 lie in the middle mass 13/27 (0.259 .. 0.741).
        let r = paired_median_ci(&d, 0.40, 20000, 3).unwrap().unwrap();
        assert_eq!((r.ci_lo, r.ci_hi), (Some(2.0), Some(2.0)));
        assert_eq!(paired_median_ci(&[], 0.95, 10, 1).unwrap(), None);
        assert!(paired_median_ci(&[1.0, f64::INFINITY], 0.95, 10, 1).is_err());
    }
}
