//! The runtime observer (SPEC §3, last bullet): the residual third state converges to the true
//! disturbance for any known input; replacing it with the model acceleration puts a pole at z = 1
//! and the estimate drifts.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::{AbgObserver, Gains};
use nalgebra::Matrix3;

/// Exact zero-order-hold plant θ̈ = u(k−1) + D over one step.
fn plant_step(theta: &mut f64, omega: &mut f64, u: f64, d: f64, t: f64) {
    let a = u + d;
    *theta += t * *omega + 0.5 * t * t * a;
    *omega += t * a;
}

fn known_input(k: usize) -> f64 {
    let t = k as f64 * 1e-3;
    3.0 * (7.0 * t).sin() + 0.5 * (31.0 * t).cos()
}

#[test]
fn residual_state_converges_to_the_disturbance_for_any_known_input() {
    let t = 1e-3;
    let g = Gains::from_s(0.55, t).unwrap();
    let mut obs = AbgObserver::new(g);
    obs.reset(0.0, 0.0, 0.0);
    let (mut theta, mut omega, d) = (0.1, -0.2, 4.0);
    let mut u_prev = 0.0;
    let mut max_theta = 0.0f64;
    for k in 0..3000 {
        plant_step(&mut theta, &mut omega, u_prev, d, t);
        obs.step(theta, u_prev);
        u_prev = known_input(k);
        max_theta = max_theta.max(theta.abs());
    }
    // Error modes decay like |√s|^k = 0.742^3000 (gone); what is left is rounding: the
    // position's ε·|θ| fed through K₃ = 2γ/T² into d̂, and through K₂ into ω̂.
    let k = g.gain();
    let noise = 64.0 * f64::EPSILON * max_theta.max(1.0);
    assert!(
        (obs.position() - theta).abs() <= noise,
        "{} vs {theta}",
        obs.position()
    );
    assert!(
        (obs.velocity() - omega).abs() <= noise * k[1],
        "{} vs {omega}",
        obs.velocity()
    );
    assert!(
        (obs.residual_acceleration() - d).abs() <= noise * k[2],
        "d̂ = {} vs D = {d}",
        obs.residual_acceleration()
    );
}

/// SPEC §3 last bullet: if the model acceleration *replaces* the third state — prediction
/// θ̃ = θ̂ + Tω̂ + T²u/2, ω̃ = ω̂ + Tu, ã = â, with â never entering the prediction — the
/// transition matrix is F′ = [[1, T, 0], [0, 1, 0], [0, 0, 1]] and (I − KH)F′ has the eigenvalue
/// z = 1 exactly (its third column is e₃, since He₃ = 0). With a disturbance D the α-β part then
/// runs with the steady innovation r = DT²/β (the α-β filter's lag for a constant acceleration)
/// and â grows by K₃·r = 2γD/β every step without bound.
#[test]
fn known_input_observer_with_model_acceleration_replacing_the_third_state_has_a_pole_at_one() {
    let t = 1e-3;
    let g = Gains::from_s(0.55, t).unwrap();
    let k = g.gain();
    let f_bad = Matrix3::new(1.0, t, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    let i_kh = Matrix3::identity() - Matrix3::new(k[0], 0.0, 0.0, k[1], 0.0, 0.0, k[2], 0.0, 0.0);
    let a_bad = i_kh * f_bad;
    let eig = a_bad.complex_eigenvalues();
    let at_one = eig
        .iter()
        .map(|z| (z - 1.0).norm())
        .fold(f64::INFINITY, f64::min);
    // Eigenvalue error of a 3×3 real Schur: ~ c·ε·‖A‖ with ‖A‖ ≤ |K₃| + 2 here.
    assert!(
        at_one <= 64.0 * f64::EPSILON * (k[2] + 2.0),
        "closest eigenvalue to 1: {at_one}"
    );
    assert!((Matrix3::identity() - a_bad).determinant().abs() <= 64.0 * f64::EPSILON * k[2]);

    // Simulate both designs against the same plant with a constant disturbance.
    let d = 2.0;
    let (mut theta, mut omega) = (0.0, 0.0);
    let (mut th_b, mut om_b, mut a_b) = (0.0f64, 0.0f64, 0.0f64);
    let mut good = AbgObserver::new(g);
    let mut history = Vec::new();
    for step in 0..4000 {
        let u = known_input(step);
        plant_step(&mut theta, &mut omega, u, d, t);
        good.step(theta, u);
        // The rejected design.
        let tp = th_b + t * om_b + 0.5 * t * t * u;
        let op = om_b + t * u;
        let r = theta - tp;
        th_b = tp + k[0] * r;
        om_b = op + k[1] * r;
        a_b += k[2] * r;
        if step == 1999 || step == 3999 {
            history.push(a_b);
        }
    }
    let per_step = 2.0 * g.gamma() * d / g.beta();
    let drift = history[1] - history[0];
    // After 2000 steps the α-β part's transient (|pole| ≤ √(1−α) < 1) is gone to rounding; the
    // drift matches 2000·2γD/β to the rounding of summing 2000 increments.
    assert!(
        (drift - 2000.0 * per_step).abs() <= 1e-9 * 2000.0 * per_step,
        "drift {drift} vs {}",
        2000.0 * per_step
    );
    assert!(drift.abs() > 100.0 * d);
    assert!((good.residual_acceleration() - d).abs() <= 1e-6 * d);
}
