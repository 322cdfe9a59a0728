//! Normalised ratio-chain evaluation for bases that are a partition of unity (Bernstein,
//! q-Bernstein, Pólya): with w_0 = 1 and w_{k+1} = w_k r_k, φ_k = w_k / Σ w. The chain is kept
//! in [1e-100, 1e100] by a coarse exponent, so nothing overflows or underflows for any n
//! (issue 2 item 4); terms below 1e-300 of the largest are dropped (they are below f64
//! resolution of the sum).

const BIG: f64 = 1e100;
const SMALL: f64 = 1e-100;
/// Terms more than `DROP` coarse exponents (of 1e100) below the largest are negligible.
const DROP: i32 = 3;

fn scale(d: i32) -> f64 {
    if d >= DROP {
        0.0
    } else {
        SMALL.powi(d)
    }
}

struct Chain {
    w: f64,
    e: i32,
}

impl Chain {
    fn step(&mut self, r: f64) {
        self.w *= r;
        if self.w > BIG {
            self.w *= SMALL;
            self.e += 1;
        } else if self.w < SMALL && self.w > 0.0 {
            self.w *= BIG;
            self.e -= 1;
        }
    }
}

/// Σ_k φ_k g_k with φ_k ∝ Π_{j<k} r(j), k = 0..len−1.
pub fn weighted_mean(len: usize, mut r: impl FnMut(usize) -> f64, g: impl Fn(usize) -> f64) -> f64 {
    let mut c = Chain { w: 1.0, e: 0 };
    let (mut num, mut den, mut big_e) = (g(0), 1.0, 0_i32);
    for k in 1..len {
        c.step(r(k - 1));
        if c.w == 0.0 {
            break;
        }
        if c.e > big_e {
            let s = scale(c.e - big_e);
            num *= s;
            den *= s;
            big_e = c.e;
        }
        let s = scale(big_e - c.e);
        num += c.w * s * g(k);
        den += c.w * s;
    }
    num / den
}

/// φ_k, k = 0..out.len()−1, into `out` (two passes: normaliser, then values).
pub fn values_into(out: &mut [f64], mut r: impl FnMut(usize) -> f64) {
    let len = out.len();
    let mut c = Chain { w: 1.0, e: 0 };
    let (mut den, mut big_e) = (1.0, 0_i32);
    for k in 1..len {
        c.step(r(k - 1));
        if c.w == 0.0 {
            break;
        }
        if c.e > big_e {
            den *= scale(c.e - big_e);
            big_e = c.e;
        }
        den += c.w * scale(big_e - c.e);
    }
    let mut c = Chain { w: 1.0, e: 0 };
    out[0] = scale(big_e) / den;
    for (k, o) in out.iter_mut().enumerate().skip(1) {
        c.step(r(k - 1));
        *o = if c.w == 0.0 || big_e - c.e >= DROP {
            0.0
        } else {
            c.w * scale(big_e - c.e) / den
        };
    }
}
