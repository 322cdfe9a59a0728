//! The two-mass observer chain (44)–(48) (SPEC §3 last bullet): convergence for a constant load
//! torque at the rate of the pole s, the equivalence with the residual reading, the divergence of
//! the literal double-counting reading, and the s trade-off (speed vs noise).

use bks_controller::servo::{
    EncoderNoise, ObserverChain, ServoError, TwoMassParams, TwoMassPlant, TwoMassState,
};
use bks_observer_tuning::{AbgObserver, Gains};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 10;
/// Load torque of the constant-disturbance tests, N·m (motor-referred; 30 N·m at the output).
const T_LOAD: f64 = 0.3;

fn frictionless() -> TwoMassParams {
    TwoMassParams {
        b1: 0.0,
        b2: 0.0,
        ..TwoMassParams::harmonic_drive()
    }
}

/// Errors of the chain on a plant held at the equilibrium under T_e = T_L = `T_LOAD`, the chain
/// started at rest at the first reading (so T̂_s, T̂_L start wrong by T_L, θ̂_l by T_L/K_s).
struct Errors {
    load_torque: Vec<f64>,
    shaft_torque: Vec<f64>,
    load_position: Vec<f64>,
    load_velocity: Vec<f64>,
    motor_velocity: Vec<f64>,
    max_theta: f64,
}

fn run_equilibrium(p: TwoMassParams, s: f64, steps: usize) -> Errors {
    let plant = TwoMassPlant::new(p, DT / SUBSTEPS as f64).unwrap();
    let mut chain = ObserverChain::new(&p, s, DT).unwrap();
    let mut x = TwoMassState::equilibrium(&p, 0.2, T_LOAD);
    chain.reset(x.theta_m);
    let mut e = Errors {
        load_torque: vec![],
        shaft_torque: vec![],
        load_position: vec![],
        load_velocity: vec![],
        motor_velocity: vec![],
        max_theta: 0.0,
    };
    for k in 0..steps {
        for i in 0..SUBSTEPS {
            plant.step(&mut x, (k * SUBSTEPS + i) as f64 * DT, T_LOAD, |_| T_LOAD);
        }
        chain.step(x.theta_m, T_LOAD);
        let c = chain.estimate();
        e.load_torque.push(c.load_torque - T_LOAD);
        e.shaft_torque.push(c.shaft_torque - p.shaft_torque(&x));
        e.load_position.push(c.load_position - x.theta_l);
        e.load_velocity.push(c.load_velocity - x.omega_l);
        e.motor_velocity.push(c.motor_velocity - x.omega_m);
        e.max_theta = e.max_theta.max(x.theta_m.abs()).max(x.theta_l.abs());
    }
    e
}

/// Rounding floor of the torque estimates: a position rounding of 64ε·max(|θ|, 1) enters the
/// residual through K₃ = 2γ/T² and the torques through J; the load side sees the motor side's
/// T̂_s rounding amplified by J₂K₃/K_s through Δθ = T̂_s/K_s (48).
fn torque_floor(p: &TwoMassParams, g: &Gains, max_theta: f64) -> f64 {
    let k3 = g.gain()[2];
    64.0 * f64::EPSILON * max_theta.max(1.0) * k3 * (p.j1 + p.j2) * (1.0 + p.j2 * k3 / p.ks)
}

/// max |e_j| over j ∈ [k, k + w).
fn window_max(e: &[f64], k: usize, w: usize) -> f64 {
    e[k..k + w].iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn chain_converges_for_constant_load_torque_at_the_rate_of_s() {
    let p = frictionless();
    let s = 0.55;
    let chain = ObserverChain::new(&p, s, DT).unwrap();
    let rho = chain.dominant_pole_modulus();
    // The α-β-γ pair modulus √s dominates the shaft pole φ = e^{−T K_s/c_s} = 0.144.
    assert!((rho - s.sqrt()).abs() <= 4.0 * f64::EPSILON, "rho = {rho}");
    let e = run_equilibrium(p, s, 2000);
    // Envelope C·k^m·ρ^k, m ≤ 2 (cascade of the motor and load sides, same poles). A window of
    // W = 20 samples covers one period 2π/0.518 = 12.1 of the complex pair, so
    // E(k) = max over [k, k+W) lies between C k^m ρ^{k+W} and C (k+W)^m ρ^k, and
    // ln(E(k2)/E(k1))/(k2−k1) ∈ [ln ρ (1 + W/Δk), ln ρ + (2 ln((k2+W)/k1) − W ln ρ)/Δk].
    let (k1, k2, w) = (30usize, 80usize, 20usize);
    let dk = (k2 - k1) as f64;
    let lo = rho.ln() * (1.0 + w as f64 / dk);
    let hi = rho.ln() + (2.0 * (((k2 + w) as f64) / k1 as f64).ln() - w as f64 * rho.ln()) / dk;
    for (name, series) in [
        ("T_L", &e.load_torque),
        ("T_s", &e.shaft_torque),
        ("theta_l", &e.load_position),
    ] {
        let slope = (window_max(series, k2, w) / window_max(series, k1, w)).ln() / dk;
        eprintln!(
            "{name}: slope {slope} in [{lo}, {hi}], ln rho = {}",
            rho.ln()
        );
        assert!(
            lo <= slope && slope <= hi,
            "{name}: decay slope {slope} not in [{lo}, {hi}] (ln rho = {})",
            rho.ln()
        );
    }
    // And to the rounding floor at the end.
    let floor = torque_floor(&p, chain.gains(), e.max_theta);
    let last = e.load_torque.len() - 100;
    assert!(
        window_max(&e.load_torque, last, 100) <= floor,
        "T_L error {} > {floor}",
        window_max(&e.load_torque, last, 100)
    );
    let pos_floor = floor / (p.j2 * chain.gains().gain()[2]);
    assert!(
        window_max(&e.load_position, last, 100) <= pos_floor,
        "theta_l"
    );
    assert!(
        window_max(&e.load_velocity, last, 100) <= pos_floor * chain.gains().gain()[1],
        "omega_l"
    );
}

#[test]
fn chain_converges_with_viscous_friction() {
    // Default joint, b₁, b₂ > 0: the ω̂ feedback moves the poles by O(bT/J) ≤ 5e-3, still inside.
    let p = TwoMassParams::harmonic_drive();
    let chain = ObserverChain::new(&p, 0.55, DT).unwrap();
    let e = run_equilibrium(p, 0.55, 3000);
    let floor = torque_floor(&p, chain.gains(), e.max_theta);
    let last = e.load_torque.len() - 100;
    assert!(window_max(&e.load_torque, last, 100) <= floor);
    assert!(window_max(&e.shaft_torque, last, 100) <= floor);
    let pos_floor = floor / (p.j2 * chain.gains().gain()[2]);
    assert!(window_max(&e.load_position, last, 100) <= pos_floor);
    assert!(window_max(&e.motor_velocity, last, 100) <= pos_floor * chain.gains().gain()[1]);
    // At the start the estimate is wrong by the full load torque (the test is not vacuous).
    assert!((e.load_torque[0]).abs() > 0.5 * T_LOAD);
}

/// The literal reading: T̂_s(k−1) in the known input **and** the residual kept as the third state
/// (no re-basing), T̂_s(k) = T̂_s(k−1) − J₁ d̂_m(k). Returns |T̂_s − T_s| after `steps` (∞ if
/// non-finite).
fn literal_motor_side(p: TwoMassParams, s: f64, steps: usize) -> f64 {
    let plant = TwoMassPlant::new(p, DT / SUBSTEPS as f64).unwrap();
    let mut obs = AbgObserver::new(Gains::from_s(s, DT).unwrap());
    let mut x = TwoMassState::equilibrium(&p, 0.2, T_LOAD);
    obs.reset(x.theta_m, 0.0, 0.0);
    let mut ts = 0.0;
    for k in 0..steps {
        for i in 0..SUBSTEPS {
            plant.step(&mut x, (k * SUBSTEPS + i) as f64 * DT, T_LOAD, |_| T_LOAD);
        }
        let u = (T_LOAD - ts - p.b1 * obs.velocity()) / p.j1;
        obs.step(x.theta_m, u);
        ts -= p.j1 * obs.residual_acceleration();
    }
    let err = (ts - p.shaft_torque(&x)).abs();
    if err.is_finite() {
        err
    } else {
        f64::INFINITY
    }
}

#[test]
fn literal_double_counting_reading_diverges_at_the_design_point() {
    // The extra integrator destabilises the motor side for s above ≈ 0.3235 (b₁ = 0); at
    // s = 0.55 the error must have grown far beyond its initial value T_L after 2000 steps,
    // while below the threshold (s = 0.2) the same code converges to the rounding floor.
    let p = frictionless();
    let diverged = literal_motor_side(p, 0.55, 2000);
    assert!(
        diverged > 1e6 * T_LOAD,
        "literal reading did not diverge: {diverged}"
    );
    let converged = literal_motor_side(p, 0.2, 2000);
    let g = Gains::from_s(0.2, DT).unwrap();
    assert!(
        converged <= torque_floor(&p, &g, 1.0),
        "s = 0.2: {converged}"
    );
}

#[test]
fn chain_equals_the_residual_reading() {
    // Re-based chain ≡ α-β-γ with known input (T_e − b₁ω̂_m)/J₁ whose residual is −T_s/J₁.
    let p = TwoMassParams::harmonic_drive();
    let plant = TwoMassPlant::new(p, DT / SUBSTEPS as f64).unwrap();
    let mut chain = ObserverChain::new(&p, 0.55, DT).unwrap();
    let g = *chain.gains();
    let mut obs = AbgObserver::new(g);
    let mut x = TwoMassState::default();
    chain.reset(0.0);
    obs.reset(0.0, 0.0, 0.0);
    let (mut te, mut te_max, mut ts_max, mut th_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut worst = 0.0f64;
    for k in 0..3000 {
        for i in 0..SUBSTEPS {
            let t = (k * SUBSTEPS + i) as f64 * DT / SUBSTEPS as f64;
            plant.step(&mut x, t, te, |t| 0.1 * (3.0 * t).sin());
        }
        let u = (te - p.b1 * obs.velocity()) / p.j1;
        obs.step(x.theta_m, u);
        chain.step(x.theta_m, te);
        let ts_b = -p.j1 * obs.residual_acceleration();
        let c = chain.estimate();
        worst = worst.max((c.shaft_torque - ts_b).abs());
        ts_max = ts_max.max(c.shaft_torque.abs());
        th_max = th_max.max(x.theta_m.abs());
        te = 0.2 * (2.0 * k as f64 * DT).sin() + 0.05 * (40.0 * k as f64 * DT).cos();
        te_max = te_max.max(te.abs());
    }
    // Per-step rounding of the torques (ε·(|T_e| + |T̂_s|)) and of the position through J₁K₃,
    // summed by a stable loop with pole modulus ρ: factor 1/(1 − ρ).
    let rho = chain.dominant_pole_modulus();
    let tol = 64.0 * f64::EPSILON * (te_max + ts_max + p.j1 * g.gain()[2] * th_max.max(1.0))
        / (1.0 - rho);
    assert!(
        worst <= tol,
        "chain vs residual reading differ by {worst} > {tol}"
    );
    assert!(ts_max > 1e-3, "the run must excite the shaft torque");
}

/// Settling sample: the first k after which |T̂_L − T_L| ≤ 1e-6·T_L for the rest of the run.
fn settling_sample(s: f64) -> usize {
    let e = run_equilibrium(frictionless(), s, 2000);
    let tol = 1e-6 * T_LOAD;
    e.load_torque
        .iter()
        .rposition(|v| v.abs() > tol)
        .map_or(0, |i| i + 1)
}

#[test]
fn smaller_s_converges_faster() {
    // Theory: envelope ρ(s)^k with ρ = √s, so the settling time grows like ln(1e-6)/ln √s:
    // ≈ 23, 46, 124 samples for s = 0.3, 0.55, 0.8 (plus the k^m factor).
    let k: Vec<usize> = [0.3, 0.55, 0.8]
        .iter()
        .map(|&s| settling_sample(s))
        .collect();
    assert!(
        k[0] < k[1] && k[1] < k[2],
        "settling samples {k:?} not increasing in s"
    );
    for (&s, &ki) in [0.3f64, 0.55, 0.8].iter().zip(&k) {
        let theory = (1e-6f64).ln() / s.sqrt().ln();
        eprintln!("s = {s}: settles in {ki} samples (envelope theory {theory:.0})");
    }
}

/// RMS of the chain's load-side estimates on a plant at rest with encoder noise only.
fn noise_rms(s: f64) -> (f64, f64) {
    let p = TwoMassParams::harmonic_drive();
    let mut chain = ObserverChain::new(&p, s, DT).unwrap();
    let mut noise = EncoderNoise::new(1e-4, 7).unwrap();
    chain.reset(noise.sample());
    let (mut sq_t, mut sq_w, mut n) = (0.0, 0.0, 0.0);
    for k in 0..20_000 {
        chain.step(noise.sample(), 0.0);
        if k >= 2000 {
            let c = chain.estimate();
            sq_t += c.load_torque * c.load_torque;
            sq_w += c.load_velocity * c.load_velocity;
            n += 1.0;
        }
    }
    ((sq_t / n).sqrt(), (sq_w / n).sqrt())
}

#[test]
fn larger_s_rejects_encoder_noise_better() {
    // Truth is zero, so the RMS estimate is the noise error; the gains K₂ = 2(1−s)²/T and
    // K₃ = 2(1−s)³/((1+s)T²) shrink with s, and so must the noise in ω̂_l and T̂_L.
    let r: Vec<(f64, f64)> = [0.3, 0.55, 0.8].iter().map(|&s| noise_rms(s)).collect();
    eprintln!("encoder noise 1e-4 rad -> (RMS T_L, RMS omega_l) for s = 0.3, 0.55, 0.8: {r:?}");
    assert!(
        r[0].0 > r[1].0 && r[1].0 > r[2].0,
        "T_L noise not decreasing in s: {r:?}"
    );
    assert!(
        r[0].1 > r[1].1 && r[1].1 > r[2].1,
        "omega_l noise not decreasing in s: {r:?}"
    );
}

#[test]
fn construction_rejects_bad_parameters() {
    let good = TwoMassParams::harmonic_drive();
    for (p, what) in [
        (TwoMassParams { j1: 0.0, ..good }, "j1"),
        (TwoMassParams { j2: -1.0, ..good }, "j2"),
        (
            TwoMassParams {
                ks: f64::NAN,
                ..good
            },
            "ks",
        ),
        (TwoMassParams { b1: -1e-3, ..good }, "b1"),
        (
            TwoMassParams {
                cs: f64::INFINITY,
                ..good
            },
            "cs",
        ),
    ] {
        match ObserverChain::new(&p, 0.55, DT) {
            Err(ServoError::InvalidParameter { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: expected InvalidParameter, got {other:?}"),
        }
        assert!(TwoMassPlant::new(p, 1e-4).is_err());
    }
    assert!(matches!(
        ObserverChain::new(&good, 1.0, DT),
        Err(ServoError::Gains(_))
    ));
    assert!(matches!(
        ObserverChain::new(&good, 0.55, 0.0),
        Err(ServoError::Gains(_))
    ));
    assert!(matches!(
        TwoMassPlant::new(good, -1.0),
        Err(ServoError::InvalidParameter { .. })
    ));
    // c_s = 0 is allowed: the static shaft, φ = 0.
    let c = ObserverChain::new(&TwoMassParams { cs: 0.0, ..good }, 0.55, DT).unwrap();
    assert_eq!(c.shaft_pole(), 0.0);
}

#[test]
fn params_deserialize_with_defaults_and_reject_unknown_fields() {
    let p: TwoMassParams = toml::from_str("j1 = 3e-4\nks = 5.0").unwrap();
    assert_eq!(p.j1, 3e-4);
    assert_eq!(p.ks, 5.0);
    assert_eq!(p.j2, TwoMassParams::harmonic_drive().j2);
    assert!(toml::from_str::<TwoMassParams>("j3 = 1.0").is_err());
    // Resonance of the documented default: 30.3 Hz.
    let f = TwoMassParams::harmonic_drive().resonance() / (2.0 * std::f64::consts::PI);
    assert!((f - 30.27).abs() < 0.01, "resonance {f} Hz");
}
