//! The simulated plant: true model (with friction), nominal model, external τ_d(t), and the
//! exact lumped disturbance D of (5) in acceleration form.
//!
//! **Definition (acceleration form, used throughout the crate).** With the nominal model
//! (M0, C0, G0, no friction) and a computed torque τ = M0(q)·u + C0(q,q̇)q̇ + G0(q), the plant
//! (1) gives q̈ = u + D, i.e.
//!
//! D(q, q̇, τ, t) := q̈_true − M0(q)⁻¹(τ − C0(q,q̇)q̇ − G0(q)),
//!
//! q̈_true = M(q)⁻¹(τ + τ_d(t) − C(q,q̇)q̇ − G(q) − F(q̇)) from the true model. D lumps model
//! error, friction and τ_d; it depends on the applied τ (equivalently on u) whenever M ≠ M0.
//! **Torque form:** D_τ := M0(q)·D = M0 q̈_true + C0 q̇ + G0 − τ, N·m.

use crate::dynamics::forward::{forward_unchecked, forward_unchecked_with_trig, ldlt, ldlt_solve};
use crate::dynamics::rnea::{rnea_unchecked, rnea_unchecked_with_trig};
use crate::error::{check_len, check_vec};
use crate::noise::VibrationNoise;
use crate::robot::{Data, Model, MAX_DOF};
use crate::{disturbance::Disturbance, Error};

const ZEROS: [f64; MAX_DOF] = [0.0; MAX_DOF];

/// True model, nominal model and external torque of one simulation (SPEC §4).
#[derive(Debug, Clone)]
pub struct Plant {
    truth: Model,
    nominal: Model,
    disturbance: Disturbance,
    vibration: Option<VibrationNoise>,
    /// True and nominal DH joint offsets agree (θ_i = q_i + offset_i is the same in both).
    same_offsets: bool,
}

/// sin θ_i, cos θ_i of the true model at a state q_a (the first stage of an RK4 step), from
/// which the other stages' values are obtained by the angle-addition formula
/// sin(θ_a + δ) = sin θ_a cos δ + cos θ_a sin δ, cos(θ_a + δ) = cos θ_a cos δ − sin θ_a sin δ
/// with δ = q − q_a and Taylor polynomials of sin δ, cos δ (|δ| ≤ [`TRIG_ANCHOR_MAX`]; beyond,
/// sin/cos are evaluated directly). Exact to rounding: the omitted Taylor terms are
/// < δ⁹/9! ≈ 3e-24 relative.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrigAnchor {
    q: [f64; MAX_DOF],
    st: [f64; MAX_DOF],
    ct: [f64; MAX_DOF],
}

/// Largest |q − q_a| (rad) for which [`TrigAnchor`] uses the angle-addition formula.
const TRIG_ANCHOR_MAX: f64 = 1e-2;

/// Preallocated workspace for the [`Plant`] functions (two [`Data`] and buffers); allocation-free.
#[derive(Debug, Clone)]
pub struct PlantWorkspace {
    pub(crate) truth: Data,
    pub(crate) nominal: Data,
    buf: [f64; MAX_DOF],
}

impl PlantWorkspace {
    /// A workspace for `plant`.
    pub fn new(plant: &Plant) -> Self {
        PlantWorkspace {
            truth: Data::new(&plant.truth),
            nominal: Data::new(&plant.nominal),
            buf: [0.0; MAX_DOF],
        }
    }
}

impl Plant {
    /// Assembles a plant. `disturbance` and `vibration` must have been built for this DOF.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if the two models differ in DOF.
    pub fn new(
        truth: Model,
        nominal: Model,
        disturbance: Disturbance,
        vibration: Option<VibrationNoise>,
    ) -> Result<Self, Error> {
        if truth.dof() != nominal.dof() {
            return Err(Error::WrongLength {
                what: "nominal model DOF",
                expected: truth.dof(),
                got: nominal.dof(),
            });
        }
        let same_offsets = truth
            .links()
            .iter()
            .zip(nominal.links())
            .all(|(a, b)| a.offset == b.offset);
        Ok(Plant {
            truth,
            nominal,
            disturbance,
            vibration,
            same_offsets,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.truth.dof()
    }

    /// The true model (M, C, G, F of (1)).
    pub fn truth(&self) -> &Model {
        &self.truth
    }

    /// The nominal model (M0, C0, G0 of (2); no friction).
    pub fn nominal(&self) -> &Model {
        &self.nominal
    }

    /// The external disturbance case.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }

    /// Replaces the external disturbance case (the vibration noise is kept). Used to fork a
    /// case run from a reference run at a time before the case's window opens: τ_d = 0 for
    /// t ≤ t0 (module `disturbance`), so the forked run equals the run from scratch.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if `disturbance` drives more joints than the plant has.
    pub fn set_disturbance(&mut self, disturbance: Disturbance) -> Result<(), Error> {
        if disturbance.joints() > self.dof() {
            return Err(Error::WrongLength {
                what: "disturbance joints (at most the DOF)",
                expected: self.dof(),
                got: disturbance.joints(),
            });
        }
        self.disturbance = disturbance;
        Ok(())
    }

    /// The vibration noise, if on.
    pub fn vibration(&self) -> Option<&VibrationNoise> {
        self.vibration.as_ref()
    }

    /// External torque τ_d(t) of (1) = disturbance case + vibration noise, N·m, written to `out`
    /// (n entries). Allocation-free.
    #[inline]
    pub fn external_torque(&self, t: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        self.disturbance.add_torque(t, out);
        if let Some(v) = &self.vibration {
            v.add_torque(t, out);
        }
    }

    /// τ + τ_d(t): the applied torque plus the scenario's external torque (first n entries).
    #[inline]
    fn total_torque(&self, tau: &[f64], t: f64) -> [f64; MAX_DOF] {
        let n = self.dof();
        let mut tt = [0.0; MAX_DOF];
        self.external_torque(t, &mut tt[..n]);
        for i in 0..n {
            tt[i] += tau[i];
        }
        tt
    }

    /// True q̈ (rad/s²) under applied τ at time t, inputs unchecked.
    #[inline]
    pub(crate) fn accel_unchecked(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        t: f64,
        qdd: &mut [f64],
    ) -> Result<(), Error> {
        let n = self.dof();
        let tt = self.total_torque(tau, t);
        forward_unchecked(&self.truth, &mut ws.truth, q, qd, &tt[..n], qdd)
    }

    /// The truth's sin θ, cos θ at q, left in `ws` by the last [`Plant::accel_unchecked`] at q.
    #[inline]
    pub(crate) fn trig_anchor(&self, ws: &PlantWorkspace, q: &[f64]) -> TrigAnchor {
        let n = self.dof();
        let mut a = TrigAnchor {
            q: [0.0; MAX_DOF],
            st: ws.truth.st,
            ct: ws.truth.ct,
        };
        a.q[..n].copy_from_slice(&q[..n]);
        a
    }

    /// As [`Plant::accel_unchecked`] at a state q near the anchor's (see [`TrigAnchor`]).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn accel_near_unchecked(
        &self,
        ws: &mut PlantWorkspace,
        anchor: &TrigAnchor,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        t: f64,
        qdd: &mut [f64],
    ) -> Result<(), Error> {
        let n = self.dof().min(MAX_DOF);
        let links = self.truth.links();
        let q = &q[..n];
        for i in 0..n {
            let d = q[i] - anchor.q[i];
            let (st, ct) = if d.abs() <= TRIG_ANCHOR_MAX {
                let d2 = d * d;
                // Horner forms of the Taylor series (multiplications by 1/k, no divisions)
                let sd = d
                    * (1.0
                        - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
                let cd = 1.0
                    - d2 * 0.5
                        * (1.0
                            - d2 * (1.0 / 12.0)
                                * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
                let (sa, ca) = (anchor.st[i], anchor.ct[i]);
                (sa * cd + ca * sd, ca * cd - sa * sd)
            } else {
                (q[i] + links[i].offset).sin_cos()
            };
            ws.truth.st[i] = st;
            ws.truth.ct[i] = ct;
        }
        let tt = self.total_torque(tau, t);
        forward_unchecked_with_trig(&self.truth, &mut ws.truth, qd, &tt[..n], qdd)
    }

    /// True acceleration q̈ = M⁻¹(τ + τ_d(t) − Cq̇ − G − F) of (1), rad/s².
    ///
    /// # Errors
    /// [`Error::WrongLength`], [`Error::NonFinite`], [`Error::NotPositiveDefinite`].
    pub fn true_acceleration(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        t: f64,
        qdd: &mut [f64],
    ) -> Result<(), Error> {
        self.check(q, qd, tau, "tau", qdd)?;
        self.accel_unchecked(ws, q, qd, tau, t, qdd)
    }

    fn check(
        &self,
        q: &[f64],
        qd: &[f64],
        x: &[f64],
        what: &'static str,
        out: &[f64],
    ) -> Result<(), Error> {
        let n = self.dof();
        check_vec("q", q, n)?;
        check_vec("qd", qd, n)?;
        check_vec(what, x, n)?;
        check_len("output", out, n)
    }

    /// D from a known true acceleration: D = q̈_true − M0⁻¹(τ − b0); also returns u = M0⁻¹(τ − b0)
    /// in `u_out`. Inputs unchecked. `qdd_true` must have just been computed by
    /// [`Plant::accel_unchecked`] at the same q with the same `ws` (its sin θ, cos θ are reused).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn disturbance_from_accel(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd_true: &[f64],
        d: &mut [f64],
        u_out: &mut [f64],
    ) -> Result<(), Error> {
        let n = self.dof();
        let nd = &mut ws.nominal;
        if self.same_offsets {
            // the truth was just evaluated at this q: reuse its sin θ, cos θ
            nd.st = ws.truth.st;
            nd.ct = ws.truth.ct;
            rnea_unchecked_with_trig(&self.nominal, nd, qd, &ZEROS[..n], &mut ws.buf[..n]);
        } else {
            rnea_unchecked(&self.nominal, nd, q, qd, &ZEROS[..n], &mut ws.buf[..n]);
        }
        for i in 0..n {
            u_out[i] = tau[i] - ws.buf[i];
        }
        crate::dynamics::crba::crba_from_trig(&self.nominal, nd); // sin θ, cos θ from RNEA above
        let inv = ldlt(&mut nd.mm, n, "nominal mass matrix")?;
        ldlt_solve(&nd.mm, &inv, n, u_out);
        for i in 0..n {
            d[i] = qdd_true[i] - u_out[i];
        }
        Ok(())
    }

    /// The lumped disturbance D of (5), acceleration form (module docs), for the applied torque
    /// τ at state (q, q̇) and time t; rad/s². Allocation-free.
    ///
    /// # Errors
    /// [`Error::WrongLength`], [`Error::NonFinite`], [`Error::NotPositiveDefinite`].
    pub fn lumped_disturbance(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        t: f64,
        d: &mut [f64],
    ) -> Result<(), Error> {
        self.check(q, qd, tau, "tau", d)?;
        let n = self.dof();
        let mut acc = [0.0; MAX_DOF];
        let mut u = [0.0; MAX_DOF];
        self.accel_unchecked(ws, q, qd, tau, t, &mut acc[..n])?;
        self.disturbance_from_accel(ws, q, qd, tau, &acc[..n], d, &mut u[..n])
    }

    /// D of (5) for the computed-torque input u (rad/s²), i.e. for τ = M0 u + C0 q̇ + G0:
    /// D = q̈_true(τ) − u. Allocation-free.
    ///
    /// # Errors
    /// As [`Plant::lumped_disturbance`].
    pub fn lumped_disturbance_for_u(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        t: f64,
        d: &mut [f64],
    ) -> Result<(), Error> {
        self.check(q, qd, u, "u", d)?;
        let n = self.dof();
        let mut tau = [0.0; MAX_DOF];
        rnea_unchecked(&self.nominal, &mut ws.nominal, q, qd, u, &mut tau[..n]);
        self.accel_unchecked(ws, q, qd, &tau[..n], t, d)?;
        for i in 0..n {
            d[i] -= u[i];
        }
        Ok(())
    }

    /// Torque form D_τ = M0(q)·D = M0 q̈_true + C0 q̇ + G0 − τ (N·m) for the applied τ.
    /// Allocation-free.
    ///
    /// # Errors
    /// As [`Plant::lumped_disturbance`].
    pub fn lumped_disturbance_torque(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        t: f64,
        d_tau: &mut [f64],
    ) -> Result<(), Error> {
        self.check(q, qd, tau, "tau", d_tau)?;
        let n = self.dof();
        let mut acc = [0.0; MAX_DOF];
        self.accel_unchecked(ws, q, qd, tau, t, &mut acc[..n])?;
        rnea_unchecked(&self.nominal, &mut ws.nominal, q, qd, &acc[..n], d_tau);
        for i in 0..n {
            d_tau[i] -= tau[i];
        }
        Ok(())
    }

    /// The torque that gives the true acceleration `qdd` at (q, q̇, t):
    /// τ = M q̈ + C q̇ + G + F − τ_d(t) (true model; the oracle's control law). Allocation-free.
    ///
    /// # Errors
    /// [`Error::WrongLength`], [`Error::NonFinite`].
    pub fn true_inverse_dynamics(
        &self,
        ws: &mut PlantWorkspace,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        t: f64,
        tau: &mut [f64],
    ) -> Result<(), Error> {
        self.check(q, qd, qdd, "qdd", tau)?;
        let n = self.dof();
        rnea_unchecked(&self.truth, &mut ws.truth, q, qd, qdd, tau);
        self.external_torque(t, &mut ws.buf[..n]);
        for i in 0..n {
            tau[i] -= ws.buf[i];
        }
        Ok(())
    }
}
