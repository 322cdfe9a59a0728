//! Shape-parameter optimisation (SPEC §2.4, issue 6): the LP/QP optimum is never worse than the
//! paper's parameters on the same grid, lies inside the positivity box, agrees with a
//! brute-force search for the one-parameter families, and the affine model is the operator.

use bks_operators::optimize::{
    bks_paper_like, optimize_shape, AffineResidual, BksPaperLike, LambdaRange, Objective,
    OptimizeError, ShapeFamily, ShapeProblem, SolveOptions, DEFAULT_TOLERANCE,
};
use bks_operators::{Func, Interval, Operator, ShapePolicy};
use proptest::prelude::*;

fn grid(m: usize) -> Vec<f64> {
    (0..m).map(|i| i as f64 / (m - 1) as f64).collect()
}

/// True max error of the operator `spec` (any policy) for f on `g`, straight from the
/// operators API (independent of the optimiser's affine model).
fn true_error(pb: &ShapeProblem, theta: &[f64], f: &dyn Fn(f64) -> f64, g: &[f64]) -> f64 {
    let op = Operator::with_policy(pb.spec(theta), ShapePolicy::AllowNonpositive).unwrap();
    let p = op.prepare_fn(f).unwrap();
    g.iter()
        .map(|&x| (p.eval(x).unwrap() - f(x)).abs())
        .fold(0.0, f64::max)
}

/// Rounding bound of the model against the operator: each Bernstein coefficient is a sum of
/// O(1) terms with coefficients ≤ 2 (SPEC §2.2 item 6) and evaluation costs O(n ε) Σ b|G|,
/// so |model − operator| ≤ C n ε max|F| (1 + ‖u‖₁), C = 16.
fn model_tol(n: usize, fmax: f64, u1: f64) -> f64 {
    16.0 * n as f64 * f64::EPSILON * fmax.max(1.0) * (1.0 + u1)
}

/// Slack of an interior-point optimum: clarabel stops when the gap is within
/// tol·(1 + |objective|) and the constraints within tol·(1 + ‖b‖∞); a factor 10 covers the
/// projection into the box and the equilibration's rescaling.
fn solver_tol(scale: f64) -> f64 {
    10.0 * DEFAULT_TOLERANCE * (1.0 + scale)
}

#[test]
fn affine_model_is_the_operator() {
    let f = |x: f64| (10.0 * x).sin() + x * x;
    let g = grid(257);
    for (family, n, theta) in [
        (ShapeFamily::AlphaBk, 7, vec![0.3]),
        (ShapeFamily::AlphaBk, 7, vec![-2.5]),
        (ShapeFamily::LambdaBk, 9, vec![-4.0]),
        (ShapeFamily::LambdaBk, 9, vec![3.0]),
        (ShapeFamily::Bks, 6, vec![-2.0, 4.0, 5.5, 4.0, -2.0]),
        (ShapeFamily::Bks, 7, vec![-3.0, 7.0, -1.0, 2.0, 12.0, 0.5]),
        (
            ShapeFamily::Bks,
            40,
            bks_paper_like(40, BksPaperLike::BoxFraction),
        ),
    ] {
        let pb = ShapeProblem::new(family, n).unwrap().with_stancu(0.2, 0.5);
        let model = AffineResidual::new(&pb, &Func(f), &g).unwrap();
        let r = model.residual(&theta);
        let op = Operator::with_policy(pb.spec(&theta), ShapePolicy::AllowNonpositive).unwrap();
        let p = op.prepare_fn(f).unwrap();
        let u1: f64 = theta
            .iter()
            .zip(model.scale())
            .map(|(t, s)| (t / s).abs())
            .sum();
        let fmax = model
            .functional_values()
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let tol = model_tol(op.degree(), fmax, u1);
        for (&x, rg) in g.iter().zip(&r) {
            let want = p.eval(x).unwrap() - f(x);
            assert!(
                (rg - want).abs() <= tol,
                "{family:?} n={n} x={x}: model {rg} vs operator {want} (tol {tol})"
            );
        }
    }
}

fn brute_force(family: ShapeFamily, n: usize, f: &dyn Fn(f64) -> f64) {
    let g = grid(401);
    let pb = ShapeProblem::new(family, n).unwrap();
    let opt = optimize_shape(&pb, &Func(f), &g, &SolveOptions::default()).unwrap();
    let b = pb.bounds()[0];
    let steps = 2000;
    let h = (b.hi - b.lo) / steps as f64;
    let errs: Vec<f64> = (0..=steps)
        .map(|k| true_error(&pb, &[b.lo + k as f64 * h], f, &g))
        .collect();
    let (kbest, ebest) =
        errs.iter().enumerate().fold(
            (0, f64::INFINITY),
            |(kb, eb), (k, &e)| if e < eb { (k, e) } else { (kb, eb) },
        );
    let theta_bf = b.lo + kbest as f64 * h;
    // Lipschitz constant of E(θ) = max_g |r_g(θ)|: |∂r_g/∂θ| = |L_hi f − L_lo f|/(hi − lo).
    let lip = {
        let (lo, hi) = (
            Operator::new(pb.spec(&[b.lo]))
                .unwrap()
                .prepare_fn(f)
                .unwrap(),
            Operator::new(pb.spec(&[b.hi]))
                .unwrap()
                .prepare_fn(f)
                .unwrap(),
        );
        g.iter()
            .map(|&x| (hi.eval(x).unwrap() - lo.eval(x).unwrap()).abs())
            .fold(0.0, f64::max)
            / (b.hi - b.lo)
    };
    let e_lp = true_error(&pb, &opt.params, f, &g);
    let tol = solver_tol(ebest);
    // The LP is at least as good as every grid point ...
    assert!(
        e_lp <= ebest + tol,
        "{family:?}: LP {e_lp} > brute force {ebest}"
    );
    // ... and the grid's best is within one Lipschitz step of the LP's value.
    assert!(
        ebest <= e_lp + lip * h + tol,
        "{family:?}: brute {ebest} vs LP {e_lp}"
    );
    // E is convex; when the grid minimum is strict the minimiser lies within one step.
    let strict = (kbest == 0 || errs[kbest - 1] > ebest + tol)
        && (kbest == steps || errs[kbest + 1] > ebest + tol);
    if strict {
        assert!(
            (opt.params[0] - theta_bf).abs() <= h * (1.0 + 1e-9),
            "{family:?}: LP θ = {} vs brute-force θ = {theta_bf} (step {h})",
            opt.params[0]
        );
    }
    eprintln!(
        "{family:?} n={n}: LP θ = {:.6} E = {e_lp:.8}; brute θ = {theta_bf:.6} E = {ebest:.8} \
         (step {h:.2e}, strict {strict})",
        opt.params[0]
    );
}

#[test]
fn lp_agrees_with_brute_force_alpha_bk() {
    brute_force(ShapeFamily::AlphaBk, 6, &|x: f64| (10.0 * x).sin());
    brute_force(ShapeFamily::AlphaBk, 40, &|x: f64| (x - 0.5).abs());
    brute_force(ShapeFamily::AlphaBk, 12, &f64::exp);
}

#[test]
fn lp_agrees_with_brute_force_lambda_bk() {
    brute_force(ShapeFamily::LambdaBk, 6, &|x: f64| (10.0 * x).sin());
    brute_force(ShapeFamily::LambdaBk, 40, &|x: f64| {
        (2.0 * std::f64::consts::PI * x).sin()
    });
    brute_force(ShapeFamily::LambdaBk, 9, &f64::exp);
}

#[test]
fn empty_box_is_infeasible() {
    let pb = ShapeProblem::new(ShapeFamily::LambdaBk, 6)
        .unwrap()
        .with_bounds(vec![Interval::closed(0.5, -0.5)])
        .unwrap();
    let r = optimize_shape(&pb, &Func(f64::exp), &grid(51), &SolveOptions::default());
    assert!(matches!(r, Err(OptimizeError::Infeasible { .. })), "{r:?}");
}

#[test]
fn bounds_outside_the_positivity_box_are_rejected() {
    let pb = ShapeProblem::new(ShapeFamily::AlphaBk, 6).unwrap();
    let r = pb.with_bounds(vec![Interval::closed(-0.1, 1.0)]);
    assert!(
        matches!(r, Err(OptimizeError::BoundsOutsideBox { index: 0, .. })),
        "{r:?}"
    );
    assert!(matches!(
        ShapeProblem::new(ShapeFamily::Bks, 1),
        Err(OptimizeError::Operator(_))
    ));
}

#[test]
fn bad_grids_are_rejected() {
    let pb = ShapeProblem::new(ShapeFamily::AlphaBk, 6).unwrap();
    let o = SolveOptions::default();
    assert!(matches!(
        optimize_shape(&pb, &Func(f64::exp), &[], &o),
        Err(OptimizeError::EmptyGrid)
    ));
    assert!(matches!(
        optimize_shape(&pb, &Func(f64::exp), &[0.0, 1.5], &o),
        Err(OptimizeError::Operator(_))
    ));
    assert!(matches!(
        optimize_shape(&pb, &Func(f64::exp), &[f64::NAN], &o),
        Err(OptimizeError::Operator(_))
    ));
}

#[test]
fn literature_range_is_respected() {
    let pb = ShapeProblem::new(ShapeFamily::LambdaBk, 20)
        .unwrap()
        .with_lambda_range(LambdaRange::Literature);
    let opt = optimize_shape(
        &pb,
        &Func(|x: f64| (10.0 * x).sin()),
        &grid(201),
        &SolveOptions::default(),
    )
    .unwrap();
    assert!((-1.0..=1.0).contains(&opt.params[0]), "{:?}", opt.params);
}

#[test]
fn bks_paper_like_vectors_are_inside_the_box_and_symmetric() {
    assert_eq!(
        bks_paper_like(6, BksPaperLike::BoxFraction),
        vec![-2.0, 4.0, 5.5, 4.0, -2.0]
    );
    assert_eq!(
        bks_paper_like(6, BksPaperLike::Zero),
        vec![-2.0, 4.0, 5.5, 4.0, -2.0]
    );
    for n in 2..60 {
        let pb = ShapeProblem::new(ShapeFamily::Bks, n).unwrap();
        for choice in [BksPaperLike::BoxFraction, BksPaperLike::Zero] {
            let l = bks_paper_like(n, choice);
            assert!(pb.contains(&l), "n={n} {choice:?}: {l:?}");
            assert!(Operator::new(pb.spec(&l)).is_ok());
            for j in 0..l.len() {
                let (a, b) = (l[j], l[l.len() - 1 - j]);
                // The box is mirror symmetric up to the sign convention of the upper half
                // (SPEC §2.2 item 6: [−C(n−1,j+1), C(n−1,j)] ↔ [−C(n−1,j'), C(n−1,j'+1)]).
                assert!(
                    (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                    "n={n} j={j}: {a} vs {b}"
                );
            }
        }
    }
}

fn family_strategy() -> impl Strategy<Value = ShapeFamily> {
    prop_oneof![
        Just(ShapeFamily::AlphaBk),
        Just(ShapeFamily::LambdaBk),
        Just(ShapeFamily::Bks)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The optimum is never worse than the paper's parameters on the same grid, and lies
    /// inside the positivity box (both objectives).
    #[test]
    fn optimum_never_worse_than_paper_and_inside_box(
        family in family_strategy(),
        n in 2usize..16,
        w in 1.0f64..20.0,
        phase in 0.0f64..6.3,
        c in -2.0f64..2.0,
        a in 0.0f64..0.5,
        least_squares in proptest::bool::ANY,
    ) {
        let f = move |x: f64| (w * x + phase).sin() + c * x * x;
        let g = grid(301);
        let pb = ShapeProblem::new(family, n).unwrap().with_stancu(a, a + 0.25);
        let objective = if least_squares { Objective::LeastSquares } else { Objective::MaxAbs };
        let opt = optimize_shape(&pb, &Func(f), &g, &SolveOptions::with_objective(objective)).unwrap();
        prop_assert!(pb.contains(&opt.params), "{:?} outside {:?}", opt.params, pb.bounds());
        prop_assert!(Operator::new(opt.spec.clone()).is_ok());
        let paper = pb.paper_params(BksPaperLike::BoxFraction);
        let op = Operator::new(pb.spec(&paper)).unwrap();
        let p = op.prepare_fn(f).unwrap();
        let res: Vec<f64> = g.iter().map(|&x| p.eval(x).unwrap() - f(x)).collect();
        let e_max = res.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
        let e_rms = (res.iter().map(|r| r * r).sum::<f64>() / g.len() as f64).sqrt();
        match objective {
            Objective::MaxAbs => prop_assert!(
                opt.max_abs_error <= e_max + solver_tol(e_max),
                "max: optimum {} > paper {}", opt.max_abs_error, e_max
            ),
            // The QP's gap bounds the mean *square*: rms* ≤ √(rms² + gap) ≤ rms + √gap.
            Objective::LeastSquares => prop_assert!(
                opt.rms_error <= e_rms + solver_tol(e_rms).sqrt(),
                "rms: optimum {} > paper {}", opt.rms_error, e_rms
            ),
        }
    }
}

/// At x = 0 and x = 1 every shape gives L_θ f = F_0 and F_n (the first and last Bernstein
/// coefficients are untouched by θ: SPEC §2.2 item 6, G_0 = F_0, G_n = F_n; λ-BK's degree-n+1
/// form likewise), so no shape can beat the endpoint floor max(|F_0 − f(0)|, |F_n − f(1)|).
#[test]
fn optimum_respects_the_shape_independent_endpoint_floor() {
    let g = grid(501);
    for (f, a, b) in [
        (f64::exp as fn(f64) -> f64, 0.0, 0.0),
        (|x: f64| (10.0 * x).sin(), 0.5, 0.7),
        (|x: f64| (x - 0.5).abs(), 0.0, 0.0),
    ] {
        for family in [
            ShapeFamily::AlphaBk,
            ShapeFamily::LambdaBk,
            ShapeFamily::Bks,
        ] {
            for n in [6usize, 15] {
                let pb = ShapeProblem::new(family, n).unwrap().with_stancu(a, b);
                let opt = optimize_shape(&pb, &Func(f), &g, &SolveOptions::default()).unwrap();
                let op = Operator::new(pb.spec(&opt.params)).unwrap();
                let v = op.functional_values(&Func(f)).unwrap();
                let floor = (v[0] - f(0.0)).abs().max((v[v.len() - 1] - f(1.0)).abs());
                assert!(
                    opt.max_abs_error >= floor * (1.0 - 1e-12),
                    "{family:?} n={n}: optimum {} below the endpoint floor {floor}",
                    opt.max_abs_error
                );
            }
        }
    }
}
