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
    if args.json {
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
        return super::common::print_json(&value);
    }
    let k = g.gain();
    println!("alpha-beta-gamma observer (SPEC §3), T = {} s", g.dt());
    println!("  s               {:.15}", g.s());
    println!("  tracking index  {:.15e}", g.tracking_index());
    println!(
        "  alpha beta gamma  {:.15}  {:.15}  {:.15}",
        g.alpha(),
        g.beta(),
        g.gamma()
    );
    println!(
        "  K = [alpha, beta/T, 2 gamma/T^2]  [{:.10}, {:.10}, {:.10}]",
        k[0], k[1], k[2]
    );
    for (z, m) in v.closed_form.iter().zip(&moduli) {
        println!("  pole  {:+.12} {:+.12}j   |z| = {:.12}", z.re, z.im, m);
    }
    println!(
        "  spectral radius {:.12}   stable {}   DC gain {:.15}   3-way pole agreement {:.1e}",
        v.spectral_radius, stable, dc_gain, v.max_discrepancy
    );
    if let Some(r) = vr {
        println!(
            "  noise variance reduction: position {:.6e}, velocity*T^2 {:.6e}, acceleration*T^4 {:.6e}",
            r.position, r.velocity, r.acceleration
        );
    }
    Ok(())
}
