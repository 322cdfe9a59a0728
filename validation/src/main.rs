//! The `bks` command-line tool (DESIGN §3). Parsing lives here; each command lives in
//! `bks_validation::cli`. Every error — bad flags, bad values, unreadable files, diverging
//! simulations, a full disk on stdout — ends with exit status 2 and exactly one line on stderr;
//! a closed stdout (broken pipe) ends quietly with status 141.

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
    /// Parameter studies: a grid of scenario keys x controllers x seeds (sharded, mergeable).
    Sweep(cli::sweep::Args),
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

/// Writes the one stderr line; a failing stderr is ignored (there is nowhere left to report it,
/// and `eprintln!` would panic).
fn err_line(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "bks: {text}");
}

/// clap's message without usage and tips: the lines up to the first blank line or `Usage:`, on
/// one line, so that "required arguments were not provided" keeps the flags it lists.
fn clap_line(rendered: &str) -> String {
    let head: Vec<&str> = rendered
        .lines()
        .take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:"))
        .collect();
    let line = one_line(&head.join("\n"));
    let line = line.trim_start_matches("error: ");
    // clap quotes the offending argument; a 20 000-character one is cut, the line stays readable.
    let line = cli::common::shorten(line, 400);
    if line.is_empty() {
        "invalid arguments".into()
    } else {
        line
    }
}

/// Exit status when stdout's reader went away (`bks … | head -1`): 141 = 128 + SIGPIPE, what a
/// shell reports for a process killed by SIGPIPE, so `set -o pipefail` scripts see it; nothing is
/// written to stderr.
const EXIT_BROKEN_PIPE: u8 = 141;

fn finish(result: anyhow::Result<()>) -> ExitCode {
    let result = result.and_then(|()| cli::common::flush_stdout());
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let stdout = e
                .chain()
                .find_map(|c| c.downcast_ref::<cli::common::StdoutError>());
            if stdout.is_some_and(|s| s.0.kind() == std::io::ErrorKind::BrokenPipe) {
                return ExitCode::from(EXIT_BROKEN_PIPE);
            }
            err_line(&one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}

fn main() -> ExitCode {
    let parsed = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                let text = e.render().to_string();
                return finish(cli::common::write_stdout(format_args!(
                    "{}",
                    text.trim_end()
                )));
            }
            _ => {
                err_line(&clap_line(&e.render().to_string()));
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
        Command::Sweep(a) => cli::sweep::run(a),
        Command::Loop(a) => cli::loop_::run(a),
    };
    finish(result)
}
