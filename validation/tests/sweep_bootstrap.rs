//! The sweep's paired bootstrap interval covers the true difference at its nominal rate
//! (issue 14), on synthetic paired data with a known mean difference δ.
//!
//! Data: for seed s, baseline_s = 10 + a_s + e_s and controller_s = 10 + a_s + δ + f_s with a
//! shared seed effect a_s ~ N(0, τ²) (the pairing: large τ makes an unpaired interval far too
//! wide) and independent noise e_s, f_s ~ N(0, σ²). The paired differences are N(δ, 2σ²).
//!
//! Expected coverage. For normal data the percentile interval of the mean is, to O(B^−1/2)
//! Monte Carlo error, x̄ ± z·σ̂ₙ/√n with the plug-in σ̂ₙ (denominator n), so it covers δ iff
//! |T| ≤ z·√((n−1)/n), T ~ t_{n−1}. These probabilities (Simpson integration of the Student-t
//! density, python3, 2·10⁵ intervals) are the targets below; they approach the nominal level as
//! O(1/n). Tolerance: 4 binomial standard deviations √(c(1−c)/R) over R replicates, plus 0.005
//! for the B = 999 resampling noise of the interval's ends (their Monte Carlo sd is ≈ 0.085 of
//! the standard error, which moves the coverage by < 0.001 at second order).

use bks_validation::sweep::bootstrap::{paired_mean_ci, SplitMix64};
use proptest::prelude::*;

/// P(|t_{n−1}| ≤ z_{(1+level)/2}·√((n−1)/n)) (module docs).
fn expected_coverage(n: usize, level: f64) -> f64 {
    match (n, (level * 100.0).round() as u32) {
        (20, 95) => 0.928699,
        (20, 90) => 0.874616,
        (40, 95) => 0.939773,
        (40, 90) => 0.887603,
        _ => panic!("no target for n = {n}, level {level}"),
    }
}

struct Normal(SplitMix64);
impl Normal {
    /// Box–Muller on SplitMix64 uniforms in (0, 1).
    fn draw(&mut self) -> f64 {
        let u = |r: &mut SplitMix64| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let (u1, u2) = (u(&mut self.0), u(&mut self.0));
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// Fraction of R replicates whose interval covers δ.
fn coverage(seed: u64, n: usize, reps: usize, level: f64, delta: f64, tau: f64, sigma: f64) -> f64 {
    let mut g = Normal(SplitMix64::new(seed));
    let mut covered = 0;
    for r in 0..reps {
        let d: Vec<f64> = (0..n)
            .map(|_| {
                let a = tau * g.draw();
                let base = 10.0 + a + sigma * g.draw();
                let ctrl = 10.0 + a + delta + sigma * g.draw();
                ctrl - base
            })
            .collect();
        let ci = paired_mean_ci(&d, level, 999, seed ^ (r as u64).wrapping_mul(0x9e37_79b9))
            .unwrap()
            .unwrap();
        if ci.ci_lo.unwrap() <= delta && delta <= ci.ci_hi.unwrap() {
            covered += 1;
        }
    }
    covered as f64 / reps as f64
}

fn tolerance(c: f64, reps: usize) -> f64 {
    4.0 * (c * (1.0 - c) / reps as f64).sqrt() + 0.005
}

#[test]
fn coverage_at_95_and_90_percent_matches_the_derived_rate() {
    let reps = 2000;
    for (n, level) in [(40, 0.95), (40, 0.90), (20, 0.95)] {
        let c = expected_coverage(n, level);
        let got = coverage(7 + n as u64, n, reps, level, 0.3, 5.0, 1.0);
        let tol = tolerance(c, reps);
        eprintln!("n = {n}, level {level}: coverage {got} (derived {c:.4} ± {tol:.4})");
        assert!(
            (got - c).abs() <= tol,
            "n = {n}, level {level}: coverage {got}, expected {c} ± {tol}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    #[test]
    fn bootstrap_ci_covers_the_true_difference_at_its_nominal_rate(
        seed in any::<u64>(),
        delta in -5.0f64..5.0,
        tau in 0.0f64..20.0,
        sigma in 0.01f64..3.0,
        small in any::<bool>(),
    ) {
        let n = if small { 20 } else { 40 };
        let reps = 800;
        let c = expected_coverage(n, 0.95);
        let got = coverage(seed, n, reps, 0.95, delta, tau, sigma);
        let tol = tolerance(c, reps);
        prop_assert!((got - c).abs() <= tol, "n = {}: coverage {}, expected {} ± {}", n, got, c, tol);
    }
}
