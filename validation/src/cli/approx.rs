//! `bks approx` (DESIGN §3). Not implemented yet.

/// Arguments of `bks approx`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks approx`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks approx` is not implemented yet")
}
