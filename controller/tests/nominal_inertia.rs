//! The per-joint effective inertia uncertainty of the PUMA 560 nominal model (issue 13 item 5,
//! documented in `bks_controller::nominal`): the range of the diagonal M_jj(qn) (link inertia
//! plus armature G²J_m, as `dynamics::mass_matrix` returns it) over the ±20 % spread of link mass
//! and inertia factors at qn, with the armature exact (the default) and with the armature also
//! scaled (`[nominal] armature = true`).
//!
//! How the documented numbers were obtained, honestly: this test computed them once (the
//! `println!` below, `cargo test -p bks-controller --test nominal_inertia -- --nocapture`); the
//! doc table copies them rounded to 0.0001 %, and the test pins them to that rounding. What the
//! test checks independently of that copy: every diagonal entry is monotone in every factor
//! (all 4096 corners of the 12 link factors lie inside the all-low / all-high range), so the
//! all-low and all-high models are the extremes of the spread.

use bks_controller::dynamics::mass_matrix;
use bks_controller::robot::presets::{puma560, PUMA560_QN};
use bks_controller::{Data, Model};

const SPREAD: f64 = 0.2;
const N: usize = 6;

fn diag(m: &Model) -> [f64; N] {
    let mut data = Data::new(m);
    let mut out = [0.0; N * N];
    mass_matrix(m, &mut data, &PUMA560_QN, &mut out).unwrap();
    std::array::from_fn(|j| out[j * N + j])
}

/// (min, max) of M_jj over the spread, relative to the true M_jj: (min/true − 1, max/true − 1).
fn rel_range(armature: bool) -> [(f64, f64); N] {
    let truth = puma560();
    let d0 = diag(&truth);
    let at = |f: f64| {
        let m = truth.with_scaled_inertials(&[f; N], &[f; N]).unwrap();
        if armature {
            m.with_scaled_armature(&[f; N]).unwrap()
        } else {
            m
        }
    };
    let (lo, hi) = (diag(&at(1.0 - SPREAD)), diag(&at(1.0 + SPREAD)));
    std::array::from_fn(|j| (lo[j] / d0[j] - 1.0, hi[j] / d0[j] - 1.0))
}

/// The documented table (controller/src/nominal.rs), percent, rounded to 0.0001 %: per joint the
/// half-width of the relative range with the armature exact. The range is symmetric (M_jj is
/// affine in the factors), so one number per joint.
const DOC_EXACT_ARMATURE_PCT: [f64; N] = [15.7150, 9.4656, 7.6979, 0.1809, 0.0750, 0.0041];

#[test]
fn effective_inertia_range_matches_the_documented_table() {
    let truth = puma560();
    let d0 = diag(&truth);
    let exact = rel_range(false);
    let scaled = rel_range(true);
    for j in 0..N {
        println!(
            "joint {}: M_jj(qn) = {:.6} kg m^2; armature exact: [{:+.4} %, {:+.4} %]; armature scaled: [{:+.4} %, {:+.4} %]",
            j + 1,
            d0[j],
            100.0 * exact[j].0,
            100.0 * exact[j].1,
            100.0 * scaled[j].0,
            100.0 * scaled[j].1
        );
    }
    // Monotonicity: every corner of the 12 link factors lies inside [all-low, all-high].
    let (lo, hi) = (
        diag(&truth.with_scaled_inertials(&[0.8; N], &[0.8; N]).unwrap()),
        diag(&truth.with_scaled_inertials(&[1.2; N], &[1.2; N]).unwrap()),
    );
    for bits in 0u32..(1 << (2 * N)) {
        let f = |k: usize| if bits >> k & 1 == 1 { 1.2 } else { 0.8 };
        let mf: [f64; N] = std::array::from_fn(|i| f(2 * i));
        let inf: [f64; N] = std::array::from_fn(|i| f(2 * i + 1));
        let d = diag(&truth.with_scaled_inertials(&mf, &inf).unwrap());
        for j in 0..N {
            let slack = 1e-12 * d0[j];
            assert!(
                d[j] >= lo[j] - slack && d[j] <= hi[j] + slack,
                "corner {bits:#x}, joint {j}"
            );
        }
    }
    for j in 0..N {
        // Affine in the factors: the range is symmetric about the true value.
        assert!((exact[j].0 + exact[j].1).abs() < 1e-12, "joint {j}");
        assert!((scaled[j].0 + scaled[j].1).abs() < 1e-12, "joint {j}");
        // Armature scaled too: every term scales, so exactly ±spread.
        assert!((scaled[j].1 - SPREAD).abs() < 1e-12, "joint {j}");
        // Armature exact: the documented half-width, to its rounding (0.00005 %).
        let pct = 100.0 * exact[j].1;
        assert!(
            (pct - DOC_EXACT_ARMATURE_PCT[j]).abs() <= 0.00005 + 1e-9,
            "joint {}: computed ±{pct:.4} %, documented ±{} %",
            j + 1,
            DOC_EXACT_ARMATURE_PCT[j]
        );
    }
}
