//! The ESO baseline (Gao 2003, discretised as in Miklosovic–Radke–Gao 2006): triple pole at
//! e^{−ω_o T}, zero steady error for a constant disturbance, decay at the bandwidth rate.

use bks_controller::servo::{Eso, ServoError, TwoMassParams, TwoMassPlant, TwoMassState};
use nalgebra::Matrix3;

const DT: f64 = 1e-3;

/// The error transition (I − L H) F of the current estimator, built from the gains only.
fn error_matrix(eso: &Eso) -> Matrix3<f64> {
    let l = eso.gains();
    let t = DT;
    let f = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
    let lh = Matrix3::new(l[0], 0.0, 0.0, l[1], 0.0, 0.0, l[2], 0.0, 0.0);
    (Matrix3::identity() - lh) * f
}

#[test]
fn error_poles_are_a_triple_pole_at_exp_minus_omega_t() {
    for omega_o in [50.0, 299.0, 1500.0] {
        let eso = Eso::new(1.0, omega_o, DT).unwrap();
        let p = (-omega_o * DT).exp();
        assert_eq!(eso.pole(), p);
        // Oracle: det(zI − M) from nalgebra against (z − p)³ at several z. M is similar to a
        // matrix with O(1) entries (scale by diag(1, T, T²)), so the determinant carries
        // rounding of order 64ε·(1 + |z|)³.
        let m = error_matrix(&eso);
        let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, DT, DT * DT));
        let di = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0 / DT, 1.0 / (DT * DT)));
        let ms = d * m * di;
        for z in [-1.0, 0.0, 0.5, 1.0, 2.0] {
            let det = (Matrix3::identity() * z - ms).determinant();
            let want = (z - p).powi(3);
            let tol = 64.0 * f64::EPSILON * (1.0 + f64::abs(z)).powi(3);
            assert!(
                (det - want).abs() <= tol,
                "w_o={omega_o} z={z}: {det} vs {want}"
            );
        }
    }
}

#[test]
fn discrete_gains_tend_to_gao_continuous_gains_times_t() {
    // L_d = [3ω_oT, 3ω_o²T, ω_o³T]·(1 + O(ω_o T)); check the relative gap shrinks linearly.
    let omega_o = 300.0;
    let mut prev = f64::INFINITY;
    for dt in [1e-3, 1e-4, 1e-5] {
        let eso = Eso::new(1.0, omega_o, dt).unwrap();
        let (l, c) = (eso.gains(), eso.continuous_gains());
        let gap = (0..3)
            .map(|i| (l[i] / (c[i] * dt) - 1.0).abs())
            .fold(0.0, f64::max);
        // Leading term of the expansion is at most 1.5·ω_o T (from 1 − p³ = 3x − 4.5x² + …).
        assert!(gap <= 1.5 * omega_o * dt, "dt={dt}: gap {gap}");
        assert!(gap < prev);
        prev = gap;
    }
}

/// Exact ZOH rigid plant ÿ = b₀u + f over one step.
fn rigid_step(y: &mut f64, v: &mut f64, a: f64) {
    *y += DT * *v + 0.5 * DT * DT * a;
    *v += DT * a;
}

#[test]
fn constant_disturbance_error_decays_at_the_bandwidth_rate() {
    let (b0, omega_o, f) = (1.0 / 3.5e-4, 299.0, -850.0);
    let mut eso = Eso::new(b0, omega_o, DT).unwrap();
    let p = eso.pole();
    let (mut y, mut v) = (0.3, 0.0);
    eso.reset(y, 0.0, 0.0);
    let mut u = 0.0;
    let mut err = vec![];
    let mut ymax = 0.0f64;
    for k in 0..3000 {
        rigid_step(&mut y, &mut v, b0 * u + f);
        eso.step(y, u);
        err.push(eso.total_disturbance() - f);
        ymax = ymax.max(y.abs());
        u = 0.05 * (5.0 * k as f64 * DT).sin();
    }
    // e(k) = poly₂(k)·p^k (triple pole: Jordan block of size 3). With windows of W samples,
    // E(k) ∈ [C k^m p^{k+W}, C (k+W)^m p^k], m ≤ 2, so the slope lies in
    // [ln p (1 + W/Δk), ln p + (2 ln((k2+W)/k1) − W ln p)/Δk].
    let wmax = |k: usize, w: usize| err[k..k + w].iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let (k1, k2, w) = (40usize, 100usize, 10usize);
    let dk = (k2 - k1) as f64;
    let slope = (wmax(k2, w) / wmax(k1, w)).ln() / dk;
    let lo = p.ln() * (1.0 + w as f64 / dk);
    let hi = p.ln() + (2.0 * (((k2 + w) as f64) / k1 as f64).ln() - w as f64 * p.ln()) / dk;
    eprintln!(
        "ESO: slope {slope} in [{lo}, {hi}], ln p = -omega_o T = {}",
        p.ln()
    );
    assert!(
        lo <= slope && slope <= hi,
        "slope {slope} not in [{lo}, {hi}]"
    );
    // Steady state: the rounding floor 64ε·max(|y|, 1) through K₃.
    let floor = 64.0 * f64::EPSILON * ymax.max(1.0) * eso.gains()[2];
    assert!(wmax(2900, 100) <= floor, "{} > {floor}", wmax(2900, 100));
    assert!(
        err[0].abs() > 0.5 * f.abs(),
        "the start error must be the full disturbance"
    );
}

#[test]
fn on_the_two_mass_plant_at_rest_the_eso_finds_t_l_but_not_the_shaft_deflection() {
    let p = TwoMassParams::harmonic_drive();
    let plant = TwoMassPlant::new(p, DT / 10.0).unwrap();
    let mut eso = Eso::for_plant(&p, 299.0, DT).unwrap();
    let t_l = 0.3;
    let mut x = TwoMassState::equilibrium(&p, 0.0, t_l);
    eso.reset(x.theta_m, 0.0, 0.0);
    for k in 0..3000 {
        for i in 0..10 {
            plant.step(&mut x, (10 * k + i) as f64 * DT / 10.0, t_l, |_| t_l);
        }
        eso.step(x.theta_m, t_l);
    }
    let floor = 64.0 * f64::EPSILON * eso.gains()[2] * p.total_inertia();
    assert!(
        (eso.load_torque() - t_l).abs() <= floor,
        "T_L {}",
        eso.load_torque()
    );
    // Rigid-body estimate of the load angle: off by the deflection T_L/K_s (structural).
    let off = eso.position() - x.theta_l;
    assert!((off - t_l / p.ks).abs() <= 1e-12, "offset {off}");
}

#[test]
fn construction_rejects_bad_parameters() {
    assert!(matches!(
        Eso::new(0.0, 300.0, DT),
        Err(ServoError::InvalidParameter { what: "eso b0", .. })
    ));
    assert!(matches!(
        Eso::new(1.0, -1.0, DT),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        Eso::new(1.0, 300.0, f64::NAN),
        Err(ServoError::InvalidParameter { .. })
    ));
    let bad = TwoMassParams {
        j2: 0.0,
        ..TwoMassParams::harmonic_drive()
    };
    assert!(matches!(
        Eso::for_plant(&bad, 300.0, DT),
        Err(ServoError::InvalidParameter { what: "j2", .. })
    ));
    assert!(Eso::bandwidth_for_pole(1.0, DT).is_err());
    assert!(Eso::bandwidth_for_pole(0.0, DT).is_err());
    let w = Eso::bandwidth_for_pole(0.55f64.sqrt(), DT).unwrap();
    assert!((Eso::new(1.0, w, DT).unwrap().pole() - 0.55f64.sqrt()).abs() <= 4.0 * f64::EPSILON);
}
