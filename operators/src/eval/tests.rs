//! Oracles of the run-time dispatch and the block alignment of the window.

use super::{window, BernsteinEval, STRIDE};

/// Many evaluation points: a golden-ratio sequence, both sides of ½, and the extremes.
fn points() -> Vec<f64> {
    let mut xs: Vec<f64> = (0..4000)
        .map(|i| ((i as f64 + 0.5) * 0.618_033_988_749_894_9).fract())
        .collect();
    let half_up = f64::from_bits(0.5_f64.to_bits() + 1);
    let half_down = f64::from_bits(0.5_f64.to_bits() - 1);
    xs.extend([
        0.0,
        1e-300,
        1e-9,
        1e-4,
        0.25,
        half_down,
        0.5,
        half_up,
        0.75,
        0.999,
        1.0 - 1e-9,
        1.0,
    ]);
    xs
}

/// The AVX2 copy of the block loop (taken by `eval` when the CPU has AVX2) gives the same bits
/// as the baseline build (same IEEE operations in the same order per lane), for smooth and
/// rough coefficients on both sides of the Horner / window switch and at n = 10⁵.
#[test]
fn dispatch_is_bit_identical_to_baseline() {
    #[cfg(target_arch = "x86_64")]
    eprintln!(
        "avx2 detected: {} (if false, both sides are the baseline build)",
        std::arch::is_x86_feature_detected!("avx2")
    );
    let xs = points();
    for &n in &[161_usize, 1000, 100_000] {
        let smooth: Vec<f64> = (0..=n).map(|k| (k as f64 / n as f64).exp()).collect();
        let rough: Vec<f64> = (0..=n)
            .map(|k| 2.0 + if k % 2 == 0 { 1.0 } else { -0.5 } + (k % 7) as f64 / 7.0)
            .collect();
        for g in [smooth, rough] {
            let p = BernsteinEval::new(g);
            for &x in &xs {
                let (fast, base) = (p.eval(x), p.eval_baseline(x));
                assert_eq!(
                    fast.to_bits(),
                    base.to_bits(),
                    "n = {n}, x = {x:e}: {fast:e} vs {base:e}"
                );
                assert!(fast.is_finite(), "n = {n}, x = {x:e}");
            }
        }
    }
}

/// The window starts on a block boundary and ends at a block end or at n, and contains the
/// mean n·y (the widening only adds terms).
#[test]
fn window_is_block_aligned() {
    for &n in &[161_usize, 162, 167, 168, 1000, 100_001] {
        for &y in &[0.0, 1e-12, 1e-3, 0.1, 0.3, 0.5] {
            let (lo, hi) = window(n, y);
            assert_eq!(lo % STRIDE, 0, "n = {n}, y = {y}");
            assert!(
                (hi + 1) % STRIDE == 0 || hi == n,
                "n = {n}, y = {y}: hi {hi}"
            );
            assert!(lo <= hi && hi <= n);
            let mu = n as f64 * y;
            assert!(lo as f64 <= mu && mu <= hi as f64 + 1.0, "n = {n}, y = {y}");
        }
    }
}
