//! Moments K(e_k; x), k = 0..4 (SPEC §2.3), computed two independent ways:
//! (a) [`applied`]: the operator applied to e_k with exact cell integrals ([`Monomial`]) through
//!     the whole prepare/evaluate path;
//! (b) [`closed_form`]: closed forms. For the Bernstein-type operators the coefficient G_j of e_k
//!     is a polynomial P(j) in the index j; with the factorial moments Σ_j β_j(x) j^{(r)}
//!     (= d^{(r)} x^r for Bernstein of degree d, d^{(r)} Π_{v<r}(x+va)/(1+va) for Pólya) and
//!     Stirling numbers of the second kind, Σ_j β_j P(j) is a closed polynomial in x. This gives
//!     the SPEC formulas for KS (e0..e3, and e4), α-BK (e1, e2, and beyond), λ-BK (e1 with the
//!     boundary terms x^{n+1}, (1−x)^{n+1}), Bernstein and Stancu–Pólya–Schurer. BKS uses the
//!     SPEC's Σ_j b_{j,n}(x) G_j[e_k] with F_j[e_k] = Δ_{j,k}/((k+1)N^k). q-BK: the q-cell
//!     mean of t^k is a polynomial in [j]_q, and Phillips' q-difference form of the q-Bernstein
//!     basis gives its power moments in closed form ([`qbk_moment`]), for every k.

use crate::basis::{bernstein, binom, extended};
use crate::error::{check_x, Result};
use crate::functional::{q_int, Monomial};
use crate::operator::{Operator, OperatorSpec};

/// Highest moment order reported by [`table`].
pub const MAX_K: u32 = 4;

/// (a) K(e_k; x) by applying the operator to e_k (exact cell means).
pub fn applied(op: &Operator, k: u32, x: f64) -> Result<f64> {
    check_x(x)?;
    op.prepare(&Monomial { k, shift: 0.0 })?.eval(x)
}

/// Central moment K((t − x)^k; x) by applying the operator to (t − x)^k (exact cell means).
pub fn central_applied(op: &Operator, k: u32, x: f64) -> Result<f64> {
    check_x(x)?;
    op.prepare(&Monomial { k, shift: x })?.eval(x)
}

/// One row of the moment table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentRow {
    /// Order k.
    pub k: u32,
    /// (a) applied.
    pub applied: f64,
    /// (b) closed form (None where none is implemented: q-BK k ≥ 3).
    pub closed_form: Option<f64>,
}

/// K(e_k; x), k = 0..=[`MAX_K`], applied and closed form.
pub fn table(op: &Operator, x: f64) -> Result<Vec<MomentRow>> {
    (0..=MAX_K)
        .map(|k| {
            Ok(MomentRow {
                k,
                applied: applied(op, k, x)?,
                closed_form: closed_form(op, k, x)?,
            })
        })
        .collect()
}

/// The second central moment μ2(x) in closed form: SPEC's
/// [n x(1−x) + ((β+1)x − a − ½)² + 1/12]/N² for BK/KS, otherwise e2 − 2x e1 + x² from the closed
/// forms (None if unavailable).
pub fn central2_closed_form(op: &Operator, x: f64) -> Result<Option<f64>> {
    check_x(x)?;
    let ks = match op.spec() {
        OperatorSpec::Bk { n } => Some((*n, 0.0, 0.0)),
        OperatorSpec::Ks {
            n,
            stancu_a,
            stancu_b,
        } => Some((*n, *stancu_a, *stancu_b)),
        _ => None,
    };
    if let Some((n, a, b)) = ks {
        let nf = n as f64;
        let big_n = nf + b + 1.0;
        let t = (b + 1.0) * x - a - 0.5;
        return Ok(Some(
            (nf * x * (1.0 - x) + t * t + 1.0 / 12.0) / (big_n * big_n),
        ));
    }
    let e1 = closed_form(op, 1, x)?;
    let e2 = closed_form(op, 2, x)?;
    Ok(match (e1, e2) {
        (Some(e1), Some(e2)) => Some(e2 - 2.0 * x * e1 + x * x),
        _ => None,
    })
}

// ---------------------------------------------------------------- polynomials in j

type Poly = Vec<f64>;

fn p_add(a: &Poly, b: &Poly) -> Poly {
    let mut c = vec![0.0; a.len().max(b.len())];
    for (i, v) in a.iter().enumerate() {
        c[i] += v;
    }
    for (i, v) in b.iter().enumerate() {
        c[i] += v;
    }
    c
}
fn p_scale(a: &Poly, s: f64) -> Poly {
    a.iter().map(|v| v * s).collect()
}
fn p_mul(a: &Poly, b: &Poly) -> Poly {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, u) in a.iter().enumerate() {
        for (j, v) in b.iter().enumerate() {
            c[i + j] += u * v;
        }
    }
    c
}
/// p(j + c).
fn p_shift(a: &Poly, c: f64) -> Poly {
    let mut r: Poly = vec![0.0];
    for &coef in a.iter().rev() {
        r = p_add(&p_mul(&r, &vec![c, 1.0]), &vec![coef]);
    }
    r
}
fn p_eval(a: &Poly, j: f64) -> f64 {
    a.iter().rev().fold(0.0, |s, c| s * j + c)
}
/// ((j + c)/s)^k.
fn p_affine_pow(c: f64, s: f64, k: u32) -> Poly {
    let base = vec![c / s, 1.0 / s];
    (0..k).fold(vec![1.0], |acc, _| p_mul(&acc, &base))
}

/// Stirling numbers of the second kind S(i, r), i, r ≤ deg.
fn stirling2(deg: usize) -> Vec<Vec<f64>> {
    let mut s = vec![vec![0.0; deg + 1]; deg + 1];
    s[0][0] = 1.0;
    for i in 1..=deg {
        for r in 1..=i {
            s[i][r] = s[i - 1][r - 1] + r as f64 * s[i - 1][r];
        }
    }
    s
}

/// Σ_j β_j(x) P(j) given the factorial moments M_r = Σ_j β_j(x) j^{(r)}.
fn combine(p: &Poly, m: impl Fn(usize) -> f64) -> f64 {
    let deg = p.len() - 1;
    let s = stirling2(deg);
    let mut total = 0.0;
    for r in 0..=deg {
        let c: f64 = p.iter().zip(&s).skip(r).map(|(pi, si)| pi * si[r]).sum();
        if c != 0.0 {
            total += c * m(r);
        }
    }
    total
}

/// Factorial moments of the Bernstein (a = 0) or Pólya basis of degree d at x.
fn factorial_moment(d: usize, a: f64, x: f64, r: usize) -> f64 {
    (0..r)
        .map(|v| (d as f64 - v as f64) * (x + v as f64 * a) / (1.0 + v as f64 * a))
        .product()
}

/// KS cell mean of e_k as a polynomial in the cell index j:
/// Σ_{i=0}^{k} C(k+1,i)(j+a)^i / ((k+1)N^k).
fn ks_poly(k: u32, a: f64, big_n: f64) -> Poly {
    let mut p: Poly = vec![0.0];
    for i in 0..=k {
        let term = p_affine_pow(a, 1.0, i);
        p = p_add(&p, &p_scale(&term, binom(k as i64 + 1, i as i64)));
    }
    p_scale(&p, 1.0 / ((k + 1) as f64 * big_n.powi(k as i32)))
}

/// (b) K(e_k; x) in closed form (see the module docs). `Ok(None)` is reserved for an operator
/// without a closed form (every operator of SPEC §2 has one for every k).
pub fn closed_form(op: &Operator, k: u32, x: f64) -> Result<Option<f64>> {
    check_x(x)?;
    if k == 0 {
        return Ok(Some(1.0));
    }
    let bern = |d: usize| move |r: usize| factorial_moment(d, 0.0, x, r);
    Ok(match op.spec() {
        OperatorSpec::Bernstein { n } => Some(combine(&p_affine_pow(0.0, *n as f64, k), bern(*n))),
        OperatorSpec::Stancu {
            n,
            schurer_p,
            polya,
            node_beta,
            node_gamma,
        } => {
            let p = p_affine_pow(*node_beta, *n as f64 + node_gamma, k);
            let d = n + schurer_p;
            Some(combine(&p, |r| factorial_moment(d, *polya, x, r)))
        }
        OperatorSpec::Bk { n } => Some(combine(&ks_poly(k, 0.0, *n as f64 + 1.0), bern(*n))),
        OperatorSpec::Ks {
            n,
            stancu_a,
            stancu_b,
        } => Some(combine(
            &ks_poly(k, *stancu_a, *n as f64 + stancu_b + 1.0),
            bern(*n),
        )),
        OperatorSpec::AlphaBk {
            n,
            shape_alpha: al,
            stancu_a,
            stancu_b,
        } => {
            let nf = *n as f64;
            let f = ks_poly(k, *stancu_a, nf + stancu_b + 1.0);
            let d = nf * (nf - 1.0);
            // ((n−j)(n−j−1) + j(j−1))/(n(n−1)) and j(n−j)/(n(n−1)) as polynomials in j.
            let mid = vec![nf * (nf - 1.0) / d, (-2.0 * nf) / d, 2.0 / d];
            let side = vec![0.0, nf / d, -1.0 / d];
            let nb = p_add(&p_shift(&f, -1.0), &p_shift(&f, 1.0));
            let g = p_add(
                &p_scale(&f, *al),
                &p_scale(&p_add(&p_mul(&f, &mid), &p_mul(&nb, &side)), 1.0 - al),
            );
            Some(combine(&g, bern(*n)))
        }
        OperatorSpec::LambdaBk {
            n,
            shape_lambda: l,
            stancu_a,
            stancu_b,
        } => {
            let nf = *n as f64;
            let f = ks_poly(k, *stancu_a, nf + stancu_b + 1.0);
            let fm = p_shift(&f, -1.0);
            let d = nf * nf - 1.0;
            // H(j) = ((n+1−j)F(j) + j F(j−1))/(n+1) + λ(n−2j+1)/(n²−1)(F(j) − F(j−1)).
            let elev = p_scale(
                &p_add(
                    &p_mul(&f, &vec![nf + 1.0, -1.0]),
                    &p_mul(&fm, &vec![0.0, 1.0]),
                ),
                1.0 / (nf + 1.0),
            );
            let diff = p_add(&f, &p_scale(&fm, -1.0));
            let lam = p_mul(&diff, &vec![l * (nf + 1.0) / d, -2.0 * l / d]);
            let h = p_add(&elev, &lam);
            let generic = combine(&h, bern(n + 1));
            // The generic λ term does not apply at j = 0 and j = n+1.
            let c0 = l * (nf + 1.0) / d * (p_eval(&f, 0.0) - p_eval(&f, -1.0));
            let c1 = -l * (nf + 1.0) / d * (p_eval(&f, nf + 1.0) - p_eval(&f, nf));
            Some(generic - (1.0 - x).powi(*n as i32 + 1) * c0 - x.powi(*n as i32 + 1) * c1)
        }
        OperatorSpec::Bks {
            n,
            lambdas,
            stancu_a: a,
            stancu_b: b,
        } => {
            let n = *n;
            let big_n = n as f64 + b + 1.0;
            // F_j[e_k] = Δ_{j,k}/((k+1)N^k), Δ_{j,k} = (u+1)^{k+1} − u^{k+1} = Σ_{i≤k} C(k+1,i) u^i
            // with u = j + a ≥ 0: a sum of nonnegative terms (the difference of the two powers
            // would cancel ≈ log10(j) digits at large j).
            let coef: Vec<f64> = (0..=k).map(|i| binom(k as i64 + 1, i as i64)).collect();
            let scale = 1.0 / ((k + 1) as f64 * big_n.powi(k as i32));
            let fj = |j: usize| {
                let u = j as f64 + a;
                coef.iter().rev().fold(0.0, |s, c| s * u + c) * scale
            };
            let nf = n as f64;
            let m = n / 2;
            let start = if n % 2 == 0 { m } else { m + 1 };
            let mut bv = vec![0.0; n + 1];
            bernstein::values_into(n, x, &mut bv);
            // G_j = F_j + c_j (F_{j−1} − F_j) [1 ≤ j ≤ m] + c'_j (F_{j+1} − F_j) [start ≤ j < n],
            // c_j = j/n − λ_{j−1}/C(n,j), c'_j = (n−j)/n − λ_{j−1}/C(n,j) (C(n−1,j−1)/C(n,j) = j/n,
            // C(n−1,j)/C(n,j) = (n−j)/n), the shape terms finite for every n: O(n) in all.
            let mut g: Vec<f64> = (0..=n).map(fj).collect();
            let f = g.clone();
            extended::shape_terms(n, lambdas, |j, r| {
                if j <= m {
                    g[j] += (j as f64 / nf - r) * (f[j - 1] - f[j]);
                }
                if j >= start {
                    g[j] += ((nf - j as f64) / nf - r) * (f[j + 1] - f[j]);
                }
            });
            Some(bv.iter().zip(&g).map(|(b, g)| b * g).sum())
        }
        OperatorSpec::QBk { n, q } => Some(qbk_moment(*n, *q, k, x)),
        _ => None,
    })
}

/// q-BK closed form of K(e_m; x) (SPEC §2.2 item 3, §2.3), for any m.
///
/// The ordinary mean of t^m over the q-cell [u, v] = [[j]/[n+1], [j+1]/[n+1]] is
/// Σ_{i=0}^{m} v^i u^{m−i}/(m+1), and with [j+1] = 1 + q[j] it is the polynomial
/// P_m(K) = Σ_{i=0}^{m} (1 + qK)^i K^{m−i} / ((m+1)[n+1]^m) in K = [j]_q. The power moments of
/// the q-Bernstein basis p_{n,j}(q; x) = [n j]_q x^j Π_{s<n−j}(1 − q^s x) follow from Phillips'
/// expansion Σ_j f_j p_{n,j}(q; x) = Σ_r [n r]_q Δ_q^r f_0 x^r with
/// Δ_q^r f_0 = q^{r(r−1)/2} [r]_q! f[y_0, …, y_r] on the nodes y_j = [j]_q; for f(y) = y^d the
/// divided difference is the complete homogeneous symmetric polynomial h_{d−r}(y_0, …, y_r), so
/// T_d(x) = Σ_j p_{n,j}(q; x) [j]_q^d = Σ_{r=0}^{min(d,n)} q^{r(r−1)/2} [n][n−1]…[n−r+1]
/// h_{d−r}([0], …, [r]) x^r, and K(e_m; x) = Σ_d c_d T_d(x) with P_m(K) = Σ_d c_d K^d.
/// For q = 1 this is the BK closed form. Every term is ≥ 0 for x ∈ [0, 1], q ∈ (0, 1]: no
/// cancellation.
pub fn qbk_moment(n: usize, q: f64, m: u32, x: f64) -> f64 {
    let m = m as usize;
    let qi = |k: usize| q_int(k, q);
    // c_d: coefficients of P_m(K) in K.
    let mut c = vec![0.0; m + 1];
    for i in 0..=m {
        for l in 0..=i {
            c[m - i + l] += binom(i as i64, l as i64) * q.powi(l as i32);
        }
    }
    let scale = 1.0 / ((m + 1) as f64 * qi(n + 1).powi(m as i32));
    // h[d][r] = h_d([0], …, [r]) for d ≤ m, r ≤ m: h_0 = 1, h_d(y_0) = 0 (y_0 = 0),
    // h_d(y_0..y_r) = h_d(y_0..y_{r−1}) + y_r h_{d−1}(y_0..y_r).
    let mut h = vec![vec![0.0; m + 1]; m + 1];
    h[0].fill(1.0);
    for d in 1..=m {
        for r in 1..=m {
            h[d][r] = h[d][r - 1] + qi(r) * h[d - 1][r];
        }
    }
    let mut total = 0.0;
    for (d, cd) in c.iter().enumerate() {
        let mut t = 0.0;
        let mut falling = 1.0; // [n][n−1]…[n−r+1]
        for r in 0..=d.min(n) {
            if r > 0 {
                falling *= qi(n - r + 1);
            }
            let qpow = q.powi((r * r.saturating_sub(1) / 2) as i32);
            t += qpow * falling * h[d - r][r] * x.powi(r as i32);
        }
        total += cd * t;
    }
    total * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q-BK closed forms k = 0..4 = the operator applied to e_k (exact q-cell means), over a
    /// grid of n, q and x; and q = 1 gives the BK closed form.
    #[test]
    fn qbk_closed_forms_match_applied_moments() {
        for n in [1_usize, 2, 3, 5, 6, 11, 40] {
            for q in [0.05, 0.3, 0.6, 0.9, 0.999, 1.0] {
                let op = Operator::new(OperatorSpec::QBk { n, q }).unwrap();
                let bk = Operator::new(OperatorSpec::Bk { n }).unwrap();
                for i in 0..=20 {
                    let x = i as f64 / 20.0;
                    for k in 0..=MAX_K {
                        let a = applied(&op, k, x).unwrap();
                        let c = closed_form(&op, k, x).unwrap().unwrap();
                        assert!(
                            (a - c).abs() <= 1e-13,
                            "n={n} q={q} x={x} k={k}: {a} vs {c}"
                        );
                        if q == 1.0 {
                            let b = closed_form(&bk, k, x).unwrap().unwrap();
                            assert!((b - c).abs() <= 1e-13, "q = 1 vs BK: {b} vs {c}");
                        }
                    }
                }
            }
        }
    }
}
