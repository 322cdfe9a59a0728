//! Accuracy of the fast evaluation (issue 2 item 4) against an independent double-double
//! oracle (de Casteljau in ~106-bit arithmetic, written here, sharing no code with the crate),
//! finiteness and correctness at n = 10⁶, convergence verdicts, and the sample-weight API.

use bks_operators::convergence::{self, Verdict};
use bks_operators::{moments, Func, Monomial, Operator, OperatorSpec, SampleWeights, Samples};

// ---------------------------------------------------------------- double-double oracle
#[derive(Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}
fn split(a: f64) -> (f64, f64) {
    let c = 134217729.0 * a; // 2^27 + 1 (Dekker; no FMA needed)
    let hi = c - (c - a);
    (hi, a - hi)
}
fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}
fn add(a: Dd, b: Dd) -> Dd {
    let s = two_sum(a.0, b.0);
    let e = s.1 + a.1 + b.1;
    two_sum(s.0, e)
}
fn mul(a: Dd, b: Dd) -> Dd {
    let p = two_prod(a.0, b.0);
    let e = p.1 + a.0 * b.1 + a.1 * b.0;
    two_sum(p.0, e)
}

/// Σ G_k b_{n,k}(x) by de Casteljau in double-double.
fn oracle(g: &[f64], x: f64) -> f64 {
    let xd = Dd(x, 0.0);
    let omx = two_sum(1.0, -x);
    let mut b: Vec<Dd> = g.iter().map(|&v| Dd(v, 0.0)).collect();
    let n = g.len() - 1;
    for r in 1..=n {
        for k in 0..=n - r {
            b[k] = add(mul(omx, b[k]), mul(xd, b[k + 1]));
        }
    }
    b[0].0 + b[0].1
}

fn exp_means(n: usize) -> Vec<f64> {
    let big = (n + 1) as f64;
    (0..=n)
        .map(|k| big * ((k as f64 + 1.0) / big).exp() - big * (k as f64 / big).exp())
        .collect()
}

/// Issue 2: relative error ≤ 1e-12 for n up to 1000.
const REL_TOL: f64 = 1e-12;

#[test]
fn fast_eval_matches_double_double_oracle_up_to_n1000() {
    let xs: Vec<f64> = (0..41)
        .map(|i| i as f64 / 40.0)
        .chain([1e-9, 0.123456789, 1.0 - 1e-9])
        .collect();
    let mut worst: f64 = 0.0;
    for &n in &[1_usize, 2, 6, 40, 100, 160, 161, 400, 1000] {
        let op = Operator::new(OperatorSpec::Bk { n }).unwrap();
        let p = op.prepare_values(&exp_means(n)).unwrap();
        let g = p.coefficients().to_vec();
        for &x in &xs {
            let want = oracle(&g, x);
            let rel = (p.eval(x).unwrap() - want).abs() / want.abs();
            worst = worst.max(rel);
            assert!(rel <= REL_TOL, "n = {n}, x = {x}: rel {rel:e}");
        }
        // BKS with box shapes (mixed-sign corrections of the coefficients).
        if n >= 2 {
            let l: Vec<f64> = (0..n - 1)
                .map(|j| {
                    let b = bks_operators::basis::extended::positivity_box(n, j);
                    0.5 * (b.lo.max(-1e6) + b.hi.min(1e6))
                })
                .collect();
            let op = Operator::new(OperatorSpec::Bks {
                n,
                lambdas: l,
                stancu_a: 0.0,
                stancu_b: 0.0,
            })
            .unwrap();
            let p = op.prepare_values(&exp_means(n)).unwrap();
            let g = p.coefficients().to_vec();
            for &x in &xs {
                let want = oracle(&g, x);
                let rel = (p.eval(x).unwrap() - want).abs() / want.abs();
                assert!(rel <= REL_TOL, "BKS n = {n}, x = {x}: rel {rel:e}");
            }
        }
    }
    eprintln!("worst relative error vs double-double oracle (BK, n <= 1000): {worst:e}");
}

#[test]
fn cell_means_match_analytic_means() {
    // Adaptive Gauss–Legendre vs the analytic mean of exp on the BK cells (target ~1e-15).
    for &n in &[6_usize, 40, 1000] {
        let op = Operator::new(OperatorSpec::Bk { n }).unwrap();
        let f = op.functional_values(&Func(f64::exp)).unwrap();
        let big = (n + 1) as f64;
        for (k, v) in f.iter().enumerate() {
            let (lo, hi) = (k as f64 / big, (k + 1) as f64 / big);
            // e^lo · expm1(hi − lo)/(hi − lo): no cancellation.
            let want = lo.exp() * (hi - lo).exp_m1() / (hi - lo);
            assert!(
                (v - want).abs() <= 8.0 * f64::EPSILON * want,
                "n = {n}, k = {k}"
            );
        }
    }
}

#[test]
fn n_one_million_is_finite_and_correct() {
    let n = 1_000_000;
    let op = Operator::new(OperatorSpec::Bk { n }).unwrap();
    let p = op.prepare_values(&exp_means(n)).unwrap();
    let e1 = op.prepare(&Monomial { k: 1, shift: 0.0 }).unwrap();
    for &x in &[0.0, 1e-300, 1e-7, 0.3, 0.5, 0.999_999, 1.0 - 1e-12, 1.0] {
        let v = p.eval(x).unwrap();
        assert!(v.is_finite());
        // BK error ≤ |(1−2x)/(2N)| e + x(1−x)/(2n) e + O(n⁻²) (Voronovskaja) ≤ e/n.
        assert!(
            (v - x.exp()).abs() <= std::f64::consts::E / n as f64,
            "x = {x}: {v}"
        );
        // BK(e1; x) = (n x + 1/2)/(n + 1) exactly (SPEC §2.3).
        let want = (n as f64 * x + 0.5) / (n as f64 + 1.0);
        let got = e1.eval(x).unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "x = {x}: {got} vs {want}"
        );
    }
}

#[test]
fn q_bk_fixed_q_does_not_converge_but_schedule_does() {
    let grid = convergence::uniform_grid(101).unwrap();
    let ns = [8, 16, 32, 64, 128, 256];
    let fixed = convergence::study(
        |n| Operator::new(OperatorSpec::QBk { n, q: 0.6 }),
        f64::exp,
        &ns,
        &grid,
    )
    .unwrap();
    assert_eq!(fixed.verdict, Verdict::DoesNotConverge, "{fixed:?}");
    // The limit K(e1; x) → ((1+q)x + 1 − q)/2 = (4x+1)/5 for q = 0.6 (SPEC §2.2 item 3).
    let op = Operator::new(OperatorSpec::QBk { n: 400, q: 0.6 }).unwrap();
    let e1 = moments::applied(&op, 1, 0.3).unwrap();
    assert!((e1 - (4.0 * 0.3 + 1.0) / 5.0).abs() < 1e-12);
    let sched = convergence::study(
        |n| {
            Operator::new(OperatorSpec::QBk {
                n,
                q: 1.0 - 1.0 / (n * n) as f64,
            })
        },
        f64::exp,
        &ns,
        &grid,
    )
    .unwrap();
    assert_eq!(sched.verdict, Verdict::Converges, "{sched:?}");
    let bk = convergence::study(
        |n| Operator::new(OperatorSpec::Bk { n }),
        f64::exp,
        &ns,
        &grid,
    )
    .unwrap();
    assert_eq!(bk.verdict, Verdict::Converges);
    // BK error is O(1/n) for smooth f (Voronovskaja): fitted rate near 1.
    assert!((bk.rate - 1.0).abs() < 0.1, "rate {}", bk.rate);
}

#[test]
fn shisha_mond_bound_holds_for_positive_operators() {
    let f = |t: f64| (t - 0.4).abs() + (5.0 * t).sin();
    for spec in [
        OperatorSpec::Bk { n: 20 },
        OperatorSpec::Ks {
            n: 20,
            stancu_a: 0.3,
            stancu_b: 0.8,
        },
        OperatorSpec::bks_paper(),
        OperatorSpec::AlphaBk {
            n: 12,
            shape_alpha: 0.5,
            stancu_a: 0.0,
            stancu_b: 0.0,
        },
    ] {
        let op = Operator::new(spec).unwrap();
        let p = op.prepare_fn(f).unwrap();
        for i in 0..=20 {
            let x = i as f64 / 20.0;
            // f is Lipschitz with L = 1 + 5 (|t − 0.4| and sin 5t): the guaranteed bound.
            let bound = convergence::shisha_mond_bound(&op, f, 6.0, x).unwrap();
            let estimate = convergence::shisha_mond_estimate(&op, f, x).unwrap();
            assert!(estimate <= bound, "estimate {estimate} > bound {bound}");
            assert!(
                (p.eval(x).unwrap() - f(x)).abs() <= bound,
                "{} x = {x}",
                op.spec().name()
            );
        }
    }
}

#[test]
fn voronovskaja_limit_for_ks() {
    let (a, b, x) = (0.5, 1.0, 0.3);
    let limit = convergence::voronovskaja_limit(a, b, x, x.exp(), x.exp());
    let gap = |n: usize| {
        let op = Operator::new(OperatorSpec::Ks {
            n,
            stancu_a: a,
            stancu_b: b,
        })
        .unwrap();
        let v = op.prepare_fn(f64::exp).unwrap().eval(x).unwrap();
        (n as f64 * (v - x.exp()) - limit).abs()
    };
    let (g1, g2) = (gap(500), gap(2000));
    // The remainder of n(K f − f) is O(1/n): quadrupling n must shrink it about 4×.
    assert!(g2 < 0.35 * g1 && g2 < 1e-2, "{g1} {g2}");
}

#[test]
fn sample_weights_reproduce_the_operator_on_the_interpolant() {
    let m = 33;
    let vals: Vec<f64> = (0..m)
        .map(|i| ((i as f64) / (m - 1) as f64 * 3.0).sin())
        .collect();
    let samples = Samples::uniform(vals.clone()).unwrap();
    for spec in [
        OperatorSpec::bks_paper(),
        OperatorSpec::Ks {
            n: 9,
            stancu_a: 0.2,
            stancu_b: 0.5,
        },
        OperatorSpec::QBk { n: 7, q: 0.8 },
    ] {
        let op = Operator::new(spec).unwrap();
        let p = op.prepare(&samples).unwrap();
        let mut sw = SampleWeights::new(&op, m).unwrap();
        let mut w = vec![0.0; m];
        for i in 0..=10 {
            let x = i as f64 / 10.0;
            sw.weights_into(x, &mut w).unwrap();
            let s: f64 = w.iter().sum();
            assert!((s - 1.0).abs() < 1e-14);
            assert!(w.iter().all(|&v| v >= -1e-15));
            let lin: f64 = w.iter().zip(&vals).map(|(a, b)| a * b).sum();
            assert!(
                (lin - p.eval(x).unwrap()).abs() < 1e-14,
                "{} x = {x}",
                op.spec().name()
            );
        }
    }
}

// ------------------------------------------- large-n window (issue 2, n > 160 fast path)

/// b_{n,k}(y) for all k, normalised to Σ = 1, from the mode outwards (f64 ratio chain over the
/// whole range; entries below ~1e-300 of the mode underflow to 0, far below what is checked).
fn pmf(n: usize, y: f64) -> Vec<f64> {
    let mut w = vec![0.0; n + 1];
    let ks = (((n + 1) as f64 * y).floor() as usize).min(n);
    w[ks] = 1.0;
    let s = y / (1.0 - y);
    for k in ks..n {
        w[k + 1] = w[k] * (n - k) as f64 / (k + 1) as f64 * s;
    }
    for k in (1..=ks).rev() {
        w[k - 1] = w[k] * k as f64 / (n - k + 1) as f64 / s;
    }
    let tot: f64 = w.iter().sum();
    w.iter().map(|v| v / tot).collect()
}

/// The documented truncation bound: the binomial mass outside `significant_window` is
/// ≤ 2 exp(−L) = 2^−55 (Bernstein's inequality), checked against the exact pmf; and the
/// window is not wastefully wide (≤ 18.5 σ + 60 terms).
#[test]
fn significant_window_drops_at_most_2_pow_minus_55() {
    use bks_operators::operator::significant_window;
    let bound = 2f64.powi(-55);
    for &n in &[161_usize, 400, 1000, 10_000, 1_000_000] {
        for &x in &[1e-9, 1e-4, 0.01, 0.1, 0.25, 0.5, 0.7, 0.999, 1.0 - 1e-7] {
            let y = f64::min(x, 1.0 - x);
            let p = pmf(n, y);
            let (lo, hi) = significant_window(n, x);
            let dropped: f64 = p[..lo].iter().sum::<f64>() + p[hi + 1..].iter().sum::<f64>();
            assert!(dropped <= bound, "n = {n}, x = {x}: dropped {dropped:e}");
            let sigma = (n as f64 * y * (1.0 - y)).sqrt();
            let width = (hi - lo + 1) as f64;
            assert!(
                width <= 18.5 * sigma + 60.0,
                "n = {n}, x = {x}: {width} terms"
            );
        }
    }
}

/// Σ G_k b_{n,k}(x) in double-double over the full significant range (weights by a
/// double-double ratio chain from the mode until they fall below 1e-40 of it).
fn dd_pmf_sum(g: &[f64], x: f64) -> f64 {
    let n = g.len() - 1;
    let xd = Dd(x, 0.0);
    let omx = two_sum(1.0, -x);
    let ks = (((n + 1) as f64 * x).floor() as usize).min(n);
    let (mut num, mut den) = (Dd(g[ks], 0.0), Dd(1.0, 0.0));
    // up: w_{k+1} = w_k (n−k) x / ((k+1)(1−x)); down: w_{k−1} = w_k k (1−x) / ((n−k+1) x).
    let div = |a: Dd, b: Dd| {
        let q = a.0 / b.0;
        let r = add(a, mul(Dd(-q, 0.0), b));
        two_sum(q, r.0 / b.0)
    };
    let mut w = Dd(1.0, 0.0);
    for k in ks..n {
        w = div(
            mul(mul(w, Dd((n - k) as f64, 0.0)), xd),
            mul(Dd((k + 1) as f64, 0.0), omx),
        );
        num = add(num, mul(w, Dd(g[k + 1], 0.0)));
        den = add(den, w);
        if w.0 < 1e-40 {
            break;
        }
    }
    let mut w = Dd(1.0, 0.0);
    for k in (1..=ks).rev() {
        w = div(
            mul(mul(w, Dd(k as f64, 0.0)), omx),
            mul(Dd((n - k + 1) as f64, 0.0), xd),
        );
        num = add(num, mul(w, Dd(g[k - 1], 0.0)));
        den = add(den, w);
        if w.0 < 1e-40 {
            break;
        }
    }
    let q = div(num, den);
    q.0 + q.1
}

/// The windowed fast path at large n against the double-double pmf sum: relative error
/// ≤ 1e-12 up to n = 10⁶, for smooth (exp means) and rough (alternating) coefficients.
#[test]
fn large_n_matches_double_double_pmf_sum() {
    let mut worst: f64 = 0.0;
    for &n in &[1000_usize, 20_000, 1_000_000] {
        let smooth = exp_means(n);
        let rough: Vec<f64> = (0..=n)
            .map(|k| 2.0 + if k % 2 == 0 { 1.0 } else { -0.5 } + (k % 7) as f64 / 7.0)
            .collect();
        for g in [smooth, rough] {
            let op = Operator::new(OperatorSpec::Bk { n }).unwrap();
            let p = op.prepare_values(&g).unwrap();
            for &x in &[
                1e-7,
                0.01,
                0.123456789,
                0.3,
                0.5,
                0.61803398875,
                0.9,
                1.0 - 1e-6,
            ] {
                let want = dd_pmf_sum(p.coefficients(), x);
                let got = p.eval(x).unwrap();
                let rel = (got - want).abs() / want.abs();
                worst = worst.max(rel);
                assert!(rel <= REL_TOL, "n = {n}, x = {x}: rel {rel:e}");
            }
        }
    }
    eprintln!("worst relative error vs double-double pmf sum (n <= 1e6): {worst:e}");
}
