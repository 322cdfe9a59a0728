//! Convergence checks that are what they say (issue 16 item 8): the Shisha–Mond *estimate*
//! (grid modulus of continuity, a lower estimate) against the guaranteed bound (Lipschitz
//! constant); Voronovskaja limits on a grid of x for BK, KS, α-BK, λ-BK and BKS; Stancu (34)
//! converges only as its Pólya increment → 0.

use bks_operators::convergence::{self, Verdict};
use bks_operators::{Operator, OperatorSpec};

/// A tent of height 1 and half-width 1e-5 centred between two nodes of the 4001-point grid
/// (spacing 2.5e-4): every node value is 0, so the grid estimate of ω is 0 and the
/// Shisha–Mond *estimate* is 0 — yet the operator misses the peak by ≈ 1. The guaranteed
/// bound (Lipschitz constant 1e5) holds.
#[test]
fn shisha_mond_estimate_is_not_a_bound_but_the_lipschitz_bound_is() {
    let t0 = 0.5 + 1.25e-4;
    let w = 1e-5;
    let tent = move |t: f64| (1.0 - (t - t0).abs() / w).max(0.0);
    let op = Operator::new(OperatorSpec::Bk { n: 50 }).unwrap();
    let p = op.prepare_fn(tent).unwrap();
    let err = (p.eval(t0).unwrap() - tent(t0)).abs();
    assert!(err > 0.99, "error {err}");
    let estimate = convergence::shisha_mond_estimate(&op, tent, t0).unwrap();
    assert_eq!(estimate, 0.0, "the grid sees nothing of the tent");
    let bound = convergence::shisha_mond_bound(&op, tent, 1.0 / w, t0).unwrap();
    assert!(err <= bound, "error {err} > guaranteed bound {bound}");
    // ω(f; δ) ≤ L δ and ≥ the true value for f(t) = t (ω = δ), δ off the grid.
    let h = 1.0 / 4000.0;
    for delta in [0.3 * h, 1.7 * h, 0.01, 0.5] {
        let lower = convergence::modulus_of_continuity(|t| t, delta, 4001).unwrap();
        let upper = convergence::modulus_of_continuity_upper(|t| t, delta, 4001, 1.0).unwrap();
        assert!(lower <= delta * (1.0 + 1e-12), "{lower} vs {delta}");
        assert!(upper >= delta * (1.0 - 1e-12), "{upper} vs {delta}");
    }
    // A non-positive operator is refused (Shisha–Mond does not hold for it).
    let np = Operator::with_policy(
        OperatorSpec::LambdaBk {
            n: 5,
            shape_lambda: 3.0,
            stancu_a: 0.0,
            stancu_b: 0.0,
        },
        bks_operators::ShapePolicy::AllowNonpositive,
    )
    .unwrap();
    assert!(convergence::shisha_mond_bound(&np, tent, 1.0 / w, 0.5).is_err());
}

/// n[L_n f(x) − f(x)] → the Voronovskaja limit at every x of a grid in (0, 1), f = exp,
/// n = 400 → 1600. The remainder is O(1/n) at fixed x (x ≠ ½ for BKS), so quadrupling n must
/// shrink the worst gap at least by 0.35 (≈ ¼ expected) and below 1e-2 at n = 1600. For BKS
/// (λ fixed) the step of the limit at x = ½ is smoothed over |x − ½| ≲ 1/√n: its grid keeps
/// |x − ½| ≥ 0.1 (there P(p ≥ m) ≤ 3e-5 at n = 400), and x = ½ is checked on its own below.
#[test]
fn voronovskaja_limits_on_a_grid() {
    let grid: Vec<f64> = (1..=19).map(|i| i as f64 * 0.05).collect();
    let specs = |n: usize| {
        vec![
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
                lambdas: vec![0.0; n - 1],
                stancu_a: 0.0,
                stancu_b: 0.0,
            },
            OperatorSpec::Bks {
                n,
                lambdas: vec![0.5; n - 1],
                stancu_a: 0.3,
                stancu_b: 0.8,
            },
        ]
    };
    let gap = |spec: &OperatorSpec, x: f64| {
        let op = Operator::new(spec.clone()).unwrap();
        let n = op.spec().n() as f64;
        let p = op.prepare_fn(f64::exp).unwrap();
        let lim = convergence::voronovskaja_limit_of(spec, x, x.exp(), x.exp()).unwrap();
        n * (p.eval(x).unwrap() - x.exp()) - lim
    };
    for (s1, s2) in specs(400).into_iter().zip(specs(1600)) {
        let name = s1.name();
        let xs: Vec<f64> = if name == "bks" {
            grid.iter()
                .copied()
                .filter(|x| (x - 0.5).abs() >= 0.1)
                .collect()
        } else {
            grid.clone()
        };
        let worst = |s: &OperatorSpec| xs.iter().map(|&x| gap(s, x).abs()).fold(0.0, f64::max);
        let (g1, g2) = (worst(&s1), worst(&s2));
        eprintln!("{name}: worst gap n = 400: {g1:.3e}, n = 1600: {g2:.3e}");
        assert!(g2 <= 0.35 * g1 && g2 < 1e-2, "{name}: {g1} -> {g2}");
    }
    // BKS at x = ½ (even n, where H = P(p ≥ m) = ½ exactly): the shift S = 1{p ≥ m}/N of the
    // upper-half nodes correlates with the deviation D = (p + a + ½)/N − x, and the cross term
    // n f″ E[D S] ≈ f″(½)/(2√(2π n)) is the leading remainder: the rate at x = ½ is n^−½, not
    // n^−1. Checked with its constant: |gap − f″(½)/(2√(2πn))| ≤ 1/n (observed ≈ 0.36/n).
    for n in [400, 1600, 6400] {
        let spec = OperatorSpec::Bks {
            n,
            lambdas: vec![0.0; n - 1],
            stancu_a: 0.0,
            stancu_b: 0.0,
        };
        let g = gap(&spec, 0.5);
        let lead = 0.5_f64.exp() / (2.0 * (2.0 * std::f64::consts::PI * n as f64).sqrt());
        eprintln!("bks x = 1/2, n = {n}: gap {g:.4e}, predicted n^-1/2 term {lead:.4e}");
        assert!((g - lead).abs() <= 1.0 / n as f64, "n = {n}: {g} vs {lead}");
    }
    // The BKS limit is not KS's: at λ = 0 the upper half's nodes shift by 1/N, so using the KS
    // limit for BKS leaves a gap of ≈ x f′(x) at x < ½ that does not shrink.
    let n = 1600;
    let op = Operator::new(OperatorSpec::Bks {
        n,
        lambdas: vec![0.0; n - 1],
        stancu_a: 0.0,
        stancu_b: 0.0,
    })
    .unwrap();
    let p = op.prepare_fn(f64::exp).unwrap();
    let x: f64 = 0.3;
    let ks = convergence::voronovskaja_limit(0.0, 0.0, x, x.exp(), x.exp());
    let gap = (n as f64 * (p.eval(x).unwrap() - x.exp()) - ks).abs();
    assert!((gap - x * x.exp()).abs() < 2e-2, "gap {gap}");
}

/// Stancu (34) converges only as its Pólya increment → 0 (SPEC §2.2 item 7): with a fixed
/// increment the sup error stalls (the Pólya basis keeps a variance ≈ x(1−x)·a/(1+a)), with
/// a = 1/n it converges.
#[test]
fn stancu_converges_only_as_polya_goes_to_zero() {
    let grid = convergence::uniform_grid(101).unwrap();
    let ns = [8, 16, 32, 64, 128, 256];
    let stancu = |polya: f64, n: usize| {
        Operator::new(OperatorSpec::Stancu {
            n,
            schurer_p: 0,
            polya,
            node_beta: 0.0,
            node_gamma: 0.0,
        })
    };
    // (a, degrees): the error tends to its floor once 1/n ≪ a, so a = 0.05 needs larger n.
    let long = [64, 128, 256, 512, 1024, 2048, 4096];
    for (a, ns) in [(0.05, &long[..]), (0.2, &ns[..]), (0.5, &ns[..])] {
        let fixed = convergence::study(|n| stancu(a, n), f64::exp, ns, &grid).unwrap();
        assert_eq!(
            fixed.verdict,
            Verdict::DoesNotConverge,
            "polya = {a}: {fixed:?}"
        );
        // The stalled error is about the Pólya variance times f″/2: ≥ a/(1+a)·x(1−x)/2 at x = ½.
        let last = *fixed.errors.last().unwrap();
        assert!(
            last >= 0.5 * a / (1.0 + a) * 0.25 * 0.5,
            "polya = {a}: {last}"
        );
    }
    let vanishing =
        convergence::study(|n| stancu(1.0 / n as f64, n), f64::exp, &ns, &grid).unwrap();
    assert_eq!(vanishing.verdict, Verdict::Converges, "{vanishing:?}");
    let zero = convergence::study(|n| stancu(0.0, n), f64::exp, &ns, &grid).unwrap();
    assert_eq!(zero.verdict, Verdict::Converges, "{zero:?}");
}
