//! The error observer (27) closed with the law (26) on the double integrator ë = u (D = D̂):
//! as printed, with the Table 2 gains, the loop is unstable (the Routh array of
//! s⁴ + L_d s³ + L_p s² + (K_d L_p + K_p L_d)s + K_p L_p has the negative entry
//! L_d L_p − K_d L_p − K_p L_d < 0); with the known input it is the product of the two stable
//! quadratics s² + K_d s + K_p and s² + L_d s + L_p.

use bks_controller::observer::{ErrorObserver, ObserverGains, ObserverInput};

fn run(input: ObserverInput, seconds: f64) -> (f64, f64) {
    let (kp, kd, t) = (14.0, 10.0, 1e-3);
    let gains = ObserverGains::table2(1).unwrap();
    assert!((gains.lp(0) - 10.0 / 3.0).abs() < 1e-15 && (gains.ld(0) - 17.0 / 3.0).abs() < 1e-15);
    let mut obs = ErrorObserver::new(&gains, t, input).unwrap();
    let (mut e, mut ed) = (0.05, 0.0);
    obs.reset(&[e], &[0.0]);
    let mut a = [0.0];
    let mut peak: f64 = 0.0;
    for k in 0..(seconds / t) as usize {
        if k > 0 {
            obs.step(&[e], &a);
        }
        let u = -kd * obs.rho(0) - kp * obs.e_hat(0);
        a[0] = u;
        // exact ZOH step of ë = u
        e += t * ed + 0.5 * t * t * u;
        ed += t * u;
        peak = peak.max(e.abs());
    }
    (e.abs(), peak)
}

#[test]
fn printed_observer_is_unstable_and_known_input_is_stable_with_table2_gains() {
    let (lp, ld, kp, kd) = (10.0 / 3.0, 17.0 / 3.0, 14.0, 10.0);
    assert!(ld * lp - kd * lp - kp * ld < 0.0); // the Routh entry
    let (end_printed, _) = run(ObserverInput::AsPrinted, 20.0);
    let (end_known, peak_known) = run(ObserverInput::KnownInput, 20.0);
    println!("|e(20 s)|: as printed {end_printed:.3e}, known input {end_known:.3e} (peak {peak_known:.3e})");
    // Known input: the loop's slowest pole is the observer's −l_d = −2/3 s⁻¹ (excited at O(T) by
    // the sampling even though the observer starts exact), so |e(20 s)| ≤ 0.05·e^{−40/3} ≈ 8e-8.
    assert!(end_known < 0.05 * (-20.0f64 * 2.0 / 3.0).exp());
    assert!(peak_known <= 0.05 + 1e-12);
    // As printed: an unstable pair, so the error has grown well beyond the initial 0.05 rad.
    assert!(end_printed > 1.0, "{end_printed}");
}

#[test]
fn observer_gains_are_validated() {
    assert!(ObserverGains::new(&[1.0], &[0.0]).is_err());
    assert!(ObserverGains::new(&[f64::NAN], &[1.0]).is_err());
    assert!(ObserverGains::new(&[1.0, 2.0], &[1.0]).is_err());
    let g = ObserverGains::table2(2).unwrap();
    assert!(ErrorObserver::new(&g, 0.0, ObserverInput::KnownInput).is_err());
}
