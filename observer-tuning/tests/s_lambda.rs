//! s ↔ λ (SPEC §3 "s from λ"): accuracy against an exact big-integer oracle, monotonicity,
//! round trips, the paper's (53) and its loss of accuracy, typed errors.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

mod common;

use bks_observer_tuning::{
    one_minus_s_from_tracking_index, s_from_tracking_index, s_from_tracking_index_paper,
    tracking_index_from_s, Error, Gains, MIN_TRACKING_INDEX, PAPER_FORMULA_MAX_LAMBDA,
};
use common::{ref_rows, rel_err, relative_error_of_lambda, relative_error_of_s};
use proptest::prelude::*;

/// The requirement: ≤ 1e-14 relative error of s for λ ∈ [1e-12, 1e12].
const S_REL_TOL: f64 = 1e-14;

/// tracking_index_from_s does 5 correctly rounded operations (1−s exact by Sterbenz for s ≥ ½,
/// at most one more rounding otherwise): ≤ 6 half-ulps plus the product's growth → 8ε.
const LAMBDA_REL_TOL: f64 = 8.0 * f64::EPSILON;

/// s and u = 1 − s to 2ε relative (the solver's bound, `s_lambda::solve_su`).
const U_REL_TOL: f64 = 2.0 * f64::EPSILON;

fn log_grid(lo_exp: f64, hi_exp: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 10f64.powf(lo_exp + (hi_exp - lo_exp) * i as f64 / (n - 1) as f64))
        .collect()
}

#[test]
fn s_from_lambda_is_accurate_over_24_decades() {
    let mut worst = (0.0f64, 0.0f64);
    for lambda in log_grid(-12.0, 12.0, 241) {
        let s = s_from_tracking_index(lambda).unwrap();
        let err = relative_error_of_s(lambda, s);
        if err > worst.0 {
            worst = (err, lambda);
        }
        assert!(
            err <= S_REL_TOL,
            "λ = {lambda:e}: s = {s:e}, relative error {err:e}"
        );
    }
    eprintln!(
        "s_from_tracking_index: worst relative error {:e} at λ = {:e}",
        worst.0, worst.1
    );
}

#[test]
fn design_point_of_the_paper() {
    // SPEC §3: s = 0.55 ⇔ λ = 729/3410.
    let lambda = 729.0 / 3410.0;
    let l = tracking_index_from_s(0.55).unwrap();
    assert!(
        (l - lambda).abs() <= LAMBDA_REL_TOL * lambda,
        "{l} vs {lambda}"
    );
    let s = s_from_tracking_index(lambda).unwrap();
    // |dlnS/dlnλ| ≤ 1, so the rounding of 729/3410 (½ ulp) adds at most ½ ulp to s.
    assert!((s - 0.55).abs() <= S_REL_TOL * 0.55, "{s}");
    let p = s_from_tracking_index_paper(lambda).unwrap();
    assert!((p - 0.55).abs() <= 1e-12, "(53) gives {p}");
}

#[test]
fn tracking_index_from_s_is_accurate() {
    for i in 1..1000 {
        let s = i as f64 / 1000.0;
        let l = tracking_index_from_s(s).unwrap();
        let err = relative_error_of_lambda(s, l);
        assert!(err <= LAMBDA_REL_TOL, "s = {s}: relative error {err:e}");
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    for l in [0.0, -1.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match s_from_tracking_index(l) {
            Err(Error::TrackingIndex { value }) => {
                assert!(value.to_bits() == l.to_bits() || (value.is_nan() && l.is_nan()))
            }
            other => panic!("λ = {l}: {other:?}"),
        }
        assert!(matches!(
            s_from_tracking_index_paper(l),
            Err(Error::TrackingIndex { .. })
        ));
    }
    for s in [0.0, 1.0, -0.5, 1.5, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(tracking_index_from_s(s), Err(Error::S { .. })),
            "s = {s}"
        );
    }
    let too_big = PAPER_FORMULA_MAX_LAMBDA * (1.0 + 1e-12);
    assert!(matches!(
        s_from_tracking_index_paper(too_big),
        Err(Error::ReferenceFormulaRange { .. })
    ));
    // The message names the parameter, the value and the range.
    let msg = s_from_tracking_index(-2.0).unwrap_err().to_string();
    assert!(
        msg.contains("tracking_index") && msg.contains("-2") && msg.contains("> 0"),
        "{msg}"
    );
}

#[test]
fn paper_max_lambda_is_12_sqrt_3() {
    let m = 12.0 * 3.0_f64.sqrt();
    assert!((PAPER_FORMULA_MAX_LAMBDA - m).abs() <= 2.0 * f64::EPSILON * m);
}

/// (53) is Cardano's formula: in its range it agrees with the stable solver where it is
/// well-conditioned, and loses accuracy as λ → 0 (SPEC §3). The error bound derived in the docs of
/// `s_from_tracking_index_paper` is ~ c·ε/λ^{2/3}; check the measured error stays below it with
/// c = 64 and that it really degrades (so the documented loss is not imaginary).
#[test]
fn paper_formula_loses_accuracy_at_small_lambda() {
    let mut table = Vec::new();
    for lambda in log_grid(-12.0, PAPER_FORMULA_MAX_LAMBDA.log10(), 131) {
        let lambda = lambda.min(PAPER_FORMULA_MAX_LAMBDA);
        let p = s_from_tracking_index_paper(lambda).unwrap();
        let err = relative_error_of_s(lambda, p);
        let bound = 64.0 * f64::EPSILON * (1.0 + lambda.powf(-2.0 / 3.0));
        table.push((lambda, err));
        assert!(
            err <= bound,
            "λ = {lambda:e}: (53) error {err:e} above its bound {bound:e}"
        );
    }
    for (l, e) in table.iter().step_by(10) {
        eprintln!("(53): λ = {l:9.3e}  relative error of s = {e:9.3e}");
    }
    let small = table
        .iter()
        .filter(|(l, _)| *l < 1e-9)
        .map(|t| t.1)
        .fold(0.0, f64::max);
    assert!(
        small > 1e-10,
        "expected (53) to lose digits below λ = 1e-9, worst {small:e}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn s_decreases_in_lambda(a in -12.0f64..12.0, d in 1e-6f64..3.0) {
        let (l1, l2) = (10f64.powf(a), 10f64.powf(a + d));
        let (s1, s2) = (s_from_tracking_index(l1).unwrap(), s_from_tracking_index(l2).unwrap());
        // |dln s/dln λ| ≥ κ_min > 0 on every compact range, and the gap d ≥ 1e-6 in log10 λ
        // exceeds 2·S_REL_TOL/κ_min ≈ 2e-14/1e-4 at λ = 1e-12 (κ ≈ λ^{1/3}/3 there): strict.
        prop_assert!(s1 > s2, "s({l1:e}) = {s1} ≤ s({l2:e}) = {s2}");
        prop_assert!(s1 > 0.0 && s1 < 1.0 && s2 > 0.0 && s2 < 1.0);
    }

    #[test]
    fn s_of_lambda_of_s_is_s(s in 1e-6f64..0.999_999) {
        let l = tracking_index_from_s(s).unwrap();
        let back = s_from_tracking_index(l).unwrap();
        // Conditioning |dln s/dln λ| ≤ 1: LAMBDA_REL_TOL on λ moves s by at most that much.
        prop_assert!((back - s).abs() <= (S_REL_TOL + LAMBDA_REL_TOL) * s, "{s} -> {l} -> {back}");
    }

    #[test]
    fn s_from_lambda_matches_exact_oracle(a in -12.0f64..12.0) {
        let l = 10f64.powf(a);
        let s = s_from_tracking_index(l).unwrap();
        prop_assert!(relative_error_of_s(l, s) <= S_REL_TOL);
    }
}

/// Item 6 of issue 16. The old test accepted any s in (0, 1] below λ = 1e-45 — and so the wrong
/// root 0.99999999107 (whose λ is 7e-25) returned for λ = 1e-48 and 1e-300. Now: every λ below
/// `MIN_TRACKING_INDEX` is a typed error naming the parameter and the allowed range and carrying
/// u = 1 − s (checked against mpmath), every λ above it an s < 1 that is right to 2ε
/// (`tests/edges.rs` covers the accuracy over 5e-324..f64::MAX).
#[test]
fn extreme_lambdas_give_the_right_s_or_a_typed_error() {
    for r in ref_rows() {
        match s_from_tracking_index(r.lambda) {
            Err(Error::TrackingIndexBelowResolution {
                value,
                min,
                one_minus_s,
            }) => {
                assert!(r.lambda < MIN_TRACKING_INDEX, "λ = {:e}", r.lambda);
                assert_eq!(value.to_bits(), r.lambda.to_bits());
                assert_eq!(min, MIN_TRACKING_INDEX);
                assert!(rel_err(one_minus_s, r.u) <= U_REL_TOL, "λ = {:e}", r.lambda);
            }
            Ok(s) => {
                assert!(r.lambda >= MIN_TRACKING_INDEX && s < 1.0 && s > 0.0);
                let abs = ((s - r.s.0) - r.s.1).abs();
                assert!(
                    abs <= U_REL_TOL * r.s.0 || abs <= 5e-324,
                    "λ = {:e}: {s:e}",
                    r.lambda
                );
            }
            other => panic!("λ = {:e}: {other:?}", r.lambda),
        }
    }
    let msg = s_from_tracking_index(1e-300).unwrap_err().to_string();
    assert!(
        msg.contains("tracking_index = 1e-300") && msg.contains("λ ≥ 1.7105694144590234e-49"),
        "{msg}"
    );
}

/// u = 1 − s is right to 2ε for every reference λ, 5e-324 to f64::MAX — also where s rounds to
/// 1 (there it is the only honest output), e.g. u(1e-300) = 1e-100·(1 − 1.2e-17).
#[test]
fn one_minus_s_is_right_for_every_lambda() {
    let mut worst = (0.0f64, 0.0f64);
    for r in ref_rows() {
        let u = one_minus_s_from_tracking_index(r.lambda).unwrap();
        let e = rel_err(u, r.u);
        if e > worst.0 {
            worst = (e, r.lambda);
        }
        assert!(
            e <= U_REL_TOL,
            "λ = {:e}: u = {u:e} vs {:e}, rel {e:e}",
            r.lambda,
            r.u.0
        );
    }
    eprintln!(
        "1 − s: worst relative error {:e} at λ = {:e}",
        worst.0, worst.1
    );
    assert!(one_minus_s_from_tracking_index(0.0).is_err());
    assert!(one_minus_s_from_tracking_index(f64::NAN).is_err());
}

/// `MIN_TRACKING_INDEX` is where it says: at it s < 1 (the reference s is 1 − 2^-53 there), one
/// f64 below it the typed error, and at the f64 nearest λ* (1 − s = 2^-54 exactly) the
/// reference s rounds to 1.
#[test]
fn smallest_tracking_index_is_the_edge_of_s_below_one() {
    let rows = ref_rows();
    let at = |l: f64| rows.iter().find(|r| r.lambda == l).copied().unwrap();
    assert!(!at(MIN_TRACKING_INDEX).s_rounds_to_one);
    assert!(at(1.710_569_414_459_005_2e-49).s_rounds_to_one);
    assert_eq!(
        s_from_tracking_index(MIN_TRACKING_INDEX).unwrap(),
        1.0 - f64::EPSILON / 2.0
    );
    let below = f64::from_bits(MIN_TRACKING_INDEX.to_bits() - 1);
    assert!(matches!(
        s_from_tracking_index(below),
        Err(Error::TrackingIndexBelowResolution { .. })
    ));
    assert!(matches!(
        Gains::from_tracking_index(below, 1e-3),
        Err(Error::TrackingIndexBelowResolution { .. })
    ));
    let g = Gains::from_tracking_index(MIN_TRACKING_INDEX, 1e-3).unwrap();
    assert!(g.s() < 1.0 && g.one_minus_s() > 0.0);
}

/// The two independent references agree: the mpmath values of `tests/ref/` (60 digits, Newton
/// with a certified sign change) and the exact big-integer bisection of `tests/common` (115
/// bits), for every reference λ in [1e-12, 1e12]. The mpmath s is carried as hi + lo; its hi
/// part alone is the correctly rounded s, so its error against the exact root is ≤ ε/2 (plus
/// the oracle's 2^-72 bracket at s ≥ 1e-13).
#[test]
fn mpmath_references_agree_with_the_big_integer_oracle() {
    let mut n = 0;
    for r in ref_rows()
        .iter()
        .filter(|r| (1e-12..=1e12).contains(&r.lambda))
    {
        let e = relative_error_of_s(r.lambda, r.s.0);
        assert!(e <= 0.5 * f64::EPSILON + 1e-21, "λ = {:e}: {e:e}", r.lambda);
        n += 1;
    }
    assert!(n > 600, "{n}");
}
