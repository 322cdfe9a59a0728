//! Scenario keys of the controller side (SPEC §4; issue 13 item 3): every parameter a study may
//! vary, as plain TOML tables of the scenario file so that a sweep can set them by dotted path
//! (`observer.s`, `controller.loop`, `estimator.window`, …) before deserialising.
//!
//! ```toml
//! [observer]
//! s = 0.55                 # α-β-γ design parameter, 0 < s < 1 (SPEC §3)
//!
//! [controller]
//! name = "bks-smooth"      # default for `bks simulate` when --controller is not given
//! loop = "paper"           # "paper": (26) with observer (27); "direct": ê, ė̂ from the α-β-γ states
//! kp = 14.0                # K_p, s⁻² (all joints)
//! kd = 10.0                # K_d, s⁻¹
//! lp = 3.3333333333333335  # L_p of (27), s⁻² (loop "paper" only)
//! ld = 5.666666666666667   # L_d of (27), s⁻¹ (loop "paper" only)
//! mu_d = 5.0               # μ_d of s₁ = ė + μ_d e (30), s⁻¹
//!
//! [estimator]
//! window = 42              # m (samples): FIR window of bks-smooth/-predict, boxcar, lsq-predict;
//!                          # T_w of bks-adaptive/-composite (default 250 for those)
//! min_window = 7           # m_min after a restart (FIR estimators)
//! eval_x = 0.9285714285714286   # basis argument x (bks-smooth default (n+½)/(n+1); bks-predict 1)
//! restart = "surface_crossing"  # "never" | "surface_crossing" | "boundary_layer"
//! phi = 0.05               # boundary-layer half-width φ, rad/s (restart = "boundary_layer")
//! gamma = 2000.0           # adaptation gain γ (bks-adaptive, bks-composite)
//! law = "leakage"          # "leakage" | "projection" (bks-adaptive leakage, bks-composite projection)
//! sigma = 0.05             # leakage σ, s⁻¹
//! bound = 1000.0           # projection bound W_max, rad/s² (bks-composite; 100 if bks-adaptive switches)
//! kappa = 0.25             # prediction-error weight κ, s⁻¹ (bks-composite)
//! ```
//!
//! Every key is optional; an absent key keeps the controller's documented default, so a scenario
//! without these tables runs exactly as before. Unknown keys are errors (`deny_unknown_fields`).
//! Which key applies to which controller:
//! * `observer.s`: every controller (the α-β-γ bank of the paper family, `tdo-smc`, `ndob`);
//! * `controller.kp`, `kd`: the paper family (`pd`, `raw`, `bks-*`, `boxcar`, `lsq-predict`,
//!   `oracle`) and `ndob`; `lp`, `ld` only the paper family in loop `paper`; `mu_d` the paper
//!   family; `controller.loop` only the paper family. `tdo-smc` has its own gains
//!   (`bks_controller::control::TdoSmcConfig`) and ignores these five keys and the loop.
//! * `estimator.*`: the estimator of the chosen name (a key the estimator does not have is
//!   ignored: e.g. `kappa` for `bks-smooth`).

use super::error::ControlError;
use serde::{Deserialize, Serialize};

/// Which closed loop the paper-family law runs in (SPEC §4 "Loops").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// (26) with the error observer (27) in known-input form (today's loop; default).
    #[default]
    Paper,
    /// The same law with ê = θ̂ − q_d and ė̂ = ω̂ − q̇_d from the α-β-γ states; no (27).
    Direct,
}

impl LoopKind {
    /// The names accepted by `--loop` and `controller.loop`.
    pub const NAMES: [&'static str; 2] = ["paper", "direct"];

    /// The CLI / scenario name.
    pub fn name(self) -> &'static str {
        match self {
            LoopKind::Paper => "paper",
            LoopKind::Direct => "direct",
        }
    }

    /// Parses `paper` or `direct`.
    ///
    /// # Errors
    /// [`ControlError::UnknownLoop`].
    pub fn parse(name: &str) -> Result<Self, ControlError> {
        match name {
            "paper" => Ok(LoopKind::Paper),
            "direct" => Ok(LoopKind::Direct),
            _ => Err(ControlError::UnknownLoop {
                name: name.to_string(),
            }),
        }
    }
}

/// `[observer]`: the α-β-γ bank.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverSettings {
    /// Design parameter s ∈ (0, 1) (SPEC §3, (52)); default 0.55.
    #[serde(default)]
    pub s: Option<f64>,
}

/// `[controller]`: the law (26)–(28) and the loop.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSettings {
    /// Controller name used when the command line gives none.
    #[serde(default)]
    pub name: Option<String>,
    /// The loop (default `paper`).
    #[serde(default, rename = "loop")]
    pub loop_kind: LoopKind,
    /// K_p, s⁻², every joint (default 14, Table 2).
    #[serde(default)]
    pub kp: Option<f64>,
    /// K_d, s⁻¹ (default 10).
    #[serde(default)]
    pub kd: Option<f64>,
    /// L_p of (27), s⁻² (default 10/3).
    #[serde(default)]
    pub lp: Option<f64>,
    /// L_d of (27), s⁻¹ (default 17/3).
    #[serde(default)]
    pub ld: Option<f64>,
    /// μ_d of (30), s⁻¹ (default 5).
    #[serde(default)]
    pub mu_d: Option<f64>,
}

/// Restart rule names of `estimator.restart` (with `estimator.phi` for the boundary layer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestartName {
    /// No restarts.
    Never,
    /// Paper rule 1.
    SurfaceCrossing,
    /// Paper rule 2 (needs φ: `estimator.phi`, default 0.05 rad/s).
    BoundaryLayer,
}

/// Weight-law names of `estimator.law`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawName {
    /// σ-modification (`estimator.sigma`).
    Leakage,
    /// Projection onto |Ŵ_i| ≤ `estimator.bound`.
    Projection,
}

/// `[estimator]`: window, restarts, adaptive gains.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorSettings {
    /// Window length m (FIR estimators) or T_w (adaptive), samples.
    #[serde(default)]
    pub window: Option<usize>,
    /// Window length after a restart, samples (FIR estimators).
    #[serde(default)]
    pub min_window: Option<usize>,
    /// Basis argument x ∈ [0, 1] (BKS FIR estimators).
    #[serde(default)]
    pub eval_x: Option<f64>,
    /// Restart rule.
    #[serde(default)]
    pub restart: Option<RestartName>,
    /// Boundary-layer half-width φ, rad/s.
    #[serde(default)]
    pub phi: Option<f64>,
    /// Adaptation gain γ.
    #[serde(default)]
    pub gamma: Option<f64>,
    /// Weight law.
    #[serde(default)]
    pub law: Option<LawName>,
    /// Leakage σ, s⁻¹.
    #[serde(default)]
    pub sigma: Option<f64>,
    /// Projection bound, rad/s².
    #[serde(default)]
    pub bound: Option<f64>,
    /// Prediction-error weight κ of `bks-composite`, s⁻¹.
    #[serde(default)]
    pub kappa: Option<f64>,
}

/// The three tables together (what [`super::build_controller_with`] reads).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ControlSettings {
    /// `[observer]`.
    pub observer: ObserverSettings,
    /// `[controller]`.
    pub controller: ControllerSettings,
    /// `[estimator]`.
    pub estimator: EstimatorSettings,
}
