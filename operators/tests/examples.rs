//! The user-side operators of `examples/user_ops` (issue 18 item 3), compiled and checked
//! here: known moments, the generic checks of `bks_operators::checks`, and the example
//! binary's `run` itself.

#[path = "../examples/user_ops/mod.rs"]
mod user_ops;

use bks_operators::checks::{self, Positivity};
use bks_operators::moments;

/// Moment tolerance: the Gauss rule of `MeasureFunctional` is exact for e_0..e_4 against
/// degree-n weights, so what is left is rounding: ≈ (number of quadrature terms) ε per
/// F_k, i.e. ≤ PANELS·G·ε ≈ 8·(n/2+3)·ε relative, times the O(1) values; with n ≤ 60 that is
/// ≲ 300 ε. 1e-12 ≈ 4500 ε leaves a margin of 15.
const MOMENT_TOL: f64 = 1e-12;

fn grid() -> Vec<f64> {
    (0..=40).map(|i| i as f64 / 40.0).collect()
}

#[test]
fn durrmeyer_moments_match_closed_forms() {
    let mut worst: f64 = 0.0;
    for n in [1_usize, 2, 3, 6, 11, 25, 60] {
        let op = user_ops::durrmeyer(n).unwrap();
        let nf = n as f64;
        for x in grid() {
            let e0 = moments::applied(&op, 0, x).unwrap();
            let e1 = moments::applied(&op, 1, x).unwrap();
            let e2 = moments::applied(&op, 2, x).unwrap();
            let c1 = (nf * x + 1.0) / (nf + 2.0);
            let c2 = (nf * (nf - 1.0) * x * x + 4.0 * nf * x + 2.0) / ((nf + 2.0) * (nf + 3.0));
            for (a, c) in [(e0, 1.0), (e1, c1), (e2, c2)] {
                worst = worst.max((a - c).abs());
                assert!((a - c).abs() <= MOMENT_TOL, "n={n} x={x}: {a} vs {c}");
            }
        }
    }
    println!("durrmeyer worst moment error {worst:e}");
}

#[test]
fn genuine_durrmeyer_reproduces_linear_functions() {
    for n in [1_usize, 2, 3, 6, 11, 25, 60] {
        let op = user_ops::genuine_durrmeyer(n).unwrap();
        let nf = n as f64;
        for x in grid() {
            let e0 = moments::applied(&op, 0, x).unwrap();
            let e1 = moments::applied(&op, 1, x).unwrap();
            let e2 = moments::applied(&op, 2, x).unwrap();
            let c2 = x * x + 2.0 * x * (1.0 - x) / (nf + 1.0);
            assert!((e0 - 1.0).abs() <= MOMENT_TOL, "n={n} x={x} e0 {e0}");
            assert!((e1 - x).abs() <= MOMENT_TOL, "n={n} x={x} e1 {e1}");
            assert!((e2 - c2).abs() <= MOMENT_TOL, "n={n} x={x} e2 {e2} vs {c2}");
            // and it interpolates at the ends
            let p = op.prepare_fn(|t| (3.0 * t).sin()).unwrap();
            assert_eq!(p.eval(0.0).unwrap(), 0.0);
            assert!((p.eval(1.0).unwrap() - 3.0_f64.sin()).abs() <= 1e-15);
        }
    }
}

#[test]
fn alpha_durrmeyer_moments_and_positivity() {
    for n in [2_usize, 3, 6, 20] {
        for alpha in [0.0, 0.3, 1.0] {
            let op = user_ops::alpha_durrmeyer(n, alpha).unwrap();
            assert!(
                matches!(op.positivity(), Positivity::Certified { .. }),
                "{:?}",
                op.positivity()
            );
            let nf = n as f64;
            for x in grid() {
                let e1 = moments::applied(&op, 1, x).unwrap();
                let e2 = moments::applied(&op, 2, x).unwrap();
                let m2 = (nf * (nf - 1.0) * x * x + 4.0 * nf * x + 2.0) / ((nf + 2.0) * (nf + 3.0));
                let c2 = m2 + 2.0 * (1.0 - alpha) * x * (1.0 - x) / ((nf + 2.0) * (nf + 3.0));
                assert!((e1 - (nf * x + 1.0) / (nf + 2.0)).abs() <= MOMENT_TOL);
                assert!(
                    (e2 - c2).abs() <= MOMENT_TOL,
                    "n={n} α={alpha} x={x}: {e2} vs {c2}"
                );
            }
        }
    }
    // Outside [0, 1] the α-basis goes negative: reported with the offending x and k.
    let op = user_ops::alpha_durrmeyer(6, 3.0).unwrap();
    match *op.positivity() {
        Positivity::Negative { value, x, k } => {
            assert!(value < 0.0);
            let direct = bks_operators::basis::alpha::value_direct(6, 3.0, k, x);
            assert_eq!(direct, value, "reported value is φ_k(x)");
        }
        ref p => panic!("expected Negative, got {p:?}"),
    }
    assert!(!op.is_positive());
}

#[test]
fn durrmeyer_gets_every_check() {
    let g = grid();
    // Korovkin: e_0 exact; e_1, e_2 deviations equal the closed forms' sup deviations on the
    // grid, and the fitted rates equal those of the closed forms.
    let ns = [8_usize, 16, 32, 64];
    let k = checks::korovkin(user_ops::durrmeyer, &ns, &g).unwrap();
    assert!(k.passes);
    assert_eq!(k.rates[0], None, "e_0 reproduced: {:?}", k.errors[0]);
    let sup = |h: &dyn Fn(f64) -> f64| g.iter().map(|&x| h(x).abs()).fold(0.0, f64::max);
    let want1: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let nf = n as f64;
            sup(&|x| (nf * x + 1.0) / (nf + 2.0) - x)
        })
        .collect();
    let want2: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let nf = n as f64;
            sup(&|x| {
                (nf * (nf - 1.0) * x * x + 4.0 * nf * x + 2.0) / ((nf + 2.0) * (nf + 3.0)) - x * x
            })
        })
        .collect();
    for (got, want) in [(&k.errors[1], &want1), (&k.errors[2], &want2)] {
        for (a, b) in got.iter().zip(want) {
            assert!((a - b).abs() <= MOMENT_TOL, "{a} vs {b}");
        }
    }
    let r1 = bks_operators::convergence::fitted_rate(&ns, &want1);
    let r2 = bks_operators::convergence::fitted_rate(&ns, &want2);
    assert!((k.rates[1].unwrap() - r1).abs() < 1e-9 && (k.rates[2].unwrap() - r2).abs() < 1e-9);
    assert!(r1 > 0.8 && r2 > 0.8, "O(1/n): {r1} {r2}");
    let kg = checks::korovkin(user_ops::genuine_durrmeyer, &[8, 16, 32, 64], &g).unwrap();
    assert_eq!(kg.rates[1], None, "e_1 reproduced: {:?}", kg.errors[1]);
    // Error table with rates.
    let sin = |x: f64| (2.0 * x).sin();
    let table = checks::error_table(
        user_ops::durrmeyer,
        &[("sin2x", &sin)],
        &[8, 16, 32, 64],
        &g,
    )
    .unwrap();
    assert!(
        (table[0].study.rate - 1.0).abs() < 0.15,
        "{:?}",
        table[0].study
    );
    // Moment report: central moments.
    let m = checks::moment_report(&user_ops::durrmeyer(10).unwrap(), 0.3).unwrap();
    let c1 = (10.0 * 0.3 + 1.0) / 12.0 - 0.3;
    assert!((m.central1 - c1).abs() < MOMENT_TOL);
    assert!(m.closed_form.iter().all(|c| c.is_none()) || m.closed_form[0] == Some(1.0));
    // Positivity: known from the built-in Bernstein basis, and certified afresh from the
    // coefficients (identity transform) by the generic check.
    let op = user_ops::durrmeyer(7).unwrap();
    assert_eq!(*op.positivity(), Positivity::Known(true));
    assert!(matches!(
        checks::positivity(&op),
        Positivity::Certified { .. }
    ));
}

#[test]
fn alpha_durrmeyer_optimal_shape_by_the_lp() {
    use bks_operators::optimize::{optimize_affine, SolveOptions};
    use bks_operators::{Func, Interval};
    let g = grid();
    let f = Func(|x: f64| (6.0 * x).sin());
    let make = |th: &[f64]| user_ops::alpha_durrmeyer(8, th[0]);
    let opt = optimize_affine(
        &make,
        &[Interval::closed(0.0, 1.0)],
        &f,
        &g,
        &SolveOptions::default(),
    )
    .unwrap();
    // The optimum is no worse than both ends of the box and any interior sample.
    for a in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let p = user_ops::alpha_durrmeyer(8, a)
            .unwrap()
            .prepare(&f)
            .unwrap();
        let e = g
            .iter()
            .map(|&x| (p.eval(x).unwrap() - (6.0 * x).sin()).abs())
            .fold(0.0, f64::max);
        assert!(
            opt.max_abs_error <= e + 1e-9,
            "α*={:?}: {} > {e} at α={a}",
            opt.params,
            opt.max_abs_error
        );
    }
}

/// The example binary's report runs and covers the three operators.
#[test]
fn example_report_runs() {
    let s = user_ops::run().unwrap();
    for name in ["durrmeyer:", "genuine-durrmeyer:", "alpha-durrmeyer(0.5):"] {
        assert!(s.contains(name), "{s}");
    }
    assert!(!s.contains("NaN"), "{s}");
}

/// Table 1 with a user operator: its rows are the same sup-norm errors as computed by hand.
#[test]
fn table1_extra_rows_for_user_operators() {
    use bks_operators::table1::{run_table1, ExtraOperator, NamedFunction, Table1Config, Variant};
    let cfg = Table1Config {
        functions: vec![NamedFunction::new("exp", f64::exp)],
        ns: vec![6, 12],
        grid: 101,
        optimize: false,
        extra: vec![ExtraOperator {
            name: "durrmeyer",
            label: "Durrmeyer".into(),
            make: std::sync::Arc::new(user_ops::durrmeyer),
        }],
        ..Table1Config::default()
    };
    let t = run_table1(&cfg).unwrap();
    for n in [6, 12] {
        let row = t
            .rows
            .iter()
            .find(|r| r.operator == "durrmeyer" && r.n == n)
            .unwrap();
        assert_eq!(row.variant, Variant::User);
        let p = user_ops::durrmeyer(n)
            .unwrap()
            .prepare_fn(f64::exp)
            .unwrap();
        let e = (0..101)
            .map(|i| i as f64 / 100.0)
            .map(|x| (p.eval(x).unwrap() - x.exp()).abs())
            .fold(0.0, f64::max);
        assert!(
            (row.max_abs_error - e).abs() <= 1e-15,
            "{} vs {e}",
            row.max_abs_error
        );
        assert!(t.smallest("exp", n, false).unwrap().operator != "durrmeyer");
    }
}
