//! Oracle tests of the dynamics kernels (DESIGN §4 "every fast path has an oracle").

use bks_controller::dynamics::*;
use bks_controller::robot::presets::{planar2, puma560, PUMA560_QN};
use bks_controller::{Data, Error, Friction, LinkParams, Model};
use proptest::prelude::*;

/// Relative tolerance for identities that hold exactly in real arithmetic and are evaluated by
/// O(n) sums of O(1)-conditioned terms: c·ε·n with c = 64 (a few dozen flops per entry), n = 6.
const IDENTITY_RTOL: f64 = 64.0 * f64::EPSILON * 6.0;

fn scale(v: &[f64]) -> f64 {
    v.iter().fold(1.0_f64, |a, b| a.max(b.abs()))
}

fn models() -> Vec<Model> {
    vec![puma560(), planar2()]
}

fn arb_state(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-3.0..3.0f64, n),
        prop::collection::vec(-2.0..2.0f64, n),
        prop::collection::vec(-5.0..5.0f64, n),
    )
}

/// Column j of M(q) (CRBA) = RNEA(q, 0, e_j) − RNEA(q, 0, 0) for a frictionless model.
fn crba_columns_equal_rnea(m: &Model, q: &[f64]) -> Result<(), TestCaseError> {
    let n = m.dof();
    let mut d = Data::new(m);
    let mm = mat(m, &mut d, q);
    let zero = vec![0.0; n];
    let mut b = vec![0.0; n];
    rnea(m, &mut d, q, &zero, &zero, &mut b).unwrap();
    let s = scale(&mm).max(scale(&b));
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let mut t = vec![0.0; n];
        rnea(m, &mut d, q, &zero, &e, &mut t).unwrap();
        for i in 0..n {
            prop_assert!(
                (t[i] - b[i] - mm[i * n + j]).abs() <= IDENTITY_RTOL * s,
                "M[{i}][{j}] = {} vs RNEA {}",
                mm[i * n + j],
                t[i] - b[i]
            );
        }
    }
    Ok(())
}

fn mat(model: &Model, data: &mut Data, q: &[f64]) -> Vec<f64> {
    let n = model.dof();
    let mut m = vec![0.0; n * n];
    mass_matrix(model, data, q, &mut m).unwrap();
    m
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// M q̈ + C q̇ + G + F = RNEA(q, q̇, q̈).
    #[test]
    fn rnea_equals_m_qdd_plus_c_qd_plus_g_plus_f((q, qd, qdd) in arb_state(6)) {
        let m = puma560();
        let mut d = Data::new(&m);
        let n = 6;
        let mut tau = vec![0.0; n];
        rnea(&m, &mut d, &q, &qd, &qdd, &mut tau).unwrap();
        let mm = mat(&m, &mut d, &q);
        let (mut c, mut g, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        coriolis_vector(&m, &mut d, &q, &qd, &mut c).unwrap();
        gravity(&m, &mut d, &q, &mut g).unwrap();
        friction(&m, &qd, &mut f).unwrap();
        let mut cm = vec![0.0; n * n];
        coriolis_matrix(&m, &mut d, &q, &qd, &mut cm).unwrap();
        let s = scale(&tau).max(scale(&mm) * scale(&qdd));
        for i in 0..n {
            let mq: f64 = (0..n).map(|j| mm[i * n + j] * qdd[j]).sum();
            let cq: f64 = (0..n).map(|j| cm[i * n + j] * qd[j]).sum();
            prop_assert!((mq + c[i] + g[i] + f[i] - tau[i]).abs() <= IDENTITY_RTOL * s);
            // the Christoffel matrix reproduces the Coriolis vector
            prop_assert!((cq - c[i]).abs() <= IDENTITY_RTOL * s);
        }
    }

    /// Column j of M(q) = RNEA(q, 0, e_j) − RNEA(q, 0, 0) with friction off.
    #[test]
    fn mass_matrix_columns_equal_rnea_unit_accelerations((q, _qd, _qdd) in arb_state(6)) {
        crba_columns_equal_rnea(&puma560().with_friction(Friction::OFF), &q)?;
    }

    /// forward ∘ inverse = identity: FD(q, q̇, RNEA(q, q̇, q̈)) = q̈.
    #[test]
    fn forward_of_inverse_dynamics_is_identity((q, qd, qdd) in arb_state(6)) {
        let m = puma560();
        let mut d = Data::new(&m);
        let mut tau = vec![0.0; 6];
        rnea(&m, &mut d, &q, &qd, &qdd, &mut tau).unwrap();
        let mut back = vec![0.0; 6];
        forward_dynamics(&m, &mut d, &q, &qd, &tau, &mut back).unwrap();
        // Error amplification is the condition number of M (≤ ~1e3 for the PUMA: armature
        // dominates the wrist); 1e3 · IDENTITY_RTOL · scale(τ)/λ_min(M) ~ 1e3 · rtol · scale(q̈).
        let s = scale(&qdd);
        for i in 0..6 {
            prop_assert!((back[i] - qdd[i]).abs() <= 1e3 * IDENTITY_RTOL * s, "{i}: {} vs {}", back[i], qdd[i]);
        }
    }

    /// Ṁ − 2C is skew-symmetric (Christoffel C), with Ṁ by central differences along q̇.
    #[test]
    fn mdot_minus_2c_is_skew_symmetric((q, qd, _qdd) in arb_state(6)) {
        let m = puma560();
        let mut d = Data::new(&m);
        let n = 6;
        // Central difference: truncation h²/6·|d³M/dt³| ≈ h²·|M|·|q̇|³, rounding ε|M|/h. With
        // h = 1e-4, |q̇| ≤ 2 (so |q̇|³ ≤ 8·√6³) the bound is ≈ 1e-6·|M|.
        let h = 1e-4;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let (mp, mmn) = (mat(&m, &mut d, &qp), mat(&m, &mut d, &qm));
        let mut c = vec![0.0; n * n];
        coriolis_matrix(&m, &mut d, &q, &qd, &mut c).unwrap();
        let s = scale(&mp);
        let tol = h * h * s * 8.0 * 6f64.powf(1.5) + 1e3 * f64::EPSILON * s / h;
        for i in 0..n {
            for j in 0..n {
                let nij = (mp[i * n + j] - mmn[i * n + j]) / (2.0 * h) - 2.0 * c[i * n + j];
                let nji = (mp[j * n + i] - mmn[j * n + i]) / (2.0 * h) - 2.0 * c[j * n + i];
                prop_assert!((nij + nji).abs() <= tol, "N+Nᵀ[{i}{j}] = {}", nij + nji);
            }
        }
    }
}

/// The Spong closed form of SPEC §4: d11 = 1.5 + cos q2, d12 = 0.25 + 0.5 cos q2, d22 = 0.25.
#[test]
fn planar2_mass_matrix_matches_spong_closed_form() {
    let m = planar2();
    let mut d = Data::new(&m);
    for q2 in [-2.0, -0.3, 0.0, 0.7, 3.0] {
        let mm = mat(&m, &mut d, &[0.4, q2]);
        let want = [
            1.5 + q2.cos(),
            0.25 + 0.5 * q2.cos(),
            0.25 + 0.5 * q2.cos(),
            0.25,
        ];
        for k in 0..4 {
            assert!(
                (mm[k] - want[k]).abs() <= IDENTITY_RTOL,
                "{k}: {} vs {}",
                mm[k],
                want[k]
            );
        }
    }
    // gravity of the planar arm: G1 = 1.5 g cos q1 + 0.5 g cos(q1+q2), G2 = 0.5 g cos(q1+q2).
    let (q1, q2) = (0.3, -1.1);
    let mut g = [0.0; 2];
    gravity(&m, &mut d, &[q1, q2], &mut g).unwrap();
    let gg = 9.8;
    assert!(
        (g[0] - (1.5 * gg * q1.cos() + 0.5 * gg * (q1 + q2).cos())).abs() <= IDENTITY_RTOL * 20.0
    );
    assert!((g[1] - 0.5 * gg * (q1 + q2).cos()).abs() <= IDENTITY_RTOL * 20.0);
}

#[test]
fn every_model_rejects_wrong_lengths_and_non_finite_input() {
    for m in models() {
        let n = m.dof();
        let mut d = Data::new(&m);
        let mut tau = vec![0.0; n];
        let ok = vec![0.1; n];
        let short = vec![0.1; n - 1];
        assert_eq!(
            rnea(&m, &mut d, &short, &ok, &ok, &mut tau),
            Err(Error::WrongLength {
                what: "q",
                expected: n,
                got: n - 1
            })
        );
        let mut bad = ok.clone();
        bad[n - 1] = f64::NAN;
        assert_eq!(
            rnea(&m, &mut d, &ok, &bad, &ok, &mut tau),
            Err(Error::NonFinite {
                what: "qd",
                index: n - 1
            })
        );
        bad[n - 1] = f64::INFINITY;
        assert!(matches!(
            forward_dynamics(&m, &mut d, &ok, &ok, &bad, &mut tau),
            Err(Error::NonFinite { .. })
        ));
        let mut small = vec![0.0; n * n - 1];
        assert!(matches!(
            mass_matrix(&m, &mut d, &ok, &mut small),
            Err(Error::WrongLength { .. })
        ));
    }
    // a workspace made for another model
    let (p, s) = (puma560(), planar2());
    let mut d = Data::new(&s);
    let mut tau = [0.0; 6];
    assert!(matches!(
        rnea(&p, &mut d, &PUMA560_QN, &[0.0; 6], &[0.0; 6], &mut tau),
        Err(Error::WrongLength { .. })
    ));
}

#[test]
fn model_file_round_trips_and_bad_parameters_are_rejected() {
    let m = puma560();
    let text = m.to_toml_string().unwrap();
    let back = Model::from_toml_str(&text).unwrap();
    assert_eq!(back, m);
    let mut links = m.links().to_vec();
    links[1].mass = -1.0;
    assert!(matches!(
        Model::new("x", &links, [0.0, 0.0, -9.81], Friction::ON),
        Err(Error::InvalidParameter {
            what: "link mass",
            index: 1,
            ..
        })
    ));
    let mut links = m.links().to_vec();
    links[2].products = [1.0, 0.0, 0.0]; // |Ixy| > sqrt(Ixx Iyy): indefinite
    assert!(matches!(
        Model::new("x", &links, [0.0; 3], Friction::ON),
        Err(Error::InvalidParameter { index: 2, .. })
    ));
    assert!(matches!(
        Model::from_toml_str("name = 'a'\nbogus = 1\nlink = []"),
        Err(Error::Parse { .. })
    ));
    assert!(matches!(
        Model::from_toml_str("name = 'a'\nlink = []"),
        Err(Error::InvalidParameter { .. })
    ));
}

/// A random standard-DH chain: every twist either a snapped one (0, ±π/2, which the kernels
/// apply as permutations) or an arbitrary angle (the general rotation), arbitrary a, d,
/// offsets, COMs and (diagonally dominant, hence PSD) inertia tensors with products.
fn arb_chain(n: usize) -> impl Strategy<Value = Model> {
    use std::f64::consts::FRAC_PI_2;
    let twist = prop_oneof![
        Just(0.0),
        Just(FRAC_PI_2),
        Just(-FRAC_PI_2),
        -3.1..3.1f64,
        -3.1..3.1f64,
    ];
    let link = (
        twist,
        (-0.6..0.6f64, -0.6..0.6f64, -3.0..3.0f64),
        (0.1..6.0f64, prop::array::uniform3(-0.3..0.3f64)),
        (
            prop::array::uniform3(0.02..0.6f64),
            prop::array::uniform3(-0.006..0.006f64),
        ),
        0.0..0.5f64,
    );
    prop::collection::vec(link, n).prop_map(|ls| {
        let params: Vec<LinkParams> = ls
            .into_iter()
            .map(
                |(alpha, (a, d, offset), (mass, com), (inertia, products), jm)| LinkParams {
                    d,
                    a,
                    alpha,
                    offset,
                    mass,
                    com,
                    inertia,
                    products,
                    jm,
                    gear: 1.0,
                    viscous: 0.0,
                    coulomb: [0.0, 0.0],
                    qlim: None,
                },
            )
            .collect();
        Model::new("random", &params, [0.0, 0.0, -9.81], Friction::OFF).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Random chains (general and snapped twists) of every length 1..=8 (each DOF has its own
    /// compiled copy of the kernels): CRBA columns = RNEA unit accelerations and
    /// forward ∘ inverse = identity.
    #[test]
    fn random_chain_crba_equals_rnea_columns(
        (m, (q, qd, qdd)) in (1usize..=8).prop_flat_map(|n| (arb_chain(n), arb_state(n))),
    ) {
        let n = m.dof();
        prop_assert_eq!(q.len(), n);
        crba_columns_equal_rnea(&m, &q)?;
        let mut d = Data::new(&m);
        let mm = mat(&m, &mut d, &q);
        let mut tau = vec![0.0; n];
        rnea(&m, &mut d, &q, &qd, &qdd, &mut tau).unwrap();
        let mut back = vec![0.0; n];
        forward_dynamics(&m, &mut d, &q, &qd, &tau, &mut back).unwrap();
        // Backward error (independent of M's conditioning): RNEA(q, q̇, FD(q, q̇, τ)) = τ.
        let mut again = vec![0.0; n];
        rnea(&m, &mut d, &q, &qd, &back, &mut again).unwrap();
        let st = scale(&tau).max(scale(&mm) * scale(&back));
        for i in 0..n {
            prop_assert!((again[i] - tau[i]).abs() <= IDENTITY_RTOL * st,
                "τ[{i}] = {} vs {}", again[i], tau[i]);
        }
    }
}
