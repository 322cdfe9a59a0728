//! The `bks` command-line tool (DESIGN §3). Parsing lives here; each command lives in
//! `bks_validation::cli`. Every error — bad flags, bad values, unreadable files, diverging
//! simulations — ends with exit status 2 and exactly one line on stderr.

use bks_validation::cli;
use clap::{error::ErrorKind, Parser, Subcommand};
use std::process::ExitCode;

/// bks — Bernstein-family operators, observer tuning and disturbance-rejecting robot control.
#[derive(Debug, Parser)]
#[command(name = "bks", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate an operator L_n(f; x).
    Approx(cli::approx::Args),
    /// Moments K(e_k; x), k = 0..4, applied and closed form.
    Moments(cli::moments::Args),
    /// Design the alpha-beta-gamma observer from s or the tracking index.
    Tune(cli::tune::Args),
    /// Table 1 of the paper as a procedure.
    Table1(cli::table1::Args),
    /// Inverse or forward dynamics of a robot model.
    Dynamics(cli::dynamics::Args),
    /// One closed-loop run.
    Simulate(cli::simulate::Args),
    /// The whole validation suite (the main job).
    Validate(cli::validate::Args),
    /// Closed-loop linear analysis of a controller (faer).
    Loop(cli::loop_::Args),
}

fn one_line(text: &str) -> String {
    text.split('\n')
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

fn main() -> ExitCode {
    let parsed = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            _ => {
                // clap's message, without usage and tips: the first line only.
                let rendered = e.to_string();
                let first = rendered.lines().next().unwrap_or("invalid arguments");
                eprintln!("bks: {}", first.trim_start_matches("error: "));
                return ExitCode::from(2);
            }
        },
    };
    let result = match &parsed.command {
        Command::Approx(a) => cli::approx::run(a),
        Command::Moments(a) => cli::moments::run(a),
        Command::Tune(a) => cli::tune::run(a),
        Command::Table1(a) => cli::table1::run(a),
        Command::Dynamics(a) => cli::dynamics::run(a),
        Command::Simulate(a) => cli::simulate::run(a),
        Command::Validate(a) => cli::validate::run(a),
        Command::Loop(a) => cli::loop_::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bks: {}", one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}
