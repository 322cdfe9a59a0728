//! `bks moments` (DESIGN §3). Not implemented yet.

/// Arguments of `bks moments`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks moments`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks moments` is not implemented yet")
}
