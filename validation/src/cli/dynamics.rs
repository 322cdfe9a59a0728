//! `bks dynamics` (DESIGN §3): inverse dynamics (given q̈) or forward dynamics (given τ) of a
//! robot model at one state, with the mass matrix and the gravity load (SPEC §4, plant (1)).

use super::common::{parse_list, print_json};
use anyhow::{bail, Context, Result};
use bks_controller::dynamics::{forward_dynamics, gravity, mass_matrix, rnea};
use bks_controller::robot::presets;
use bks_controller::{Data, Friction, Model};
use serde_json::json;

/// Arguments of `bks dynamics`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Robot: a preset (`puma560`, `planar2`) or the path of a TOML model file.
    #[arg(long, value_name = "R")]
    pub robot: Option<String>,
    /// Joint positions q, rad (comma-separated; use `--q=-1,2` when it starts with `-`).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities q̇, rad/s.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint accelerations q̈, rad/s²: inverse dynamics (exclusive with --tau).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub qdd: Option<String>,
    /// Joint torques τ, N·m: forward dynamics (exclusive with --qdd).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Switch the model's friction off (default: the model's own setting; presets have it on).
    #[arg(long)]
    pub no_friction: bool,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Loads a preset by name, or a TOML model file by path.
fn load_robot(name: &str) -> Result<Model> {
    match presets::by_name(name) {
        Ok(m) => Ok(m),
        Err(_) if name.ends_with(".toml") || std::path::Path::new(name).is_file() => {
            let text = std::fs::read_to_string(name)
                .with_context(|| format!("--robot: reading model file `{name}`"))?;
            Model::from_toml_str(&text)
                .map_err(|e| anyhow::anyhow!("--robot: model file `{name}`: {e}"))
        }
        Err(_) => {
            bail!("--robot: `{name}` is neither a preset (puma560, planar2) nor a TOML model file")
        }
    }
}

fn list(flag: &str, text: &str, n: usize, robot: &str) -> Result<Vec<f64>> {
    let v = parse_list(flag, text)?;
    if v.len() != n {
        bail!("{flag}: expected {n} values for {robot}, got {}", v.len());
    }
    Ok(v)
}

/// A required flag (checked here rather than by clap so that the one error line names it).
fn required<'a>(flag: &str, v: &'a Option<String>, example: &str) -> Result<&'a str> {
    v.as_deref()
        .with_context(|| format!("{flag}: missing (e.g. {flag} {example})"))
}

/// Runs `bks dynamics`.
pub fn run(args: &Args) -> Result<()> {
    let robot = required("--robot", &args.robot, "puma560")?;
    let q_text = required("--q", &args.q, "0,0")?;
    let qd_text = required("--qd", &args.qd, "0,0")?;
    let mut model = load_robot(robot)?;
    if args.no_friction {
        model = model.with_friction(Friction::OFF);
    }
    let n = model.dof();
    let name = model.name().to_string();
    let q = list("--q", q_text, n, &name)?;
    let qd = list("--qd", qd_text, n, &name)?;
    let mut data = Data::new(&model);
    let (mode, input_key, input, output_key, output) = match (&args.qdd, &args.tau) {
        (Some(a), None) => {
            let qdd = list("--qdd", a, n, &name)?;
            let mut tau = vec![0.0; n];
            rnea(&model, &mut data, &q, &qd, &qdd, &mut tau).context("inverse dynamics")?;
            ("inverse", "qdd", qdd, "tau", tau)
        }
        (None, Some(t)) => {
            let tau = list("--tau", t, n, &name)?;
            let mut qdd = vec![0.0; n];
            forward_dynamics(&model, &mut data, &q, &qd, &tau, &mut qdd)
                .context("forward dynamics")?;
            ("forward", "tau", tau, "qdd", qdd)
        }
        (Some(_), Some(_)) => bail!("--qdd and --tau: give exactly one of them, not both"),
        (None, None) => {
            bail!("--qdd or --tau: give exactly one of them (inverse or forward dynamics)")
        }
    };
    let mut m = vec![0.0; n * n];
    mass_matrix(&model, &mut data, &q, &mut m).context("mass matrix")?;
    let mut g = vec![0.0; n];
    gravity(&model, &mut data, &q, &mut g).context("gravity")?;
    let rows: Vec<Vec<f64>> = m.chunks(n).map(<[f64]>::to_vec).collect();
    if args.json {
        let mut obj = serde_json::Map::new();
        obj.insert("robot".into(), json!(name));
        obj.insert("dof".into(), json!(n));
        obj.insert("mode".into(), json!(mode));
        obj.insert(
            "friction".into(),
            json!(model.friction().viscous || model.friction().coulomb),
        );
        obj.insert("q".into(), json!(q));
        obj.insert("qd".into(), json!(qd));
        obj.insert(input_key.into(), json!(input));
        obj.insert(output_key.into(), json!(output));
        obj.insert("mass_matrix".into(), json!(rows));
        obj.insert("gravity".into(), json!(g));
        return print_json(&serde_json::Value::Object(obj));
    }
    let unit = |k: &str| if k == "tau" { "N m" } else { "rad/s^2" };
    println!("robot {name} ({n} joints), {mode} dynamics");
    println!(
        "{:>5} {:>14} {:>14} {:>14} {:>14}",
        "joint",
        format!("{input_key} [{}]", unit(input_key)),
        format!("{output_key} [{}]", unit(output_key)),
        "gravity [N m]",
        "q [rad]"
    );
    for i in 0..n {
        println!(
            "{:>5} {:>14.6} {:>14.6} {:>14.6} {:>14.6}",
            i + 1,
            input[i],
            output[i],
            g[i],
            q[i]
        );
    }
    println!("mass matrix [kg m^2]:");
    for r in &rows {
        println!(
            "  {}",
            r.iter()
                .map(|v| format!("{v:>11.6}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    Ok(())
}
