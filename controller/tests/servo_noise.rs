//! The seeded noise sources of the servo experiment (SPEC §4 vibration noise).

use bks_controller::servo::{BandLimitedNoise, EncoderNoise, ServoError, NOISE_COMPONENTS};
use std::f64::consts::PI;

#[test]
fn multisine_is_in_band_seeded_and_scaled() {
    let a = BandLimitedNoise::new(0.02, [80.0, 200.0], 1).unwrap();
    let b = BandLimitedNoise::new(0.02, [80.0, 200.0], 1).unwrap();
    let c = BandLimitedNoise::new(0.02, [80.0, 200.0], 2).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.frequencies_hz().iter().all(|f| (80.0..200.0).contains(f)));
    assert!((a.sigma() - 0.02).abs() <= 4.0 * f64::EPSILON * 0.02);
    // Mean square over a long record T: sin² = (1 − cos 2a)/2 and
    // 2 sin a sin b = cos(a − b) − cos(a + b), and (1/T)|∫₀ᵀ cos(ωt + φ) dt| ≤ 2/(ωT); so each
    // self term deviates from amp²/2 by ≤ amp²/(4πf T) and each pair i < j contributes
    // ≤ amp²(1/(πΔf T) + 1/(πΣf T)). Sampling at fs replaces 1/(πfT) by 1/(n sin(πf/fs)),
    // at most 1.02× larger for f ≤ 400 Hz, fs = 4 kHz.
    let (t_rec, fs) = (50.0, 4000.0);
    let n = (t_rec * fs) as usize;
    let ms = (0..n).map(|i| a.value(i as f64 / fs).powi(2)).sum::<f64>() / n as f64;
    let f = a.frequencies_hz();
    let amp2 = 0.02f64.powi(2) * 2.0 / NOISE_COMPONENTS as f64;
    let mut bound = 0.0;
    for i in 0..NOISE_COMPONENTS {
        bound += amp2 / (4.0 * PI * f[i] * t_rec);
        for j in i + 1..NOISE_COMPONENTS {
            let (d, s) = ((f[i] - f[j]).abs(), f[i] + f[j]);
            bound += amp2 * (1.0 / (PI * d * t_rec) + 1.0 / (PI * s * t_rec));
        }
    }
    let bound = 1.02 * bound;
    eprintln!(
        "mean square {ms:.4e}, sigma^2 {:.4e}, bound {bound:.3e}",
        0.02f64.powi(2)
    );
    assert!(
        (ms - 0.02f64.powi(2)).abs() <= bound,
        "mean square {ms} vs {} ± {bound}",
        0.02f64.powi(2)
    );
    assert_eq!(
        BandLimitedNoise::new(0.0, [80.0, 200.0], 1)
            .unwrap()
            .value(0.3),
        0.0
    );
}

#[test]
fn encoder_noise_is_seeded_gaussian() {
    let mut a = EncoderNoise::new(1e-4, 5).unwrap();
    let mut b = EncoderNoise::new(1e-4, 5).unwrap();
    let xs: Vec<f64> = (0..100_000).map(|_| a.sample()).collect();
    assert!(xs.iter().all(|&x| x == b.sample()));
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    // 5-sigma sampling bands: sd(mean) = σ/√n, sd(var) = σ²√(2/(n−1)).
    assert!(mean.abs() <= 5.0 * 1e-4 / n.sqrt(), "mean {mean}");
    assert!(
        (var - 1e-8).abs() <= 5.0 * 1e-8 * (2.0 / (n - 1.0)).sqrt(),
        "var {var}"
    );
}

#[test]
fn bad_noise_parameters_are_rejected() {
    assert!(matches!(
        BandLimitedNoise::new(-1.0, [80.0, 200.0], 1),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        BandLimitedNoise::new(1.0, [0.0, 200.0], 1),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        BandLimitedNoise::new(1.0, [200.0, 80.0], 1),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        EncoderNoise::new(f64::NAN, 1),
        Err(ServoError::InvalidParameter { .. })
    ));
}

#[test]
fn tabulated_multisine_equals_the_exact_one_to_rounding() {
    let a = BandLimitedNoise::new(0.02, [80.0, 200.0], 3).unwrap();
    // the servo experiment's grid: h/2 = 50 µs over 10 s (200 002 samples)
    let (grid, horizon) = (5e-5, 10.0);
    let tb = a.tabulate(grid, horizon).unwrap();
    assert_eq!(tb.len(), 200_002);
    // RK4 stage times of the experiment, t_prev + i·h (+ h/2, + h), h = 1e-4, computed as it
    // computes them, hit the table; the largest difference over the whole horizon is rounding
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    for k in 1..=10_000usize {
        let t_prev = (k - 1) as f64 * 1e-3;
        for i in 0..10 {
            let t = t_prev + i as f64 * h;
            for tt in [t, t + 0.5 * h, t + h] {
                worst = worst.max((tb.value(tt) - a.value(tt)).abs());
            }
        }
    }
    eprintln!("worst |table - exact| = {worst:e} N m (sigma 0.02)");
    assert!(worst > 0.0, "the table was not used (all values exact)");
    assert!(worst <= 1e-12, "{worst:e}");
    // off the grid, before it and past it: the exact value, not an interpolation
    for t in [1.234_567e-5, 3.000_025_1, -1e-3, 10.5, f64::NAN] {
        let (x, y) = (tb.value(t), a.value(t));
        assert!(x == y || (x.is_nan() && y.is_nan()), "t = {t}: {x} vs {y}");
    }
    // a table too long is not built; values stay exact
    let big = a.tabulate(1e-7, 1.0).unwrap();
    assert!(big.is_empty());
    assert_eq!(big.value(0.25), a.value(0.25));
    // bad grid / horizon: typed errors
    for (g, hz) in [
        (0.0, 1.0),
        (-1e-3, 1.0),
        (f64::NAN, 1.0),
        (1e-3, -1.0),
        (1e-3, f64::INFINITY),
    ] {
        assert!(
            matches!(a.tabulate(g, hz), Err(ServoError::InvalidParameter { .. })),
            "grid {g}, horizon {hz}"
        );
    }
}
