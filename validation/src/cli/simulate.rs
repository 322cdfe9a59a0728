//! `bks simulate` (DESIGN §3). Not implemented yet.

/// Arguments of `bks simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks simulate`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks simulate` is not implemented yet")
}
