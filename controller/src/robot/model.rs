//! The immutable robot [`Model`] (DESIGN §4: Model/Data split, validated at construction).

use super::dh::{rx_mul, twist, AlphaKind, LinkParams, Sym3};
use crate::Error;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Largest number of joints a [`Model`] may have. [`crate::Data`] holds fixed-size arrays of
/// this length so that every kernel runs on the stack without heap allocation.
pub const MAX_DOF: usize = 8;

/// Which friction terms of F(q̇) in the plant (1) are active (SPEC §4 friction convention).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Viscous term B·G²·q̇.
    pub viscous: bool,
    /// Coulomb term |G|·Tc^{sign q̇}.
    pub coulomb: bool,
    /// Smoothed Coulomb term: with `Some(v_s)` (rad/s, finite > 0) the sign is replaced by
    /// tanh(q̇/v_s), i.e. |G|·Tc⁺·tanh(q̇/v_s) for q̇ > 0 and |G|·|Tc⁻|·tanh(q̇/v_s) for q̇ < 0
    /// (continuous; within 1 − tanh(3) ≈ 0.5 % of the sign law for |q̇| ≥ 3v_s). `None`
    /// (default) is the discontinuous sign of SPEC §4, which makes single-sample spikes in D at
    /// velocity reversals. TOML: `friction = { viscous = true, coulomb = true, smoothing = 0.01 }`.
    #[serde(default)]
    pub smoothing: Option<f64>,
}

impl Friction {
    /// Both terms on.
    pub const ON: Friction = Friction {
        viscous: true,
        coulomb: true,
        smoothing: None,
    };
    /// Both terms off (the nominal model of SPEC §4).
    pub const OFF: Friction = Friction {
        viscous: false,
        coulomb: false,
        smoothing: None,
    };

    /// Validates the smoothing velocity (finite > 0 when given).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `friction.smoothing`.
    pub fn validate(&self) -> Result<(), Error> {
        match self.smoothing {
            Some(v) if !(v.is_finite() && v > 0.0) => Err(invalid(
                "friction.smoothing (Coulomb tanh velocity v_s)",
                0,
                v,
                "finite > 0 rad/s",
            )),
            _ => Ok(()),
        }
    }

    /// The Coulomb torque of a link with (already gear-scaled) levels `pos` ≥ 0 and `neg` ≤ 0 at
    /// joint velocity v (module docs of the field `smoothing`), N·m.
    #[inline(always)]
    pub(crate) fn coulomb_torque(&self, pos: f64, neg: f64, v: f64) -> f64 {
        match self.smoothing {
            None => {
                if v > 0.0 {
                    pos
                } else if v < 0.0 {
                    neg
                } else {
                    0.0
                }
            }
            Some(vs) => {
                let t = (v / vs).tanh();
                if t > 0.0 {
                    pos * t
                } else {
                    -neg * t
                }
            }
        }
    }
}

/// Per-link constants precomputed from [`LinkParams`] for the kernels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkK {
    pub sa: f64,
    pub ca: f64,
    pub a: f64,
    pub d: f64,
    pub offset: f64,
    pub mass: f64,
    /// COM in frame i.
    pub com: Vector3<f64>,
    /// Inertia about the COM in frame i.
    pub inertia: Matrix3<f64>,
    /// Inertia tensor is exactly zero (skips work in the kernels).
    pub inertia_zero: bool,
    /// G²·J_m.
    pub armature: f64,
    /// B·G² (link-side viscous coefficient).
    pub visc: f64,
    /// |G|·Tc⁺.
    pub coul_pos: f64,
    /// |G|·Tc⁻.
    pub coul_neg: f64,
    /// Origin of frame i relative to origin i−1, in frame i: [a, d sin α, d cos α].
    pub pstar: Vector3<f64>,
    /// First moment m·c about the origin of frame i, in frame i.
    pub h: Vector3<f64>,
    /// How Rx(α) is applied ([`AlphaKind`]; `sa`, `ca` are exact for the snapped kinds).
    pub kind: AlphaKind,
    /// First moment m·r of the link about origin i−1 in the joint frame i′ (frame i−1 turned
    /// by Rz(θ_i): z along joint i's axis), r = [a, 0, d] + Rx(α)c — constant, since frame i′
    /// moves with link i.
    pub hj: Vector3<f64>,
    /// Rotational inertia about origin i−1 in frame i′: Rx I_c Rxᵀ + m(|r|²E − r rᵀ).
    pub jj: Sym3,
}

/// An immutable serial-chain robot model: standard-DH revolute links with masses, centres of
/// mass, inertia tensors, motor armature G²J_m and switchable viscous + Coulomb friction
/// (SPEC §4, plant (1)). Gravity is a vector in the base frame, m/s².
///
/// Construct with [`Model::new`] (validates every parameter), a preset
/// ([`crate::robot::presets::puma560`], [`crate::robot::presets::planar2`]) or a TOML file
/// ([`Model::from_toml_str`]). Kernels take `&Model` and a [`crate::Data`] workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    params: Vec<LinkParams>,
    links: Vec<LinkK>,
    gravity: Vector3<f64>,
    friction: Friction,
}

fn invalid(what: &'static str, index: usize, value: f64, allowed: &'static str) -> Error {
    Error::InvalidParameter {
        what,
        index,
        value,
        allowed,
    }
}

impl Model {
    /// Builds and validates a model from DH link parameters and the gravity vector (base frame,
    /// m/s²; e.g. `[0, 0, -9.81]`). Friction starts as given by `friction`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for 0 or more than [`MAX_DOF`] links, a negative mass,
    /// J_m, B or Tc⁺, a positive Tc⁻, a zero gear ratio, a non-PSD inertia tensor, or inverted
    /// joint limits; [`Error::NonFinite`] for any non-finite number.
    pub fn new(
        name: &str,
        params: &[LinkParams],
        gravity: [f64; 3],
        friction: Friction,
    ) -> Result<Self, Error> {
        let n = params.len();
        if n == 0 || n > MAX_DOF {
            return Err(invalid("number of links", 0, n as f64, "1..=8"));
        }
        friction.validate()?;
        for (index, g) in gravity.iter().enumerate() {
            if !g.is_finite() {
                return Err(Error::NonFinite {
                    what: "gravity",
                    index,
                });
            }
        }
        let mut links = Vec::with_capacity(n);
        for (i, p) in params.iter().enumerate() {
            let mut all = vec![p.d, p.a, p.alpha, p.offset, p.mass, p.jm, p.gear, p.viscous];
            all.extend_from_slice(&p.com);
            all.extend_from_slice(&p.inertia);
            all.extend_from_slice(&p.products);
            all.extend_from_slice(&p.coulomb);
            if let Some(l) = p.qlim {
                all.extend_from_slice(&l);
            }
            if all.iter().any(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    what: "link parameters (index = link)",
                    index: i,
                });
            }
            if p.mass < 0.0 {
                return Err(invalid("link mass", i, p.mass, ">= 0 kg"));
            }
            if p.jm < 0.0 {
                return Err(invalid("motor inertia jm", i, p.jm, ">= 0 kg m^2"));
            }
            if p.gear == 0.0 {
                return Err(invalid("gear ratio", i, p.gear, "nonzero"));
            }
            if p.viscous < 0.0 {
                return Err(invalid("viscous friction B", i, p.viscous, ">= 0"));
            }
            if p.coulomb[0] < 0.0 {
                return Err(invalid("Coulomb friction Tc+", i, p.coulomb[0], ">= 0 N m"));
            }
            if p.coulomb[1] > 0.0 {
                return Err(invalid("Coulomb friction Tc-", i, p.coulomb[1], "<= 0 N m"));
            }
            if let Some([lo, hi]) = p.qlim {
                if lo >= hi {
                    return Err(invalid("joint limit lower bound", i, lo, "< upper bound"));
                }
            }
            let inertia = p.inertia_tensor();
            let eig = inertia.symmetric_eigenvalues();
            let scale = p.inertia.iter().map(|v| v.abs()).fold(0.0, f64::max);
            // PSD up to the rounding of a 3x3 symmetric eigen-solve: 8 ε · max|I_jj|.
            let tol = 8.0 * f64::EPSILON * scale;
            let min = eig.min();
            if min < -tol {
                return Err(invalid(
                    "inertia tensor min eigenvalue",
                    i,
                    min,
                    ">= 0 (PSD)",
                ));
            }
            let (sa, ca, kind) = twist(p.alpha);
            let g = p.gear.abs();
            let com = Vector3::from(p.com);
            let r = Vector3::new(p.a, 0.0, p.d) + rx_mul(kind, sa, ca, &com);
            let mut jj = Sym3::from_matrix(&inertia).rx_congruence(kind, sa, ca);
            let rr = r.dot(&r);
            jj.add(&Sym3 {
                xx: p.mass * (rr - r.x * r.x),
                yy: p.mass * (rr - r.y * r.y),
                zz: p.mass * (rr - r.z * r.z),
                xy: -p.mass * r.x * r.y,
                xz: -p.mass * r.x * r.z,
                yz: -p.mass * r.y * r.z,
            });
            links.push(LinkK {
                sa,
                ca,
                a: p.a,
                d: p.d,
                offset: p.offset,
                mass: p.mass,
                com,
                inertia,
                inertia_zero: p.inertia.iter().chain(p.products.iter()).all(|v| *v == 0.0),
                armature: p.gear * p.gear * p.jm,
                visc: p.viscous * g * g,
                coul_pos: g * p.coulomb[0],
                coul_neg: g * p.coulomb[1],
                pstar: Vector3::new(p.a, p.d * sa, p.d * ca),
                h: com * p.mass,
                kind,
                hj: r * p.mass,
                jj,
            });
        }
        Ok(Model {
            name: name.to_string(),
            params: params.to_vec(),
            links,
            gravity: Vector3::from(gravity),
            friction,
        })
    }

    /// Number of joints n.
    #[inline]
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The validated link parameters.
    pub fn links(&self) -> &[LinkParams] {
        &self.params
    }

    /// Gravity vector in the base frame, m/s².
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity.into()
    }

    /// Active friction terms.
    pub fn friction(&self) -> Friction {
        self.friction
    }

    /// A copy with the friction switch changed.
    pub fn with_friction(&self, friction: Friction) -> Model {
        let mut m = self.clone();
        m.friction = friction;
        m
    }

    /// A copy with link i's mass multiplied by `mass_factors[i]` and its inertia tensor by
    /// `inertia_factors[i]` (COM, armature and friction unchanged). Used for the nominal model
    /// M0 of (2) (SPEC §4).
    ///
    /// # Errors
    /// [`Error::WrongLength`]; [`Error::InvalidParameter`] for a negative or non-finite factor.
    pub fn with_scaled_inertials(
        &self,
        mass_factors: &[f64],
        inertia_factors: &[f64],
    ) -> Result<Model, Error> {
        let n = self.dof();
        crate::error::check_vec("mass_factors", mass_factors, n)?;
        crate::error::check_vec("inertia_factors", inertia_factors, n)?;
        let mut params = self.params.clone();
        for (i, p) in params.iter_mut().enumerate() {
            if mass_factors[i] < 0.0 {
                return Err(invalid("mass factor", i, mass_factors[i], ">= 0"));
            }
            if inertia_factors[i] < 0.0 {
                return Err(invalid("inertia factor", i, inertia_factors[i], ">= 0"));
            }
            p.mass *= mass_factors[i];
            for v in p.inertia.iter_mut().chain(p.products.iter_mut()) {
                *v *= inertia_factors[i];
            }
        }
        Model::new(&self.name, &params, self.gravity.into(), self.friction)
    }

    /// A copy with link i's motor armature J_m (hence G²J_m) multiplied by `factors[i]` (the
    /// nominal-model option `nominal.armature`, SPEC §4 review).
    ///
    /// # Errors
    /// [`Error::WrongLength`]; [`Error::InvalidParameter`] for a negative or non-finite factor.
    pub fn with_scaled_armature(&self, factors: &[f64]) -> Result<Model, Error> {
        crate::error::check_vec("armature_factors", factors, self.dof())?;
        let mut params = self.params.clone();
        for (i, p) in params.iter_mut().enumerate() {
            if factors[i] < 0.0 {
                return Err(invalid("armature factor", i, factors[i], ">= 0"));
            }
            p.jm *= factors[i];
        }
        Model::new(&self.name, &params, self.gravity.into(), self.friction)
    }

    /// A copy whose links all use the general twist rotation (same sin α, cos α values), to
    /// test that the snapped [`AlphaKind`]s change no result.
    #[cfg(test)]
    pub(crate) fn with_general_twists(&self) -> Model {
        let mut m = self.clone();
        for l in m.links.iter_mut() {
            l.kind = AlphaKind::General;
        }
        m
    }

    #[inline(always)]
    pub(crate) fn k(&self) -> &[LinkK] {
        &self.links
    }

    #[inline(always)]
    pub(crate) fn gravity_vec(&self) -> Vector3<f64> {
        self.gravity
    }
}
