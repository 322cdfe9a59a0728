//! The loop is wired right: with the true D fed in (`oracle`), the tracking error of a run that
//! starts on the reference is only the sampled-data error — one period of zero-order hold of τ
//! and of D̂ — so it is first order in the control period T: halving T halves it. Friction off
//! (the Coulomb discontinuity would make D non-smooth), nominal model ±20 %, case 2 pulse.

use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::sim::Signal;
use bks_controller::{build_controller, Friction, Scenario};

fn max_error(name: &str, dt: f64) -> f64 {
    let mut sc = Scenario {
        duration: 2.0,
        control_dt: dt,
        plant_dt: dt / 2.0,
        friction: Friction::OFF,
        ..Scenario::default()
    };
    sc.initial_offset = Some(vec![0.0; 6]);
    sc.disturbance = DisturbanceSpec {
        window: Some([0.5, 1.5]),
        ..DisturbanceSpec::case(2)
    };
    let mut sim = sc.build().unwrap();
    let mut c = build_controller(name, sim.plant().nominal(), dt).unwrap();
    sim.run(&mut c).unwrap();
    let rec = sim.recording();
    (0..6)
        .flat_map(|j| {
            rec.joint(Signal::Q, j)
                .zip(rec.joint(Signal::QDesired, j))
                .map(|(a, b)| (a - b).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn oracle_error_is_first_order_in_the_control_period() {
    let e1 = max_error("oracle", 1e-3);
    let e2 = max_error("oracle", 5e-4);
    let e4 = max_error("oracle", 2.5e-4);
    let pd = max_error("pd", 1e-3);
    println!("oracle max|e|: T=1ms {e1:.3e}, 0.5ms {e2:.3e}, 0.25ms {e4:.3e}; pd {pd:.3e}");
    // First order: ratio 2(1 + O(ωT)), ω ≲ π/0.1 s (the raised-cosine edges), ωT ≤ 0.03.
    for (r, t) in [(e1 / e2, 1e-3), (e2 / e4, 5e-4)] {
        let tol = 2.0 * (std::f64::consts::PI / 0.1) * t;
        assert!((r - 2.0).abs() < 2.0 * tol, "ratio {r}");
    }
    // and it is far below the error without an estimate
    assert!(e1 < 1e-2 * pd);
}
