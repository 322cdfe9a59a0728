//! Fast evaluation of a polynomial in Bernstein form P(x) = Σ_{k=0}^{n} G_k b_{n,k}(x),
//! b_{n,k}(x) = C(n,k) x^k (1−x)^{n−k} (SPEC §2, the coefficient form of SPEC §2.2 item 6;
//! issue 2 item 4). [`Prepared`](crate::Prepared) uses it for every Bernstein-family operator.
//!
//! All schemes first mirror x > ½ to y = 1 − x (exact, Sterbenz) with the coefficients read in
//! reverse order, so that s = y/(1−y) ≤ 1 and no weight grows without bound.
//!
//! * n ≤ [`HORNER_MAX`]: Schumaker–Volk — Horner in s on the pre-scaled coefficients
//!   C(n,k)G_k, times (1−y)^n. The dependency chain is cut to ⌈(n+1)/[`LANES`]⌉ steps by
//!   [`LANES`] interleaved chains in s^LANES (coefficients padded with zeros to a multiple of
//!   [`LANES`], both orientations stored, so the x ≤ ½ / x > ½ choice is a slice offset, not a
//!   code path). Every term is bounded by C(n,k)|G_k| ≤ 2^n max|G|; the error is O(n ε)
//!   Σ_k b_{n,k}|G_k|.
//! * n > [`HORNER_MAX`]: a truncated, normalised pmf sum over the window of [`window`] (a
//!   Bernstein-inequality bound, see there): with the relative weights w_{j+1} = w_j r_j,
//!   r_j = (n−j)/(j+1)·s, P = Σ w_j G_j / Σ w_j over the window (partition of unity makes the
//!   normaliser free and removes any need for the absolute size of b_{n,j}). Two kernels
//!   compute it; both treat the window in blocks of [`STRIDE`] indices J = STRIDE·b and chain
//!   the block weights with the tabulated lane ratio ρ_j = Π_{i<STRIDE} (n−j−i)/(j+1+i)
//!   = C(n, j+STRIDE)/C(n, j) (correctly rounded via a double-double quotient in `prepare`;
//!   0 once j + STRIDE > n): w_{j+STRIDE} = w_j ρ_j s^STRIDE. They differ in how much they
//!   read per term.
//!
//!   **Ratio-table kernel** (HORNER_MAX < n < [`STREAM_MIN`]). The serial multiply chain is
//!   broken into [`STRIDE`] independent lanes: lane c holds the weights of j ≡ c (mod STRIDE)
//!   and steps with its own ρ_j, tabulated for every j. The window is widened to whole blocks
//!   and the data of a block — its [`STRIDE`] coefficients, then its [`STRIDE`] ratios, 128
//!   bytes on two cache lines — is stored contiguously, twice: once forward, (G_j, ρ_j), for
//!   x ≤ ½, and once mirrored, (G_{n−j}, ρ_j), for x > ½ (32 bytes per coefficient in all,
//!   zero-padded past j = n). Either orientation is one forward stream with no in-register
//!   reversal, and the hot loop has no division, no branch, no bounds check and no tail: 16
//!   bytes and ≈ 1.25 vector operations per term, compute-bound while the touched tables fit
//!   in L2. The lane prefix weights at the block-aligned window edge are exact-ratio
//!   products (w_lo = 1).
//!
//!   **Streamed kernel** (n ≥ [`STREAM_MIN`]). At n = 10⁶ the window averages ≈ 7000 terms per
//!   point (x uniform), read from L3, and 16 bytes per term make the ratio-table loop
//!   bandwidth-bound. The streamed kernel reads 9 bytes per term: per term only
//!   h_j = 2^e G_j / D_c(J), j = J + c, D_c(J) = Π_{m<c} (J+1+m) (x-independent, correctly
//!   rounded in `prepare`; 2^e, a power of two with max|2^e G| ∈ [1, 2), keeps G/D_c clear of
//!   underflow and is undone exactly at the end), and per block only ρ_J. The relative weights
//!   inside a block, E_c = C(n,J+c) s^c / C(n,J) = A_c/D_c with A_c = Π_{m<c} a_m,
//!   a_m = (N−m)s, N = n − J, are computed on the fly by two Horner recurrences down
//!   c = STRIDE−1..0 (no division per term): h ← h_c + a_c·h gives Σ_c G_c E_c, and
//!   v ← P_c + a_c·v with P_c = Π_{m=c}^{STRIDE−2} d_m, d_m = J+1+m, gives Σ_c E_c = v/P_0
//!   (one reciprocal per block, four per `vdivpd`). Four consecutive blocks form a group,
//!   stored transposed (`h[c][k]`, block k of the group in vector lane k, then the four ρ: 288
//!   bytes per 32 terms), so every recurrence step is one 4-wide operation; the block
//!   weights chain through the lanes of a group as the exclusive products [1, f₀, f₀f₁,
//!   (f₀f₁)f₂] of f = ρ·s^STRIDE and to the next group by w₀ ← w₀·((f₀f₁)(f₂f₃)); the two
//!   halves of the window run as two such chains side by side (more loads in flight), the
//!   upper one scaled at the end by the lower one's final w₀. The window
//!   is widened to whole groups (≤ 31 more terms each side, in the same cache lines; the
//!   sum starts at the group boundary with w = 1); past j = n every contribution is exactly
//!   0 (h = 0 there, the factor a_{n−J} = fl(N s) − fl(N s) = 0, and ρ = 0 zeroes the
//!   following block weights). ≈ 2.2 vector operations per term: compute and bandwidth
//!   roughly balance on the reference host. The products stay in range for n < 2^53: P_c <
//!   (n+32)^7, A_c ≤ (n s)^c, h ≤ 2 (after the 2^e scaling), and the weights lie between the
//!   (widened) window edge and the mode, as in the ratio-table kernel: below lo the weights
//!   fall by the factors (j+1)(1−y)/((n−j)y) ≥ (J₀+1)/(2ny) over ≤ 31 steps from the group
//!   start J₀; as ny < lo + 1 + t (t the window's half-width), the worst case is J₀ = 0 <
//!   lo ≤ 31 with ny ≤ 157, a factor ≥ 1/314 per step, so the extra terms shrink the smallest
//!   weight by at most 314^−31 > 10^−78 (tested finite and accurate to n = 10⁷).
//!
//!   **Error of the weights** (u = 2^−53, first order). Common to both kernels: s = y/(1−y)
//!   is rounded once and s^STRIDE (three squarings) carries ≤ 7u; both act as a perturbation
//!   of s by ≤ 2u relative (the sum is evaluated at a point within 2u·s of s), which moves P
//!   by ≤ 2u·|Cov_w(j, G_j)| ≤ 2uσ max|G|, σ = √(n y(1−y)). Along the block chain, per
//!   block: ρ (½u), ρ·s^STRIDE (u) and on average one product of the lane/group scan (the
//!   streamed kernel: 4 ρ·s^STRIDE, 3 in-group products and w₀·(…) per four blocks) — ≤ 2.5u
//!   per STRIDE terms in both kernels (the ratio-table lane step: ρ, ρ·s^STRIDE,
//!   w·(ρ s^STRIDE)), i.e. ≤ 2.5u·B + 3u after B blocks (+u in the streamed kernel's upper
//!   half for its scaling by the lower half's final w₀). Within a block, not accumulated
//!   along the chain: the ratio-table kernel's lane prefix weights carry ≤ 3c u ≤ 21u; the
//!   streamed kernel's numerator weight of term c carries ≤ ½u (h) + γ₁₄ (Horner) +
//!   Σ_{m<c} |α_m| ≤ 30u and the normaliser's ≤ 44u (P_c, P₀, 1/P₀, v·(1/P₀) add ≤ 14u), where
//!   α_m ≤ (2 + 2m/(N−m))u is the error of fl(fl(N s) − fl(m s)) (≤ 2.3u for N ≥ 60, which
//!   holds over the whole summed range for n ≥ STREAM_MIN, where N ≥ n/2 − t − 40 > 7·10⁴;
//!   at the small n where tests force this kernel, terms with small N lie beyond the window,
//!   in the dropped tail). With the summation (γ_{B/4+5}, positive weights), every weight of
//!   the numerator and of the normaliser is exact to Δ ≤ (2.75 B + 52)u, so the computed sum
//!   P̂ of the window satisfies |P̂ − P̃| ≤ 2Δ max|G|: with the truncation (see [`window`]) and the s
//!   perturbation, |P̂ − P| ≤ [(5.5 B + 104 + 2σ)u + 2^−54] max|G| for the streamed kernel
//!   (B ≈ 17.6σ/8 + 8 blocks), and the same form with 21u in place of 44u for the
//!   ratio-table kernel. The tests check this bound against a double-double pmf sum (the
//!   observed error is ~1e−15 relative, far below it).
//!
//!   **Run-time dispatch (the crate's one `unsafe`).** On x86-64 both windowed kernels also
//!   exist as an AVX2 copy (the same always-inlined code compiled with `#[target_feature(enable
//!   = "avx2")]`, one function for both, selected by the [`Job`] it is handed), chosen when
//!   `is_x86_feature_detected!("avx2")` (cached by std: one relaxed atomic load) says the CPU
//!   has it; otherwise, and on every other target, the baseline build runs. Calling a
//!   `target_feature` function needs one `unsafe` block, allowed locally
//!   (`#[allow(unsafe_code)]` on the private `block_sum_dispatch` only, with its SAFETY
//!   argument: the feature was detected at run time). Both copies perform the same IEEE
//!   operations in the same order per lane — Rust never contracts a·b + c into an FMA and no
//!   `mul_add` is used — so the results are bit-identical (tested on many x for both kernels
//!   at n = 161, 1000, 10⁵ and 10⁶). The per-lane accumulators leave the loops through
//!   `std::hint::black_box` and the ratio-table weight sum adds w_{c ⊕ STRIDE/2}: both only
//!   steer LLVM's code generation (see `block_sum`), neither changes a result.

/// Largest degree evaluated by the Horner (Schumaker–Volk) scheme.
pub const HORNER_MAX: usize = 160;

/// Interleaved Horner chains (n ≤ [`HORNER_MAX`]).
pub const LANES: usize = 4;

/// Interleaved pmf lanes of the ratio-table kernel, and the block length of both windowed
/// kernels (n > [`HORNER_MAX`]).
pub const STRIDE: usize = 8;

/// Smallest degree evaluated by the streamed kernel (9 bytes per term read instead of 16);
/// below it the ratio-table kernel is faster (its tables fit in L2 and it does less arithmetic
/// per term). Measured crossover ≈ 1.5·10⁵ on the reference host (2 MB L2 per core).
pub const STREAM_MIN: usize = 150_000;

/// L = 56 ln 2: the window drops at most 2e^{−L} = 2^{−55} of the binomial mass (see [`window`]).
pub const LN_TAIL: f64 = 56.0 * std::f64::consts::LN_2;

/// The significant window [lo, hi] of b_{n,·}(y), 0 ≤ y ≤ 1.
///
/// **Truncation bound.** K ~ Bin(n, y) has mean μ = ny and variance σ² = ny(1−y); Bernstein's
/// inequality (the summands are bounded by 1) gives, for t > 0 and each tail,
/// P(±(K − μ) ≥ t) ≤ exp(−t² / (2(σ² + t/3))).
/// With t = L/3 + √(L²/9 + 2Lσ²) the exponent is exactly −L, so the mass outside
/// (μ − t, μ + t) is τ ≤ 2e^{−L} = 2^{−55} for L = [`LN_TAIL`]. One extra unit is added to t
/// against rounding in μ and t, lo is rounded down, and the window is then widened to whole
/// [`STRIDE`] blocks (lo down to a multiple of STRIDE, hi up to the end of its block, capped at
/// n): more terms, never fewer, so the dropped mass only shrinks. The
/// normalised truncated sum P̃ = Σ_win b G / Σ_win b then satisfies
/// |P̃ − P| = |Σ_out b_k (G_k − P̃)| ≤ 2τ max|G| ≤ 2^{−54} max|G| (< ε/2 · max|G|).
/// For large n the window holds ≈ 2·√(2L)·σ ≈ 17.6σ terms (≈ 2·(2L/3) terms when σ → 0),
/// plus at most 2(STRIDE − 1) for the block alignment.
pub fn window(n: usize, y: f64) -> (usize, usize) {
    let nf = n as f64;
    let mu = nf * y;
    let var = mu * (1.0 - y);
    let l = LN_TAIL;
    let t = l / 3.0 + (l * l / 9.0 + 2.0 * l * var).sqrt() + 1.0;
    // `as usize` truncates toward zero and saturates negatives to 0.
    let lo = (mu - t) as usize;
    let hi = ((mu + t) as usize).min(n);
    // Widen to whole STRIDE blocks (more terms, never fewer).
    let lo = lo.min(hi) / STRIDE * STRIDE;
    let hi = (hi / STRIDE * STRIDE + STRIDE - 1).min(n);
    (lo, hi)
}

/// A polynomial in Bernstein form, prepared for fast evaluation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BernsteinEval {
    g: Vec<f64>,
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// Scaled coefficients C(n,k)G_k, zero-padded to `m` (a multiple of [`LANES`]), forward
    /// then reversed: `c[..m]` for x ≤ ½, `c[m..]` for x > ½.
    Horner { c: Vec<f64>, m: usize },
    /// The ratio-table kernel's tables (HORNER_MAX < n < STREAM_MIN).
    Window(Window),
    /// The streamed kernel's tables (n ≥ STREAM_MIN).
    Stream(StreamEval),
}

/// The window data in [`Block`]s of [`STRIDE`] indices j = STRIDE·b + c, zero-padded past
/// j = n: `fwd` holds (G_j, ρ_j) for x ≤ ½, `rev` the mirrored (G_{n−j}, ρ_j) for x > ½, so
/// either orientation is one forward stream.
#[derive(Debug, Clone, PartialEq)]
struct Window {
    fwd: Vec<Block>,
    rev: Vec<Block>,
}

impl Window {
    /// The windowed sum with the dispatched block loop (n > [`HORNER_MAX`]), G = `g`. Kept out
    /// of line (one call, three arguments) so that `BernsteinEval::eval` stays small enough to
    /// be inlined into its callers' loops on the Horner path.
    #[inline(never)]
    fn eval(&self, g: &[f64], x: f64) -> f64 {
        windowed(g, &self.fwd, &self.rev, x, block_sum_dispatch)
    }
}

/// The streamed kernel (n ≥ [`STREAM_MIN`]), see [`stream`].
#[derive(Debug, Clone, PartialEq)]
struct StreamEval(stream::Stream);

impl StreamEval {
    /// The streamed sum with the dispatched kernel, G = `g` (endpoints exact). Out of line
    /// for the same reason as [`Window::eval`].
    #[inline(never)]
    fn eval(&self, g: &[f64], x: f64) -> f64 {
        self.eval_with(g, x, block_sum_dispatch)
    }

    #[inline(always)]
    fn eval_with(&self, g: &[f64], x: f64, sum: impl FnOnce(Job<'_>) -> f64) -> f64 {
        let n = g.len() - 1;
        if x <= 0.0 {
            return g[0];
        }
        if x >= 1.0 {
            return g[n];
        }
        self.0.eval(n, x, sum)
    }
}

/// [`STRIDE`] consecutive coefficients and their lane ratios
/// ρ_j = Π_{i<STRIDE} (n−j−i)/(j+1+i) (0 once a factor reaches zero), cache-line aligned.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Block {
    g: [f64; STRIDE],
    rho: [f64; STRIDE],
}

impl BernsteinEval {
    /// From the coefficients G_0..G_n (n = len − 1 ≥ 0).
    pub(crate) fn new(g: Vec<f64>) -> Self {
        let n = g.len() - 1;
        let kernel = if n <= HORNER_MAX {
            Kernel::Horner
        } else if n < STREAM_MIN {
            Kernel::Table
        } else {
            Kernel::Stream
        };
        Self::with_kernel(g, kernel)
    }

    /// From the coefficients with the kernel chosen by the caller (tests force the windowed
    /// kernels on either side of [`STREAM_MIN`]; both need n > [`HORNER_MAX`]).
    fn with_kernel(g: Vec<f64>, kernel: Kernel) -> Self {
        let n = g.len() - 1;
        let kind = if kernel == Kernel::Horner {
            let m = (n + 1).div_ceil(LANES) * LANES;
            let mut c = vec![0.0; 2 * m];
            let mut binom = 1.0;
            for (k, gk) in g.iter().enumerate() {
                c[k] = binom * gk;
                c[m + n - k] = binom * gk;
                binom = binom * (n - k) as f64 / (k + 1) as f64;
            }
            Kind::Horner { c, m }
        } else if kernel == Kernel::Stream {
            Kind::Stream(StreamEval(stream::Stream::new(&g)))
        } else {
            let nb = (n + 1).div_ceil(STRIDE);
            let zero = Block {
                g: [0.0; STRIDE],
                rho: [0.0; STRIDE],
            };
            let (mut fwd, mut rev) = (vec![zero; nb], vec![zero; nb]);
            for j in 0..=n {
                let (b, c) = (j / STRIDE, j % STRIDE);
                let r = stride_ratio(n, j);
                fwd[b].g[c] = g[j];
                fwd[b].rho[c] = r;
                rev[b].g[c] = g[n - j];
                rev[b].rho[c] = r;
            }
            Kind::Window(Window { fwd, rev })
        };
        Self { g, kind }
    }

    /// Coefficients G_k.
    pub(crate) fn coefficients(&self) -> &[f64] {
        &self.g
    }

    /// P(x) for x ∈ [0, 1] (unchecked: the caller validates x).
    #[inline]
    pub(crate) fn eval(&self, x: f64) -> f64 {
        match &self.kind {
            Kind::Horner { c, m } => horner(c, *m, self.g.len() - 1, x),
            Kind::Window(win) => win.eval(&self.g, x),
            Kind::Stream(st) => st.eval(&self.g, x),
        }
    }

    /// [`Self::eval`] with the windowed sum forced onto the baseline build (the oracle of the
    /// run-time dispatch in tests).
    #[cfg(test)]
    pub(crate) fn eval_baseline(&self, x: f64) -> f64 {
        match &self.kind {
            Kind::Horner { c, m } => horner(c, *m, self.g.len() - 1, x),
            Kind::Window(win) => windowed(&self.g, &win.fwd, &win.rev, x, block_sum_baseline),
            Kind::Stream(st) => st.eval_with(&self.g, x, block_sum_baseline),
        }
    }

    /// [`Self::new`] with the windowed kernel forced (n > [`HORNER_MAX`]): the streamed one
    /// (`stream = true`) or the ratio-table one, whatever n.
    #[cfg(test)]
    pub(crate) fn new_windowed(g: Vec<f64>, stream: bool) -> Self {
        assert!(
            g.len() > HORNER_MAX + 1,
            "windowed kernels need n > HORNER_MAX"
        );
        let kernel = if stream {
            Kernel::Stream
        } else {
            Kernel::Table
        };
        Self::with_kernel(g, kernel)
    }

    /// The streamed kernel summed over every group from j = 0 (no window; 0 < x < 1), with
    /// the dispatched (`baseline = false`) or the baseline build.
    #[cfg(test)]
    pub(crate) fn eval_stream_all(&self, x: f64, baseline: bool) -> f64 {
        let Kind::Stream(st) = &self.kind else {
            panic!("not the streamed kernel")
        };
        let n = self.g.len() - 1;
        if baseline {
            st.0.eval_all(n, x, block_sum_baseline)
        } else {
            st.0.eval_all(n, x, block_sum_dispatch)
        }
    }

    /// Whether the streamed kernel evaluates this polynomial.
    #[cfg(test)]
    pub(crate) fn is_streamed(&self) -> bool {
        matches!(self.kind, Kind::Stream(_))
    }
}

/// The evaluation scheme of a [`BernsteinEval`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kernel {
    /// Interleaved Horner chains (n ≤ [`HORNER_MAX`]).
    Horner,
    /// The ratio-table windowed sum.
    Table,
    /// The streamed windowed sum.
    Stream,
}

/// Σ_{k<m} c_k s^k · z^n with [`LANES`] chains in s^LANES; `c` holds both orientations.
#[inline]
fn horner(c: &[f64], m: usize, n: usize, x: f64) -> f64 {
    let rev = x > 0.5;
    let y = if rev { 1.0 - x } else { x };
    let z = 1.0 - y; // = x exactly when mirrored
    let off = usize::from(rev) * m;
    let cs = &c[off..off + m];
    let s = y / z;
    let s2 = s * s;
    let t = s2 * s2;
    let mut p = [0.0_f64; LANES];
    for ch in cs.rchunks_exact(LANES) {
        for (pj, cj) in p.iter_mut().zip(ch) {
            *pj = *pj * t + cj;
        }
    }
    let v = (p[0] + p[1] * s) + (p[2] + p[3] * s) * s2;
    v * z.powi(n as i32)
}

/// ρ_j = Π_{i<STRIDE} (n−j−i)/(j+1+i), rounded once from double-double numerator and
/// denominator products (so each lane step adds one rounding from ρ).
fn stride_ratio(n: usize, j: usize) -> f64 {
    if j + STRIDE > n {
        return 0.0; // a factor (n − j − i) is zero: the weight past k = n vanishes
    }
    let (mut num, mut den) = (Dd(1.0, 0.0), Dd(1.0, 0.0));
    for i in 0..STRIDE {
        num = num.mul_f64((n - j - i) as f64);
        den = den.mul_f64((j + 1 + i) as f64);
    }
    num.div_to_f64(den)
}

/// Double-double (hi + lo) for the table ρ (prepare time only).
#[derive(Clone, Copy)]
struct Dd(f64, f64);

/// Dekker split (exact, no FMA needed).
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// a·b = p + e exactly.
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd(s, b - (s - a))
}

impl Dd {
    fn mul_f64(self, b: f64) -> Dd {
        let (p, e) = two_prod(self.0, b);
        quick_two_sum(p, e + self.1 * b)
    }
    /// self / d rounded to f64 (one correction step: error ≤ ½ ulp + O(2^−100)).
    fn div_to_f64(self, d: Dd) -> f64 {
        let q = self.0 / d.0;
        let (p, e) = two_prod(q, d.0);
        let r = ((self.0 - p) - e) + self.1 - q * d.1;
        q + r / d.0
    }
}

/// The windowed, normalised pmf sum (n > [`HORNER_MAX`]): prefix weights of the [`STRIDE`]
/// lanes at the block-aligned window edge, then [`block_sum`] over the window's blocks of the
/// layout of the orientation (`rev` for x > ½).
#[inline(always)]
fn windowed(
    g: &[f64],
    fwd: &[Block],
    rev: &[Block],
    x: f64,
    sum: impl FnOnce(Job<'_>) -> f64,
) -> f64 {
    let n = g.len() - 1;
    if x <= 0.0 {
        return g[0];
    }
    if x >= 1.0 {
        return g[n];
    }
    let mirrored = x > 0.5;
    let y = if mirrored { 1.0 - x } else { x }; // exact (Sterbenz)
    let s = y / (1.0 - y);
    // lo ≡ 0 (mod STRIDE). Lane c starts at j = lo + c with the exact-ratio prefix weight
    // (w_lo = 1); weights past k = n are 0 (the factor n − j vanishes), so the zero padding
    // of the last block adds 0.
    let (lo, hi) = window(n, y);
    let mut w = [0.0_f64; STRIDE];
    let mut acc = 1.0_f64;
    for (c, wc) in w.iter_mut().enumerate() {
        *wc = acc;
        let j = lo + c;
        acc *= (n.saturating_sub(j)) as f64 / (j + 1) as f64 * s;
    }
    let mut sp = s; // s^STRIDE by squaring (STRIDE is a power of two)
    for _ in 0..STRIDE.trailing_zeros() {
        sp *= sp;
    }
    let blocks = if mirrored { rev } else { fwd };
    sum(Job::Table {
        blocks: &blocks[lo / STRIDE..=hi / STRIDE],
        w,
        sp,
    })
}

/// One windowed sum, as handed to the dispatched kernels.
enum Job<'a> {
    /// [`block_sum`] over the ratio-table blocks with the lane prefix weights `w` and s^STRIDE.
    Table {
        blocks: &'a [Block],
        w: [f64; STRIDE],
        sp: f64,
    },
    /// [`stream::group_sum`] over the groups starting at index `j0`, degree `n`, s = y/(1−y).
    Stream {
        groups: &'a [stream::Group],
        j0: usize,
        n: usize,
        s: f64,
    },
}

/// The kernel of a [`Job`]; always inlined into each build.
#[inline(always)]
fn run(job: Job<'_>) -> f64 {
    match job {
        Job::Table { blocks, w, sp } => block_sum(blocks, w, sp),
        Job::Stream { groups, j0, n, s } => stream::group_sum(groups, j0, n, s),
    }
}

/// Σ w_j G'_j / Σ w_j over whole blocks: per block num += w·G', den += w, w ← w·ρ·s^STRIDE,
/// as three separate passes over the lanes, then the lanes summed in order c = 0..STRIDE.
/// Two code-generation aids, neither of which changes a result (as read in the disassembly,
/// rustc 1.95): the accumulators pass through `black_box` before the final sums — without
/// it LLVM's SLP vectoriser packs (num_c, den_c) pairs to match the two final sums, which
/// costs shuffles and scalar multiplies per term; with it the AVX2 loop is 10 packed 4-wide
/// operations per block of STRIDE terms, loads folded in — and `den` adds the weights with
/// the vector halves swapped (c ⊕ STRIDE/2, shuffle-free for 2- and 4-wide vectors; only the
/// total Σ den is used), which gives the SSE2 build a loop without spills.
///
/// Always inlined, so that each caller (the baseline build and the AVX2 copy of
/// [`block_sum_dispatch`]) gets its own code for the same operations in the same order.
#[inline(always)]
fn block_sum(blocks: &[Block], mut w: [f64; STRIDE], sp: f64) -> f64 {
    let mut num = [0.0_f64; STRIDE];
    let mut den = [0.0_f64; STRIDE];
    for b in blocks {
        for c in 0..STRIDE {
            num[c] += w[c] * b.g[c];
        }
        for c in 0..STRIDE {
            den[c] += w[c ^ (STRIDE / 2)];
        }
        for (wc, rc) in w.iter_mut().zip(&b.rho) {
            *wc *= rc * sp;
        }
    }
    let (num, den) = std::hint::black_box((num, den));
    let (mut tn, mut td) = (0.0, 0.0);
    for c in 0..STRIDE {
        tn += num[c];
        td += den[c];
    }
    tn / td
}

/// The kernels ([`block_sum`], [`stream::group_sum`]) compiled for the baseline target (SSE2
/// on x86-64).
fn block_sum_baseline(job: Job<'_>) -> f64 {
    run(job)
}

/// The kernels ([`block_sum`], [`stream::group_sum`]) on the widest instruction set detected
/// at run time: an AVX2 copy on x86-64
/// CPUs that have it (std caches the CPUID result; the check is one relaxed atomic load), the
/// baseline build otherwise. Both copies perform the same IEEE operations in the same order
/// per lane (Rust never contracts a·b + c into an FMA), so the results are bit-identical.
#[allow(unsafe_code)] // the one exception in the crate; see the module doc
#[inline]
fn block_sum_dispatch(job: Job<'_>) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        unsafe fn avx2(job: Job<'_>) -> f64 {
            run(job)
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `avx2` only requires the AVX2 target feature, which was detected on
            // this CPU at run time just above; it has no other precondition.
            return unsafe { avx2(job) };
        }
    }
    block_sum_baseline(job)
}

mod stream;

#[cfg(test)]
mod tests;
