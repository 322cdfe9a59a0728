//! The nominal model M0, C0, G0 of (2) (SPEC §4): link masses and inertia tensors of the true
//! model scaled by seeded factors in [1 − spread, 1 + spread] (default spread 0.2, i.e.
//! [0.8, 1.2]), and **no friction**, so friction and the model error are part of the lumped
//! disturbance D of (5). COM, kinematics and motor armature are kept.
//!
//! **Effective inertia uncertainty per joint** (PUMA 560 at qn = [0, π/4, π, 0, π/4, 0], issue 13
//! item 5): the relative range of the diagonal M_jj(qn) + G_j²J_mj of the nominal model over the
//! default spread (every link mass and inertia factor at 0.8, resp. 1.2; M_jj is affine and
//! non-decreasing in each factor, so these are the extremes). Computed once by
//! `controller/tests/nominal_inertia.rs`, which pins the numbers below (to the 0.0001 % printed)
//! and checks that all 4096 corners of the 12 link factors stay inside the range:
//!
//! | joint | true M_jj(qn), kg·m² | armature exact (default) | `[nominal] armature = true` |
//! |---|---|---|---|
//! | 1 | 3.659375 | ±15.7150 % | ±20 % |
//! | 2 | 4.413742 | ±9.4656 % | ±20 % |
//! | 3 | 0.937842 | ±7.6979 % | ±20 % |
//! | 4 | 0.192532 | ±0.1809 % | ±20 % |
//! | 5 | 0.171348 | ±0.0750 % | ±20 % |
//! | 6 | 0.194105 | ±0.0041 % | ±20 % |
//!
//! With the armature exact, the wrist joints' effective inertia is almost entirely G²J_m, so the
//! "±20 %" spread barely touches them; `armature = true` scales every term, hence exactly ±20 %.

use crate::robot::{Friction, Model};
use crate::Error;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// Nominal-model perturbation as scenario data (TOML `[nominal]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalSpec {
    /// Seed of the factors.
    #[serde(default = "seed")]
    pub seed: u64,
    /// Half-width of the factor interval (default 0.2; 0 ≤ spread < 1; 0 = exact model without
    /// friction).
    #[serde(default = "spread")]
    pub spread: f64,
    /// Also perturb the motor armature G²J_m by a factor in [1 − spread, 1 + spread] per joint
    /// (default false: the armature is exact, as before). Drawn after all mass and inertia
    /// factors, so the link factors of a seed do not change when this is switched on.
    #[serde(default)]
    pub armature: bool,
}

fn seed() -> u64 {
    1
}
fn spread() -> f64 {
    0.2
}

impl Default for NominalSpec {
    fn default() -> Self {
        NominalSpec {
            seed: 1,
            spread: 0.2,
            armature: false,
        }
    }
}

/// The nominal model of `truth` per `spec`: per link one mass factor and one inertia factor,
/// drawn uniformly in [1 − spread, 1 + spread] from `StdRng::seed_from_u64(seed)` in the order
/// (mass_0, inertia_0, mass_1, inertia_1, …); friction off.
///
/// # Errors
/// [`Error::InvalidParameter`] for a spread outside [0, 1).
pub fn nominal_model(truth: &Model, spec: &NominalSpec) -> Result<Model, Error> {
    if !(spec.spread >= 0.0 && spec.spread < 1.0) {
        return Err(Error::InvalidParameter {
            what: "nominal spread",
            index: 0,
            value: spec.spread,
            allowed: "[0, 1)",
        });
    }
    let n = truth.dof();
    let mut rng = rand::rngs::StdRng::seed_from_u64(spec.seed);
    let (mut mf, mut inf) = (vec![1.0; n], vec![1.0; n]);
    for i in 0..n {
        let (lo, hi) = (1.0 - spec.spread, 1.0 + spec.spread);
        if spec.spread > 0.0 {
            mf[i] = rng.random_range(lo..=hi);
            inf[i] = rng.random_range(lo..=hi);
        }
    }
    let mut m = truth.with_scaled_inertials(&mf, &inf)?;
    if spec.armature && spec.spread > 0.0 {
        let (lo, hi) = (1.0 - spec.spread, 1.0 + spec.spread);
        let af: Vec<f64> = (0..n).map(|_| rng.random_range(lo..=hi)).collect();
        m = m.with_scaled_armature(&af)?;
    }
    Ok(m.with_friction(Friction::OFF))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::presets::puma560;

    #[test]
    fn nominal_factors_are_in_range_seeded_and_frictionless() {
        let t = puma560();
        let a = nominal_model(&t, &NominalSpec::default()).unwrap();
        let b = nominal_model(&t, &NominalSpec::default()).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.friction(), Friction::OFF);
        for (lt, ln) in t.links().iter().zip(a.links()) {
            if lt.mass > 0.0 {
                let f = ln.mass / lt.mass;
                assert!((0.8..=1.2).contains(&f), "{f}");
            }
            assert_eq!(lt.com, ln.com);
            assert_eq!(lt.jm, ln.jm);
        }
        let c = nominal_model(
            &t,
            &NominalSpec {
                seed: 2,
                spread: 0.2,
                armature: false,
            },
        )
        .unwrap();
        assert_ne!(a, c);
        assert!(nominal_model(
            &t,
            &NominalSpec {
                seed: 2,
                spread: 1.0,
                armature: false,
            }
        )
        .is_err());
    }
}
