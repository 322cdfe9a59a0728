//! `bks tune` (DESIGN §3). Not implemented yet.

/// Arguments of `bks tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks tune`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks tune` is not implemented yet")
}
