//! The steady-state Kalman baseline (issue 20 item 2): its Riccati solution against independent
//! solutions (a hand-derived scalar case and a plain Riccati recursion iterated to convergence,
//! a different algorithm from the doubling in the library), its discretisation against the
//! plant's own RK4, and its behaviour on a run.

use bks_controller::servo::kalman::{dare, discrete_model, DareFailure};
use bks_controller::servo::{
    run, KalmanConfig, KalmanFilter, ObserverSpec, ServoError, ServoExperiment, TwoMassParams,
    TwoMassPlant, TwoMassState,
};
use nalgebra::DMatrix;

/// Scalar DARE p = a²p − a²p²/(p + r) + q, solved by hand: p² + p(r(1 − a²) − q) − q r = 0,
/// p = (−(r(1 − a²) − q) + √((r(1 − a²) − q)² + 4qr))/2 (the positive root).
#[test]
fn scalar_dare_matches_the_hand_solution() {
    for (a, q, r) in [(0.9f64, 1.0f64, 1.0f64), (1.0, 1e-3, 2.0), (1.5, 0.2, 1e-2)] {
        let b = r * (1.0 - a * a) - q;
        let want = 0.5 * (-b + (b * b + 4.0 * q * r).sqrt());
        let m = |v: f64| DMatrix::from_element(1, 1, v);
        let p = dare(&m(a), &m(1.0), &m(q), &m(r)).unwrap();
        // The quadratic's roots are computed with a few roundings: 1e-12 relative.
        assert!(
            (p[(0, 0)] - want).abs() <= 1e-12 * want,
            "a={a}: {} vs {want}",
            p[(0, 0)]
        );
    }
}

/// The plain recursion P ← F P Fᵀ − F P Hᵀ (H P Hᵀ + r)⁻¹ H P Fᵀ + Q from P = Q until it stops
/// changing, written out here element-wise-free with nalgebra products (not the library path).
fn iterate_riccati(f: &DMatrix<f64>, qd: &DMatrix<f64>, r: f64) -> DMatrix<f64> {
    let n = f.nrows();
    let mut p = qd.clone();
    for it in 0..2_000_000 {
        let ph = p.column(0).into_owned(); // P Hᵀ, H = e₁ᵀ
        let s = p[(0, 0)] + r;
        let fph = f * &ph;
        let next = f * &p * f.transpose() - &fph * fph.transpose() / s + qd;
        let d = (&next - &p).norm();
        p = next;
        if d <= 1e-15 * p.norm() && it > 10 {
            return p;
        }
    }
    panic!("recursion did not converge for n = {n}");
}

#[test]
fn servo_dare_matches_the_iterated_riccati_recursion() {
    let pm = TwoMassParams::harmonic_drive();
    let dt = 1e-3;
    for q in [1e-2, 1.0, 1e2] {
        let r = 1e-8;
        let (f, _g, qd) = discrete_model(&pm, dt, q);
        let mut h = DMatrix::<f64>::zeros(1, 5);
        h[(0, 0)] = 1.0;
        let p = dare(&f, &h, &qd, &DMatrix::from_element(1, 1, r)).unwrap();
        let want = iterate_riccati(&f, &qd, r);
        // Both are converged to ~1e-15 relative; the state scales differ by ~1e6, so the
        // comparison is per entry relative to √(P_ii P_jj) (the Cauchy–Schwarz bound on |P_ij|),
        // with 1e-9: the recursion's fixed point is reached in ~1e4 steps of rounding.
        for i in 0..5 {
            for j in 0..5 {
                let scale = (want[(i, i)] * want[(j, j)]).sqrt();
                assert!(
                    (p[(i, j)] - want[(i, j)]).abs() <= 1e-9 * scale,
                    "q={q} P[{i},{j}] = {} vs {}",
                    p[(i, j)],
                    want[(i, j)]
                );
            }
        }
        // The filter's gain is P Hᵀ/(H P Hᵀ + r) of that solution.
        let kf = KalmanFilter::new(
            &pm,
            KalmanConfig {
                load_torque_intensity: q,
                measurement_variance: r,
            },
            dt,
        )
        .unwrap();
        let k = kf.gain();
        for i in 0..5 {
            let want_k = want[(i, 0)] / (want[(0, 0)] + r);
            assert!(
                (k[i] - want_k).abs() <= 1e-8 * want_k.abs().max(1e-300),
                "K[{i}] {} vs {want_k}",
                k[i]
            );
        }
        // Error dynamics (I − K H) F are stable.
        let mut kh = DMatrix::<f64>::zeros(5, 5);
        for i in 0..5 {
            kh[(i, 0)] = k[i];
        }
        let closed = (DMatrix::<f64>::identity(5, 5) - kh) * &f;
        let rho = closed
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        assert!(rho < 1.0, "q={q}: spectral radius {rho}");
    }
}

#[test]
fn discretisation_matches_the_plants_rk4() {
    let pm = TwoMassParams::harmonic_drive();
    let dt = 1e-3;
    let (f, g, _) = discrete_model(&pm, dt, 1.0);
    // RK4 with 1000 substeps (h = 1 µs, local error ~ (ω_r h)⁵ ≈ 2.5e-14).
    let plant = TwoMassPlant::new(pm, dt / 1000.0).unwrap();
    let x0 = TwoMassState {
        theta_m: 0.3,
        omega_m: -2.0,
        theta_l: 0.1,
        omega_l: 5.0,
    };
    let (te, tl) = (0.05, 0.2);
    let mut x = x0;
    for i in 0..1000 {
        plant.step(&mut x, i as f64 * dt / 1000.0, te, |_| tl);
    }
    let v0 = [x0.theta_m, x0.omega_m, x0.theta_l, x0.omega_l, tl];
    let got: Vec<f64> = (0..5)
        .map(|i| (0..5).map(|j| f[(i, j)] * v0[j]).sum::<f64>() + g[(i, 0)] * te)
        .collect();
    let want = [x.theta_m, x.omega_m, x.theta_l, x.omega_l, tl];
    for i in 0..5 {
        assert!(
            (got[i] - want[i]).abs() <= 1e-10 * (1.0 + want[i].abs()),
            "x[{i}]: {} vs {}",
            got[i],
            want[i]
        );
    }
}

#[test]
fn kalman_tracks_a_static_load_and_the_pulse() {
    let e = ServoExperiment {
        duration: 1.2,
        disturbance_window: [0.6, 1.0],
        static_load_torque: 0.1,
        ..ServoExperiment::default()
    };
    let r = run(&e).unwrap();
    let spec = ObserverSpec::Kalman(KalmanConfig::default());
    let tr = spec.replay(&r, &e.plant, e.dt).unwrap();
    // After the start-up the estimate has converged onto T_L0 = 0.1 N·m (before the pulse).
    let i = r.time.iter().position(|&t| t >= 0.5).unwrap();
    assert!(
        (tr.load_torque[i] - 0.1).abs() < 1e-3,
        "{}",
        tr.load_torque[i]
    );
    let errs = spec.errors(&r, &e).unwrap();
    assert!(errs.disturbance_window.load_torque < 0.03, "{errs:?}");
}

#[test]
fn bad_settings_are_refused() {
    let pm = TwoMassParams::harmonic_drive();
    for (q, r) in [
        (0.0, 1e-8),
        (f64::NAN, 1e-8),
        (1.0, -1.0),
        (1.0, f64::INFINITY),
    ] {
        let e = KalmanFilter::new(
            &pm,
            KalmanConfig {
                load_torque_intensity: q,
                measurement_variance: r,
            },
            1e-3,
        )
        .unwrap_err();
        assert!(matches!(e, ServoError::InvalidParameter { .. }), "{e:?}");
    }
    let m = |v: f64| DMatrix::from_element(1, 1, v);
    assert_eq!(
        dare(&m(1.0), &DMatrix::zeros(1, 2), &m(1.0), &m(1.0)),
        Err(DareFailure::Dimensions)
    );
}
