//! Oracles of the run-time dispatch, of the streamed kernel (against an independent
//! double-double pmf sum and the ratio-table kernel) and the block alignment of the window.

use super::{window, BernsteinEval, STREAM_MIN, STRIDE};

/// Many evaluation points: a golden-ratio sequence, both sides of ½, and the extremes.
fn points() -> Vec<f64> {
    let mut xs: Vec<f64> = (0..4000)
        .map(|i| ((i as f64 + 0.5) * 0.618_033_988_749_894_9).fract())
        .collect();
    let half_up = f64::from_bits(0.5_f64.to_bits() + 1);
    let half_down = f64::from_bits(0.5_f64.to_bits() - 1);
    xs.extend([
        0.0,
        1e-300,
        1e-9,
        1e-4,
        0.25,
        half_down,
        0.5,
        half_up,
        0.75,
        0.999,
        1.0 - 1e-9,
        1.0,
    ]);
    xs
}

/// Smooth (exp means on the Kantorovich cells) and rough (alternating, period-7) coefficients.
fn smooth_and_rough(n: usize) -> [Vec<f64>; 2] {
    let big = (n + 1) as f64;
    let smooth = (0..=n)
        .map(|k| big * ((k as f64 + 1.0) / big).exp() - big * (k as f64 / big).exp())
        .collect();
    let rough = (0..=n)
        .map(|k| 2.0 + if k % 2 == 0 { 1.0 } else { -0.5 } + (k % 7) as f64 / 7.0)
        .collect();
    [smooth, rough]
}

fn assert_bit_identical(p: &BernsteinEval, xs: &[f64], what: &str) {
    for &x in xs {
        let (fast, base) = (p.eval(x), p.eval_baseline(x));
        assert_eq!(
            fast.to_bits(),
            base.to_bits(),
            "{what}, x = {x:e}: {fast:e} vs {base:e}"
        );
        assert!(fast.is_finite(), "{what}, x = {x:e}");
    }
}

/// The AVX2 copy of the kernels (taken by `eval` when the CPU has AVX2) gives the same bits
/// as the baseline build (same IEEE operations in the same order per lane), for smooth and
/// rough coefficients, both windowed kernels (ratio-table and streamed, each forced on both
/// sides of its natural range) at n = 161, 1000, 10⁵, and the natural choice at n = 10⁶.
#[test]
fn dispatch_is_bit_identical_to_baseline() {
    #[cfg(target_arch = "x86_64")]
    eprintln!(
        "avx2 detected: {} (if false, both sides are the baseline build)",
        std::arch::is_x86_feature_detected!("avx2")
    );
    let xs = points();
    for &n in &[161_usize, 1000, 100_000] {
        for g in smooth_and_rough(n) {
            let p = BernsteinEval::new(g.clone());
            assert!(!p.is_streamed());
            assert_bit_identical(&p, &xs, &format!("n = {n}, natural"));
            let p = BernsteinEval::new_windowed(g, true);
            assert_bit_identical(&p, &xs, &format!("n = {n}, streamed"));
        }
    }
    let n = 1_000_000;
    for g in smooth_and_rough(n) {
        let p = BernsteinEval::new(g.clone());
        assert!(p.is_streamed());
        assert_bit_identical(&p, &xs[3600..], &format!("n = {n}, natural"));
        let p = BernsteinEval::new_windowed(g, false);
        assert_bit_identical(&p, &xs[3600..], &format!("n = {n}, ratio table"));
    }
}

// ------------------------------------------------------------- double-double pmf oracle
// Independent of the kernels (its own double-double operations, a different recurrence: the
// exact ratio b_{k+1}/b_k = (n−k)x/((k+1)(1−x)) in double-double, from the mode outwards until
// the weights fall below 1e−40 of the mode's).

#[derive(Clone, Copy)]
struct D2(f64, f64);

fn two_sum(a: f64, b: f64) -> D2 {
    let s = a + b;
    let bb = s - a;
    D2(s, (a - (s - bb)) + (b - bb))
}

fn two_prod(a: f64, b: f64) -> D2 {
    let split = |v: f64| {
        let c = 134_217_729.0 * v;
        let hi = c - (c - v);
        (hi, v - hi)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    D2(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

fn dd_add(a: D2, b: D2) -> D2 {
    let s = two_sum(a.0, b.0);
    two_sum(s.0, s.1 + a.1 + b.1)
}

fn dd_mul(a: D2, b: D2) -> D2 {
    let p = two_prod(a.0, b.0);
    two_sum(p.0, p.1 + a.0 * b.1 + a.1 * b.0)
}

fn dd_div(a: D2, b: D2) -> D2 {
    let q = a.0 / b.0;
    let r = dd_add(a, dd_mul(D2(-q, 0.0), b));
    two_sum(q, r.0 / b.0)
}

/// Σ_k G_k b_{n,k}(x) / Σ_k b_{n,k}(x) in double-double over every non-negligible k.
fn dd_pmf_sum(g: &[f64], x: f64) -> f64 {
    let n = g.len() - 1;
    let (xd, omx) = (D2(x, 0.0), two_sum(1.0, -x));
    let mode = (((n + 1) as f64 * x).floor() as usize).min(n);
    let (mut num, mut den) = (D2(g[mode], 0.0), D2(1.0, 0.0));
    let mut w = D2(1.0, 0.0);
    for k in mode..n {
        let up = dd_mul(D2((n - k) as f64, 0.0), xd);
        w = dd_div(dd_mul(w, up), dd_mul(D2((k + 1) as f64, 0.0), omx));
        num = dd_add(num, dd_mul(w, D2(g[k + 1], 0.0)));
        den = dd_add(den, w);
        if w.0 < 1e-40 {
            break;
        }
    }
    let mut w = D2(1.0, 0.0);
    for k in (1..=mode).rev() {
        let down = dd_mul(D2(k as f64, 0.0), omx);
        w = dd_div(dd_mul(w, down), dd_mul(D2((n - k + 1) as f64, 0.0), xd));
        num = dd_add(num, dd_mul(w, D2(g[k - 1], 0.0)));
        den = dd_add(den, w);
        if w.0 < 1e-40 {
            break;
        }
    }
    let q = dd_div(num, den);
    q.0 + q.1
}

/// The module doc's bound on |P̂ − P| for the streamed kernel at x, over the group-widened
/// window of `window` (B blocks) or, with `all`, over every block:
/// [(5.5 B + 104 + 2σ) u + 2^−54] · max|G|, u = 2^−53, σ = √(n y (1−y)).
fn stream_bound(g: &[f64], x: f64, all: bool) -> f64 {
    let n = g.len() - 1;
    let y = x.min(1.0 - x);
    let blocks = if all {
        (n + 1).div_ceil(32) * 4
    } else {
        let (lo, hi) = window(n, y);
        (hi / 32 - lo / 32 + 1) * 4
    };
    let sigma = (n as f64 * y * (1.0 - y)).sqrt();
    let u = f64::EPSILON / 2.0;
    let gmax = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    ((5.5 * blocks as f64 + 104.0 + 2.0 * sigma) * u + 2f64.powi(-54)) * gmax
}

/// Deterministic "random" points (a 64-bit LCG, fixed seed) plus points near 0, ½ and 1.
fn random_points(count: usize) -> Vec<f64> {
    let mut state = 0x853c_49e6_748f_ea9b_u64;
    let mut xs: Vec<f64> = (0..count)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        })
        .collect();
    let half_up = f64::from_bits(0.5_f64.to_bits() + 1);
    let half_down = f64::from_bits(0.5_f64.to_bits() - 1);
    xs.extend([
        1e-300,
        1e-12,
        1e-7,
        1e-3,
        0.499,
        half_down,
        0.5,
        half_up,
        0.501,
        0.999,
        1.0 - 1e-7,
        1.0 - 1e-12,
    ]);
    xs
}

/// The streamed kernel against the double-double pmf sum, within the derived bound, at
/// n = 161, 1000, 10⁵, 10⁶ (forced or natural) and on both sides of [`STREAM_MIN`] (where
/// `new` switches kernels: the ratio-table kernel below, checked with the same bound).
#[test]
fn streamed_kernel_matches_double_double_pmf_sum() {
    let mut worst: f64 = 0.0;
    let cases: [(usize, usize); 7] = [
        (161, 60),
        (1000, 60),
        (100_000, 12),
        (STREAM_MIN - 1, 6),
        (STREAM_MIN, 6),
        (STREAM_MIN + 37, 6),
        (1_000_000, 6),
    ];
    for (n, count) in cases {
        for g in smooth_and_rough(n) {
            let natural = BernsteinEval::new(g.clone());
            assert_eq!(natural.is_streamed(), n >= STREAM_MIN, "n = {n}");
            let forced = BernsteinEval::new_windowed(g.clone(), true);
            for &x in &random_points(count) {
                let want = dd_pmf_sum(&g, x);
                let tol = stream_bound(&g, x, false);
                for (p, what) in [(&natural, "natural"), (&forced, "streamed")] {
                    let got = p.eval(x);
                    let err = (got - want).abs();
                    assert!(
                        err <= tol,
                        "n = {n}, x = {x:e}, {what}: err {err:e} > {tol:e}"
                    );
                    worst = worst.max(err / want.abs());
                }
            }
        }
    }
    eprintln!("worst relative error of the streamed kernel vs double-double: {worst:e}");
}

/// Every term, including the zero padding past j = n (the window never reaches it for
/// n > 160, so the kernel is run over all groups): the full normalised pmf sum, for n with
/// every residue of n + 1 mod 8 and of the group length, against the double-double oracle.
#[test]
fn streamed_kernel_zero_padding_past_n() {
    for n in [161_usize, 162, 167, 168, 175, 190, 191, 192, 200, 223] {
        for g in smooth_and_rough(n) {
            let p = BernsteinEval::new_windowed(g.clone(), true);
            for x in [0.05, 0.3, 0.5, 0.7, 0.95] {
                let want = dd_pmf_sum(&g, x);
                let tol = stream_bound(&g, x, true);
                for baseline in [false, true] {
                    let got = p.eval_stream_all(x, baseline);
                    assert!(
                        (got - want).abs() <= tol,
                        "n = {n}, x = {x}: {got:e} vs {want:e}"
                    );
                }
                let (fast, base) = (p.eval_stream_all(x, false), p.eval_stream_all(x, true));
                assert_eq!(fast.to_bits(), base.to_bits(), "n = {n}, x = {x}");
            }
        }
    }
}

/// The streamed and ratio-table kernels agree within the sum of their bounds at n = 10⁶, and
/// the endpoints are exact.
#[test]
fn streamed_and_ratio_table_kernels_agree() {
    let n = 1_000_000;
    for g in smooth_and_rough(n) {
        let st = BernsteinEval::new_windowed(g.clone(), true);
        let rt = BernsteinEval::new_windowed(g.clone(), false);
        for &x in &random_points(40) {
            let tol = 2.0 * stream_bound(&g, x, false);
            let (a, b) = (st.eval(x), rt.eval(x));
            assert!((a - b).abs() <= tol, "x = {x:e}: {a:e} vs {b:e}");
        }
        assert_eq!(st.eval(0.0), g[0]);
        assert_eq!(st.eval(1.0), g[n]);
    }
}

/// The 2^e pre-scaling of the streamed tables is exact: scaling G by a power of two scales
/// P by it, bit for bit, from 2^−1000 to 2^1000 (no underflow of G/D_c, no overflow).
#[test]
fn streamed_kernel_scales_exactly_by_powers_of_two() {
    let n = 200_000;
    let [smooth, rough] = smooth_and_rough(n);
    let xs = random_points(8);
    for g in [smooth, rough] {
        let p = BernsteinEval::new(g.clone());
        assert!(p.is_streamed());
        for k in [-1000_i32, -300, 7, 300, 1000] {
            let c = 2f64.powi(k);
            let q = BernsteinEval::new(g.iter().map(|v| v * c).collect());
            for &x in &xs {
                assert_eq!(
                    (p.eval(x) * c).to_bits(),
                    q.eval(x).to_bits(),
                    "2^{k}, x = {x}"
                );
            }
        }
    }
}

/// The window starts on a block boundary and ends at a block end or at n, and contains the
/// mean n·y (the widening only adds terms).
#[test]
fn window_is_block_aligned() {
    for &n in &[161_usize, 162, 167, 168, 1000, 100_001] {
        for &y in &[0.0, 1e-12, 1e-3, 0.1, 0.3, 0.5] {
            let (lo, hi) = window(n, y);
            assert_eq!(lo % STRIDE, 0, "n = {n}, y = {y}");
            assert!(
                (hi + 1) % STRIDE == 0 || hi == n,
                "n = {n}, y = {y}: hi {hi}"
            );
            assert!(lo <= hi && hi <= n);
            let mu = n as f64 * y;
            assert!(lo as f64 <= mu && mu <= hi as f64 + 1.0, "n = {n}, y = {y}");
        }
    }
}

/// n = 10⁷ (beyond the 10⁶): finite and within the bound for windows starting at
/// j = 0 (n y ≪ 1), just above it (n y ≈ 130, 145: 0 < lo < 32 and the group widening reaches
/// down to j = 0, the worst case of the module doc) and wide (y up to ½, both orientations).
#[test]
fn streamed_kernel_at_ten_million() {
    let n = 10_000_000;
    let [smooth, rough] = smooth_and_rough(n);
    let nf = n as f64;
    let xs = [
        1e-3 / nf,
        30.0 / nf,
        100.0 / nf,
        130.0 / nf,
        145.0 / nf,
        157.0 / nf,
        200.0 / nf,
        1e4 / nf,
        0.3,
        0.5,
        1.0 - 120.0 / nf,
        1.0 - 1e-3 / nf,
    ];
    for g in [smooth, rough] {
        let p = BernsteinEval::new(g.clone());
        assert!(p.is_streamed());
        for &x in &xs {
            let (got, want) = (p.eval(x), dd_pmf_sum(&g, x));
            let tol = stream_bound(&g, x, false);
            assert!(got.is_finite(), "x = {x:e}");
            assert!((got - want).abs() <= tol, "x = {x:e}: {got:e} vs {want:e}");
        }
    }
}
