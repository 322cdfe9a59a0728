//! Plant integrators for the second-order system q̇ = v, v̇ = a(t, q, v): fixed-step classical
//! RK4 (the reference: 0.5 ms, SPEC §4) and adaptive Dormand–Prince 5(4) as a cross-check.
//! Both are allocation-free (state on the stack, at most [`MAX_DOF`] joints).

use crate::robot::MAX_DOF;
use crate::Error;
use serde::{Deserialize, Serialize};

/// Integrator choice as scenario data (TOML: `integrator = { kind = "rk4" }` or
/// `integrator = { kind = "dormand_prince", rtol = 1e-9, atol = 1e-12 }`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorSpec {
    /// Classical RK4 with the scenario's fixed `plant_dt`.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4) between control instants; `plant_dt` is the initial step.
    DormandPrince {
        /// Relative tolerance (> 0).
        #[serde(default = "rtol")]
        rtol: f64,
        /// Absolute tolerance (> 0), in the units of q (rad) and q̇ (rad/s).
        #[serde(default = "atol")]
        atol: f64,
    },
}

fn rtol() -> f64 {
    1e-9
}
fn atol() -> f64 {
    1e-12
}

/// One classical RK4 step of length h from (t, q, v). `a1` is a(t, q, v) if already known
/// (the simulator reuses it for recording D); `accel` computes a(t, q, v) into its last argument.
#[inline]
pub(crate) fn rk4_step<F>(
    n: usize,
    t: f64,
    h: f64,
    q: &mut [f64; MAX_DOF],
    v: &mut [f64; MAX_DOF],
    a1: &[f64; MAX_DOF],
    accel: &mut F,
) -> Result<(), Error>
where
    F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), Error>,
{
    let (mut qs, mut vs) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    let (mut a2, mut a3, mut a4) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
    let hh = 0.5 * h;
    // stage 2
    for i in 0..n {
        qs[i] = q[i] + hh * v[i];
        vs[i] = v[i] + hh * a1[i];
    }
    accel(t + hh, &qs[..n], &vs[..n], &mut a2[..n])?;
    let v2 = vs;
    // stage 3: q' = v2
    for i in 0..n {
        qs[i] = q[i] + hh * v2[i];
        vs[i] = v[i] + hh * a2[i];
    }
    accel(t + hh, &qs[..n], &vs[..n], &mut a3[..n])?;
    let v3 = vs;
    for i in 0..n {
        qs[i] = q[i] + h * v3[i];
        vs[i] = v[i] + h * a3[i];
    }
    accel(t + h, &qs[..n], &vs[..n], &mut a4[..n])?;
    let v4 = vs;
    let h6 = h / 6.0;
    for i in 0..n {
        q[i] += h6 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        v[i] += h6 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
    }
    Ok(())
}

const DP_C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const DP_A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus embedded 4th-order weights.
const DP_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Smallest Dormand–Prince step as a fraction of the control interval. A discontinuous
/// right-hand side (Coulomb friction sticking at q̇ = 0) drives the error-controlled step to
/// zero; the integrator then stops with [`Error::StepTooSmall`] instead of crawling. Use RK4
/// (or switch Coulomb friction off) for such plants; Dormand–Prince is the cross-check for
/// smooth ones.
pub const DP_MIN_STEP_FRACTION: f64 = 1e-7;
/// Most step attempts per control interval before [`Error::StepTooSmall`].
pub const DP_MAX_ATTEMPTS: usize = 100_000;

/// State of the adaptive integrator carried between control intervals.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DpState {
    pub h: f64,
    pub rtol: f64,
    pub atol: f64,
}

/// Integrates from t0 to t1 with Dormand–Prince 5(4) and standard step control (safety 0.9,
/// growth in [0.2, 5], RMS error norm with atol + rtol·max(|x|, |x_new|)). `check` is called
/// after every accepted step with the new time and state.
#[allow(clippy::too_many_arguments)]
pub(crate) fn dp_integrate<F, G>(
    n: usize,
    t0: f64,
    t1: f64,
    q: &mut [f64; MAX_DOF],
    v: &mut [f64; MAX_DOF],
    st: &mut DpState,
    accel: &mut F,
    check: &mut G,
) -> Result<(), Error>
where
    F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), Error>,
    G: FnMut(f64, &[f64], &[f64]) -> Result<(), Error>,
{
    let m = 2 * n;
    let mut t = t0;
    let span = t1 - t0;
    let min_step = DP_MIN_STEP_FRACTION * span;
    let mut k = [[0.0; 2 * MAX_DOF]; 7];
    let mut attempts = 0usize;
    while t1 - t > 1e-14 * t1.abs().max(1.0) {
        attempts += 1;
        if attempts > DP_MAX_ATTEMPTS {
            return Err(Error::StepTooSmall {
                t,
                step: st.h,
                min_step: span / DP_MAX_ATTEMPTS as f64,
            });
        }
        let mut h = st.h.min(t1 - t);
        let last = h >= t1 - t;
        if h < min_step && !last {
            return Err(Error::StepTooSmall {
                t,
                step: h,
                min_step,
            });
        }
        let mut x = [0.0; 2 * MAX_DOF];
        x[..n].copy_from_slice(&q[..n]);
        x[n..m].copy_from_slice(&v[..n]);
        let mut xs = [0.0; 2 * MAX_DOF];
        for s in 0..7 {
            for i in 0..m {
                let mut acc = x[i];
                for (r, a) in DP_A[s].iter().enumerate().take(s) {
                    acc += h * a * k[r][i];
                }
                xs[i] = acc;
            }
            let (qs, vs) = xs.split_at(n);
            let mut a = [0.0; MAX_DOF];
            accel(t + DP_C[s] * h, &qs[..n], &vs[..n], &mut a[..n])?;
            k[s][..n].copy_from_slice(&vs[..n]);
            k[s][n..m].copy_from_slice(&a[..n]);
        }
        // xs now holds the 5th-order solution (row 7 of A = b).
        let mut err = 0.0;
        for i in 0..m {
            let e: f64 = (0..7).map(|s| DP_E[s] * k[s][i]).sum::<f64>() * h;
            let sc = st.atol + st.rtol * x[i].abs().max(xs[i].abs());
            err += (e / sc) * (e / sc);
        }
        let err = (err / m as f64).sqrt();
        if !err.is_finite() {
            h *= 0.2;
            st.h = h;
            if h < min_step {
                return Err(Error::StepTooSmall {
                    t,
                    step: h,
                    min_step,
                });
            }
            continue;
        }
        let fac = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            t = if last { t1 } else { t + h };
            q[..n].copy_from_slice(&xs[..n]);
            v[..n].copy_from_slice(&xs[n..m]);
            check(t, &q[..n], &v[..n])?;
            if !last {
                st.h = h * fac;
            } else {
                st.h = st.h.max(h * fac);
            }
        } else {
            st.h = h * fac;
            if st.h < min_step {
                return Err(Error::StepTooSmall {
                    t,
                    step: st.h,
                    min_step,
                });
            }
        }
    }
    Ok(())
}
