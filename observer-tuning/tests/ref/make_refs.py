#!/usr/bin/env python3
"""Independent reference values for the observer-tuning edge tests (issue 16).

Nothing here calls the Rust code under test. Everything is mpmath at 60 significant digits
(mp.dps = 60; 400 for the Jury table), certified by an exact sign change where a root is involved.

Outputs (next to this script):

* ``s_lambda_gains.txt``: one line per tracking index λ (an exact f64, written as Python's
  shortest round-trip repr):  ``lambda s_hi s_lo u_hi u_lo alpha_hi alpha_lo beta_hi beta_lo
  gamma_hi gamma_lo s_rounds_to_one``. ``x_hi = float(x)`` (correctly rounded) and
  ``x_lo = float(x - x_hi)``, so hi + lo carries x to ~2^-106 relative and a test can measure an
  error below one ulp. s is the root in (0,1) of 2s^3 + (λ-6)s^2 + (λ+6)s - 2 (SPEC §3),
  u = 1 - s, α = 1 - s^2, β = 2u^2, γ = u^3/(1+s). ``s_rounds_to_one`` is 1 iff the f64 nearest
  to s is 1.0.
* ``freq_response.txt``: θ̂/θ of (55) at z = e^{jθ} (T = 1) for a few λ and θ down to 1e-9,
  from the z-form of SPEC §3 with the exact gains of λ: ``lambda theta re_G im_G``.
* ``jury_s.txt``: one line per design parameter s (exact f64): ``s stable rho_minus_one``, where
  rho is the largest root modulus of (z - s)[(1+s)z^2 + (s^2-6s+1)z + s(1+s)] (the corrected
  (54), SPEC §3), from mpmath.polyroots at 400 digits (|rho - 1| ~ 8|s| at s = 5e-324), and stable = 1 iff rho < 1. s = -1 (the
  leading coefficient vanishes: a root at infinity) is written as unstable with rho_minus_one inf.

Run:  python3 make_refs.py   (mpmath >= 1.3; takes a few seconds)
"""
import os
from mpmath import mp, mpf, polyroots, cbrt, fabs

mp.dps = 60
HERE = os.path.dirname(os.path.abspath(__file__))


def p_s(lam, s):
    """p_λ(s) = λ s (1+s) - 2 (1-s)^3, increasing on [0, 1]."""
    return lam * s * (1 + s) - 2 * (1 - s) ** 3


def q_u(lam, u):
    """The same cubic in u = 1 - s: λ (1-u)(2-u) - 2u^3, decreasing on [0, 1]."""
    return lam * (1 - u) * (2 - u) - 2 * u ** 3


def root(lam):
    """(s, u) to 60 digits. Newton in the variable that is small (s for λ >= 1/3, else u),
    then a certified bracket: the exact sign change across x(1 -+ 1e-50)."""
    lam = mpf(lam)
    if lam >= mpf(1) / 3:
        f = lambda s: p_s(lam, s)
        df = lambda s: lam * (1 + 2 * s) + 6 * (1 - s) ** 2
        x = 2 / lam if lam > 10 else mpf("0.5")
    else:
        f = lambda u: -q_u(lam, u)
        df = lambda u: lam * (3 - 2 * u) + 6 * u ** 2
        x = cbrt(lam)
    for _ in range(400):
        step = f(x) / df(x)
        x -= step
        if fabs(step) <= x * mpf(10) ** (-58):
            break
    lo, hi = x * (1 - mpf(10) ** -50), x * (1 + mpf(10) ** -50)
    assert f(lo) < 0 < f(hi), ("no certified bracket", lam)
    if lam >= mpf(1) / 3:
        return x, 1 - x
    return 1 - x, x


def hl(x):
    hi = float(x)
    lo = float(x - mpf(hi))
    return f"{hi!r} {lo!r}"


def lambdas():
    out = []
    # The SPEC range [1e-12, 1e12], 20 points per decade (Python's 10**x, an exact f64 each).
    out += [10.0 ** (-12 + k / 20) for k in range(0, 24 * 20 + 1)]
    # The edges: γ at 1.6e-12, the DC gain at 3.7e-9, Jury's 121 λ in [1.26e-12, 2e-12].
    out += [1.6e-12, 3.7e-9, 729 / 3410]
    out += [1.26e-12 + (2e-12 - 1.26e-12) * k / 120 for k in range(121)]
    # Below SPEC's range, down to where s rounds to 1 and beyond (item 6).
    out += [10.0 ** (-k) for k in range(13, 50)] + [10.0 ** (-k / 4) for k in range(48 * 4, 50 * 4)]
    # Around the edge where s rounds to 1: u = 2^-54 exactly (λ* = 1.7105694144590053e-49), and
    # MIN_TRACKING_INDEX (u = 2^-54 (1 + 2^-48)) with its f64 neighbours.
    out += [1.7105694144590052e-49, 1.7105694144590054e-49, 1.7105694144590232e-49,
            1.7105694144590234e-49, 1.7105694144590236e-49]
    out += [1e-60, 1e-100, 1e-200, 1e-300, 2.2250738585072014e-308, 5e-324]
    # Above it, up to f64::MAX.
    out += [1e13, 1e20, 1e50, 1e100, 1e200, 1e300, 1e307, 1e308, 1.7976931348623157e308]
    return sorted(set(out))


def main():
    with open(os.path.join(HERE, "s_lambda_gains.txt"), "w") as fh:
        fh.write("# lambda s_hi s_lo u_hi u_lo alpha_hi alpha_lo beta_hi beta_lo gamma_hi gamma_lo s_rounds_to_one\n")
        fh.write("# made by make_refs.py (mpmath, 60 digits); see its docstring\n")
        for lam in lambdas():
            s, u = root(lam)
            alpha = u * (2 - u)  # = 1 - s^2
            beta = 2 * u ** 2
            gamma = u ** 3 / (1 + s)
            one = 1 if float(s) == 1.0 else 0
            fh.write(f"{lam!r} {hl(s)} {hl(u)} {hl(alpha)} {hl(beta)} {hl(gamma)} {one}\n")
    # Design parameters around every boundary of the stability region and a coarse grid.
    ss = []
    for k in range(1, 60):
        e = 2.0 ** -k
        ss += [1 - e, 1 + e, e, -e, -1 + e, -1 - e]
    ss += [1 - 2.0 ** -53, 5e-324, -5e-324, 0.0, 1.0, -1.0, 7 - 4 * 3 ** 0.5, 0.55]
    ss += [-3 + k * 0.01 for k in range(601)]
    # 400 digits: rho - 1 is ~ -8s at s = 5e-324, far below 60 digits.
    mp.dps = 400
    with open(os.path.join(HERE, "jury_s.txt"), "w") as fh:
        fh.write("# s stable rho_minus_one   (made by make_refs.py; mpmath polyroots, 400 digits)\n")
        for s in sorted(set(ss)):
            S = mpf(s)
            if S == -1:
                fh.write(f"{s!r} 0 inf\n")
                continue
            quad = polyroots([1 + S, S * S - 6 * S + 1, S * (1 + S)], maxsteps=400, extraprec=400)
            rho = max([fabs(S)] + [fabs(z) for z in quad])
            stable = 1 if rho < 1 else 0
            fh.write(f"{s!r} {stable} {mp.nstr(rho - 1, 12)}\n")

    # Frequency response of θ̂/θ (55) near z = 1 (item 3's cancellation, off z = 1), T = 1 so
    # that θ = ωT is the exact f64 given: G(e^{jθ}) = z[αz² + (β+γ−2α)z + (α−β+γ)]/det(zI − A),
    # det = z³ + (α+β+γ−3)z² + (3−2α−β+γ)z + (α−1) (SPEC §3), with the exact gains of λ.
    from mpmath import expj
    mp.dps = 60
    with open(os.path.join(HERE, "freq_response.txt"), "w") as fh:
        fh.write("# lambda theta re_G im_G   (theta_hat/theta (55) at z = exp(j theta), T = 1; make_refs.py, 60 digits)\n")
        for lam in [1e-12, 1e-9, 1e-6, 729 / 3410, 1e3, 1e12]:
            s, u = root(lam)
            a, b, c = u * (2 - u), 2 * u ** 2, u ** 3 / (1 + s)
            for th in [1e-9, 1e-7, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 3.0]:
                z = expj(mpf(th))
                num = z * (a * z ** 2 + (b + c - 2 * a) * z + (a - b + c))
                den = z ** 3 + (a + b + c - 3) * z ** 2 + (3 - 2 * a - b + c) * z + (a - 1)
                g = num / den
                fh.write(f"{lam!r} {th!r} {float(g.real)!r} {float(g.imag)!r}\n")


if __name__ == "__main__":
    main()
