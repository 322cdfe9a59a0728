//! Table 1 as a procedure (SPEC §2.4) and the error-vs-n curves (SPEC §2.3).

use bks_operators::convergence::Verdict;
use bks_operators::optimize::{positivity_bounds, LambdaRange, ShapeFamily, DEFAULT_TOLERANCE};
use bks_operators::table1::{
    case2_joint2, error_curves, paper_value, run_table1, CurvesConfig, NamedFunction, ParamValue,
    Table1Config, Variant,
};

fn identity() -> Vec<NamedFunction> {
    vec![NamedFunction::new("x", |x| x)]
}

#[test]
fn paper_numbers_are_the_papers() {
    // Table 1 of the paper (seed text), typed in here independently of the library constant.
    for (op, n6, n40) in [
        ("bk", 0.89441, 0.31056),
        ("q-bk", 1.08117, 1.07137),
        ("alpha-bk", 0.80731, 0.30193),
        ("lambda-bk", 0.87743, 0.30175),
        ("bks", 0.71316, 0.24901),
    ] {
        assert_eq!(paper_value(op, 6), Some(n6));
        assert_eq!(paper_value(op, 40), Some(n40));
        assert_eq!(paper_value(op, 7), None);
    }
}

#[test]
fn case2_disturbance_is_the_spec_pulse() {
    // −50·h(t; 6, 8), t = 10x, 0.1 s raised-cosine edges inside [6, 8] (SPEC §4).
    assert_eq!(case2_joint2(0.5), 0.0);
    assert_eq!(case2_joint2(0.6), 0.0);
    assert_eq!(case2_joint2(0.7), -50.0);
    assert_eq!(case2_joint2(0.85), 0.0);
    // Mid-edge t = 6.05: h = ½(1 − cos(π/2)) = ½.
    assert!((case2_joint2(0.605) + 25.0).abs() < 1e-12);
    assert!((case2_joint2(0.795) + 25.0).abs() < 1e-12);
}

/// Independent expected values from SPEC §2.2–2.3 closed forms, for f(x) = x:
/// BK: K(e1) = (nx + ½)/(n+1), so max |K e1 − x| = ½/(n+1) (at x = 0 and 1);
/// q-BK with q = 0.6: K(e1) → ((1+q)x + 1 − q)/2, error → (1−q)/2 = 0.2 at x = 0 and 1.
#[test]
fn rows_match_closed_forms_for_the_identity() {
    let cfg = Table1Config {
        functions: identity(),
        optimize: false,
        ..Table1Config::default()
    };
    let t = run_table1(&cfg).unwrap();
    for n in [6usize, 40] {
        let bk = t.rows_for("x", n).find(|r| r.operator == "bk").unwrap();
        let want = 0.5 / (n as f64 + 1.0);
        assert!(
            (bk.max_abs_error - want).abs() < 1e-13,
            "n={n}: {}",
            bk.max_abs_error
        );
        assert_eq!(bk.paper_max_abs_error, paper_value("bk", n));
    }
    let q = t
        .rows_for("x", 40)
        .find(|r| r.operator == "q-bk" && r.variant == Variant::Paper)
        .unwrap();
    // Distance to the limit at n = 40 is O(q^n) = O(1e-9).
    assert!((q.max_abs_error - 0.2).abs() < 1e-6, "{}", q.max_abs_error);
    let qn = t
        .rows_for("x", 40)
        .find(|r| r.operator == "q-bk" && r.variant == Variant::Convergent)
        .unwrap();
    assert!(qn.max_abs_error < 0.05, "{}", qn.max_abs_error);
    // Without --optimize there are no optimal rows.
    assert!(t.rows.iter().all(|r| r.variant != Variant::Optimal));
}

#[test]
fn default_table_optimal_rows_beat_paper_rows_inside_the_box() {
    let t = run_table1(&Table1Config::default()).unwrap();
    // 5 functions × 2 degrees × (BK, q-BK ×2, 3 families × 2).
    assert_eq!(t.rows.len(), 5 * 2 * 9);
    for r in t.rows.iter().filter(|r| r.variant == Variant::Optimal) {
        let paper = t
            .rows_for(&r.function, r.n)
            .find(|p| p.operator == r.operator && p.variant == Variant::Paper)
            .unwrap();
        let tol = 10.0 * DEFAULT_TOLERANCE * (1.0 + paper.max_abs_error);
        assert!(
            r.max_abs_error <= paper.max_abs_error + tol,
            "{} {} n={}: optimal {} > paper {}",
            r.function,
            r.operator,
            r.n,
            r.max_abs_error,
            paper.max_abs_error
        );
        let family = match r.operator {
            "alpha-bk" => ShapeFamily::AlphaBk,
            "lambda-bk" => ShapeFamily::LambdaBk,
            _ => ShapeFamily::Bks,
        };
        let theta = match &r.params[0].value {
            ParamValue::Scalar(v) => vec![*v],
            ParamValue::List(v) => v.clone(),
        };
        let bx = positivity_bounds(family, r.n, LambdaRange::Positivity);
        assert_eq!(theta.len(), bx.len());
        assert!(theta.iter().zip(&bx).all(|(t, b)| b.contains(*t)));
        assert!(r.solver.is_some());
    }
    // The C1 helper: the smallest paper-parameter row is one of the five operators.
    let s = t.smallest("sin(10*x)", 6, false).unwrap();
    assert_eq!(s.variant, Variant::Paper);
    for r in &t.rows {
        eprintln!(
            "{:<13} n={:<3} {:<60} {:>12.6}  paper {:?}",
            r.function, r.n, r.label, r.max_abs_error, r.paper_max_abs_error
        );
    }
}

#[test]
fn bad_configurations_are_errors() {
    for cfg in [
        Table1Config {
            ns: vec![1],
            ..Table1Config::default()
        },
        Table1Config {
            ns: vec![],
            ..Table1Config::default()
        },
        Table1Config {
            grid: 1,
            ..Table1Config::default()
        },
        Table1Config {
            q: 1.5,
            ..Table1Config::default()
        },
        Table1Config {
            stancu_a: 0.5,
            stancu_b: 0.1,
            ..Table1Config::default()
        },
        Table1Config {
            shape_lambda: -7.0,
            ns: vec![6],
            ..Table1Config::default()
        },
    ] {
        assert!(run_table1(&cfg).is_err(), "{:?} {:?}", cfg.ns, cfg.q);
    }
}

#[test]
fn curves_have_rates_verdicts_and_a_valid_bound() {
    let cfg = CurvesConfig {
        table: Table1Config {
            functions: vec![
                NamedFunction::new("x", |x| x),
                NamedFunction::new("sin(2*pi*x)", |x: f64| {
                    (2.0 * std::f64::consts::PI * x).sin()
                }),
            ],
            ..Table1Config::default()
        },
        n_min: 2,
        n_max: 24,
        grid: 201,
        bound_ns: vec![2, 5, 10, 20],
        optimal_ns: vec![4, 8, 12, 16, 20],
    };
    let curves = error_curves(&cfg).unwrap();
    assert_eq!(curves.len(), 2 * 9);
    for c in &curves {
        assert_eq!(c.ns.len(), c.errors.len());
        assert_eq!(c.ns.len(), c.shisha_mond.len());
        // Shisha–Mond (SPEC §2.3) holds for these positive operators; ω is estimated on a
        // 4001-point grid (a lower estimate by at most L·h, L ≤ 2π here, h = 1/4000).
        for (e, b) in c.errors.iter().zip(&c.shisha_mond) {
            if let Some(b) = b {
                assert!(
                    *e <= b + 2.0 * std::f64::consts::PI / 4000.0,
                    "{}: {e} > {b}",
                    c.label
                );
            }
        }
    }
    let find = |f: &str, op: &str, v: Variant| {
        curves
            .iter()
            .find(|c| c.function == f && c.operator == op && c.variant == v)
            .unwrap()
    };
    assert_eq!(
        find("x", "q-bk", Variant::Paper).verdict,
        Verdict::DoesNotConverge
    );
    let bk = find("sin(2*pi*x)", "bk", Variant::Paper);
    assert_eq!(bk.verdict, Verdict::Converges);
    // BK's error is O(1/n) for smooth f (Voronovskaja, SPEC §2.3).
    assert!((bk.rate - 1.0).abs() < 0.2, "rate {}", bk.rate);
}
