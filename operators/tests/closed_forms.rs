//! SPEC §2.3's printed closed forms (KS e1–e3 and μ2, α-BK e2, λ-BK e1), written out here
//! literally, against both of the crate's paths (the applied moments and its own closed forms,
//! which use a Stirling-number expansion, not these formulas), from small n up to n = 10⁶;
//! and the applied-vs-closed-form agreement for every operator at large n (the property test
//! `applied_moments_equal_closed_forms` only reaches n = 30). Issue 16, "tests that can fail".

use bks_operators::operator::significant_window;
use bks_operators::{moments, Monomial, Operator, OperatorSpec, Prepared};

const U: f64 = f64::EPSILON / 2.0;
const NS: [usize; 8] = [2, 5, 40, 161, 1000, 1100, 100_000, 1_000_000];
const XS: [f64; 9] = [0.0, 1e-7, 1e-3, 0.3, 0.5, 0.77, 0.999, 1.0 - 1e-7, 1.0];

/// Error budget of a moment value v at (n, x) for a positive operator whose coefficients G lie
/// in [0, 1] (cell means of t^k, (t − x)², on cells inside [0, 1]):
/// * the inputs (cell ends, powers, the literal formula here): ≤ 32u relative, ≤ 32u|v|;
/// * the Bernstein sum: n ≤ 160 Horner, O(n u) Σ b|G| ≤ 4(n+1)u; n > 160 the windowed sum
///   (see `tests/edges.rs`): ≤ (4W + 2σ + 104)u + 2⁻⁵⁴, W the window length;
/// * the closed forms' Stirling expansion of Σ_j b_j P(j): every term is a product of ≤ 8
///   factors, ≤ 16u relative each, summed: ≤ 16u Σ|terms|, with Σ|terms| ≤ 4 for KS (all
///   terms ≥ 0) and ≤ 4·(1 + 2·(1−α)) for α-BK (the mid/side polynomials), covered by 64u.
fn tol(n: usize, x: f64, v: f64) -> f64 {
    let path = if n <= 160 {
        4.0 * (n as f64 + 1.0)
    } else {
        let y = x.min(1.0 - x);
        let sigma = (n as f64 * y * (1.0 - y)).sqrt();
        let (lo, hi) = significant_window(n, x);
        4.0 * (hi - lo + 1) as f64 + 2.0 * sigma + 104.0
    };
    32.0 * U * v.abs() + (path + 64.0) * U + f64::powi(2.0, -54)
}

/// The applied moments K(e_k; ·), k = 0..=4, prepared once (exact cell means of t^k).
fn applied(op: &Operator) -> Vec<Prepared> {
    (0..=moments::MAX_K)
        .map(|k| op.prepare(&Monomial { k, shift: 0.0 }).unwrap())
        .collect()
}

fn ks_printed(n: usize, a: f64, b: f64, k: u32, x: f64) -> f64 {
    let nf = n as f64;
    let big_n = nf + b + 1.0;
    match k {
        1 => (nf * x + a + 0.5) / big_n,
        2 => {
            (nf * (nf - 1.0) * x * x + 2.0 * (a + 1.0) * nf * x + a * a + a + 1.0 / 3.0)
                / (big_n * big_n)
        }
        3 => {
            (nf * (nf - 1.0) * (nf - 2.0) * x.powi(3)
                + 3.0 * (a + 1.5) * nf * (nf - 1.0) * x * x
                + (3.0 * a * a + 6.0 * a + 3.5) * nf * x
                + a.powi(3)
                + 1.5 * a * a
                + a
                + 0.25)
                / big_n.powi(3)
        }
        _ => unreachable!(),
    }
}

fn assert_close(what: &str, n: usize, x: f64, got: f64, want: f64) {
    let t = tol(n, x, want);
    assert!(
        (got - want).abs() <= t,
        "{what}: n = {n} x = {x}: got {got}, SPEC formula {want}, diff {:e} > tol {t:e}",
        (got - want).abs()
    );
}

#[test]
fn ks_printed_moments_e1_e2_e3_and_mu2() {
    for n in NS {
        for (a, b) in [(0.0, 0.0), (0.3, 0.8), (1.0, 1.0)] {
            let op = Operator::new(OperatorSpec::Ks {
                n,
                stancu_a: a,
                stancu_b: b,
            })
            .unwrap();
            let e = applied(&op);
            for x in XS {
                for k in 1..=3 {
                    let want = ks_printed(n, a, b, k, x);
                    let what = format!("KS(e{k}) a = {a} b = {b}");
                    assert_close(&what, n, x, e[k as usize].eval(x).unwrap(), want);
                    let c = moments::closed_form(&op, k, x).unwrap().unwrap();
                    assert_close(&format!("{what} closed"), n, x, c, want);
                }
                // μ2 = [n x(1−x) + ((β+1)x − a − ½)² + 1/12]/N² (applied to (t − x)², one
                // preparation per x: up to n = 10⁵).
                if n > 100_000 {
                    continue;
                }
                let nf = n as f64;
                let big_n = nf + b + 1.0;
                let t = (b + 1.0) * x - a - 0.5;
                let mu2 = (nf * x * (1.0 - x) + t * t + 1.0 / 12.0) / (big_n * big_n);
                let got = moments::central_applied(&op, 2, x).unwrap();
                assert_close(&format!("KS mu2 a = {a} b = {b}"), n, x, got, mu2);
            }
        }
    }
}

#[test]
fn alpha_bk_printed_e1_e2() {
    // Up to n = 10⁵ (six shapes × five preparations; n = 10⁶ is covered by KS and λ-BK).
    for n in NS.into_iter().filter(|&n| n <= 100_000) {
        for al in [0.0, 0.5, 1.0] {
            for (a, b) in [(0.0, 0.0), (0.3, 0.8)] {
                let op = Operator::new(OperatorSpec::AlphaBk {
                    n,
                    shape_alpha: al,
                    stancu_a: a,
                    stancu_b: b,
                })
                .unwrap();
                let e = applied(&op);
                let nf = n as f64;
                let big_n = nf + b + 1.0;
                for x in XS {
                    let e1 = ks_printed(n, a, b, 1, x);
                    let e2 = (nf * nf * x * x
                        + (nf + 2.0 * (1.0 - al)) * x * (1.0 - x)
                        + (2.0 * a + 1.0) * nf * x
                        + a * a
                        + a
                        + 1.0 / 3.0)
                        / (big_n * big_n);
                    for (k, want) in [(1_usize, e1), (2, e2)] {
                        let what = format!("alpha-BK(e{k}) alpha = {al} a = {a} b = {b}");
                        assert_close(&what, n, x, e[k].eval(x).unwrap(), want);
                        let c = moments::closed_form(&op, k as u32, x).unwrap().unwrap();
                        assert_close(&format!("{what} closed"), n, x, c, want);
                    }
                }
            }
        }
    }
}

#[test]
fn lambda_bk_printed_e1() {
    for n in NS {
        let nf = n as f64;
        for l in [-nf, -1.0, -0.3, 0.5, 1.0] {
            let op = Operator::new(OperatorSpec::LambdaBk {
                n,
                shape_lambda: l,
                stancu_a: 0.0,
                stancu_b: 0.0,
            })
            .unwrap();
            let e1 = op.prepare(&Monomial { k: 1, shift: 0.0 }).unwrap();
            for x in XS {
                let want = (2.0 * nf * x + 1.0) / (2.0 * (nf + 1.0))
                    + l * (1.0 - 2.0 * x + x.powi(n as i32 + 1) - (1.0 - x).powi(n as i32 + 1))
                        / (nf * nf - 1.0);
                let what = format!("lambda-BK(e1) lambda = {l}");
                // The λ term is ≤ |λ|·2/(n²−1) ≤ 1 in size: its rounding is covered by tol.
                assert_close(&what, n, x, e1.eval(x).unwrap(), want);
                let c = moments::closed_form(&op, 1, x).unwrap().unwrap();
                assert_close(&format!("{what} closed"), n, x, c, want);
            }
        }
    }
}

/// Applied vs closed form for every operator, k = 0..4, at large n (the property test stops
/// at n = 30). q-BK with q_n = 1 − 1/n² and Stancu with a Pólya increment of order 1/n.
#[test]
fn applied_moments_equal_closed_forms_at_large_n() {
    for n in [161, 1000, 1100, 20_000] {
        let nf = n as f64;
        let mut lambdas = vec![0.0; n - 1];
        lambdas[0] = -(nf - 1.0);
        lambdas[n - 2] = -(nf - 1.0);
        lambdas[1] = 0.5;
        lambdas[n - 3] = -2.0;
        let specs = [
            OperatorSpec::Bernstein { n },
            OperatorSpec::Bk { n },
            OperatorSpec::Ks {
                n,
                stancu_a: 0.3,
                stancu_b: 0.8,
            },
            OperatorSpec::AlphaBk {
                n,
                shape_alpha: 0.5,
                stancu_a: 0.3,
                stancu_b: 0.8,
            },
            OperatorSpec::LambdaBk {
                n,
                shape_lambda: -0.3,
                stancu_a: 0.3,
                stancu_b: 0.8,
            },
            OperatorSpec::Bks {
                n,
                lambdas,
                stancu_a: 0.3,
                stancu_b: 0.8,
            },
            OperatorSpec::QBk {
                n,
                q: 1.0 - 1.0 / (nf * nf),
            },
            OperatorSpec::Stancu {
                n,
                schurer_p: 2,
                polya: 1.0 / nf,
                node_beta: 0.25,
                node_gamma: 2.5,
            },
        ];
        for spec in specs {
            let op = Operator::new(spec).unwrap();
            let e = applied(&op);
            for x in XS {
                for (k, ek) in e.iter().enumerate() {
                    let c = moments::closed_form(&op, k as u32, x).unwrap().unwrap();
                    let what = format!("{} e{k} applied vs closed", op.spec().name());
                    assert_close(&what, n, x, ek.eval(x).unwrap(), c);
                }
            }
        }
    }
}
