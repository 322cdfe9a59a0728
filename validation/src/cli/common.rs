//! Helpers shared by the `bks` subcommands: list parsing, JSON output, atomic file writes.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::Path;

/// Parses a comma-separated list of finite numbers (DESIGN §3 `LIST`). `flag` names the flag in
/// the error message, e.g. `--x`.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    let mut out = Vec::new();
    for (i, item) in text.split(',').enumerate() {
        let item = item.trim();
        let v: f64 = item
            .parse()
            .map_err(|_| anyhow::anyhow!("{flag}: item {} `{item}` is not a number", i + 1))?;
        if !v.is_finite() {
            bail!("{flag}: item {} is {v}; allowed: a finite number", i + 1);
        }
        out.push(v);
    }
    if out.is_empty() {
        bail!("{flag}: empty list");
    }
    Ok(out)
}

/// Prints one JSON object on stdout (the `--json` contract of DESIGN §3).
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    serde_json::to_writer(&mut stdout, value).context("writing JSON to stdout")?;
    writeln!(stdout).context("writing JSON to stdout")?;
    Ok(())
}

/// Writes `bytes` to `path` atomically: first to a temporary file in the same directory, then
/// renamed over the target, so a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating directory {}", dir.display()))?;
    let name = path
        .file_name()
        .with_context(|| format!("{} has no file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_list_accepts_negatives_and_rejects_garbage() {
        assert_eq!(
            parse_list("--x", "-2, 4,5.5").unwrap(),
            vec![-2.0, 4.0, 5.5]
        );
        assert!(parse_list("--x", "1,abc").is_err());
        assert!(parse_list("--x", "1,NaN").is_err());
        assert!(parse_list("--x", "").is_err());
    }
}
