//! SPEC §4 golden values for the PUMA 560 (Robotics Toolbox tests) at qn.

use bks_controller::dynamics::{gravity, rnea};
use bks_controller::robot::presets::{puma560, PUMA560_QN};
use bks_controller::Data;

/// Issue 4 asks for agreement to 1e-4 (absolute, N·m).
const GOLDEN_TOL: f64 = 1e-4;

/// Tolerance for a golden value printed with `decimals` digits after the point: the printed
/// number is the true one rounded, so it can be off by half a unit in the last place (plus 1e-12
/// for our own floating-point error); never looser than [`GOLDEN_TOL`]. Printed zeros: 1e-4.
fn tol(decimals: i32) -> f64 {
    (0.5 * 10f64.powi(-decimals) + 1e-12).min(GOLDEN_TOL)
}

fn check(what: &str, got: &[f64], golden: &[(f64, i32)]) {
    for (i, (g, (v, dec))) in got.iter().zip(golden).enumerate() {
        let t = if *dec == 0 { GOLDEN_TOL } else { tol(*dec) };
        let diff = (g - v).abs();
        println!("{what}[{i}]: computed {g:.7}, golden {v}, |diff| = {diff:.2e}, tol {t:.1e}");
        assert!(
            diff <= t,
            "{what}[{i}]: computed {g}, golden {v}, diff {diff:e} > {t:e}"
        );
    }
}

#[test]
fn puma560_gravity_at_qn_matches_toolbox() {
    let m = puma560();
    let mut d = Data::new(&m);
    let mut g = [0.0; 6];
    gravity(&m, &mut d, &PUMA560_QN, &mut g).unwrap();
    check(
        "gravity",
        &g,
        &[
            (0.0, 0),
            (31.6399, 4),
            (6.0351, 4),
            (0.0, 0),
            (0.0283, 4),
            (0.0, 0),
        ],
    );
}

#[test]
fn puma560_rne_qn_unit_velocity_unit_acceleration_matches_toolbox() {
    let m = puma560();
    let mut d = Data::new(&m);
    let mut tau = [0.0; 6];
    rnea(&m, &mut d, &PUMA560_QN, &[1.0; 6], &[1.0; 6], &mut tau).unwrap();
    check(
        "rne",
        &tau,
        &[
            (32.4952, 4),
            (60.867, 3),
            (17.7436, 4),
            (1.45452, 5),
            (1.29911, 5),
            (0.713781, 6),
        ],
    );
}
