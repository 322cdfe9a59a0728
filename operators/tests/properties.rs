//! Property tests of issue 2 ("must show"), one per invariant, for every operator.

use bks_operators::basis::{alpha, extended, lambda};
use bks_operators::{moments, Func, Operator, OperatorSpec, ShapePolicy};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;
/// Partition of unity tolerance demanded by the issue.
const PU_TOL: f64 = 1e-14;
/// Applied vs closed-form moments, demanded by the issue.
const MOMENT_TOL: f64 = 1e-12;

fn cfg() -> ProptestConfig {
    ProptestConfig {
        cases: 96,
        ..ProptestConfig::default()
    }
}

/// 0 ≤ a ≤ b ≤ 2.
fn stancu() -> impl Strategy<Value = (f64, f64)> {
    (0.0..2.0_f64, 0.0..1.0_f64).prop_map(|(b, u)| (u * b, b))
}

fn bks_lambdas(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0..=1.0_f64, n - 1).prop_map(move |us| {
        us.iter()
            .enumerate()
            .map(|(j, u)| {
                let b = extended::positivity_box(n, j);
                b.lo + u * (b.hi - b.lo)
            })
            .collect()
    })
}

/// Every operator, with parameters inside their positivity ranges, n ≤ `nmax`.
fn any_spec(nmax: usize) -> impl Strategy<Value = OperatorSpec> {
    prop_oneof![
        (1..=nmax).prop_map(|n| OperatorSpec::Bernstein { n }),
        (1..=nmax).prop_map(|n| OperatorSpec::Bk { n }),
        (1..=nmax, stancu()).prop_map(|(n, (a, b))| OperatorSpec::Ks {
            n,
            stancu_a: a,
            stancu_b: b
        }),
        (1..=nmax, 0.05..=1.0_f64).prop_map(|(n, q)| OperatorSpec::QBk { n, q }),
        (2..=nmax, 0.0..=1.0_f64, stancu()).prop_map(|(n, al, (a, b))| OperatorSpec::AlphaBk {
            n,
            shape_alpha: al,
            stancu_a: a,
            stancu_b: b
        }),
        (2..=nmax, 0.0..=1.0_f64, stancu()).prop_map(|(n, u, (a, b))| OperatorSpec::LambdaBk {
            n,
            shape_lambda: -(n as f64) + u * (n as f64 + 1.0),
            stancu_a: a,
            stancu_b: b
        }),
        (2..=nmax, stancu())
            .prop_flat_map(|(n, ab)| (Just(n), bks_lambdas(n), Just(ab)))
            .prop_map(|(n, l, (a, b))| OperatorSpec::Bks {
                n,
                lambdas: l,
                stancu_a: a,
                stancu_b: b
            }),
        (
            1..=nmax,
            0..3_usize,
            0.0..0.5_f64,
            0.0..1.0_f64,
            0.0..1.0_f64
        )
            .prop_map(|(n, p, a, u, g)| {
                OperatorSpec::Stancu {
                    n,
                    schurer_p: p,
                    polya: a,
                    node_beta: u * g,
                    node_gamma: g,
                }
            }),
    ]
}

/// Points of [0,1] including log-spaced points near both ends (where out-of-box shapes first
/// produce negative values).
fn probe_points() -> Vec<f64> {
    let mut v: Vec<f64> = (0..=2000).map(|i| i as f64 / 2000.0).collect();
    for k in 1..=15 {
        let t = 10f64.powi(-k);
        v.push(t);
        v.push(1.0 - t);
    }
    v
}

fn test_fn(t: f64) -> f64 {
    (2.0 * t).exp() * (3.0 * t).cos() + 0.3
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn partition_of_unity(spec in any_spec(20), x in 0.0..=1.0_f64) {
        let op = Operator::new(spec).unwrap();
        let mut ev = op.basis_evaluator();
        let mut phi = vec![0.0; op.len()];
        ev.values_into(x, &mut phi).unwrap();
        let s: f64 = phi.iter().sum();
        prop_assert!((s - 1.0).abs() <= PU_TOL, "fast basis sum {s}");
        let d: f64 = op.basis().values_direct(x).iter().sum();
        prop_assert!((d - 1.0).abs() <= PU_TOL, "direct basis sum {d}");
        let one = op.prepare_fn(|_| 1.0).unwrap().eval(x).unwrap();
        prop_assert!((one - 1.0).abs() <= PU_TOL, "L(1) = {one}");
    }

    #[test]
    fn positive_inside_the_box(spec in any_spec(16)) {
        let op = Operator::new(spec).unwrap();
        prop_assert!(op.is_positive());
        let mut ev = op.basis_evaluator();
        let mut phi = vec![0.0; op.len()];
        for x in probe_points() {
            ev.values_into(x, &mut phi).unwrap();
            for (k, &p) in phi.iter().enumerate() {
                // Nonnegative up to rounding of a sum of a few O(1) terms.
                prop_assert!(p >= -8.0 * EPS, "phi_{k}({x}) = {p}");
            }
        }
    }

    #[test]
    fn bks_positivity_box_is_sharp(n in 2..=12_usize, j_u in 0.0..1.0_f64, upper in any::<bool>(), seed in 0.0..=1.0_f64) {
        let j = ((n - 1) as f64 * j_u) as usize;
        let mut l: Vec<f64> = (0..n - 1).map(|i| {
            let b = extended::positivity_box(n, i);
            b.lo + seed * (b.hi - b.lo)
        }).collect();
        let b = extended::positivity_box(n, j);
        let delta = 1e-2 * b.hi.abs().max(b.lo.abs()).max(1.0);
        l[j] = if upper { b.hi + delta } else { b.lo - delta };
        let spec = OperatorSpec::Bks { n, lambdas: l, stancu_a: 0.0, stancu_b: 0.0 };
        prop_assert!(Operator::new(spec.clone()).is_err());
        let op = Operator::with_policy(spec, ShapePolicy::AllowNonpositive).unwrap();
        prop_assert!(!op.is_positive());
        let min = probe_points().iter().flat_map(|&x| op.basis().values_direct(x)).fold(f64::INFINITY, f64::min);
        prop_assert!(min < 0.0, "no negative basis value found, min {min}");
    }

    #[test]
    fn linearity(spec in any_spec(20), a in -3.0..3.0_f64, b in -3.0..3.0_f64, x in 0.0..=1.0_f64) {
        let op = Operator::new(spec).unwrap();
        let f = |t: f64| t.sin() + 2.0;
        let g = |t: f64| (t * t + 0.5).sqrt();
        let lf = op.prepare_fn(f).unwrap().eval(x).unwrap();
        let lg = op.prepare_fn(g).unwrap().eval(x).unwrap();
        let lh = op.prepare_fn(|t| a * f(t) + b * g(t)).unwrap().eval(x).unwrap();
        let scale = a.abs() * lf.abs() + b.abs() * lg.abs();
        prop_assert!((lh - (a * lf + b * lg)).abs() <= 64.0 * EPS * scale.max(1.0));
    }

    #[test]
    fn endpoint_values(spec in any_spec(20)) {
        let op = Operator::new(spec).unwrap();
        let f = op.functional_values(&Func(test_fn)).unwrap();
        let p = op.prepare_fn(test_fn).unwrap();
        let (f0, fl) = (f[0], f[f.len() - 1]);
        prop_assert!((p.eval(0.0).unwrap() - f0).abs() <= 8.0 * EPS * f0.abs().max(1.0));
        prop_assert!((p.eval(1.0).unwrap() - fl).abs() <= 8.0 * EPS * fl.abs().max(1.0));
    }

    #[test]
    fn coefficient_form_equals_direct_sum(spec in any_spec(24), x in 0.0..=1.0_f64) {
        let op = Operator::new(spec).unwrap();
        let f = op.functional_values(&Func(test_fn)).unwrap();
        let fast = op.prepare_values(&f).unwrap().eval(x).unwrap();
        let direct = op.eval_direct(&f, x).unwrap();
        let fmax = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let phi_abs: f64 = op.basis().values_direct(x).iter().map(|p| p.abs()).sum();
        let tol = 16.0 * EPS * (op.len() as f64) * fmax * phi_abs.max(1.0);
        prop_assert!((fast - direct).abs() <= tol, "fast {fast} direct {direct} tol {tol}");
    }

    #[test]
    fn applied_moments_equal_closed_forms(spec in any_spec(30), x in 0.0..=1.0_f64) {
        let op = Operator::new(spec).unwrap();
        for row in moments::table(&op, x).unwrap() {
            if let Some(c) = row.closed_form {
                prop_assert!((row.applied - c).abs() <= MOMENT_TOL, "k={} applied {} closed {c}", row.k, row.applied);
            }
        }
    }

    #[test]
    fn reductions(n in 2..=30_usize, (a, b) in stancu(), x in 0.0..=1.0_f64) {
        let ev = |s: OperatorSpec| Operator::new(s).unwrap().prepare_fn(test_fn).unwrap().eval(x).unwrap();
        let ks = ev(OperatorSpec::Ks { n, stancu_a: a, stancu_b: b });
        let bk = ev(OperatorSpec::Bk { n });
        let tol = 32.0 * EPS * (n as f64) * 4.0;
        let al = ev(OperatorSpec::AlphaBk { n, shape_alpha: 1.0, stancu_a: a, stancu_b: b });
        prop_assert!((al - ks).abs() <= tol, "alpha = 1: {} vs KS {}", al, ks);
        let la = ev(OperatorSpec::LambdaBk { n, shape_lambda: 0.0, stancu_a: a, stancu_b: b });
        prop_assert!((la - ks).abs() <= tol, "lambda = 0: {} vs KS {}", la, ks);
        let q1 = ev(OperatorSpec::QBk { n, q: 1.0 });
        prop_assert!((q1 - bk).abs() <= tol, "q = 1: {} vs BK {}", q1, bk);
        let k0 = ev(OperatorSpec::Ks { n, stancu_a: 0.0, stancu_b: 0.0 });
        prop_assert!((k0 - bk).abs() <= tol, "a = b = 0: {} vs BK {}", k0, bk);
        let bern = ev(OperatorSpec::Bernstein { n });
        let st = ev(OperatorSpec::Stancu { n, schurer_p: 0, polya: 0.0, node_beta: 0.0, node_gamma: 0.0 });
        prop_assert!((st - bern).abs() <= tol);
    }

    #[test]
    fn reflection_symmetry(n in 2..=20_usize, a in 0.0..1.0_f64, al in 0.0..=1.0_f64, u in 0.0..=1.0_f64,
                           seeds in proptest::collection::vec(0.0..=1.0_f64, 20), x in 0.0..=1.0_f64) {
        let b = 2.0 * a;
        let mut l: Vec<f64> = (0..n - 1).map(|j| {
            let bx = extended::positivity_box(n, j);
            bx.lo + seeds[j] * (bx.hi - bx.lo)
        }).collect();
        for j in 0..n - 1 { l[n - 2 - j] = l[j]; }
        let specs = vec![
            OperatorSpec::Ks { n, stancu_a: a, stancu_b: b },
            OperatorSpec::AlphaBk { n, shape_alpha: al, stancu_a: a, stancu_b: b },
            OperatorSpec::LambdaBk { n, shape_lambda: -(n as f64) + u * (n as f64 + 1.0), stancu_a: a, stancu_b: b },
            OperatorSpec::Bks { n, lambdas: l, stancu_a: a, stancu_b: b },
        ];
        for s in specs {
            let op = Operator::new(s).unwrap();
            let lf = op.prepare_fn(test_fn).unwrap().eval(x).unwrap();
            let lr = op.prepare_fn(|t| test_fn(1.0 - t)).unwrap().eval(1.0 - x).unwrap();
            prop_assert!((lf - lr).abs() <= 64.0 * EPS * (n as f64) * 4.0, "{} {lf} vs {lr}", op.spec().name());
        }
    }
}

#[test]
fn alpha_upper_bound_is_sharp() {
    for n in 2..=12 {
        let spec = OperatorSpec::AlphaBk {
            n,
            shape_alpha: 1.0 + 1e-3,
            stancu_a: 0.0,
            stancu_b: 0.0,
        };
        assert!(Operator::new(spec.clone()).is_err());
        let op = Operator::with_policy(spec, ShapePolicy::AllowNonpositive).unwrap();
        let min = probe_points()
            .iter()
            .flat_map(|&x| op.basis().values_direct(x))
            .fold(f64::INFINITY, f64::min);
        assert!(min < 0.0, "n = {n}");
        assert!(alpha::validate(n, -1e-3, false).is_err());
    }
}

#[test]
fn lambda_range_is_sharp_at_both_ends() {
    for n in 2..=12 {
        for l in [1.0 + 1e-3, -(n as f64) - 1e-3] {
            let spec = OperatorSpec::LambdaBk {
                n,
                shape_lambda: l,
                stancu_a: 0.0,
                stancu_b: 0.0,
            };
            assert!(Operator::new(spec.clone()).is_err());
            let op = Operator::with_policy(spec, ShapePolicy::AllowNonpositive).unwrap();
            let min = probe_points()
                .iter()
                .flat_map(|&x| op.basis().values_direct(x))
                .fold(f64::INFINITY, f64::min);
            assert!(min < 0.0, "n = {n}, lambda = {l}");
        }
        assert!(lambda::validate(n, -(n as f64), false).is_ok());
    }
}
