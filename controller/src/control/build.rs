//! Controllers by their CLI name (DESIGN §3): [`build_controller`] and [`AnyController`].

use super::error::ControlError;
use super::ndob::{Ndob, NdobConfig};
use super::paper::{DhatSource, PaperConfig, PaperController, PaperGains};
use super::settings::{ControlSettings, LawName, RestartName};
use super::tdo_smc::{TdoSmc, TdoSmcConfig};
use crate::controller::{ControlInput, Controller};
use crate::estimator::{
    BksAdaptiveConfig, BksSmoothConfig, EstimatorSpec, FirConfig, FirKind, RestartRule, WeightLaw,
};
use crate::observer::ObserverGains;
use crate::robot::Model;
use crate::sim::{Recording, Scenario};
use crate::Error;

/// The `--controller` names, in DESIGN §3 order (the estimators-and-loops issue's four last).
pub const CONTROLLER_NAMES: [&str; 11] = [
    "pd",
    "raw",
    "bks-smooth",
    "bks-adaptive",
    "tdo-smc",
    "ndob",
    "oracle",
    "bks-predict",
    "bks-composite",
    "boxcar",
    "lsq-predict",
];

/// Any controller of [`build_controller`] (static dispatch).
#[derive(Debug, Clone)]
pub enum AnyController {
    /// `pd`, `raw`, `bks-smooth`, `bks-adaptive`, `oracle`: the paper's controller (26)–(28).
    Paper(Box<PaperController>),
    /// `tdo-smc`.
    TdoSmc(Box<TdoSmc>),
    /// `ndob`.
    Ndob(Box<Ndob>),
}

/// The paper configuration (Table 2 preset) used for the name `name` ∈ {pd, raw, bks-smooth,
/// bks-adaptive, oracle, bks-predict, bks-composite, boxcar, lsq-predict}, for callers that want
/// to change a parameter before building.
///
/// # Errors
/// [`ControlError::UnknownController`] for other names; n ∉ 1..=8.
pub fn paper_config(name: &str, n: usize) -> Result<PaperConfig, ControlError> {
    let dhat = match name {
        "pd" => DhatSource::Estimator(EstimatorSpec::None),
        "raw" => DhatSource::Estimator(EstimatorSpec::Raw),
        "bks-smooth" => DhatSource::Estimator(EstimatorSpec::BksSmooth(BksSmoothConfig::default())),
        "bks-adaptive" => {
            DhatSource::Estimator(EstimatorSpec::BksAdaptive(BksAdaptiveConfig::default()))
        }
        "oracle" => DhatSource::Oracle,
        "bks-composite" => {
            DhatSource::Estimator(EstimatorSpec::BksAdaptive(BksAdaptiveConfig::composite()))
        }
        "bks-predict" => {
            DhatSource::Estimator(EstimatorSpec::Fir(FirConfig::new(FirKind::BksPredict)))
        }
        "boxcar" => DhatSource::Estimator(EstimatorSpec::Fir(FirConfig::new(FirKind::Boxcar))),
        "lsq-predict" => {
            DhatSource::Estimator(EstimatorSpec::Fir(FirConfig::new(FirKind::LsqPredict)))
        }
        _ => {
            return Err(ControlError::UnknownController {
                name: name.to_string(),
            })
        }
    };
    PaperConfig::table2(n, dhat)
}

/// Builds the controller `name` (one of [`CONTROLLER_NAMES`]) with its documented defaults for
/// the nominal model `nominal` at control period `dt` (s):
/// * `pd`, `raw`, `bks-smooth`, `bks-adaptive`, `oracle` — [`PaperController`] with the Table 2
///   preset and D̂ = 0, the α-β-γ residual, reading (a), reading (b), the true D;
/// * `tdo-smc` — [`TdoSmc`] with [`TdoSmcConfig::default`];
/// * `ndob` — [`Ndob`] with [`NdobConfig::default_for`].
///
/// # Errors
/// [`ControlError::UnknownController`], and any construction error.
pub fn build_controller(
    name: &str,
    nominal: &Model,
    dt: f64,
) -> Result<AnyController, ControlError> {
    build_controller_with(name, nominal, dt, &ControlSettings::default())
}

/// [`paper_config`] with the scenario keys of `settings` applied (module
/// [`super::settings`]: absent keys keep the defaults).
///
/// # Errors
/// As [`paper_config`]; [`ControlError::Model`] / [`ControlError::Parameter`] for a gain out of
/// range (the gains' own validation).
pub fn paper_config_with(
    name: &str,
    n: usize,
    settings: &ControlSettings,
) -> Result<PaperConfig, ControlError> {
    let mut cfg = paper_config(name, n)?;
    let (o, c, e) = (
        &settings.observer,
        &settings.controller,
        &settings.estimator,
    );
    if let Some(s) = o.s {
        cfg.s = s;
    }
    cfg.loop_kind = c.loop_kind;
    if c.kp.is_some() || c.kd.is_some() || c.mu_d.is_some() {
        let g = cfg.gains;
        cfg.gains = PaperGains::new(
            &vec![c.kp.unwrap_or(g.kp(0)); n],
            &vec![c.kd.unwrap_or(g.kd(0)); n],
            c.mu_d.unwrap_or(g.mu_d()),
        )?;
    }
    if c.lp.is_some() || c.ld.is_some() {
        let g = cfg.observer;
        cfg.observer = ObserverGains::new(
            &vec![c.lp.unwrap_or(g.lp(0)); n],
            &vec![c.ld.unwrap_or(g.ld(0)); n],
        )?;
    }
    let rule = |current: RestartRule| -> RestartRule {
        let phi = match current {
            RestartRule::BoundaryLayer { phi } => e.phi.unwrap_or(phi),
            _ => e.phi.unwrap_or(0.05),
        };
        match e.restart {
            None => match current {
                RestartRule::BoundaryLayer { .. } => RestartRule::BoundaryLayer { phi },
                other => other,
            },
            Some(RestartName::Never) => RestartRule::Never,
            Some(RestartName::SurfaceCrossing) => RestartRule::SurfaceCrossing,
            Some(RestartName::BoundaryLayer) => RestartRule::BoundaryLayer { phi },
        }
    };
    if let DhatSource::Estimator(spec) = &mut cfg.dhat {
        match spec {
            EstimatorSpec::None | EstimatorSpec::Raw => {}
            EstimatorSpec::BksSmooth(b) => {
                b.window = e.window.unwrap_or(b.window);
                b.min_window = e.min_window.unwrap_or(b.min_window);
                b.eval_x = e.eval_x.or(b.eval_x);
                b.rule = rule(b.rule);
            }
            EstimatorSpec::Fir(f) => {
                f.window = e.window.unwrap_or(f.window);
                f.min_window = e.min_window.unwrap_or(f.min_window);
                f.eval_x = e.eval_x.or(f.eval_x);
                f.rule = rule(f.rule);
            }
            EstimatorSpec::BksAdaptive(a) => {
                a.window = e.window.unwrap_or(a.window);
                a.gamma = e.gamma.unwrap_or(a.gamma);
                a.rule = rule(a.rule);
                let (sigma, bound) = match a.law {
                    WeightLaw::Leakage { sigma } => (sigma, 100.0),
                    WeightLaw::Projection { bound } => (0.05, bound),
                };
                let law = match (e.law, a.law) {
                    (Some(LawName::Leakage), _) | (None, WeightLaw::Leakage { .. }) => {
                        WeightLaw::Leakage {
                            sigma: e.sigma.unwrap_or(sigma),
                        }
                    }
                    _ => WeightLaw::Projection {
                        bound: e.bound.unwrap_or(bound),
                    },
                };
                a.law = law;
                if a.composite.is_some() {
                    a.composite = e.kappa.or(a.composite);
                }
            }
        }
    }
    Ok(cfg)
}

/// [`build_controller`] with the scenario keys of `settings` applied (module
/// [`super::settings`]): `observer.s` for every controller, `controller.kp`/`kd` for the paper
/// family and `ndob`, everything else for the paper family only.
///
/// # Errors
/// As [`build_controller`] and [`paper_config_with`].
pub fn build_controller_with(
    name: &str,
    nominal: &Model,
    dt: f64,
    settings: &ControlSettings,
) -> Result<AnyController, ControlError> {
    let n = nominal.dof();
    let (o, c) = (&settings.observer, &settings.controller);
    Ok(match name {
        "tdo-smc" => {
            let mut cfg = TdoSmcConfig::default();
            if let Some(s) = o.s {
                cfg.s = s;
            }
            AnyController::TdoSmc(Box::new(TdoSmc::new(&cfg, nominal, dt)?))
        }
        "ndob" => {
            let mut cfg = NdobConfig::default_for(n)?;
            if let Some(s) = o.s {
                cfg.s = s;
            }
            if c.kp.is_some() || c.kd.is_some() {
                let g = cfg.gains;
                cfg.gains = PaperGains::new(
                    &vec![c.kp.unwrap_or(g.kp(0)); n],
                    &vec![c.kd.unwrap_or(g.kd(0)); n],
                    g.mu_d(),
                )?;
            }
            AnyController::Ndob(Box::new(Ndob::new(&cfg, nominal, dt)?))
        }
        _ => AnyController::Paper(Box::new(PaperController::new(
            &paper_config_with(name, n, settings)?,
            nominal,
            dt,
        )?)),
    })
}

/// Builds `scenario`, runs the controller `name` (defaults of [`build_controller`] with the
/// scenario's `[observer]`, `[controller]`, `[estimator]` keys applied) to the end
/// and returns the [`Recording`] (q, q̇, q_meas, q_d, q̇_d, q̈_d, τ, τ_d, u, D, D̂ at every
/// recorded control step).
///
/// # Errors
/// Scenario validation, [`ControlError::UnknownController`], construction errors, and the
/// simulator's runtime errors (e.g. `Error::Diverged`) as [`ControlError::Model`].
pub fn run_named(scenario: &Scenario, name: &str) -> Result<Recording, ControlError> {
    let mut sim = scenario.build()?;
    let mut ctl = build_controller_with(
        name,
        sim.plant().nominal(),
        scenario.control_dt,
        &scenario.control_settings(),
    )?;
    sim.run(&mut ctl)?;
    Ok(sim.into_recording())
}

impl Controller for AnyController {
    fn name(&self) -> &'static str {
        match self {
            AnyController::Paper(c) => c.name(),
            AnyController::TdoSmc(c) => c.name(),
            AnyController::Ndob(c) => c.name(),
        }
    }
    #[inline]
    fn control(&mut self, input: &ControlInput<'_>, tau_out: &mut [f64]) -> Result<(), Error> {
        match self {
            AnyController::Paper(c) => c.control(input, tau_out),
            AnyController::TdoSmc(c) => c.control(input, tau_out),
            AnyController::Ndob(c) => c.control(input, tau_out),
        }
    }
    fn estimate(&self) -> Option<&[f64]> {
        match self {
            AnyController::Paper(c) => c.estimate(),
            AnyController::TdoSmc(c) => c.estimate(),
            AnyController::Ndob(c) => c.estimate(),
        }
    }
}
