//! Golden values of issue 2 (independently computed; not produced by this crate).

use bks_operators::{Operator, OperatorSpec};

const XS: [f64; 4] = [0.0, 0.3, 0.5, 1.0];
/// The golden values are quoted to 14–15 significant digits; 1e-12 is the tolerance.
const TOL: f64 = 1e-12;

#[test]
fn bk_exp_n6_golden() {
    let want = [
        1.07495496426575,
        1.40848914340549,
        1.67555310094054,
        2.53304370252769,
    ];
    let p = Operator::new(OperatorSpec::Bk { n: 6 })
        .unwrap()
        .prepare_fn(f64::exp)
        .unwrap();
    for (x, w) in XS.iter().zip(want) {
        let v = p.eval(*x).unwrap();
        assert!((v - w).abs() < TOL, "BK(exp;6)({x}) = {v}, want {w}");
    }
}

#[test]
fn bks_exp_n6_paper_lambdas_golden() {
    let want = [
        1.07495496426575,
        1.3836912039271,
        1.68758552767209,
        2.53304370252769,
    ];
    let op = Operator::new(OperatorSpec::bks_paper()).unwrap();
    let p = op.prepare_fn(f64::exp).unwrap();
    let f = op
        .functional_values(&bks_operators::Func(f64::exp))
        .unwrap();
    for (x, w) in XS.iter().zip(want) {
        let v = p.eval(*x).unwrap();
        assert!((v - w).abs() < TOL, "BKS(exp;6)({x}) = {v}, want {w}");
        let d = op.eval_direct(&f, *x).unwrap();
        assert!(
            (d - w).abs() < TOL,
            "direct BKS(exp;6)({x}) = {d}, want {w}"
        );
    }
}

/// Endpoint check independent of the code: F_0 = 7(e^{1/7} − 1), F_6 = 7(e − e^{6/7}).
#[test]
fn bk_endpoints_are_the_end_cell_means() {
    let p = Operator::new(OperatorSpec::Bk { n: 6 })
        .unwrap()
        .prepare_fn(f64::exp)
        .unwrap();
    let f0 = 7.0 * (1.0_f64 / 7.0).exp_m1();
    let f6 = 7.0 * (1.0_f64.exp() - (6.0_f64 / 7.0).exp());
    assert!((p.eval(0.0).unwrap() - f0).abs() < 4.0 * f64::EPSILON * f0);
    assert!((p.eval(1.0).unwrap() - f6).abs() < 8.0 * f64::EPSILON * f6);
}
