//! Two reference controllers for tests and baselines: computed-torque PD on the nominal model
//! (D̂ = 0, CLI name `pd`) and the oracle computed torque with the true D fed in (`oracle`).
//!
//! Both implement u = q̈_d − K_d ė − K_p e (the structure of (26) with D̂ as stated) and the
//! computed torque τ = M0 u + C0 q̇ + G0 of SPEC §4.

use crate::controller::{ControlInput, Controller};
use crate::dynamics::rnea;
use crate::error::check_vec;
use crate::robot::{Data, Model, MAX_DOF};
use crate::sim::plant::{Plant, PlantWorkspace};
use crate::Error;

fn gains(n: usize, kp: &[f64], kd: &[f64]) -> Result<([f64; MAX_DOF], [f64; MAX_DOF]), Error> {
    check_vec("kp", kp, n)?;
    check_vec("kd", kd, n)?;
    let (mut p, mut d) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    for i in 0..n {
        if kp[i] < 0.0 {
            return Err(Error::InvalidParameter {
                what: "kp",
                index: i,
                value: kp[i],
                allowed: ">= 0 s^-2",
            });
        }
        if kd[i] < 0.0 {
            return Err(Error::InvalidParameter {
                what: "kd",
                index: i,
                value: kd[i],
                allowed: ">= 0 s^-1",
            });
        }
        p[i] = kp[i];
        d[i] = kd[i];
    }
    Ok((p, d))
}

/// Computed-torque PD on the nominal model with D̂ = 0:
/// τ = M0(q̂)(q̈_d − K_d(v̂ − q̇_d) − K_p(q̂ − q_d)) + C0(q̂, v̂)v̂ + G0(q̂), with q̂ the measured
/// position and v̂ its backward difference (q̂_k − q̂_{k−1})/dt (v̂ = q̇_d at k = 0).
/// K_p in s⁻², K_d in s⁻¹ (diagonal).
#[derive(Debug, Clone)]
pub struct ComputedTorquePd {
    n: usize,
    kp: [f64; MAX_DOF],
    kd: [f64; MAX_DOF],
    nominal: Model,
    data: Data,
    prev: [f64; MAX_DOF],
    started: bool,
    zero: [f64; MAX_DOF],
}

impl ComputedTorquePd {
    /// A PD controller on `nominal` with diagonal gains.
    ///
    /// # Errors
    /// [`Error::WrongLength`], [`Error::NonFinite`], [`Error::InvalidParameter`] (negative gain).
    pub fn new(nominal: &Model, kp: &[f64], kd: &[f64]) -> Result<Self, Error> {
        let n = nominal.dof();
        let (kp, kd) = gains(n, kp, kd)?;
        Ok(ComputedTorquePd {
            n,
            kp,
            kd,
            nominal: nominal.clone(),
            data: Data::new(nominal),
            prev: [0.0; MAX_DOF],
            started: false,
            zero: [0.0; MAX_DOF],
        })
    }
}

impl Controller for ComputedTorquePd {
    fn name(&self) -> &'static str {
        "pd"
    }

    fn control(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        let n = self.n;
        let (mut v, mut u) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            v[i] = if self.started {
                (x.q_measured[i] - self.prev[i]) / x.dt
            } else {
                x.qd_d[i]
            };
            u[i] = x.qdd_d[i]
                - self.kd[i] * (v[i] - x.qd_d[i])
                - self.kp[i] * (x.q_measured[i] - x.q_d[i]);
            self.prev[i] = x.q_measured[i];
        }
        self.started = true;
        rnea(
            &self.nominal,
            &mut self.data,
            x.q_measured,
            &v[..n],
            &u[..n],
            tau,
        )
    }

    fn estimate(&self) -> Option<&[f64]> {
        Some(&self.zero[..self.n])
    }
}

/// Oracle computed torque: uses the **true** state and feeds in the true D, i.e. it picks u*
/// with u* + D(u*) = v, v = q̈_d − K_d(q̇ − q̇_d) − K_p(q − q_d). Since D is affine in u this is
/// the exact inverse dynamics τ = M v + C q̇ + G + F − τ_d(t) of the true plant; the closed loop
/// is then ë + K_d ė + K_p e = 0 up to the zero-order hold. D̂ = D(u*) = v − u*.
#[derive(Debug, Clone)]
pub struct OracleComputedTorque {
    n: usize,
    kp: [f64; MAX_DOF],
    kd: [f64; MAX_DOF],
    ws: PlantWorkspace,
    est: [f64; MAX_DOF],
}

impl OracleComputedTorque {
    /// An oracle for `plant` with diagonal gains.
    ///
    /// # Errors
    /// As [`ComputedTorquePd::new`].
    pub fn new(plant: &Plant, kp: &[f64], kd: &[f64]) -> Result<Self, Error> {
        let n = plant.dof();
        let (kp, kd) = gains(n, kp, kd)?;
        Ok(OracleComputedTorque {
            n,
            kp,
            kd,
            ws: PlantWorkspace::new(plant),
            est: [0.0; MAX_DOF],
        })
    }
}

impl Controller for OracleComputedTorque {
    fn name(&self) -> &'static str {
        "oracle"
    }

    fn control(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        let n = self.n;
        let tr = &x.truth;
        let mut v = [0.0; MAX_DOF];
        for i in 0..n {
            v[i] = x.qdd_d[i]
                - self.kd[i] * (tr.qd[i] - x.qd_d[i])
                - self.kp[i] * (tr.q[i] - x.q_d[i]);
        }
        tr.inverse_dynamics(&mut self.ws, &v[..n], tau)?;
        tr.disturbance_for_torque(&mut self.ws, tau, &mut self.est[..n])
    }

    fn estimate(&self) -> Option<&[f64]> {
        Some(&self.est[..self.n])
    }
}
