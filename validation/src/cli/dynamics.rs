//! `bks dynamics` (DESIGN §3): inverse dynamics (given q̈) or forward dynamics (given τ) of a
//! robot model at one state, with the mass matrix and the gravity load (SPEC §4, plant (1)).

use super::common::{parse_list, print_json};
use anyhow::{bail, Context, Result};
use bks_controller::dynamics::{forward_dynamics, gravity, mass_matrix, rnea};
use bks_controller::robot::presets;
use bks_controller::robot::ModelFile;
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

/// Loads a preset by name, or a TOML model file by path (read with the bounds of
/// [`crate::limits::read_text_file`]; errors name `--robot`, the file, line and key).
fn load_robot(name: &str) -> Result<Model> {
    match presets::by_name(name) {
        Ok(m) => Ok(m),
        Err(_) if name.ends_with(".toml") || std::path::Path::new(name).exists() => {
            let path = std::path::Path::new(name);
            let text =
                crate::limits::read_text_file("--robot", path, crate::limits::MAX_TOML_BYTES)?;
            robot_from_text(&text, path).map_err(|e| anyhow::anyhow!("--robot {e}"))
        }
        Err(_) => {
            bail!("--robot: `{name}` is neither a preset (puma560, planar2) nor a TOML model file")
        }
    }
}

/// Parses and validates a robot model file's text (`file` only names it in errors): syntax and
/// unknown keys located by the TOML span, [`Model::new`]'s checks located at the offending
/// `[[link]]` table (`FILE:LINE: key `link[i]`: …`).
pub fn robot_from_text(
    text: &str,
    file: &std::path::Path,
) -> std::result::Result<Model, crate::ScenarioError> {
    let f: ModelFile = crate::scenario::parse_unchecked(text, file)?;
    Model::new(&f.name, &f.link, f.gravity, f.friction).map_err(|e| model_error(text, file, "", &e))
}

/// Locates a [`Model::new`] error in a TOML text whose links are `[[{prefix}link]]` tables.
pub fn model_error(
    text: &str,
    file: &std::path::Path,
    prefix: &str,
    e: &bks_controller::Error,
) -> crate::ScenarioError {
    use bks_controller::Error as E;
    let link = match e {
        E::InvalidParameter { what, .. } if what.starts_with("number of links") => None,
        E::InvalidParameter { index, .. } => Some(*index),
        E::NonFinite { what, index } if what.starts_with("link") => Some(*index),
        _ => None,
    };
    let (key, line) = match link {
        Some(i) => (
            format!("{prefix}link[{i}]"),
            crate::scenario::line_of_array_table(text, &format!("{prefix}link"), i),
        ),
        None => match e {
            E::NonFinite {
                what: "gravity", ..
            } => (
                format!("{prefix}gravity"),
                crate::scenario::line_of_key(text, &format!("{prefix}gravity")),
            ),
            _ => (
                format!("{prefix}link"),
                crate::scenario::line_of_key(text, &format!("{prefix}link")),
            ),
        },
    };
    crate::ScenarioError {
        file: file.to_path_buf(),
        line,
        key: Some(key),
        message: e.to_string(),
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
            rnea(&model, &mut data, &q, &qd, &qdd, &mut tau)
                .with_context(|| format!("--robot {robot}: inverse dynamics"))?;
            ("inverse", "qdd", qdd, "tau", tau)
        }
        (None, Some(t)) => {
            let tau = list("--tau", t, n, &name)?;
            let mut qdd = vec![0.0; n];
            forward_dynamics(&model, &mut data, &q, &qd, &tau, &mut qdd)
                .with_context(|| format!("--robot {robot}: forward dynamics"))?;
            ("forward", "tau", tau, "qdd", qdd)
        }
        (Some(_), Some(_)) => bail!("--qdd and --tau: give exactly one of them, not both"),
        (None, None) => {
            bail!("--qdd or --tau: give exactly one of them (inverse or forward dynamics)")
        }
    };
    let mut m = vec![0.0; n * n];
    mass_matrix(&model, &mut data, &q, &mut m)
        .with_context(|| format!("--robot {robot}: mass matrix"))?;
    let mut g = vec![0.0; n];
    gravity(&model, &mut data, &q, &mut g).with_context(|| format!("--robot {robot}: gravity"))?;
    let rows: Vec<Vec<f64>> = m.chunks(n).map(<[f64]>::to_vec).collect();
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
    let obj = serde_json::Value::Object(obj);
    super::common::require_finite(
        &obj,
        &[],
        &format!(
            "--robot {robot} --q {} --qd {} --{input_key} {}",
            super::common::shorten(q_text, 60),
            super::common::shorten(qd_text, 60),
            super::common::shorten(
                args.qdd.as_deref().or(args.tau.as_deref()).unwrap_or(""),
                60
            )
        ),
    )?;
    if args.json {
        return print_json(&obj);
    }
    let unit = |k: &str| if k == "tau" { "N m" } else { "rad/s^2" };
    crate::outln!("robot {name} ({n} joints), {mode} dynamics")?;
    crate::outln!(
        "{:>5} {:>14} {:>14} {:>14} {:>14}",
        "joint",
        format!("{input_key} [{}]", unit(input_key)),
        format!("{output_key} [{}]", unit(output_key)),
        "gravity [N m]",
        "q [rad]"
    )?;
    for i in 0..n {
        crate::outln!(
            "{:>5} {:>14.6} {:>14.6} {:>14.6} {:>14.6}",
            i + 1,
            input[i],
            output[i],
            g[i],
            q[i]
        )?;
    }
    crate::outln!("mass matrix [kg m^2]:")?;
    for r in &rows {
        crate::outln!(
            "  {}",
            r.iter()
                .map(|v| format!("{v:>11.6}"))
                .collect::<Vec<_>>()
                .join(" ")
        )?;
    }
    Ok(())
}
