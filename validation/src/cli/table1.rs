//! `bks table1` (DESIGN §3). Not implemented yet.

/// Arguments of `bks table1`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks table1`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("`bks table1` is not implemented yet")
}
