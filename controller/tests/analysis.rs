//! The closed-loop linear analysis (`bks_controller::analysis`, faer) against closed forms,
//! against nalgebra, against its own full-state solve, and against the simulator.

use bks_controller::analysis::{dc_gain_closed_form, LinearLoop};
use bks_controller::control::{paper_config_with, ControlSettings, LoopKind, PaperConfig};
use bks_controller::{build_controller_with, Controller, Scenario, Signal};
use faer::c64;

fn cfg(name: &str, loop_kind: LoopKind, f: impl FnOnce(&mut ControlSettings)) -> PaperConfig {
    let mut s = ControlSettings::default();
    s.controller.loop_kind = loop_kind;
    f(&mut s);
    paper_config_with(name, 1, &s).unwrap()
}

const NAMES: [&str; 9] = [
    "pd",
    "raw",
    "bks-smooth",
    "bks-adaptive",
    "oracle",
    "bks-predict",
    "bks-composite",
    "boxcar",
    "lsq-predict",
];

#[test]
fn direct_loop_dc_gain_is_one_over_kp_and_paper_loop_matches_spec() {
    // The DC gain of a ZOH discretisation equals the continuous one, and the α-β-γ position and
    // velocity estimates are exact at DC, so the discrete model must reproduce the SPEC §4
    // closed forms to rounding: a solve of (I − A) of condition ≲ 1e6 (printed) → 1e-9 relative.
    for (kp, kd, lp, ld) in [
        (14.0, 10.0, 10.0 / 3.0, 17.0 / 3.0),
        (400.0, 40.0, 50.0, 15.0),
        (2.0, 3.0, 1.0, 2.5),
    ] {
        for lk in [LoopKind::Direct, LoopKind::Paper] {
            for name in ["raw", "bks-predict", "pd"] {
                let c = cfg(name, lk, |s| {
                    s.controller.kp = Some(kp);
                    s.controller.kd = Some(kd);
                    s.controller.lp = Some(lp);
                    s.controller.ld = Some(ld);
                });
                let ll = LinearLoop::new(&c, 1e-3, 0).unwrap();
                let a = ll.analyse(&c).unwrap();
                let exact = dc_gain_closed_form(lk, kp, kd, lp, ld);
                let rel = (a.dc_gain_estimate_error_to_error - exact).abs() / exact;
                println!(
                    "{lk:?} {name} kp {kp}: {} vs {exact} (rel {rel:.1e})",
                    a.dc_gain_estimate_error_to_error
                );
                assert!(rel < 1e-9, "{lk:?} {name}: {rel}");
            }
        }
    }
    // Table 2: 1.586 s² (paper) and 1/14 s² (direct), SPEC §4.
    let p = dc_gain_closed_form(LoopKind::Paper, 14.0, 10.0, 10.0 / 3.0, 17.0 / 3.0);
    assert!((p - 1.586).abs() < 1e-3, "{p}");
}

#[test]
fn faer_eigenvalues_agree_with_nalgebra_on_the_same_matrices() {
    // Both solvers are backward stable: each computes the exact eigenvalues of A + E with
    // ‖E‖ ≲ c·dim·ε‖A‖. For a simple eigenvalue λ the first-order perturbation bound is
    // |Δλ| ≤ κ(λ)‖E‖, κ(λ) = ‖x‖‖y‖/|yᴴx| (x, y right and left eigenvectors), so two solvers agree
    // to 2κ(λ)·c·dim·ε‖A‖ (c = 10). κ is computed here from the SVD of A − λI (its smallest singular
    // vectors are y and x), independently of both solvers. The window's delay line is a nilpotent
    // block whose eigenvalues at 0 are defective (κ = ∞; every solver scatters them on a circle of
    // radius ≈ (ε‖A‖)^{1/m}), so the comparison covers the poles with |z| > 0.75 (the dominant
    // ones); all poles: every faer eigenvalue has backward error σ_min(A − λI) ≤ 1e-10‖A‖ and the
    // spectral radii agree.
    for lk in [LoopKind::Paper, LoopKind::Direct] {
        for name in NAMES {
            let c = cfg(name, lk, |_| {});
            let ll = LinearLoop::new(&c, 1e-3, 0).unwrap();
            let n = ll.dim();
            let a = nalgebra::DMatrix::from_row_slice(n, n, ll.a());
            let na = a.clone().complex_eigenvalues();
            let fa = ll.poles().unwrap();
            assert_eq!(fa.len(), n);
            let anorm = a.norm();
            let mut worst_ratio: f64 = 0.0;
            let mut worst_bw: f64 = 0.0;
            let mut worst_d: f64 = 0.0;
            let mut radius_tol: f64 = 0.0;
            for p in &fa {
                let l = nalgebra::Complex::new(p[0], p[1]);
                let m = a.map(|v| nalgebra::Complex::new(v, 0.0))
                    - nalgebra::DMatrix::<nalgebra::Complex<f64>>::identity(n, n) * l;
                let svd = m.svd(true, true);
                let (k, smin) = svd.singular_values.iter().enumerate().fold(
                    (0, f64::INFINITY),
                    |acc, (i, &v)| if v < acc.1 { (i, v) } else { acc },
                );
                worst_bw = worst_bw.max(smin / anorm);
                if l.norm() <= 0.75 {
                    continue;
                }
                let u = svd.u.as_ref().unwrap().column(k).into_owned();
                let vt = svd.v_t.as_ref().unwrap().row(k).into_owned();
                // right vector x = conj(row k of Vᴴ)ᵀ, left vector y = column k of U.
                let yx: nalgebra::Complex<f64> = (0..n).map(|i| u[i].conj() * vt[i].conj()).sum();
                let kappa = 1.0 / yx.norm();
                let tol = 2.0 * kappa * 10.0 * n as f64 * f64::EPSILON * anorm;
                let d = na
                    .iter()
                    .map(|z| (z - l).norm())
                    .fold(f64::INFINITY, f64::min);
                worst_ratio = worst_ratio.max(d / tol);
                worst_d = worst_d.max(d);
                if (l.norm() - fa[0][0].hypot(fa[0][1])).abs() < 1e-12 {
                    radius_tol = radius_tol.max(tol);
                }
            }
            let rad_n = na.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let rad_f = fa[0][0].hypot(fa[0][1]);
            println!("{name} {lk:?} dim {n}: radius {rad_f:.12}, max |Δ| (|z|>0.75) {worst_d:.1e} = {worst_ratio:.1e} of its κ bound, max backward error {worst_bw:.1e}");
            assert!(worst_ratio <= 1.0, "{name} {lk:?}: {worst_ratio}");
            assert!(
                (rad_n - rad_f).abs() <= radius_tol,
                "{name} {lk:?}: {rad_n} vs {rad_f}"
            );
            assert!(worst_bw < 1e-10, "{name} {lk:?}: {worst_bw}");
        }
    }
}

#[test]
fn reduced_frequency_response_equals_the_full_state_solve() {
    // Eliminating the delay line is exact algebra; the two complex solves differ by rounding
    // only, amplified by the conditioning of zI − A (bound 1e-9 relative).
    for lk in [LoopKind::Paper, LoopKind::Direct] {
        for name in NAMES {
            let c = cfg(name, lk, |_| {});
            let ll = LinearLoop::new(&c, 1e-3, 0).unwrap();
            for f in [0.05, 1.0, 7.0, 60.0, 400.0] {
                let w: f64 = 2.0 * std::f64::consts::PI * f * 1e-3;
                let z = c64::new(w.cos(), w.sin());
                for out in [ll.c_error(), ll.c_dhat().to_vec()] {
                    let (a, b) = (ll.response(&out, z), ll.response_full(&out, z));
                    let rel = (a - b).norm() / b.norm().max(1e-300);
                    if b.norm() > 0.0 {
                        assert!(rel < 1e-9, "{name} {lk:?} f {f}: {a} vs {b}");
                    } else {
                        assert_eq!(a.norm(), 0.0);
                    }
                }
            }
        }
    }
}

#[test]
fn group_delay_of_d_to_dhat_is_the_residual_lag_plus_the_estimator_lag() {
    // D → D̂ does not depend on the loop for the raw-driven estimators (the α-β-γ error dynamics
    // do not see u): raw lags by ℓ_res, a FIR by ℓ_res + its own first-moment lag, and the
    // predictors by ℓ_res − ℓ_res = 0.
    use bks_controller::estimator::residual_lag_samples;
    let l = residual_lag_samples(0.55).unwrap();
    for lk in [LoopKind::Paper, LoopKind::Direct] {
        let g = |name: &str| {
            let c = cfg(name, lk, |_| {});
            let ll = LinearLoop::new(&c, 1e-3, 0).unwrap();
            ll.analyse(&c).unwrap().group_delay_samples
        };
        println!(
            "{lk:?}: raw {:?} predict {:?} lsq {:?} boxcar {:?} smooth {:?} adaptive {:?} composite {:?} (ℓ_res {l})",
            g("raw"), g("bks-predict"), g("lsq-predict"), g("boxcar"), g("bks-smooth"), g("bks-adaptive"), g("bks-composite")
        );
        // referred to the continuous D (module docs of `analysis`): raw ℓ_res, predictors 0.
        assert!((g("raw").unwrap() - l).abs() < 1e-9, "{lk:?}");
        assert!(g("bks-predict").unwrap().abs() < 1e-8, "{lk:?}");
        assert!(g("lsq-predict").unwrap().abs() < 1e-8, "{lk:?}");
        assert!(
            (g("boxcar").unwrap() - (l + 41.0 / 2.0)).abs() < 1e-8,
            "{lk:?}"
        );
        assert_eq!(g("pd"), None);
    }
}

/// A 1-DOF arm about a vertical axis (no gravity torque, constant inertia), exact nominal model,
/// no friction: the simulator's plant is exactly q̈ = u + D.
const ONE_DOF: &str = r#"
robot = "x"
duration = 9.0
initial_offset = [0.0]
friction = { viscous = false, coulomb = false }
[robot_model]
name = "rot1"
friction = { viscous = false, coulomb = false }
[[robot_model.link]]
d = 0.0
a = 0.5
alpha = 0.0
mass = 2.0
com = [-0.25, 0.0, 0.0]
inertia = [0.01, 0.01, 0.01]
[nominal]
spread = 0.0
[reference]
kind = "sinusoid"
offset = [0.2]
amplitude = [0.0]
frequency = [0.0]
[disturbance]
case = 3
amplitude = [0.3]
window = [0.5, 9.5]
[estimator]
restart = "never"
"#;

/// Least-squares amplitudes of sin/cos at each f (plus a constant) over samples (t, y).
fn amplitudes(t: &[f64], y: &[f64], freqs: &[f64]) -> Vec<f64> {
    let p = 1 + 2 * freqs.len();
    let mut ata = nalgebra::DMatrix::<f64>::zeros(p, p);
    let mut aty = nalgebra::DVector::<f64>::zeros(p);
    for (&ti, &yi) in t.iter().zip(y) {
        let mut row = vec![1.0];
        for f in freqs {
            let w = 2.0 * std::f64::consts::PI * f * ti;
            row.push(w.sin());
            row.push(w.cos());
        }
        for i in 0..p {
            aty[i] += row[i] * yi;
            for j in 0..p {
                ata[(i, j)] += row[i] * row[j];
            }
        }
    }
    let x = ata.lu().solve(&aty).unwrap();
    (0..freqs.len())
        .map(|k| x[1 + 2 * k].hypot(x[2 + 2 * k]))
        .collect()
}

#[test]
fn linear_analysis_agrees_with_the_simulator_at_three_frequencies() {
    // Case 3 puts sinusoids at 3, 7 and 13 Hz on the joint; over the flat part of its window
    // the simulated e and D are fitted at those frequencies and |E|/|D| is compared with
    // |E/D|(f) of the linear model: within 5 % (the model holds D constant over each period —
    // an amplitude factor sinc(πfT) ≥ 0.9997 — and the fit window is 6 s of steady state).
    let base: Scenario = Scenario::from_toml_str(ONE_DOF).unwrap();
    let freqs = [3.0, 7.0, 13.0];
    for (name, lk) in [
        ("raw", LoopKind::Paper),
        ("raw", LoopKind::Direct),
        ("bks-predict", LoopKind::Direct),
        ("boxcar", LoopKind::Paper),
    ] {
        let mut sc = base.clone();
        sc.controller.loop_kind = lk;
        let mut sim = sc.build().unwrap();
        let mut ctl = build_controller_with(
            name,
            sim.plant().nominal(),
            sc.control_dt,
            &sc.control_settings(),
        )
        .unwrap();
        sim.run(&mut ctl).unwrap();
        assert_eq!(ctl.name(), name);
        let rec = sim.into_recording();
        let t = rec.times();
        let (k0, k1) = (
            t.iter().position(|&x| x >= 2.5).unwrap(),
            t.iter().position(|&x| x >= 8.5).unwrap(),
        );
        let e: Vec<f64> = rec
            .joint(Signal::Q, 0)
            .zip(rec.joint(Signal::QDesired, 0))
            .map(|(a, b)| a - b)
            .collect();
        let d: Vec<f64> = rec.joint(Signal::D, 0).collect();
        let (ae, ad) = (
            amplitudes(&t[k0..k1], &e[k0..k1], &freqs),
            amplitudes(&t[k0..k1], &d[k0..k1], &freqs),
        );
        let c = paper_config_with(name, 1, &sc.control_settings()).unwrap();
        let ll = LinearLoop::new(&c, sc.control_dt, 0).unwrap();
        for (i, f) in freqs.iter().enumerate() {
            let w: f64 = 2.0 * std::f64::consts::PI * f * sc.control_dt;
            let h = ll
                .response(&ll.c_error(), c64::new(w.cos(), w.sin()))
                .norm();
            let sim_ratio = ae[i] / ad[i];
            println!("{name} {lk:?} {f} Hz: simulated |E|/|D| = {sim_ratio:.6e}, linear |E/D| = {h:.6e} (ratio {:.4})", sim_ratio / h);
            assert!((sim_ratio / h - 1.0).abs() < 0.05, "{name} {lk:?} {f} Hz");
        }
    }
}
