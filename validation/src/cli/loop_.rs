//! `bks loop` (DESIGN §3): the closed-loop linear analysis of one paper-family controller
//! (`bks_controller::analysis`, faer): poles, spectral radius, stability, |E/D|(f), the DC gain
//! from the estimator error to the tracking error and the DC group delay of D → D̂.
//!
//! `bks loop --loop paper|direct --controller NAME [--s S] [--window M] [--dt T] [--json]`
//!
//! One joint of the decoupled nominal plant q̈ = u + D at the control rate (default 1 kHz) with
//! the Table 2 gains; `--s` sets the α-β-γ design parameter (default 0.55), `--window` the
//! estimator's window (FIR estimators: m; adaptive ones: T_w; others have no window and reject
//! the flag). JSON keys: `loop, controller, s, window, dim, poles` ([re, im] pairs, z-plane,
//! by decreasing modulus), `spectral_radius, stable, dc_gain_estimate_error_to_error,
//! group_delay_samples, frequency_response {freq_hz, magnitude}`, plus `dt, kp, kd, lp, ld,
//! dc_gain_closed_form`.

use super::common::print_json;
use anyhow::{bail, Result};
use bks_controller::analysis::{dc_gain_closed_form, LinearLoop};
use bks_controller::control::{
    paper_config_with, ControlSettings, DhatSource, LoopKind, CONTROLLER_NAMES,
};
use bks_controller::estimator::EstimatorSpec;
use serde_json::json;

/// Arguments of `bks loop`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The loop: paper ((26) with observer (27)) or direct (α-β-γ states).
    #[arg(long = "loop", value_name = "paper|direct", default_value = "paper")]
    pub loop_kind: String,
    /// Controller name (the paper family; tdo-smc and ndob have no model here).
    #[arg(long, value_name = "NAME")]
    pub controller: String,
    /// α-β-γ design parameter, 0 < s < 1.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub s: Option<f64>,
    /// Estimator window, samples (≥ 1; FIR estimators need ≥ their min_window 7).
    #[arg(long, value_name = "M")]
    pub window: Option<usize>,
    /// Control period, s.
    #[arg(
        long,
        value_name = "T",
        default_value_t = 0.001,
        allow_negative_numbers = true
    )]
    pub dt: f64,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks loop`.
pub fn run(args: &Args) -> Result<()> {
    let lk = LoopKind::parse(&args.loop_kind).map_err(|e| anyhow::anyhow!("--loop: {e}"))?;
    if !CONTROLLER_NAMES.contains(&args.controller.as_str()) {
        bail!(
            "--controller {}: unknown; allowed: {}",
            args.controller,
            CONTROLLER_NAMES.join(", ")
        );
    }
    if let Some(s) = args.s {
        if !(s.is_finite() && s > 0.0 && s < 1.0) {
            bail!("--s {s}: allowed: 0 < s < 1");
        }
    }
    // Lower bound 1 µs: a subnormal or tiny dt makes A numerically the identity and faer's
    // eigensolver fails without naming the flag (hostile suite, `--dt 1e-320`).
    if !(args.dt.is_finite() && (1e-6..=1.0).contains(&args.dt)) {
        bail!("--dt {}: allowed: 1e-6 <= dt <= 1 s", args.dt);
    }
    if args.window == Some(0) {
        bail!("--window 0: allowed: >= 1 samples");
    }
    let mut settings = ControlSettings::default();
    settings.controller.loop_kind = lk;
    settings.observer.s = args.s;
    settings.estimator.window = args.window;
    if args.window.is_some_and(|m| m > 100_000) {
        bail!(
            "--window {}: allowed: <= 100000 samples",
            args.window.unwrap_or(0)
        );
    }
    let cfg = paper_config_with(&args.controller, 1, &settings).map_err(|e| match e {
        bks_controller::ControlError::UnknownController { .. } => anyhow::anyhow!(
            "--controller {}: no linear model (own law); allowed: pd, raw, bks-smooth, bks-adaptive, oracle, bks-predict, bks-composite, boxcar, lsq-predict",
            args.controller
        ),
        e => anyhow::anyhow!("--controller {}: {e}", args.controller),
    })?;
    let window = match &cfg.dhat {
        DhatSource::Estimator(EstimatorSpec::BksSmooth(c)) => Some(c.window),
        DhatSource::Estimator(EstimatorSpec::Fir(c)) => Some(c.window),
        DhatSource::Estimator(EstimatorSpec::BksAdaptive(c)) => Some(c.window),
        _ => None,
    };
    if window.is_none() && args.window.is_some() {
        bail!(
            "--window: controller {} has no window; allowed only for bks-smooth, bks-predict, boxcar, lsq-predict, bks-adaptive, bks-composite",
            args.controller
        );
    }
    let flag = if args.window.is_some() {
        "--window"
    } else {
        "--controller"
    };
    let ll = LinearLoop::new(&cfg, args.dt, 0).map_err(|e| anyhow::anyhow!("{flag}: {e}"))?;
    let a = ll
        .analyse(&cfg)
        .map_err(|e| anyhow::anyhow!("bks loop: {e}"))?;
    let (kp, kd) = (cfg.gains.kp(0), cfg.gains.kd(0));
    let (lp, ld) = (cfg.observer.lp(0), cfg.observer.ld(0));
    let closed = dc_gain_closed_form(lk, kp, kd, lp, ld);
    if args.json {
        return print_json(&json!({
            "loop": lk.name(),
            "controller": args.controller,
            "s": cfg.s,
            "window": window,
            "dt": args.dt,
            "kp": kp, "kd": kd, "lp": lp, "ld": ld,
            "dim": a.dim,
            "poles": a.poles,
            "spectral_radius": a.spectral_radius,
            "stable": a.stable,
            "dc_gain_estimate_error_to_error": a.dc_gain_estimate_error_to_error,
            "dc_gain_closed_form": closed,
            "group_delay_samples": a.group_delay_samples,
            "frequency_response": {"freq_hz": a.freq_hz, "magnitude": a.magnitude},
        }));
    }
    crate::outln!(
        "bks loop: loop {}, controller {}, s {}, window {}, dt {} s, dim {}",
        lk.name(),
        args.controller,
        cfg.s,
        window.map_or("—".to_string(), |m| m.to_string()),
        args.dt,
        a.dim
    )?;
    crate::outln!(
        "spectral radius {:.9} ({}), dominant poles: {}",
        a.spectral_radius,
        if a.stable { "stable" } else { "UNSTABLE" },
        a.poles
            .iter()
            .take(4)
            .map(|p| format!("{:.6}{:+.6}j", p[0], p[1]))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    crate::outln!(
        "DC gain estimate error -> error {:.6} s^2 (closed form {:.6}); group delay D -> D-hat {}",
        a.dc_gain_estimate_error_to_error,
        closed,
        a.group_delay_samples
            .map_or("— (D-hat = 0)".to_string(), |g| format!("{g:.4} samples"))
    )?;
    crate::outln!("{:>12}  {:>14}", "f (Hz)", "|E/D| (s^2)")?;
    for (f, m) in a.freq_hz.iter().zip(&a.magnitude).step_by(6) {
        crate::outln!("{f:>12.4}  {m:>14.6e}")?;
    }
    Ok(())
}
