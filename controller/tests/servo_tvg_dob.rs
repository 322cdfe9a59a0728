//! The [14] stand-in (time-varying-gain disturbance observer on the rigid model).

use bks_controller::servo::{
    ServoError, TvgDob, TvgDobConfig, TwoMassParams, TwoMassPlant, TwoMassState,
};

#[test]
fn constant_load_torque_decays_with_the_scheduled_gain() {
    // Plant at rest at the equilibrium T_e = T_L: y is constant, so ω̂ ≡ 0 and the "measured"
    // torque is T_e = T_L exactly; the error is then T_L·exp(−T Σ_j L(t_j)) (module docs).
    let (p, dt, t_l) = (TwoMassParams::harmonic_drive(), 1e-3, 0.3);
    let cfg = TvgDobConfig::default();
    let plant = TwoMassPlant::new(p, dt / 10.0).unwrap();
    let mut dob = TvgDob::new(&p, cfg, dt).unwrap();
    let mut x = TwoMassState::equilibrium(&p, 0.0, t_l);
    dob.reset(x.theta_m);
    let mut sum_l = 0.0;
    for k in 1..=1500 {
        for i in 0..10 {
            plant.step(&mut x, ((k - 1) * 10 + i) as f64 * dt / 10.0, t_l, |_| t_l);
        }
        dob.step(x.theta_m, t_l);
        let t = k as f64 * dt;
        sum_l += cfg.l0 + (cfg.l_inf - cfg.l0) * (1.0 - (-t / cfg.tau).exp());
        let want = t_l * (-dt * sum_l).exp();
        let err = t_l - dob.load_torque();
        // Products of k factors (1 − e^{−LT}) each rounded: relative 8ε·k.
        let tol = 8.0 * f64::EPSILON * k as f64 * t_l;
        assert!((err - want).abs() <= tol, "k = {k}: error {err} vs {want}");
    }
    assert!(dob.load_torque() > 0.99 * t_l);
}

#[test]
fn bad_settings_are_rejected() {
    let p = TwoMassParams::harmonic_drive();
    let c = TvgDobConfig::default();
    assert!(matches!(
        TvgDob::new(&p, TvgDobConfig { l0: 0.0, ..c }, 1e-3),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        TvgDob::new(&p, TvgDobConfig { tau: -1.0, ..c }, 1e-3),
        Err(ServoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        TvgDob::new(&p, TvgDobConfig { s: 0.0, ..c }, 1e-3),
        Err(ServoError::Gains(_))
    ));
}
