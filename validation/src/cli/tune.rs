//! `bks tune` (DESIGN §3): the one-knob α-β-γ observer design (SPEC §3) from s or from the
//! tracking index λ, with its poles verified three ways, Jury's test and the DC gain of (55).

use anyhow::{bail, Result};
use bks_observer_tuning::{
    variance_reduction, verify_poles, Error as TuneError, Gains, TransferFunction,
};
use serde_json::json;

/// Arguments of `bks tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design parameter s = √(1−α), 0 < s < 1 (exclusive with --lambda).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub s: Option<f64>,
    /// Tracking index λ = T²σ_w/σ_v > 0 (exclusive with --s).
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lambda: Option<f64>,
    /// Sampling period T in seconds.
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

/// Largest accepted |G_θ(1) − 1| of the computed design (exactly 0 in exact arithmetic, SPEC
/// §3): off by more than this, the evaluation has lost at least 10 of its 16 digits.
const DC_GAIN_TOL: f64 = 1e-6;

/// Names the flag behind a library error, so the one stderr line points at what to change.
fn flag_of(e: &TuneError) -> &'static str {
    match e {
        TuneError::S { .. } => "--s",
        TuneError::TrackingIndex { .. } | TuneError::TrackingIndexBelowResolution { .. } => {
            "--lambda"
        }
        TuneError::SampleTime { .. } => "--dt",
        _ => "bks tune",
    }
}

/// Builds the validated design from the arguments (exactly one of --s / --lambda).
fn design(args: &Args) -> Result<Gains> {
    let (lo, hi) = crate::limits::TUNE_DT_RANGE;
    if !(args.dt >= lo && args.dt <= hi) {
        bail!(
            "--dt {}: allowed: a sampling period in [{lo:e}, {hi:e}] s (the gain 2*gamma/T^2 must stay finite)",
            super::common::num(args.dt)
        );
    }
    let g = match (args.s, args.lambda) {
        (Some(s), None) => Gains::from_s(s, args.dt),
        (None, Some(l)) => Gains::from_tracking_index(l, args.dt),
        (Some(_), Some(_)) => bail!("--s and --lambda: give exactly one of them, not both"),
        (None, None) => bail!("--s or --lambda: give exactly one of them (e.g. --s 0.55)"),
    };
    g.map_err(|e| anyhow::anyhow!("{}: {e}", flag_of(&e)))
}

/// Runs `bks tune`.
pub fn run(args: &Args) -> Result<()> {
    let g = design(args)?;
    let v = verify_poles(&g);
    let dc_gain = TransferFunction::position(&g).dc_gain();
    let stable = v.jury_stable && v.spectral_radius < 1.0;
    let vr = variance_reduction(&g);
    let poles: Vec<[f64; 2]> = v.closed_form.iter().map(|z| [z.re, z.im]).collect();
    let moduli: Vec<f64> = v.closed_form.iter().map(|z| z.norm()).collect();
    let value = json!({
        "s": g.s(),
        "tracking_index": g.tracking_index(),
        "dt": g.dt(),
        "alpha": g.alpha(),
        "beta": g.beta(),
        "gamma": g.gamma(),
        "gain": g.gain(),
        "poles": poles,
        "pole_moduli": moduli,
        "spectral_radius": v.spectral_radius,
        "stable": stable,
        "dc_gain": dc_gain,
        "jury_stable": v.jury_stable,
        "max_pole_discrepancy": v.max_discrepancy,
        "variance_reduction": vr.map(|r| json!({
            "position": r.position,
            "velocity": r.velocity,
            "acceleration": r.acceleration,
        })),
    });
    let input = match (args.s, args.lambda) {
        (Some(s), _) => format!(
            "--s {} --dt {}",
            super::common::num(s),
            super::common::num(args.dt)
        ),
        (_, Some(l)) => format!(
            "--lambda {} --dt {}",
            super::common::num(l),
            super::common::num(args.dt)
        ),
        _ => String::new(),
    };
    // SPEC §3: every s in (0, 1) gives a stable observer with G_θ(1) = 1. A computed result that
    // says otherwise has lost its accuracy in floating point (s → 1 squeezes the poles onto the
    // unit circle); refuse it instead of printing a wrong "stable: false".
    if !stable || (dc_gain - 1.0).abs() > DC_GAIN_TOL {
        bail!(
            "{}: the computed design is not numerically reliable here (spectral radius {:.12}, Jury {}, DC gain {dc_gain:.12}; exact: < 1, stable, 1 within {DC_GAIN_TOL:e}); allowed: s farther from 1 (smaller --s or larger --lambda)",
            if args.s.is_some() { format!("--s {}", g.s()) } else { format!("--lambda {}", g.tracking_index()) },
            v.spectral_radius,
            if v.jury_stable { "stable" } else { "unstable" },
        );
    }
    // `variance_reduction` is null where the closed form has no finite value (documented).
    super::common::require_finite(&value, &["variance_reduction"], &input)?;
    if args.json {
        return super::common::print_json(&value);
    }
    let k = g.gain();
    crate::outln!("alpha-beta-gamma observer (SPEC §3), T = {} s", g.dt())?;
    crate::outln!("  s               {:.15}", g.s())?;
    crate::outln!("  tracking index  {:.15e}", g.tracking_index())?;
    crate::outln!(
        "  alpha beta gamma  {:.15}  {:.15}  {:.15}",
        g.alpha(),
        g.beta(),
        g.gamma()
    )?;
    crate::outln!(
        "  K = [alpha, beta/T, 2 gamma/T^2]  [{:.10}, {:.10}, {:.10}]",
        k[0],
        k[1],
        k[2]
    )?;
    for (z, m) in v.closed_form.iter().zip(&moduli) {
        crate::outln!("  pole  {:+.12} {:+.12}j   |z| = {:.12}", z.re, z.im, m)?;
    }
    crate::outln!(
        "  spectral radius {:.12}   stable {}   DC gain {:.15}   3-way pole agreement {:.1e}",
        v.spectral_radius,
        stable,
        dc_gain,
        v.max_discrepancy
    )?;
    if let Some(r) = vr {
        crate::outln!(
            "  noise variance reduction: position {:.6e}, velocity*T^2 {:.6e}, acceleration*T^4 {:.6e}",
            r.position, r.velocity, r.acceleration
        )?;
    }
    Ok(())
}
