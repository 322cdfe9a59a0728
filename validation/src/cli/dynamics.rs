//! `bks dynamics` (DESIGN §3). Not implemented yet.

/// Arguments of `bks dynamics`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks dynamics`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks dynamics` is not implemented yet")
}
