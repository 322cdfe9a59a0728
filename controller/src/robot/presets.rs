//! Robot presets of SPEC §4: the PUMA 560 and the Spong two-link planar arm.

use super::dh::LinkParams;
use super::model::{Friction, Model};
use crate::Error;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// The PUMA 560 "nominal" configuration qn = [0, π/4, π, 0, π/4, 0] rad of the Robotics Toolbox,
/// where SPEC §4's golden values are stated.
pub const PUMA560_QN: [f64; 6] = [0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0];

#[allow(clippy::too_many_arguments)]
fn link(
    d: f64,
    a: f64,
    alpha: f64,
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 3],
    jm: f64,
    gear: f64,
    viscous: f64,
    coulomb: [f64; 2],
    qlim_deg: f64,
) -> LinkParams {
    let lim = qlim_deg.to_radians();
    LinkParams {
        d,
        a,
        alpha,
        offset: 0.0,
        mass,
        com,
        inertia,
        products: [0.0; 3],
        jm,
        gear,
        viscous,
        coulomb,
        qlim: Some([-lim, lim]),
    }
}

/// The PUMA 560 link table of SPEC §4 (Corke & Armstrong-Hélouvry 1994, as in the Robotics
/// Toolbox for Python): standard DH, SI units, COM and inertia about the COM in the link frame,
/// motor-referred J_m, B, Tc and gear ratio G; joint limits ±160°, ±110°, ±135°, ±266°, ±100°,
/// ±266°.
pub fn puma560_links() -> Vec<LinkParams> {
    vec![
        link(
            0.67183,
            0.0,
            FRAC_PI_2,
            0.0,
            [0.0; 3],
            [0.0, 0.35, 0.0],
            200e-6,
            -62.6111,
            1.48e-3,
            [0.395, -0.435],
            160.0,
        ),
        link(
            0.0,
            0.4318,
            0.0,
            17.4,
            [-0.3638, 0.006, 0.2275],
            [0.13, 0.524, 0.539],
            200e-6,
            107.815,
            0.817e-3,
            [0.126, -0.071],
            110.0,
        ),
        link(
            0.15005,
            0.0203,
            -FRAC_PI_2,
            4.8,
            [-0.0203, -0.0141, 0.070],
            [0.066, 0.086, 0.0125],
            200e-6,
            -53.7063,
            1.38e-3,
            [0.132, -0.105],
            135.0,
        ),
        link(
            0.4318,
            0.0,
            FRAC_PI_2,
            0.82,
            [0.0, 0.019, 0.0],
            [1.8e-3, 1.3e-3, 1.8e-3],
            33e-6,
            76.0364,
            71.2e-6,
            [11.2e-3, -16.9e-3],
            266.0,
        ),
        link(
            0.0,
            0.0,
            -FRAC_PI_2,
            0.34,
            [0.0; 3],
            [0.3e-3, 0.4e-3, 0.3e-3],
            33e-6,
            71.923,
            82.6e-6,
            [9.26e-3, -14.5e-3],
            100.0,
        ),
        link(
            0.0,
            0.0,
            0.0,
            0.09,
            [0.0, 0.0, 0.032],
            [0.15e-3, 0.15e-3, 0.04e-3],
            33e-6,
            76.686,
            36.7e-6,
            [3.96e-3, -10.5e-3],
            266.0,
        ),
    ]
}

/// The PUMA 560 of SPEC §4 with friction on, gravity 9.81 m/s² along −z.
pub fn puma560() -> Model {
    Model::new("puma560", &puma560_links(), [0.0, 0.0, -9.81], Friction::ON)
        .expect("the SPEC §4 PUMA 560 table is valid")
}

/// The two-link planar arm of SPEC §4 (Spong): l = 1 m, m = 1 kg point masses at mid-link,
/// zero link inertia, g = 9.8 m/s² along −y of the base (the arm moves in the vertical x–y
/// plane), no armature, no friction. Mass matrix d11 = 1.5 + cos q2, d12 = 0.25 + 0.5 cos q2,
/// d22 = 0.25.
pub fn planar2() -> Model {
    let l = |_: usize| LinkParams {
        d: 0.0,
        a: 1.0,
        alpha: 0.0,
        offset: 0.0,
        mass: 1.0,
        com: [-0.5, 0.0, 0.0],
        inertia: [0.0; 3],
        products: [0.0; 3],
        jm: 0.0,
        gear: 1.0,
        viscous: 0.0,
        coulomb: [0.0; 2],
        qlim: None,
    };
    Model::new("planar2", &[l(0), l(1)], [0.0, -9.8, 0.0], Friction::ON)
        .expect("the SPEC §4 planar arm is valid")
}

/// A preset by name: `puma560` or `planar2`.
///
/// # Errors
/// [`Error::UnknownRobot`] for any other name.
pub fn by_name(name: &str) -> Result<Model, Error> {
    match name {
        "puma560" => Ok(puma560()),
        "planar2" => Ok(planar2()),
        _ => Err(Error::UnknownRobot {
            name: name.to_string(),
        }),
    }
}
