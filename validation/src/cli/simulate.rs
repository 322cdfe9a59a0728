//! `bks simulate` (DESIGN §3): one closed-loop run of a controller on a scenario.
//!
//! `bks simulate (--scenario FILE | --case 1..4) [--controller NAME] [--noise] [--duration S]
//! [--json]`
//!
//! * `--scenario FILE`: a controller-crate `Scenario` TOML (errors name file, line and key);
//!   `--case N`: the SPEC §4 reference run (PUMA 560, 10 s, 1 kHz, RK4 0.5 ms, nominal ±20 %,
//!   friction on) with disturbance case N.
//! * `--controller NAME` ∈ pd, raw, bks-smooth (default), bks-adaptive, tdo-smc, ndob, oracle,
//!   bks-predict, bks-composite, boxcar, lsq-predict (`bks_controller::build_controller_with`,
//!   with the scenario's `[observer]`, `[controller]`, `[estimator]` keys); without the flag the
//!   scenario's `controller.name`, else bks-smooth.
//! * `--loop paper|direct`: the loop of the paper-family law (default the scenario's
//!   `controller.loop`, else paper; tdo-smc and ndob have their own law and ignore it, JSON
//!   `loop: null`).
//! * `--noise`: vibration torque noise and position measurement noise on (SPEC §4.3).
//! * `--duration S`: overrides the horizon (s; a positive multiple of the control period).
//!
//! Metrics, per joint, from the recording at every control step, with e = q − q_d (rad):
//! `rms_error`, `max_error` (whole run); `window_rms_error` over the disturbance window
//! [t0, t1 + 0.5 s) (the pulse support plus a 0.5 s recovery tail, clipped to the run; case 0:
//! [0.5, 0.75]·horizon; `null` if the run ends before the window); `estimation_rms_error` =
//! RMS of D̂ − D (rad/s², acceleration form) over the whole run; `settling_time_s` after
//! start-up (search window [0, min(3 s, horizon)), band 2 % of |e(0)| with a 1e-4 rad floor;
//! `null` = did not settle); `effort` = ∫τ² dt (N²·m²·s); `chattering` = total variation of τ
//! per second (N·m/s). `wall_time_s` = wall-clock time of the simulation including control.

use super::common::print_json;
use anyhow::{bail, Result};
use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::sim::Signal;
use bks_controller::{
    build_controller_with, Controller, LoopKind, Recording, Scenario, CONTROLLER_NAMES,
};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Arguments of `bks simulate`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("source").multiple(false).args(["scenario", "case"])))]
pub struct Args {
    /// Scenario TOML file.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// SPEC §4 disturbance case on the reference run.
    #[arg(long, value_name = "1..4", value_parser = clap::value_parser!(u8).range(1..=4))]
    pub case: Option<u8>,
    /// Controller name (default: the scenario's `controller.name`, else bks-smooth).
    #[arg(long, value_name = "NAME", value_parser = clap::builder::PossibleValuesParser::new(CONTROLLER_NAMES))]
    pub controller: Option<String>,
    /// The loop of the paper-family law (overrides the scenario's `controller.loop`).
    #[arg(long = "loop", value_name = "LOOP", value_parser = clap::builder::PossibleValuesParser::new(LoopKind::NAMES))]
    pub loop_kind: Option<String>,
    /// Vibration torque noise and measurement noise on.
    #[arg(long)]
    pub noise: bool,
    /// Horizon override, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Raise the resource bounds (control, plant and recorded steps) to their large values.
    #[arg(long)]
    pub allow_large: bool,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Settling search window end (s) and disturbance-window recovery tail (s).
const STARTUP_END_S: f64 = 3.0;
const RECOVERY_S: f64 = 0.5;

/// The scenario of the run, with `--noise` and `--duration` applied and every bound of
/// [`crate::scenario::check_simulation`] checked; errors name the file, line and key (or the
/// flag that set the value).
fn scenario(args: &Args) -> Result<Scenario> {
    let lim = crate::limits::Limits::new(args.allow_large);
    let (mut s, text) = match (&args.scenario, args.case) {
        (Some(path), _) => {
            let text = crate::scenario::read_toml_file(path)
                .map_err(|e| anyhow::anyhow!("--scenario {e}"))?;
            let s =
                scenario_from_text(&text, path).map_err(|e| anyhow::anyhow!("--scenario {e}"))?;
            (s, Some(text))
        }
        (None, Some(case)) => (
            Scenario {
                disturbance: DisturbanceSpec::case(case),
                ..Scenario::default()
            },
            None,
        ),
        (None, None) => bail!("--scenario FILE or --case 1..4: one of them is required"),
    };
    if args.noise {
        s.noise.vibration = true;
        s.noise.measurement = true;
    }
    if let Some(l) = &args.loop_kind {
        s.controller.loop_kind = LoopKind::parse(l).map_err(|e| anyhow::anyhow!("--loop: {e}"))?;
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            bail!(
                "--duration {}: allowed: a finite duration > 0 s",
                super::common::num(d)
            );
        }
        s.duration = d;
    }
    if let Some(issue) = crate::scenario::check_simulation(&s, &lim)
        .into_iter()
        .next()
    {
        if issue.key == "duration" && args.duration.is_some() {
            bail!(
                "--duration {}: {}",
                super::common::num(s.duration),
                issue.message
            );
        }
        match (&args.scenario, &text) {
            (Some(path), Some(text)) => bail!(
                "--scenario {}",
                crate::ScenarioError {
                    file: path.clone(),
                    line: crate::scenario::line_of_key(text, &issue.key),
                    key: Some(issue.key),
                    message: issue.message,
                }
            ),
            _ => bail!("--case: key `{}`: {}", issue.key, issue.message),
        }
    }
    Ok(s)
}

/// Parses a scenario file's text (`file` only names it in errors): TOML errors located by span,
/// the resource bounds of [`crate::scenario::check_simulation`] (default limits), and the
/// controller crate's own validation (`Scenario::build`) located at its key where it names one.
/// This is the loader `bks simulate --scenario` uses (and the fuzz target calls).
pub fn scenario_from_text(
    text: &str,
    file: &std::path::Path,
) -> std::result::Result<Scenario, crate::ScenarioError> {
    let s: Scenario = crate::scenario::parse_unchecked(text, file)?;
    if let Some(f) = &s.robot_model {
        bks_controller::Model::new(&f.name, &f.link, f.gravity, f.friction)
            .map_err(|e| super::dynamics::model_error(text, file, "robot_model.", &e))?;
    }
    Ok(s)
}

/// Validates a scenario completely without running it: bounds, then `Scenario::build` (which
/// allocates the recording, so the bounds come first). Errors are located in `text`.
pub fn check_scenario_text(
    text: &str,
    file: &std::path::Path,
    lim: &crate::limits::Limits,
) -> std::result::Result<Scenario, crate::ScenarioError> {
    let s = scenario_from_text(text, file)?;
    if let Some(issue) = crate::scenario::check_simulation(&s, lim)
        .into_iter()
        .next()
    {
        return Err(crate::ScenarioError {
            file: file.to_path_buf(),
            line: crate::scenario::line_of_key(text, &issue.key),
            key: Some(issue.key),
            message: issue.message,
        });
    }
    s.build()
        .map_err(|e| crate::scenario::locate_build_error(text, file, &e))?;
    Ok(s)
}

fn columns(rec: &Recording, s: Signal) -> Vec<Vec<f64>> {
    (0..rec.dof()).map(|j| rec.joint(s, j).collect()).collect()
}

fn null_or(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |x| json!(x))
}

/// Per-joint metrics of one recording (module docs), as a JSON object.
pub fn metrics_json(rec: &Recording, window: [f64; 2], horizon: f64) -> Result<Value> {
    use crate::metrics::{self, SettlingBand, Window};
    let t = rec.times();
    let n = rec.dof();
    let (q, qd) = (columns(rec, Signal::Q), columns(rec, Signal::QDesired));
    let tau = columns(rec, Signal::Tau);
    let (d, dh) = (columns(rec, Signal::D), columns(rec, Signal::DHat));
    let win = Window::new(window[0], (window[1] + RECOVERY_S).min(horizon + 1e-9)).ok();
    let startup = Window::new(0.0, STARTUP_END_S.min(horizon))?;
    let duration = (t[t.len() - 1] - t[0]).max(f64::MIN_POSITIVE);
    let mut out: [Vec<Value>; 7] = Default::default();
    for j in 0..n {
        let e: Vec<f64> = q[j].iter().zip(&qd[j]).map(|(a, b)| a - b).collect();
        out[0].push(json!(metrics::rms_in(t, &e, Window::ALL)?));
        out[1].push(json!(metrics::max_abs_in(t, &e, Window::ALL)?));
        let w = win.filter(|w| w.range(t).is_ok());
        out[2].push(null_or(w.map(|w| metrics::rms_in(t, &e, w)).transpose()?));
        let est = if rec.has_estimate() {
            Some(metrics::estimation_rms_in(t, &d[j], &dh[j], Window::ALL)?)
        } else {
            None
        };
        out[3].push(null_or(est));
        out[4].push(null_or(metrics::settling_time(
            t,
            &e,
            startup,
            SettlingBand::DEFAULT,
        )?));
        out[5].push(json!(metrics::integral_sq_in(t, &tau[j], Window::ALL)?));
        out[6].push(json!(
            metrics::total_variation_in(t, &tau[j], Window::ALL)? / duration
        ));
    }
    let [rms, max, wrms, est, settle, effort, chat] = out;
    Ok(json!({
        "rms_error": rms,
        "max_error": max,
        "window_rms_error": wrms,
        "estimation_rms_error": est,
        "settling_time_s": settle,
        "effort": effort,
        "chattering": chat,
    }))
}

/// Runs of at least this many control steps show a progress bar on a terminal (≈ 1 s of work).
const PROGRESS_MIN_STEPS: usize = 100_000;
/// The bar is updated every this many control steps.
const PROGRESS_EVERY: usize = 10_000;

/// Runs `bks simulate`.
pub fn run(args: &Args) -> Result<()> {
    run_recorded(args).map(|_| ())
}

/// Runs `bks simulate` and also returns the run's [`Recording`] (every control step; the Python
/// bindings' `bks.simulate`). Output and errors as [`run`].
pub fn run_recorded(args: &Args) -> Result<Recording> {
    let sc = scenario(args)?;
    let mut source = match (&args.scenario, args.case) {
        (Some(p), _) => format!("--scenario {}", p.display()),
        (None, Some(c)) => format!("--case {c}"),
        _ => String::new(),
    };
    if let Some(d) = args.duration {
        source.push_str(&format!(" --duration {}", super::common::num(d)));
    }
    let mut sim = match (&args.scenario, sc.build()) {
        (_, Ok(sim)) => sim,
        (Some(path), Err(e)) if args.duration.is_none() => {
            let text = crate::scenario::read_toml_file(path).unwrap_or_default();
            bail!(
                "--scenario {}",
                crate::scenario::locate_build_error(&text, path, &e)
            )
        }
        (Some(_), Err(e)) => bail!("{source}: {e}"),
        (None, Err(e)) => bail!("{source}: {e}"),
    };
    let name = args
        .controller
        .clone()
        .or_else(|| sc.controller.name.clone())
        .unwrap_or_else(|| "bks-smooth".to_string());
    let mut ctl = build_controller_with(
        &name,
        sim.plant().nominal(),
        sc.control_dt,
        &sc.control_settings(),
    )
    .map_err(|e| anyhow::anyhow!("--controller {name}: {e}"))?;
    let paper_family = !matches!(name.as_str(), "tdo-smc" | "ndob");
    let case = sim.plant().disturbance().case();
    let window = if case == 0 {
        [0.5 * sc.duration, 0.75 * sc.duration]
    } else {
        sim.plant().disturbance().window()
    };
    let start = std::time::Instant::now();
    // Progress on a terminal for long runs (issue 17: an `--allow-large` run of 10⁸ steps takes
    // ~15 min): the bar counts control steps, updated every PROGRESS_EVERY steps; silent in
    // pipes, CI and tests (crate::montecarlo::bar).
    let total = sim.total_steps();
    let pb = crate::montecarlo::bar(
        if total >= PROGRESS_MIN_STEPS {
            total
        } else {
            0
        },
        "bks simulate (steps)",
        if total >= PROGRESS_MIN_STEPS {
            crate::montecarlo::Progress::Auto
        } else {
            crate::montecarlo::Progress::Hidden
        },
    );
    loop {
        let more = sim.step(&mut ctl).map_err(|e| {
            anyhow::anyhow!(
                "{source} --controller {}: simulation failed: {e}",
                ctl.name()
            )
        })?;
        let k = sim.steps_done();
        if !more || k % PROGRESS_EVERY == 0 {
            pb.set_position(k as u64);
        }
        if !more {
            break;
        }
    }
    pb.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let rec = sim.into_recording();
    let metrics = metrics_json(&rec, window, sc.duration)
        .map_err(|e| anyhow::anyhow!("{source} --controller {name}: metrics: {e}"))?;
    let obj = json!({
        "case": case,
        "controller": name,
        "loop": if paper_family { json!(sc.controller.loop_kind.name()) } else { Value::Null },
        "noise": args.noise,
        "duration_s": sc.duration,
        "disturbance_window_s": if window[0] < sc.duration { json!([window[0], (window[1] + RECOVERY_S).min(sc.duration)]) } else { Value::Null },
        "metrics": metrics,
        "wall_time_s": wall,
    });
    // Documented nulls: no loop (tdo-smc, ndob have their own law), no disturbance window in the
    // run, no estimate, did not settle.
    super::common::require_finite(
        &obj,
        &[
            "loop",
            "disturbance_window_s",
            "metrics.window_rms_error",
            "metrics.estimation_rms_error",
            "metrics.settling_time_s",
        ],
        &format!("{source} --controller {name}"),
    )?;
    if args.json {
        print_json(&obj)?;
        return Ok(rec);
    }
    crate::outln!(
        "bks simulate: case {case}, controller {name}, loop {}, noise {}, {} s, wall time {:.3} s",
        if paper_family {
            sc.controller.loop_kind.name()
        } else {
            "(own law)"
        },
        if args.noise { "on" } else { "off" },
        sc.duration,
        wall
    )?;
    crate::outln!(
        "{:<22}{}",
        "metric",
        (1..=rec.dof())
            .map(|j| format!("{:>12}", format!("joint {j}")))
            .collect::<String>()
    )?;
    for key in [
        "rms_error",
        "max_error",
        "window_rms_error",
        "estimation_rms_error",
        "settling_time_s",
        "effort",
        "chattering",
    ] {
        let row: String = metrics[key]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|v| {
                        v.as_f64()
                            .map_or(format!("{:>12}", "—"), |x| format!("{x:>12.4e}"))
                    })
                    .collect()
            })
            .unwrap_or_default();
        crate::outln!("{key:<22}{row}")?;
    }
    Ok(rec)
}
