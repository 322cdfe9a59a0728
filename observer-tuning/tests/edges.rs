//! The edges of issue 16 (observer tuning, items 3–6), against independent 60-digit mpmath
//! references (`tests/ref/s_lambda_gains.txt`, made by `tests/ref/make_refs.py`; nothing in it
//! comes from this crate). The checks use only the crate's long-standing API, so each test was
//! run against the code before the fix: see the failures recorded in each doc comment. (The
//! tolerance of `frequency_response_near_z_1` reads the new w-coefficients for its condition
//! number; its run against the old code used a fixed 64ε.)
#![allow(clippy::needless_range_loop)]

mod common;

use bks_observer_tuning::{s_from_tracking_index, verify_poles, Gains, TransferFunction, C64};
use common::{ref_rows, rel_err, RefRow};

/// SPEC §3's range of λ.
const SPEC_RANGE: (f64, f64) = (1e-12, 1e12);
/// Item 5: α, β, γ to 1e-15 relative (the bounds derived in `Gains::from_tracking_index`:
/// α ≤ 2ε, β ≤ 2.5ε, γ ≤ 1.5ε ≈ 5.6e-16, under it).
const GAIN_REL_TOL: f64 = 1e-15;
/// Item 3: |G_θ(1) − 1| over the whole range.
const DC_TOL: f64 = 1e-14;
/// s (and u) to 2ε relative, the solver's bound (SPEC asks 1e-14 on its range); a subnormal s
/// (λ ≥ 9e307) is allowed one subnormal ulp.
const S_REL_TOL: f64 = 2.0 * f64::EPSILON;

/// The documented conservative edge (`MIN_TRACKING_INDEX`): from λ* = 1.7105694144590053e-49,
/// where 1 − s = 2^-54 exactly and s starts to round to 1 − 2^-53, up to the constant
/// 1.7105694144590234e-49, λ is refused although its s would round below 1 (relative width
/// ≈ 1e-14; the margin keeps the verdict independent of the last bit of u).
const REFUSED_SLIVER: (f64, f64) = (1.710_569_414_459_005_3e-49, 1.710_569_414_459_023_4e-49);

fn in_spec(r: &RefRow) -> bool {
    r.lambda >= SPEC_RANGE.0 && r.lambda <= SPEC_RANGE.1
}

/// Item 5. Before the fix (γ from u = 1 − s after rounding s): worst γ error 8.7e-13-class at
/// λ ≈ 1e-12 — FAILED (see the report of issue 16).
#[test]
fn gains_from_lambda_to_1e_15_over_the_spec_range() {
    let mut worst = [(0.0f64, 0.0f64); 3];
    for r in ref_rows().iter().filter(|r| in_spec(r)) {
        let g = Gains::from_tracking_index(r.lambda, 1e-3).unwrap();
        for (j, (got, want)) in [
            (g.alpha(), r.alpha),
            (g.beta(), r.beta),
            (g.gamma(), r.gamma),
        ]
        .into_iter()
        .enumerate()
        {
            let e = rel_err(got, want);
            if e > worst[j].0 {
                worst[j] = (e, r.lambda);
            }
        }
    }
    eprintln!(
        "worst relative error (error, λ): α {:?}  β {:?}  γ {:?}",
        worst[0], worst[1], worst[2]
    );
    for (j, name) in ["alpha", "beta", "gamma"].iter().enumerate() {
        assert!(
            worst[j].0 <= GAIN_REL_TOL,
            "{name}: relative error {:e} at λ = {:e}",
            worst[j].0,
            worst[j].1
        );
    }
}

/// Item 6 (and SPEC's s): over every reference λ from 5e-324 to f64::MAX, s(λ) is right to 2ε
/// or, exactly where the f64 nearest to s is 1.0, an error — never a wrong number. Before the
/// fix: λ = 1e-48 returned 0.99999999107 (whose λ is 7e-25) — FAILED.
#[test]
fn s_is_right_or_an_error_over_the_whole_f64_range() {
    let mut worst = (0.0f64, 0.0f64);
    for r in ref_rows() {
        match s_from_tracking_index(r.lambda) {
            Ok(s) => {
                assert!(
                    !r.s_rounds_to_one,
                    "λ = {:e}: s = {s} but s rounds to 1",
                    r.lambda
                );
                assert!(s > 0.0 && s < 1.0, "λ = {:e}: s = {s}", r.lambda);
                let abs = ((s - r.s.0) - r.s.1).abs();
                let ok = abs <= S_REL_TOL * r.s.0 || abs <= 5e-324;
                assert!(
                    ok,
                    "λ = {:e}: s = {s:e} vs {:e} (rel {:e})",
                    r.lambda,
                    r.s.0,
                    rel_err(s, r.s)
                );
                if r.s.0 >= f64::MIN_POSITIVE {
                    let e = rel_err(s, r.s);
                    if e > worst.0 {
                        worst = (e, r.lambda);
                    }
                }
            }
            Err(e) => assert!(
                r.s_rounds_to_one || (r.lambda >= REFUSED_SLIVER.0 && r.lambda < REFUSED_SLIVER.1),
                "λ = {:e}: error {e} although s = {} < 1",
                r.lambda,
                r.s.0
            ),
        }
    }
    eprintln!("s: worst relative error {:e} at λ = {:e}", worst.0, worst.1);
}

/// Item 3: G_θ(1) = 1 and the DC gains of the other outputs (SPEC §3) on the whole range where
/// gains exist. Before the fix (ΣN/ΣD of z-coefficients): |G_θ(1) − 1| = 2e-4 at λ = 1e-12 —
/// FAILED.
#[test]
fn dc_gains_are_exact_on_the_whole_range() {
    let mut worst = (0.0f64, 0.0f64);
    for r in ref_rows().iter().filter(|r| !r.s_rounds_to_one) {
        let Ok(g) = Gains::from_tracking_index(r.lambda, 1e-3) else {
            continue;
        };
        let dt = g.dt();
        for (name, dc, scale) in [
            (
                "position",
                TransferFunction::position(&g).dc_gain() - 1.0,
                1.0,
            ),
            (
                "predicted position",
                TransferFunction::predicted_position(&g).dc_gain() - 1.0,
                1.0,
            ),
            ("velocity", TransferFunction::velocity(&g).dc_gain(), dt),
            (
                "acceleration",
                TransferFunction::acceleration(&g).dc_gain(),
                dt * dt,
            ),
            (
                "predicted velocity",
                TransferFunction::predicted_velocity(&g).dc_gain(),
                dt,
            ),
            (
                "predicted acceleration",
                TransferFunction::predicted_acceleration(&g).dc_gain(),
                dt * dt,
            ),
            (
                "tracking error",
                TransferFunction::tracking_error(&g).dc_gain(),
                1.0,
            ),
        ] {
            let e = (dc * scale).abs();
            if name == "position" && e > worst.0 {
                worst = (e, r.lambda);
            }
            assert!(
                e <= DC_TOL,
                "{name}: |G(1) − G_exact(1)| = {e:e} at λ = {:e}",
                r.lambda
            );
        }
    }
    eprintln!("|G_θ(1) − 1|: worst {:e} at λ = {:e}", worst.0, worst.1);
}

/// Item 4: `verify_poles` reports Jury-stable for every λ whose s < 1 (s ∈ (0, 1) ⇔ stable,
/// SPEC §3), including the 121 λ in [1.26e-12, 2e-12] and everything below 1e-13.
/// Before the fix (Jury on the expanded cubic): `stable: false` at λ ≤ 1e-13 — FAILED.
#[test]
fn jury_verdict_is_stable_wherever_s_is_in_the_open_interval() {
    let mut checked = 0;
    for r in ref_rows().iter().filter(|r| !r.s_rounds_to_one) {
        let Ok(g) = Gains::from_tracking_index(r.lambda, 1e-3) else {
            continue;
        };
        assert!(
            verify_poles(&g).jury_stable,
            "λ = {:e}, s = {}",
            r.lambda,
            g.s()
        );
        checked += 1;
    }
    assert!(checked > 600, "{checked}");
}

/// Item 3 off z = 1: θ̂/θ (55) on the unit circle close to z = 1 (θ = ωT down to 1e-9), where
/// the z-coefficients cancel just as at z = 1, against 60-digit values from the z-form of SPEC
/// §3 with the exact gains (`tests/ref/freq_response.txt`). Error budget: the gains carry
/// ≤ 2.5ε and w = e^{jθ} − 1 ~2ε, each perturbing N(w) and D(w) by at most that times
/// κ_p = Σ|c_k||w|^k/|p(w)|, and complex Horner adds ≤ ~8ε·κ_p per polynomial; so
/// |ΔG|/|G| ≤ 16ε·(1 + κ_N + κ_D). (κ is ~1 near z = 1 and large only where a polynomial nearly
/// vanishes, e.g. D(w ≈ −2) for large λ, near the deadbeat limit.) Before the fix (Horner in z):
/// relative error 1.9e-4 at λ = 1e-12, θ = 1e-9 — FAILED.
#[test]
fn frequency_response_near_z_1() {
    let text = include_str!("ref/freq_response.txt");
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut n = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let (lambda, theta, want) = (v[0], v[1], C64::new(v[2], v[3]));
        let g = Gains::from_tracking_index(lambda, 1.0).unwrap();
        let tf = TransferFunction::position(&g);
        let got = tf.frequency_response(theta);
        let w = C64::new(-2.0 * (0.5 * theta).sin().powi(2), theta.sin());
        let kappa = |c: [f64; 4]| {
            let size =
                ((c[0] * w.norm() + c[1].abs()) * w.norm() + c[2].abs()) * w.norm() + c[3].abs();
            size / (((w * c[0] + c[1]) * w + c[2]) * w + c[3]).norm()
        };
        let tol = 16.0 * f64::EPSILON * (1.0 + kappa(tf.num_w()) + kappa(tf.den_w()));
        let e = (got - want).norm() / want.norm();
        if e / tol > worst.0 {
            worst = (e / tol, lambda, theta);
        }
        assert!(
            e <= tol,
            "λ = {lambda:e}, θ = {theta:e}: {got} vs {want} (rel {e:e}, tol {tol:e})"
        );
        n += 1;
    }
    assert_eq!(n, 54);
    eprintln!(
        "G_θ(e^jθ): worst error / tolerance {:e} at λ = {:e}, θ = {:e}",
        worst.0, worst.1, worst.2
    );
}
