#!/usr/bin/env python3
"""Independent reference values for BKS at large n (issue 16 items 1 and 2).

Computes BKS(e_k; x), k = 0..4, with mpmath at 60 significant digits, from the *definition*
of the extended basis (SPEC section 2.2 item 6, the corrected (10)-(11): each b~_i as a
combination of b_{i,n} and b_{i+-1,n}) and the exact Kantorovich-Stancu cell means
F_i[e_k] = ((i+a+1)^{k+1} - (i+a)^{k+1}) / ((k+1) N^k), N = n + b + 1.
Nothing here uses the Rust code: not its coefficient form (14), not its binomials.

The shape vectors lambda are chosen here: nonzero only where the positivity-box ends are
below 1e300 (so they are finite f64), as fractions theta of a box end, with the box edge itself
(theta = 1) at j = 0 and j = n-2 (lambda = -(n-1): the issue's failing case). Every lambda is an
f64 (written with repr, round-trip exact) and is used exactly (as a Fraction) here.

Sums are restricted to the window |i - n x| <= t with Bernstein's inequality at exponent 170
(dropped binomial mass < 2 e^-170 < 1e-73; every |coefficient| <= 1 inside the box), far below
f64 resolution.

Output (bks_large_n.txt), whitespace-separated lines:
  case N A B                  start of a case (n, stancu_a, stancu_b as f64 repr)
  lambda J VALUE              lambda_J (all others are 0)
  moment K X VALUE            BKS(e_K; X) to 25 significant digits
Run: python3 bks_large_n.py > bks_large_n.txt   (about a minute)
"""
from fractions import Fraction
from math import comb, sqrt, log10, lgamma, log
import mpmath as mp

mp.mp.dps = 60


def box(n, j):
    """Positivity box of lambda_j (SPEC 2.2 item 6) as exact integers."""
    m = n // 2
    if n % 2 == 0 and j + 1 == m:
        return 0, comb(n - 1, j)
    if (n % 2 == 0 and j + 1 < m) or (n % 2 == 1 and j < m):
        return -comb(n - 1, j + 1), comb(n - 1, j)
    return -comb(n - 1, j), comb(n - 1, j + 1)


def log10_comb(n, k):
    return (lgamma(n + 1) - lgamma(k + 1) - lgamma(n - k + 1)) / log(10)


def choose_lambdas(n):
    lam = {}
    m = n // 2
    for j in range(0, n - 1):
        # only the ends: box ends below 1e300
        if min(j, n - 2 - j) > 400:
            continue
        lo, hi = box(n, j)
        if max(log10_comb(n - 1, min(j + 1, n - 1 - j)), log10_comb(n - 1, min(j, n - 1 - j))) > 300:
            continue
        # deterministic pattern: theta in (0, 0.95], sign alternating by a hash of j
        h = (j * 7919 + n * 104729) % 101
        theta = Fraction(5 + 90 * h // 100, 100)
        end = lo if (h % 3) != 0 else hi
        v = float(theta * end)
        if not (lo <= Fraction(v) <= hi):
            continue
        lam[j] = v
    # the box edge at both ends: lambda_0 = lambda_{n-2} = -(n-1) (exact integers)
    lam[0] = float(-(n - 1))
    lam[n - 2] = float(-(n - 1))
    return lam


def reference(n, a, b, lam, x, ks):
    """BKS(e_k; x) for k in ks from the basis definition."""
    a_, b_ = mp.mpf(a), mp.mpf(b)
    big_n = n + b_ + 1
    m = n // 2
    xf = mp.mpf(x)

    def L(j):
        return Fraction(lam.get(j, 0.0)) if 0 <= j <= n - 2 else Fraction(0)

    def lam_over_c(j, i):
        """lambda_j / C(n, i) as mpf (exact rational first)."""
        l = L(j)
        if l == 0:
            return mp.mpf(0)
        return mp.mpf(l.numerator) / (mp.mpf(l.denominator) * comb(n, i))

    def F(i, k):
        u = i + a_
        return ((u + 1) ** (k + 1) - u ** (k + 1)) / ((k + 1) * big_n ** k)

    # basis coefficients: b~_i = sum over (index p, weight w) of w * b_{p,n}
    def basis_terms(i):
        nn = mp.mpf(n)
        if i < m:
            # (C(n-1,i)+lam_{i-1})/C(n,i) b_i + (C(n-1,i)-lam_i)/C(n,i+1) b_{i+1}
            return [(i, (n - i) / nn + lam_over_c(i - 1, i)),
                    (i + 1, (i + 1) / nn - lam_over_c(i, i + 1))]
        if n % 2 == 0 and i == m:
            return [(m, 2 * lam_over_c(m - 1, m))]
        if n % 2 == 1 and i in (m, m + 1):
            # C(n-1,m)/C(n,i): i = m -> (n-m)/n, i = m+1 -> (m+1)/n
            base = (n - m) / nn if i == m else (m + 1) / nn
            return [(i, base + lam_over_c(i - 1, i))]
        # (C(n-1,i-1)-lam_{i-2})/C(n,i-1) b_{i-1} + (C(n-1,i-1)+lam_{i-1})/C(n,i) b_i
        return [(i - 1, (n - i + 1) / nn - lam_over_c(i - 2, i - 1)),
                (i, i / nn + lam_over_c(i - 1, i))]

    if x == 0.0 or x == 1.0:
        p = 0 if x == 0.0 else n
        out = {}
        for k in ks:
            s = mp.mpf(0)
            for i in range(max(0, p - 1), min(n, p + 1) + 1):
                for (q, w) in basis_terms(i):
                    if q == p:
                        s += w * F(i, k)
            out[k] = s
        return out

    y = min(x, 1 - x)
    sig2 = n * y * (1 - y)
    Lx = 170.0
    t = Lx / 3 + sqrt(Lx * Lx / 9 + 2 * Lx * sig2) + 2
    lo = max(0, int(n * x - t))
    hi = min(n, int(n * x + t) + 1)
    # b_{p,n}(x) for p in [lo, hi]
    bv = {}
    bl = mp.binomial(n, lo) * xf ** lo * (1 - xf) ** (n - lo)
    r = xf / (1 - xf)
    bv[lo] = bl
    for p in range(lo, hi):
        bl = bl * (n - p) / (p + 1) * r
        bv[p + 1] = bl
    out = {k: mp.mpf(0) for k in ks}
    for i in range(max(0, lo - 1), min(n, hi + 1) + 1):
        terms = [(q, w) for (q, w) in basis_terms(i) if q in bv]
        if not terms:
            continue
        phi = sum(w * bv[q] for (q, w) in terms)
        for k in ks:
            out[k] += phi * F(i, k)
    return out


def main():
    cases = [
        (1000, 0.0, 0.0),     # old code still right here (control)
        (1100, 0.0, 0.0),     # the case
        (2000, 0.25, 0.75),
        (10_001, 0.5, 1.0),   # odd n
        (100_000, 0.0, 0.0),  # ratio-table kernel
        (1_000_000, 0.125, 0.5),  # streamed kernel
    ]
    print("# BKS(e_k; x) references, generated by bks_large_n.py (mpmath, 60 digits); do not edit")
    for (n, a, b) in cases:
        lam = choose_lambdas(n)
        print(f"case {n} {a!r} {b!r}")
        for j in sorted(lam):
            print(f"lambda {j} {lam[j]!r}")
        xs = [0.0, 1e-3, 3.0 / n, 0.3, 0.5, 0.999, 1.0 - 3.0 / n, 1.0 - 0.5 / n, 1.0]
        for x in xs:
            ref = reference(n, a, b, lam, x, range(5))
            for k in range(5):
                print(f"moment {k} {x!r} {mp.nstr(ref[k], 25, strip_zeros=False)}")


if __name__ == "__main__":
    main()
