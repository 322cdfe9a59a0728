//! `bks moments` (DESIGN §3): K(e_k; x), k = 0..4, applied (the operator on e_k with exact cell
//! integrals) and in closed form (SPEC §2.3), plus the second central moment μ2.
//!
//! ```text
//! bks moments --operator OP --n N [params] --x LIST [--json]
//! ```
//! Parameters as for `bks approx`. JSON keys: operator, n, params, x, k (= [0..4]),
//! applied and closed_form (one row of five per x; `null` would mark a missing closed form —
//! every operator has them for k = 0..4), central_moment_2 {applied, closed_form}.

use super::approx::{flag_error, params_json, parse_x, OperatorArgs};
use super::common::print_json;
use anyhow::Result;
use bks_operators::moments;
use serde_json::json;

/// Arguments of `bks moments`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The operator and its parameters.
    #[command(flatten)]
    pub op: OperatorArgs,
    /// Evaluation points, comma-separated, in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks moments`.
pub fn run(args: &Args) -> Result<()> {
    let op = args.op.build()?;
    let xs = parse_x(&args.x)?;
    let (mut applied, mut closed, mut mu_a, mut mu_c) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &x in &xs {
        let rows = moments::table(&op, x).map_err(flag_error)?;
        applied.push(rows.iter().map(|r| r.applied).collect::<Vec<_>>());
        closed.push(rows.iter().map(|r| r.closed_form).collect::<Vec<_>>());
        mu_a.push(moments::central_applied(&op, 2, x).map_err(flag_error)?);
        mu_c.push(moments::central2_closed_form(&op, x).map_err(flag_error)?);
    }
    let ks: Vec<u32> = (0..=moments::MAX_K).collect();
    let spec = op.spec();
    let obj = json!({
        "operator": spec.name(),
        "n": spec.n(),
        "params": params_json(spec),
        "x": xs,
        "k": ks,
        "applied": applied,
        "closed_form": closed,
        "central_moment_2": {"applied": mu_a, "closed_form": mu_c},
    });
    super::common::require_finite(
        &obj,
        // `null` marks a missing closed form (module docs); applied moments are always numbers.
        &["closed_form", "central_moment_2.closed_form"],
        &format!(
            "--operator {} --n {} --x {}",
            spec.name(),
            spec.n(),
            super::common::shorten(&args.x, 60)
        ),
    )?;
    if args.json {
        return print_json(&obj);
    }
    crate::outln!("{} n = {} {}", spec.name(), spec.n(), params_json(spec))?;
    crate::outln!(
        "{:>10} {:>3} {:>24} {:>24} {:>10}",
        "x",
        "k",
        "applied",
        "closed form",
        "diff"
    )?;
    for (i, x) in xs.iter().enumerate() {
        for k in 0..ks.len() {
            let a = applied[i][k];
            let (c, d) = match closed[i][k] {
                Some(c) => (format!("{c:.17e}"), format!("{:.2e}", (a - c).abs())),
                None => ("-".into(), "-".into()),
            };
            crate::outln!("{x:>10} {k:>3} {a:>24.17e} {c:>24} {d:>10}")?;
        }
        let c = mu_c[i].map_or("-".to_string(), |c| format!("{c:.17e}"));
        crate::outln!("{x:>10} {:>3} {:>24.17e} {c:>24}", "mu2", mu_a[i])?;
    }
    Ok(())
}
