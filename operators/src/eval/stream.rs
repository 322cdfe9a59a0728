//! The streamed windowed sum for n ≥ [`STREAM_MIN`](super::STREAM_MIN): 9 bytes per term
//! (a pre-divided coefficient per term and one lane ratio per block of [`STRIDE`] terms), the
//! within-block weights computed on the fly by Horner in the numerator factors. See the
//! module doc of [`eval`](super) for the scheme, the layout and the error bound.

use super::{stride_ratio, Dd, Job, STRIDE};

/// Blocks per [`Group`]: the vector lanes of the kernel (one AVX2 register of f64).
pub(super) const GROUP: usize = 4;

// The in-group scan of `group_sum` is written out for four lanes.
const _: () = assert!(GROUP == 4);

/// Terms per [`Group`].
pub(super) const GROUP_TERMS: usize = GROUP * STRIDE;

/// Lane values: one per block of a group.
type Lanes = [f64; GROUP];

/// [`GROUP`] consecutive blocks of [`STRIDE`] terms, transposed so that position c of all
/// four blocks is one 32-byte row: `h[c][k]` = 2^e G_j / D_c(J) for j = J + c, J = STRIDE·b,
/// b = GROUP·i + k (i the group index), D_c(J) = Π_{m<c} (J+1+m) (0 past j = n); `rho[k]` =
/// ρ_J = C(n, J+STRIDE)/C(n, J) (0 once J + STRIDE > n). 288 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(super) struct Group {
    h: [Lanes; STRIDE],
    rho: Lanes,
}

/// The tables of the streamed sum: `fwd` for x ≤ ½ (G_j at j), `rev` for x > ½ (G_{n−j} at
/// j), both scaled by 2^e (so that max|2^e G| ∈ [1, 2)), and the unscaling factor 2^−e.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Stream {
    fwd: Vec<Group>,
    rev: Vec<Group>,
    down: f64,
}

/// (2^e, 2^−e) with 2^e·m ∈ [1, 2) for a finite m > 0 (e clamped to ±1000 for zero and
/// subnormal m); powers of two, so the scaling is exact.
fn pow2_scale(m: f64) -> (f64, f64) {
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i64;
    let e = if m == 0.0 || !m.is_finite() {
        0
    } else {
        (1023 - biased).clamp(-1000, 1000)
    };
    let pow = |e: i64| f64::from_bits(((1023 + e) as u64) << 52);
    (pow(e), pow(-e))
}

impl Stream {
    /// From the coefficients G_0..G_n. Each h is correctly rounded (double-double quotient),
    /// each ρ too (as in the ratio-table kernel).
    pub(super) fn new(g: &[f64]) -> Self {
        let n = g.len() - 1;
        let gmax = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let (up, down) = pow2_scale(gmax);
        let zero = Group {
            h: [[0.0; GROUP]; STRIDE],
            rho: [0.0; GROUP],
        };
        let ng = (n + 1).div_ceil(GROUP_TERMS);
        let (mut fwd, mut rev) = (vec![zero; ng], vec![zero; ng]);
        for b in 0..ng * GROUP {
            let (i, k) = (b / GROUP, b % GROUP);
            let jb = STRIDE * b;
            let rho = stride_ratio(n, jb);
            fwd[i].rho[k] = rho;
            rev[i].rho[k] = rho;
            let mut d = Dd(1.0, 0.0); // D_c(J), c = 0..STRIDE
            for c in 0..STRIDE {
                let j = jb + c;
                if j <= n {
                    fwd[i].h[c][k] = Dd(up * g[j], 0.0).div_to_f64(d);
                    rev[i].h[c][k] = Dd(up * g[n - j], 0.0).div_to_f64(d);
                }
                d = d.mul_f64((j + 1) as f64);
            }
        }
        Self { fwd, rev, down }
    }

    /// P(x), 0 < x < 1, n = `n`: the groups covering the window of [`super::window`] (widened
    /// to whole groups), summed by `sum` (the dispatched or the baseline [`group_sum`]).
    #[inline(always)]
    pub(super) fn eval(&self, n: usize, x: f64, sum: impl FnOnce(Job<'_>) -> f64) -> f64 {
        let mirrored = x > 0.5;
        let y = if mirrored { 1.0 - x } else { x }; // exact (Sterbenz)
        let s = y / (1.0 - y);
        let (lo, hi) = super::window(n, y);
        let (i0, i1) = (lo / GROUP_TERMS, hi / GROUP_TERMS);
        let groups = if mirrored { &self.rev } else { &self.fwd };
        let job = Job::Stream {
            groups: &groups[i0..=i1],
            j0: i0 * GROUP_TERMS,
            n,
            s,
        };
        sum(job) * self.down
    }
}

// Lane-wise helpers, written as plain loops over a copy (the form LLVM's SLP vectoriser turns
// into one packed operation each).
#[inline(always)]
fn mul(a: Lanes, b: Lanes) -> Lanes {
    let mut r = a;
    for k in 0..GROUP {
        r[k] = a[k] * b[k];
    }
    r
}

#[inline(always)]
fn add(a: Lanes, b: Lanes) -> Lanes {
    let mut r = a;
    for k in 0..GROUP {
        r[k] = a[k] + b[k];
    }
    r
}

#[inline(always)]
fn add_scalar(a: Lanes, b: f64) -> Lanes {
    let mut r = a;
    for k in 0..GROUP {
        r[k] = a[k] + b;
    }
    r
}

#[inline(always)]
fn sub_scalar(a: Lanes, b: f64) -> Lanes {
    let mut r = a;
    for k in 0..GROUP {
        r[k] = a[k] - b;
    }
    r
}

#[inline(always)]
fn mul_scalar(a: Lanes, b: f64) -> Lanes {
    let mut r = a;
    for k in 0..GROUP {
        r[k] = a[k] * b;
    }
    r
}

/// Σ w_j G_j / Σ w_j (times 2^e) over whole groups starting at j = `j0`, with w_{j0} = 1.
///
/// Per group, lane k holds the block J = j0 + GROUP_TERMS·i + STRIDE·k, N = n − J. With
/// a_c = fl(fl(N s) − fl(c s)) ≈ (N−c)s and d_c = J+1+c (exact), two Horner recurrences run
/// down c = STRIDE−1..0: h ← h_c + a_c·h (numerator: Σ_c h_c A_c = Σ_c G_c E_c, A_c =
/// Π_{m<c} a_m, E_c = A_c/D_c the relative weight C(n,J+c)s^c / C(n,J)) and v ← P_c + a_c·v
/// with P ← P·d_c, P_c = Π_{m=c}^{STRIDE−2} d_m (so v/P_0 = Σ_c A_c/D_c = Σ_c E_c, one
/// division per group of four blocks). The block weights W_J = w_J chain through the lanes
/// and groups by W_{J+STRIDE} = W_J·(ρ_J s^STRIDE): within a group as the exclusive products
/// [1, f_0, f_0 f_1, (f_0 f_1) f_2] of f = ρ·s^STRIDE, and w_0 ← w_0·((f_0 f_1)(f_2 f_3)) to
/// the next group. Past j = n every contribution is exactly 0: h = 0 there, the factor
/// a_{n−J} is exactly 0 (fl(N s) − fl(N s)), and ρ = 0 zeroes the following block weights.
///
/// The groups are split into two halves streamed side by side (one [`Chain`] each, stepped
/// alternately): twice the independent loads and arithmetic in flight, which measured ≈ 6 %
/// faster at n = 10⁶ than one stream (four streams were slower: register spills). The upper
/// half's weights are relative to its own first block; its sums are scaled at the end by
/// the lower half's final w₀, which is that block's weight (one more rounding).
///
/// Always inlined, so that each caller (the baseline build and the AVX2 copy of
/// `block_sum_dispatch`) gets its own code for the same IEEE operations in the same order per
/// lane; the accumulators pass through `black_box` as in [`super::block_sum`].
#[inline(always)]
pub(super) fn group_sum(groups: &[Group], j0: usize, n: usize, s: f64) -> f64 {
    let mut cs = [0.0; STRIDE];
    for (c, cc) in cs.iter_mut().enumerate() {
        *cc = c as f64 * s;
    }
    let mut sp = s; // s^STRIDE by squaring (STRIDE is a power of two)
    for _ in 0..STRIDE.trailing_zeros() {
        sp *= sp;
    }
    let k = Consts { s, sp, cs };
    let half = groups.len() / 2;
    let (lower, upper) = groups.split_at(half);
    let mut a = Chain::new(j0, n);
    let mut b = Chain::new(j0 + half * GROUP_TERMS, n);
    for (ga, gb) in lower.iter().zip(upper) {
        a.step(ga, &k);
        b.step(gb, &k);
    }
    if let Some(last) = upper.get(half) {
        b.step(last, &k);
    }
    let (a_num, a_den, b_num, b_den) = std::hint::black_box((a.num, a.den, b.num, b.den));
    let (mut tn, mut td, mut un, mut ud) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..GROUP {
        tn += a_num[k];
        td += a_den[k];
        un += b_num[k];
        ud += b_den[k];
    }
    (tn + a.w0 * un) / (td + a.w0 * ud)
}

/// Per-call constants of [`group_sum`].
struct Consts {
    s: f64,
    sp: f64,
    cs: [f64; STRIDE],
}

/// The running state of one stream of groups: N and d_0 = J+1 per lane (exact integers), the
/// first block weight w₀ of the next group and the per-lane sums.
struct Chain {
    nv: Lanes,
    dv: Lanes,
    w0: f64,
    num: Lanes,
    den: Lanes,
}

impl Chain {
    /// The state at the group whose first block starts at j (w₀ = 1).
    #[inline(always)]
    fn new(j: usize, n: usize) -> Self {
        let mut nv: Lanes = [0.0; GROUP];
        let mut dv: Lanes = [0.0; GROUP];
        for k in 0..GROUP {
            nv[k] = n as f64 - (j + STRIDE * k) as f64;
            dv[k] = (j + STRIDE * k + 1) as f64;
        }
        Self {
            nv,
            dv,
            w0: 1.0,
            num: [0.0; GROUP],
            den: [0.0; GROUP],
        }
    }

    /// One group: the two Horner recurrences, the lane weights, the sums, the chain.
    #[inline(always)]
    fn step(&mut self, grp: &Group, k: &Consts) {
        let ns = mul_scalar(self.nv, k.s);
        let mut h = grp.h[STRIDE - 1];
        let mut p: Lanes = [1.0; GROUP];
        let mut v: Lanes = [1.0; GROUP];
        for c in (0..STRIDE - 1).rev() {
            let a = sub_scalar(ns, k.cs[c]);
            p = mul(p, add_scalar(self.dv, c as f64));
            h = add(grp.h[c], mul(a, h));
            v = add(p, mul(a, v));
        }
        let mut r: Lanes = [0.0; GROUP];
        for l in 0..GROUP {
            r[l] = 1.0 / p[l];
        }
        let f = mul_scalar(grp.rho, k.sp);
        let f01 = f[0] * f[1];
        let lane_w = mul_scalar([1.0, f[0], f01, f01 * f[2]], self.w0);
        self.num = add(self.num, mul(lane_w, h));
        self.den = add(self.den, mul(lane_w, mul(v, r)));
        self.w0 *= f01 * (f[2] * f[3]);
        self.nv = sub_scalar(self.nv, GROUP_TERMS as f64);
        self.dv = add_scalar(self.dv, GROUP_TERMS as f64);
    }
}

#[cfg(test)]
impl Stream {
    /// Σ_{j=0}^{n} b_{n,j}(y) G'_j over all groups (no window): P(x) for 0 < x < 1 with every
    /// term, including the zero padding past j = n (`sum` as in [`Self::eval`]).
    pub(super) fn eval_all(&self, n: usize, x: f64, sum: impl FnOnce(Job<'_>) -> f64) -> f64 {
        let mirrored = x > 0.5;
        let y = if mirrored { 1.0 - x } else { x };
        let s = y / (1.0 - y);
        let groups = if mirrored { &self.rev } else { &self.fwd };
        sum(Job::Stream {
            groups,
            j0: 0,
            n,
            s,
        }) * self.down
    }
}
