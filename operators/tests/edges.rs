//! Numerics at the edges (issue 16 items 1 and 2): BKS at large n against independent
//! references (`tests/ref/bks_large_n.py`, mpmath at 60 digits, from the *definition* of the
//! extended basis and exact cell means, never from this crate), through every path that uses
//! the BKS transform: the applied moments (`Prepared`), the closed form, `BasisEvaluator` and
//! `SampleWeights`.
//!
//! Shapes: λ_j nonzero at both ends, up to the positivity-box edge λ_0 = λ_{n−2} = −(n−1)
//! (so the coefficients λ_{j−1}/C(n,j) are O(1) there), n = 1000 (the old code was right
//! there), 1100 (the case), 2000, 10 001, 10⁵ and 10⁶.

use bks_operators::operator::significant_window;
use bks_operators::{moments, Monomial, Operator, OperatorSpec, SampleWeights};

const U: f64 = f64::EPSILON / 2.0;

/// One reference case.
struct Case {
    n: usize,
    a: f64,
    b: f64,
    lambdas: Vec<f64>,
    /// (k, x, BKS(e_k; x)).
    moments: Vec<(u32, f64, f64)>,
}

fn cases() -> Vec<Case> {
    let text = include_str!("ref/bks_large_n.txt");
    let mut out: Vec<Case> = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w[0] {
            "case" => {
                let n: usize = w[1].parse().unwrap();
                out.push(Case {
                    n,
                    a: w[2].parse().unwrap(),
                    b: w[3].parse().unwrap(),
                    lambdas: vec![0.0; n - 1],
                    moments: Vec::new(),
                });
            }
            "lambda" => {
                let c = out.last_mut().unwrap();
                c.lambdas[w[1].parse::<usize>().unwrap()] = w[2].parse().unwrap();
            }
            "moment" => out.last_mut().unwrap().moments.push((
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
                w[3].parse().unwrap(),
            )),
            other => panic!("bad line kind {other}"),
        }
    }
    assert_eq!(out.len(), 6, "reference file incomplete");
    out
}

fn op_of(c: &Case) -> Operator {
    Operator::new(OperatorSpec::Bks {
        n: c.n,
        lambdas: c.lambdas.clone(),
        stancu_a: c.a,
        stancu_b: c.b,
    })
    .unwrap()
}

/// Error budget of one value v = BKS(e_k; x) (u = 2⁻⁵³), for a positive operator (λ inside
/// the box: every coefficient c_j, c'_j ∈ [0, 1], so |G_j| ≤ max of the neighbouring F):
/// * the cell means F_j[e_k] carry ≤ (6k + 2)u relative error (endpoints (j+a)/N rounded
///   twice, powers, k+1 positive terms), and the transform adds ≤ 4u; with φ ≥ 0, Σφ = 1,
///   F ≥ 0 this moves v by ≤ (6k + 6)u·v;
/// * the sum over the window of W = hi − lo + 1 terms (`significant_window`): the weights
///   are products along a chain, ≤ 4u per step relative to each other (the ratio chain of
///   `bernstein::values_into`; the kernel of `Prepared` documents (5.5 W/8 + 104 + 2σ)u,
///   which is smaller), s = y/(1−y) rounded (≤ 2σu, σ = √(n y(1−y))), normalisation and
///   summation (≤ 104u): ≤ (4W + 2σ + 104)u·Gmax; the truncation ≤ 2⁻⁵⁴ max_j |G_j| ≤ 2⁻⁵⁴
///   (F ≤ 1 on [0, 1]);
/// * Gmax = max |G| over the window ≤ F at its top index (F increases in j for e_k).
fn tolerance(c: &Case, k: u32, x: f64, v: f64) -> f64 {
    let n = c.n;
    let y = x.min(1.0 - x);
    let sigma = (n as f64 * y * (1.0 - y)).sqrt();
    let (lo, hi) = significant_window(n, x);
    let w = (hi - lo + 1) as f64;
    let top = if x > 0.5 { n } else { hi + 1 };
    let big_n = n as f64 + c.b + 1.0;
    let gmax = ((top as f64 + c.a + 1.0) / big_n).min(1.0).powi(k as i32);
    (6.0 * k as f64 + 6.0) * U * v.abs()
        + (4.0 * w + 2.0 * sigma + 104.0) * U * gmax
        + f64::powi(2.0, -54)
}

fn check(path: &str, c: &Case, k: u32, x: f64, want: f64, got: f64, worst: &mut f64) {
    let tol = tolerance(c, k, x, want);
    let err = (got - want).abs();
    *worst = worst.max(err / tol);
    assert!(
        err <= tol,
        "{path}: n = {} k = {k} x = {x}: got {got}, want {want}, error {err:e} > tol {tol:e}",
        c.n
    );
}

/// Item 1: the applied moments (cell means of e_k through `prepare`/`eval`, the transform of
/// the corrected (14) and the fast Bernstein kernels) equal the references at every n.
#[test]
fn bks_applied_moments_at_large_n_match_the_reference() {
    for c in cases() {
        let op = op_of(&c);
        let mut worst: f64 = 0.0;
        for k in 0..=4 {
            let p = op.prepare(&Monomial { k, shift: 0.0 }).unwrap();
            for &(kk, x, want) in c.moments.iter().filter(|m| m.0 == k) {
                check("applied", &c, kk, x, want, p.eval(x).unwrap(), &mut worst);
            }
        }
        eprintln!("applied n = {}: worst error / tolerance {worst:.3e}", c.n);
    }
}

/// Item 1: `BasisEvaluator` (φ = Tᵀβ) dotted with the cell means, and `SampleWeights` on
/// samples of e_1 (its piecewise-linear interpolant is e_1), equal the references.
#[test]
fn bks_basis_values_and_sample_weights_at_large_n_match_the_reference() {
    for c in cases() {
        let op = op_of(&c);
        let mut be = op.basis_evaluator();
        let mut phi = vec![0.0; op.len()];
        let fs: Vec<Vec<f64>> = (0..=4)
            .map(|k| op.functional_values(&Monomial { k, shift: 0.0 }).unwrap())
            .collect();
        let m = 257;
        let mut sw = SampleWeights::new(&op, m).unwrap();
        let mut wts = vec![0.0; m];
        let samples: Vec<f64> = (0..m).map(|i| i as f64 / (m - 1) as f64).collect();
        let mut worst: f64 = 0.0;
        let mut last_x = f64::NAN;
        for &(k, x, want) in &c.moments {
            if x != last_x {
                be.values_into(x, &mut phi).unwrap();
                sw.weights_into(x, &mut wts).unwrap();
                last_x = x;
            }
            let got: f64 = phi.iter().zip(&fs[k as usize]).map(|(p, f)| p * f).sum();
            check("basis evaluator", &c, k, x, want, got, &mut worst);
            if k == 1 {
                let got: f64 = wts.iter().zip(&samples).map(|(w, s)| w * s).sum();
                check("sample weights", &c, k, x, want, got, &mut worst);
            }
        }
        eprintln!(
            "basis/samples n = {}: worst error / tolerance {worst:.3e}",
            c.n
        );
    }
}

/// Item 2: the closed form (SPEC §2.3's Σ_j b_{j,n}(x) G_j[e_k] with
/// F_j[e_k] = Δ_{j,k}/((k+1)N^k)) is finite and equals the references at every n up to 10⁶
/// (O(n): the whole test runs in well under a second in release, a few in the dev profile).
#[test]
fn bks_closed_form_moments_at_large_n_match_the_reference() {
    for c in cases() {
        let op = op_of(&c);
        let mut worst: f64 = 0.0;
        for &(k, x, want) in &c.moments {
            let got = moments::closed_form(&op, k, x).unwrap().unwrap();
            check("closed form", &c, k, x, want, got, &mut worst);
        }
        eprintln!(
            "closed form n = {}: worst error / tolerance {worst:.3e}",
            c.n
        );
    }
}

/// Item 7: bounds in error messages are readable: f64::MAX (the bound of "any finite value")
/// and huge binomial box ends print in scientific notation, never as a 300-digit integer.
#[test]
fn error_messages_print_bounds_readably() {
    let longest_digit_run = |s: &str| {
        s.split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0)
    };
    let ks = Operator::new(OperatorSpec::Ks {
        n: 5,
        stancu_a: f64::INFINITY,
        stancu_b: 1.0,
    })
    .unwrap_err()
    .to_string();
    let stancu = Operator::new(OperatorSpec::Stancu {
        n: 5,
        schurer_p: 0,
        polya: -1.0,
        node_beta: 0.0,
        node_gamma: 0.0,
    })
    .unwrap_err()
    .to_string();
    let n = 1100;
    let mut lambdas = vec![0.0; n - 1];
    lambdas[300] = -1e307; // box [−C(1099, 301), C(1099, 300)], ends ≈ −4.4e278, 1.6e278
    let bks = Operator::new(OperatorSpec::Bks {
        n,
        lambdas,
        stancu_a: 0.0,
        stancu_b: 0.0,
    })
    .unwrap_err()
    .to_string();
    eprintln!("{ks}\n{stancu}\n{bks}");
    for msg in [&ks, &stancu, &bks] {
        assert!(
            longest_digit_run(msg) <= 17 && msg.len() < 300,
            "unreadable message: {msg}"
        );
    }
    assert!(ks.contains("stancu_a") && ks.contains("max finite"), "{ks}");
    assert!(
        stancu.contains("polya") && stancu.contains("[0, max finite"),
        "{stancu}"
    );
    assert!(
        bks.contains("lambdas[300] = -1e307") && bks.contains("e278"),
        "{bks}"
    );
}
