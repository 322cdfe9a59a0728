//! Closed-loop simulator tests: wiring (oracle), the lumped disturbance D, energy conservation,
//! divergence, RK4 vs Dormand–Prince, scenario parsing.

use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::dynamics::energy;
use bks_controller::nominal::NominalSpec;
use bks_controller::robot::presets::puma560;
use bks_controller::sim::IntegratorSpec;
use bks_controller::*;

/// Critically damped gains ω = 20 rad/s: K_p = ω², K_d = 2ω (6 joints).
const KP: [f64; 6] = [400.0; 6];
const KD: [f64; 6] = [40.0; 6];

struct ZeroTorque;
impl Controller for ZeroTorque {
    fn name(&self) -> &'static str {
        "zero"
    }
    fn control(&mut self, _: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        tau.iter_mut().for_each(|v| *v = 0.0);
        Ok(())
    }
}

struct Constant(f64);
impl Controller for Constant {
    fn name(&self) -> &'static str {
        "constant"
    }
    fn control(&mut self, _: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        tau.iter_mut().for_each(|v| *v = self.0);
        Ok(())
    }
}

/// Viscous friction only: a smooth plant. With Coulomb friction the oracle's ZOH torque cannot
/// follow sign changes of q̇ inside a control period (sticking at q̇ = 0), which is physics of
/// the sampled loop, not a wiring error; see `oracle_with_coulomb_friction_...`.
const SMOOTH: Friction = Friction {
    viscous: true,
    coulomb: false,
    smoothing: None,
};

fn scenario(duration: f64, case: u8) -> Scenario {
    Scenario {
        duration,
        disturbance: DisturbanceSpec::case(case),
        friction: SMOOTH,
        ..Scenario::default()
    }
}

fn max_err(rec: &Recording, from_t: f64) -> f64 {
    let (q, qd) = (rec.signal(Signal::Q), rec.signal(Signal::QDesired));
    let n = rec.dof();
    let mut m = 0.0f64;
    for k in 0..rec.len() {
        if rec.times()[k] >= from_t {
            for j in 0..n {
                m = m.max((q[k * n + j] - qd[k * n + j]).abs());
            }
        }
    }
    m
}

/// With the true D fed in, the closed loop is ë + K_d ė + K_p e = 0 up to the ZOH, so the
/// tracking error after the start-up transient is a pure discretisation effect: it must be
/// first order in dt_c (halving dt_c halves it, ratio in [1.6, 2.4] for a first-order term
/// with an O(dt²) remainder), and far below the PD controller's error.
#[test]
fn oracle_tracking_error_is_a_first_order_zoh_effect() {
    let run = |dt: f64| {
        let mut s = Scenario {
            control_dt: dt,
            plant_dt: dt / 2.0,
            ..scenario(8.0, 2)
        };
        s.initial_offset = Some(vec![0.0; 6]);
        let mut sim = s.build().unwrap();
        let mut c = OracleComputedTorque::new(sim.plant(), &KP, &KD).unwrap();
        sim.run(&mut c).unwrap();
        max_err(sim.recording(), 0.0)
    };
    let (e1, e2) = (run(1e-3), run(5e-4));
    let mut s = scenario(8.0, 2);
    s.initial_offset = Some(vec![0.0; 6]);
    let mut sim = s.build().unwrap();
    let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
    sim.run(&mut pd).unwrap();
    let e_pd = max_err(sim.recording(), 0.0);
    println!(
        "oracle max |e|: dt=1ms {e1:.3e}, dt=0.5ms {e2:.3e}, ratio {:.3}; PD {e_pd:.3e}",
        e1 / e2
    );
    assert!((1.6..=2.4).contains(&(e1 / e2)), "ratio {}", e1 / e2);
    assert!(e1 < 1e-2 * e_pd);
}

/// With Coulomb friction the oracle still beats PD, but its error is no longer a pure ZOH
/// effect: a sign change of q̇ inside a control period is compensated one period late
/// (measured: oracle 7e-3 rad vs PD 2.3e-2 rad over 3 s). Documented limitation.
#[test]
fn oracle_with_coulomb_friction_still_beats_pd() {
    let mut s = Scenario {
        friction: Friction::ON,
        ..scenario(3.0, 0)
    };
    s.initial_offset = Some(vec![0.0; 6]);
    let mut sim = s.clone().build().unwrap();
    let mut c = OracleComputedTorque::new(sim.plant(), &KP, &KD).unwrap();
    sim.run(&mut c).unwrap();
    let e_or = max_err(sim.recording(), 0.0);
    let mut sim = s.build().unwrap();
    let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
    sim.run(&mut pd).unwrap();
    let e_pd = max_err(sim.recording(), 0.0);
    println!("Coulomb on: oracle {e_or:.3e}, PD {e_pd:.3e}");
    assert!(e_or < e_pd);
}

/// The oracle's start-up transient converges to the closed form of ë + 2ωė + ω²e = 0,
/// e(t) = e0(1 + ωt)e^{−ωt} (e0 = 0.05 rad, ω = 20 rad/s), at first order in dt_c (the ZOH):
/// halving dt_c halves max |e − e_linear| (ratio in [1.6, 2.4]), and at 1 ms the deviation is
/// below 1 % of e0.
#[test]
fn oracle_start_up_converges_to_the_linear_error_dynamics() {
    let run = |dt: f64| {
        let s = Scenario {
            control_dt: dt,
            plant_dt: dt / 2.0,
            ..scenario(1.0, 0)
        };
        let mut sim = s.build().unwrap();
        let mut c = OracleComputedTorque::new(sim.plant(), &KP, &KD).unwrap();
        sim.run(&mut c).unwrap();
        let rec = sim.recording();
        let w = 20.0;
        let mut worst = 0.0f64;
        for k in 0..rec.len() {
            let t = rec.times()[k];
            let want = 0.05 * (1.0 + w * t) * (-w * t).exp();
            let e = rec.at(Signal::Q, k)[0] - rec.at(Signal::QDesired, k)[0];
            worst = worst.max((e - want).abs());
        }
        worst
    };
    let (a, b) = (run(1e-3), run(5e-4));
    println!(
        "max |e − e_linear|: dt=1ms {a:.3e}, 0.5ms {b:.3e}, ratio {:.3}",
        a / b
    );
    assert!((1.6..=2.4).contains(&(a / b)));
    assert!(a < 0.01 * 0.05);
}

/// Recorded D (from τ → u → D) equals the independent path u → τ(u) → D(u) of
/// `lumped_disturbance_for_u`, and D_τ = M0·D.
#[test]
fn recorded_disturbance_matches_independent_computation() {
    let s = scenario(7.0, 2);
    let mut sim = s.build().unwrap();
    let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
    sim.run(&mut pd).unwrap();
    let plant = sim.plant().clone();
    let rec = sim.recording();
    let mut ws = PlantWorkspace::new(&plant);
    let mut worst = 0.0f64;
    for k in (0..rec.len()).step_by(97) {
        let t = rec.times()[k];
        let (q, qd, u, d) = (
            rec.at(Signal::Q, k),
            rec.at(Signal::Qd, k),
            rec.at(Signal::U, k),
            rec.at(Signal::D, k),
        );
        let mut d2 = [0.0; 6];
        plant
            .lumped_disturbance_for_u(&mut ws, q, qd, u, t, &mut d2)
            .unwrap();
        let mut d3 = [0.0; 6];
        plant
            .lumped_disturbance(&mut ws, q, qd, rec.at(Signal::Tau, k), t, &mut d3)
            .unwrap();
        for j in 0..6 {
            let s = d[j].abs().max(u[j].abs()).max(1.0);
            worst = worst
                .max((d2[j] - d[j]).abs() / s)
                .max((d3[j] - d[j]).abs() / s);
        }
    }
    // two solves with cond(M0) ≲ 1e3: 1e3 · 64ε relative
    assert!(worst < 1e3 * 64.0 * f64::EPSILON, "{worst:e}");
    // inside the case-2 plateau [6.1, 7.9] s the recorded τ_d is the case's amplitude exactly
    // (h = 1, no vibration noise): joint 2 sees −50 N·m. The run ends at 7 s, so sample at
    // 6.9 s (before issue 15 this looked for t ≥ 7 s, found none, and passed vacuously).
    let k = rec
        .times()
        .iter()
        .position(|t| *t >= 6.9 - 1e-9)
        .expect("a sample inside the plateau");
    assert_eq!(rec.at(Signal::TauD, k)[..3], [30.0, -50.0, 16.0]);
    // and before the window it is zero
    assert_eq!(rec.at(Signal::TauD, 5990)[..3], [0.0, 0.0, 0.0]);
}

/// Exact nominal model (spread 0), no friction, no τ_d ⇒ D ≡ 0 to rounding.
#[test]
fn disturbance_vanishes_for_an_exact_frictionless_model() {
    let s = Scenario {
        duration: 0.5,
        friction: Friction::OFF,
        nominal: NominalSpec {
            seed: 1,
            spread: 0.0,
            armature: false,
        },
        ..Scenario::default()
    };
    let mut sim = s.build().unwrap();
    let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
    sim.run(&mut pd).unwrap();
    let rec = sim.recording();
    let m = rec
        .signal(Signal::D)
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    let u = rec
        .signal(Signal::U)
        .iter()
        .fold(1.0f64, |a, b| a.max(b.abs()));
    assert!(m <= 1e3 * 64.0 * f64::EPSILON * u, "max |D| = {m:e}");
}

/// Frictionless, torque-free PUMA 560 under RK4 at 0.5 ms for 10 s: the mechanical energy
/// T + V drifts by ≤ 1e-6 relative to the energy exchanged, max_t T(t) (issue 4).
#[test]
fn energy_is_conserved_for_the_free_frictionless_arm() {
    let s = Scenario {
        duration: 10.0,
        friction: Friction::OFF,
        initial_offset: Some(vec![0.0; 6]),
        record_every: 10,
        ..Scenario::default()
    };
    let mut sim = s.build().unwrap();
    sim.run(&mut ZeroTorque).unwrap();
    let model = sim.plant().truth().clone();
    let mut data = Data::new(&model);
    let rec = sim.recording();
    let mut e0 = None;
    let (mut drift, mut tmax) = (0.0f64, 0.0f64);
    for k in 0..rec.len() {
        let (t, v) = energy(
            &model,
            &mut data,
            rec.at(Signal::Q, k),
            rec.at(Signal::Qd, k),
        )
        .unwrap();
        let e = t + v;
        let e0 = *e0.get_or_insert(e);
        drift = drift.max((e - e0).abs());
        tmax = tmax.max(t);
    }
    println!(
        "energy drift {drift:.3e} J over max kinetic {tmax:.3e} J: relative {:.3e}",
        drift / tmax
    );
    assert!(tmax > 1.0, "the arm must actually move");
    assert!(drift / tmax <= 1e-6);
}

#[test]
fn runaway_and_non_finite_torques_stop_the_run_with_typed_errors() {
    let mut sim = scenario(1.0, 0).build().unwrap();
    match sim.run(&mut Constant(1e6)) {
        Err(Error::Diverged { t, joint }) => {
            assert!(t > 0.0 && t < 1.0 && joint < 6, "t {t} joint {joint}");
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    let mut sim = scenario(1.0, 0).build().unwrap();
    assert_eq!(
        sim.run(&mut Constant(f64::NAN)),
        Err(Error::NonFinite {
            what: "controller torque",
            index: 0
        })
    );
}

/// RK4 (0.5 ms) and Dormand–Prince (rtol 1e-10) agree on a 1-s PD run with case-1 disturbance
/// and no friction (smooth right-hand side). Tolerance: RK4's own error estimated by
/// Richardson extrapolation, |q_h − q_{h/2}|·16/15, times 2, plus DP's 1e-8 scale.
#[test]
fn rk4_and_dormand_prince_agree() {
    let run = |integrator: IntegratorSpec, plant_dt: f64| {
        let s = Scenario {
            duration: 1.0,
            friction: Friction::OFF,
            disturbance: DisturbanceSpec {
                window: Some([0.2, 0.8]),
                ..DisturbanceSpec::case(1)
            },
            integrator,
            plant_dt,
            ..Scenario::default()
        };
        let mut sim = s.build().unwrap();
        let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
        sim.run(&mut pd).unwrap();
        let (q, qd) = sim.state();
        let mut x = q.to_vec();
        x.extend_from_slice(qd);
        x
    };
    let a = run(IntegratorSpec::Rk4, 5e-4);
    let b = run(IntegratorSpec::Rk4, 2.5e-4);
    let c = run(
        IntegratorSpec::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        5e-4,
    );
    for i in 0..12 {
        let rich = (a[i] - b[i]).abs() * 16.0 / 15.0;
        let tol = 2.0 * rich + 1e-8 * a[i].abs().max(1.0);
        assert!(
            (a[i] - c[i]).abs() <= tol,
            "{i}: rk4 {} dp {} (tol {tol:e})",
            a[i],
            c[i]
        );
    }
}

#[test]
fn scenario_toml_parses_and_rejects_unknown_keys() {
    let text = r#"
        robot = "puma560"
        duration = 2.0
        integrator = { kind = "dormand_prince", rtol = 1e-8 }
        friction = { viscous = true, coulomb = false }
        record_every = 5
        [nominal]
        seed = 3
        [reference]
        kind = "quintic"
        start = [0, 0, 0, 0, 0, 0]
        end = [1, 1, 1, 0, 0, 0]
        t0 = 0.0
        t1 = 1.5
        [disturbance]
        case = 3
        phases = [[0, 0, 0], [1, 1, 1], [2, 2, 2]]
        [noise]
        vibration = true
        measurement = true
    "#;
    let s = Scenario::from_toml_str(text).unwrap();
    assert_eq!(s.record_every, 5);
    let mut sim = s.build().unwrap();
    let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &KP, &KD).unwrap();
    for _ in 0..50 {
        sim.step(&mut pd).unwrap();
    }
    assert_eq!(sim.recording().len(), 10);
    let mut csv = Vec::new();
    sim.recording().write_csv(&mut csv).unwrap();
    let text_csv = String::from_utf8(csv).unwrap();
    assert_eq!(text_csv.lines().count(), 11);
    assert!(text_csv.starts_with("t,q_0,"));
    assert!(Scenario::from_toml_str("duration = 1.0\nbogus = 2").is_err());
    assert!(Scenario::from_toml_str("[reference]\nkind = \"reference_run\"\nwhat = 1").is_err());
    let bad = Scenario {
        plant_dt: 3e-4,
        ..Scenario::default()
    };
    assert!(matches!(bad.build(), Err(Error::InvalidParameter { .. })));
    let _ = puma560();
}

#[test]
fn smoothed_coulomb_is_continuous_and_matches_sign_away_from_zero() {
    // tanh(q̇/v_s) → sign(q̇): at |q̇| = 10 v_s the two laws differ by |G|Tc(1 − tanh 10) < 1e-8 N·m;
    // at q̇ = 0 the smoothed law is 0 and at q̇ = ±v_s/1000 within 1e-3 of 0 relative (continuity),
    // whereas the sign law jumps to Tc±. Bad v_s values are rejected naming the key.
    use bks_controller::dynamics::friction;
    use bks_controller::robot::presets::puma560;
    let vs = 0.01;
    let sign = puma560();
    let smooth = sign.with_friction(Friction {
        smoothing: Some(vs),
        ..Friction::ON
    });
    let n = sign.dof();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    for v in [-1.0, -10.0 * vs, 10.0 * vs, 0.5] {
        friction(&sign, &vec![v; n], &mut a).unwrap();
        friction(&smooth, &vec![v; n], &mut b).unwrap();
        for j in 0..n {
            assert!(
                (a[j] - b[j]).abs() < 1e-8 * a[j].abs().max(1.0),
                "v {v} j {j}"
            );
        }
    }
    for v in [vs / 1000.0, -vs / 1000.0] {
        friction(&sign, &vec![v; n], &mut a).unwrap();
        friction(&smooth, &vec![v; n], &mut b).unwrap();
        for j in 0..n {
            // viscous part identical; Coulomb part scaled by tanh(1e-3) ≈ 1e-3
            let visc_only = {
                let m = sign.with_friction(Friction {
                    coulomb: false,
                    ..Friction::ON
                });
                let mut c = vec![0.0; n];
                friction(&m, &vec![v; n], &mut c).unwrap();
                c[j]
            };
            let (cs, cb) = (a[j] - visc_only, b[j] - visc_only);
            assert!(
                (cb - cs * (1e-3f64).tanh()).abs() < 1e-12,
                "v {v} j {j}: {cb} vs {cs}"
            );
        }
    }
    for bad in [0.0, -1.0, f64::NAN] {
        let sc = Scenario {
            friction: Friction {
                smoothing: Some(bad),
                ..Friction::ON
            },
            ..Scenario::default()
        };
        let e = sc.build().unwrap_err().to_string();
        assert!(e.contains("friction.smoothing"), "{e}");
    }
    // TOML key.
    let sc =
        Scenario::from_toml_str("friction = { viscous = true, coulomb = true, smoothing = 0.02 }")
            .unwrap();
    assert_eq!(sc.friction.smoothing, Some(0.02));
}

#[test]
fn nominal_armature_option_perturbs_g2jm_and_keeps_the_link_factors() {
    use bks_controller::nominal::nominal_model;
    use bks_controller::robot::presets::puma560;
    let t = puma560();
    let plain = nominal_model(&t, &NominalSpec::default()).unwrap();
    let arm = nominal_model(
        &t,
        &NominalSpec {
            armature: true,
            ..NominalSpec::default()
        },
    )
    .unwrap();
    for ((lt, lp), la) in t.links().iter().zip(plain.links()).zip(arm.links()) {
        assert_eq!(lp.mass, la.mass);
        assert_eq!(lp.inertia, la.inertia);
        assert_eq!(lp.jm, lt.jm);
        let f = la.jm / lt.jm;
        assert!((0.8..=1.2).contains(&f) && f != 1.0, "{f}");
    }
}
