//! `bks validate` (DESIGN §3). Not implemented yet.

/// Arguments of `bks validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks validate`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks validate` is not implemented yet")
}
