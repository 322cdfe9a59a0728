//! Variance-reduction factors: Lyapunov solution vs Parseval (Σ of squared impulse responses of
//! the transfer functions) vs a seeded Monte Carlo of the runtime observer.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3-vectors read clearer

use bks_observer_tuning::{variance_reduction, AbgObserver, Gains, TransferFunction};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

fn impulse_energy(tf: &TransferFunction, n: usize) -> f64 {
    let mut u = vec![0.0; n];
    u[0] = 1.0;
    let mut y = vec![0.0; n];
    tf.filter(&u, &mut y);
    y.iter().map(|v| v * v).sum()
}

#[test]
fn lyapunov_equals_parseval() {
    for s in [0.1, 0.3, 0.55, 0.8, 0.95] {
        let dt = 1e-3;
        let g = Gains::from_s(s, dt).unwrap();
        let vr = variance_reduction(&g).unwrap();
        // Impulse responses decay like ρᵏ, ρ = √s; n = 20000 leaves ρ^{2n} ≪ ε.
        let n = 20_000;
        let p = impulse_energy(&TransferFunction::position(&g), n);
        let v = impulse_energy(&TransferFunction::velocity(&g), n) * dt * dt;
        let a = impulse_energy(&TransferFunction::acceleration(&g), n) * dt.powi(4);
        // Both are sums of O(1/(1−ρ)) positive terms and a 9×9 LU: relative 1e-11 is ~1e4·ε.
        for (name, x, y) in [
            ("position", vr.position, p),
            ("velocity", vr.velocity, v),
            ("acceleration", vr.acceleration, a),
        ] {
            assert!(
                (x - y).abs() <= 1e-11 * y,
                "s = {s} {name}: Lyapunov {x:e} vs Parseval {y:e}"
            );
        }
        eprintln!(
            "s = {s}: VRF position {:.6e} velocity {:.6e} acceleration {:.6e}",
            vr.position, vr.velocity, vr.acceleration
        );
    }
}

/// Bounds that need no solver: var(θ̂)/σ² = ‖G_θ‖² = Σ hₖ² ≥ h₀² = α² (the first impulse sample
/// is the feedthrough α), and the factor decreases as s grows (more smoothing).
#[test]
fn position_vrf_bounds() {
    let mut prev = f64::INFINITY;
    for i in 1..99 {
        let g = Gains::from_s(i as f64 / 100.0, 1e-3).unwrap();
        let vr = variance_reduction(&g).unwrap();
        assert!(vr.position >= g.alpha() * g.alpha() * (1.0 - 1e-12));
        assert!(vr.position < prev, "not decreasing at s = {}", g.s());
        prev = vr.position;
    }
}

/// Monte Carlo: the observer driven by seeded unit white noise. 40 independent batches of
/// 20 000 steps after a 5 000-step burn-in; the batch means' spread gives the standard error, and
/// the analytic factor must lie within 5 standard errors (a false alarm has probability ~6e-7).
#[test]
fn monte_carlo_matches_analytic_factors() {
    for (s, seed) in [(0.3, 11u64), (0.55, 12), (0.85, 13)] {
        let dt = 1e-3;
        let g = Gains::from_s(s, dt).unwrap();
        let vr = variance_reduction(&g).unwrap();
        let want = [vr.position, vr.velocity, vr.acceleration];
        let mut rng = StdRng::seed_from_u64(seed);
        let batches = 40;
        let len = 20_000;
        let mut means = vec![[0.0f64; 3]; batches];
        for m in means.iter_mut() {
            let mut obs = AbgObserver::new(g);
            for _ in 0..5_000 {
                obs.step(StandardNormal.sample(&mut rng), 0.0);
            }
            for _ in 0..len {
                obs.step(StandardNormal.sample(&mut rng), 0.0);
                let x = [
                    obs.position(),
                    obs.velocity() * dt,
                    obs.residual_acceleration() * dt * dt,
                ];
                for j in 0..3 {
                    m[j] += x[j] * x[j];
                }
            }
            for v in m.iter_mut() {
                *v /= len as f64;
            }
        }
        for j in 0..3 {
            let mean = means.iter().map(|m| m[j]).sum::<f64>() / batches as f64;
            let var =
                means.iter().map(|m| (m[j] - mean).powi(2)).sum::<f64>() / (batches - 1) as f64;
            let se = (var / batches as f64).sqrt();
            eprintln!(
                "s = {s}, component {j}: Monte Carlo {mean:.6e} ± {se:.1e}, analytic {:.6e}",
                want[j]
            );
            assert!(se < 0.02 * want[j], "Monte Carlo too short to be a test");
            assert!(
                (mean - want[j]).abs() <= 5.0 * se,
                "s = {s}, j = {j}: {mean} vs {}",
                want[j]
            );
        }
    }
}
