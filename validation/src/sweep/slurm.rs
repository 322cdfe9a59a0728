//! `bks sweep PLAN --out DIR --emit-slurm FILE --shards N`: an sbatch job-array script.
//!
//! The script has three roles, chosen by how it is started:
//! * `bash FILE [--wait]` on a login node submits itself as the job array (`--array=1-N`) and
//!   then a merge job with `--dependency=afterok:<array>` (`--kill-on-invalid-dep=yes`, so a
//!   failed shard cancels the merge instead of leaving it pending); `--wait` makes the merge
//!   submission block (`sbatch --wait`) until the merge ends and return its status;
//! * as array task I (SLURM sets `SLURM_ARRAY_TASK_ID`) it runs
//!   `bks sweep PLAN --out DIR/shard-I --shard I/N --resume` with `RAYON_NUM_THREADS` =
//!   `SLURM_CPUS_PER_TASK` (a requeued task resumes instead of starting over);
//! * `bash FILE --merge` (the merge job) runs `bks sweep merge DIR/shard-1 … DIR/shard-N --out
//!   DIR/merged`.
//!
//! Logs go to DIR/logs/. Paths are made absolute, since jobs start in other directories.

use crate::error::{Result, ValidationError};
use std::fmt::Write as _;
use std::path::Path;

/// Options of the emitted script.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// Number of array tasks (= shards), ≥ 1.
    pub shards: usize,
    /// Time limit per task, SLURM syntax (`MM`, `HH:MM:SS`, `D-HH:MM:SS`).
    pub time: String,
    /// CPUs per task (rayon threads per shard), ≥ 1.
    pub cpus_per_task: usize,
    /// Partition, if any.
    pub partition: Option<String>,
}

fn sweep_err(what: impl Into<String>, message: impl Into<String>) -> ValidationError {
    ValidationError::Sweep {
        what: what.into(),
        message: message.into(),
    }
}

/// Single-quotes `s` for bash.
fn sh(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn plain_path(flag: &str, p: &Path) -> Result<String> {
    let s = p
        .to_str()
        .ok_or_else(|| sweep_err(flag, "path is not valid UTF-8"))?;
    if s.chars()
        .any(|c| c.is_whitespace() || c == '\'' || c == '"' || c == '%')
    {
        return Err(sweep_err(
            format!("{flag} {s}"),
            "contains whitespace, a quote or %; #SBATCH lines cannot carry it — choose a plain path",
        ));
    }
    Ok(s.to_string())
}

/// Checks the options (errors name the flag and the allowed values).
pub fn check(o: &SlurmOptions) -> Result<()> {
    if o.shards == 0 {
        return Err(sweep_err("--shards 0", "allowed: an integer >= 1"));
    }
    if o.cpus_per_task == 0 {
        return Err(sweep_err("--cpus-per-task 0", "allowed: an integer >= 1"));
    }
    let t = &o.time;
    let ok = !t.is_empty()
        && t.chars()
            .all(|c| c.is_ascii_digit() || c == ':' || c == '-')
        && t.split([':', '-']).all(|p| !p.is_empty())
        && t.matches('-').count() <= 1
        && t.matches(':').count() <= 2;
    if !ok {
        return Err(sweep_err(
            format!("--time {t}"),
            "allowed: SLURM time MM, MM:SS, HH:MM:SS, D-HH or D-HH:MM:SS",
        ));
    }
    if let Some(p) = &o.partition {
        if p.is_empty()
            || !p
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-,.".contains(c))
        {
            return Err(sweep_err(
                format!("--partition {p}"),
                "allowed: letters, digits, _ - , .",
            ));
        }
    }
    Ok(())
}

/// The script text (module docs). `bks`, `plan`, `out` must be absolute.
pub fn script(
    o: &SlurmOptions,
    bks: &Path,
    plan: &Path,
    out: &Path,
    plan_hash: &str,
    cells_total: usize,
) -> Result<String> {
    check(o)?;
    let bks = plain_path("--bks", bks)?;
    let plan = plain_path("PLAN", plan)?;
    let out = plain_path("--out", out)?;
    let n = o.shards;
    let per = cells_total.div_ceil(n);
    let name = format!("bks-sweep-{}", &plan_hash[..plan_hash.len().min(8)]);
    let part = o
        .partition
        .as_ref()
        .map(|p| format!("#SBATCH --partition={p}\n"))
        .unwrap_or_default();
    let part_flag = o
        .partition
        .as_ref()
        .map(|p| format!(" --partition={p}"))
        .unwrap_or_default();
    let mut s = String::new();
    let _ = write!(
        s,
        r#"#!/bin/bash
# bks sweep as a SLURM job array, written by `bks sweep PLAN --emit-slurm FILE`.
# plan {plan} (plan hash {plan_hash}): {cells_total} cells in {n} shards, at most {per} cells each.
# Submit on a login node:   bash THIS_FILE            (or `bash THIS_FILE --wait` to block until the merge ends)
# Results: shard I in {out}/shard-I/, merged in {out}/merged/ (index.html, summary.json, summary.csv,
# cells.jsonl, heatmaps); logs in {out}/logs/. A failed or timed-out task: resubmit the array
# (`sbatch --array=I THIS_FILE`); it resumes. Then run the merge: `bash THIS_FILE --merge`.
#SBATCH --job-name={name}
#SBATCH --array=1-{n}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task={cpus}
#SBATCH --time={time}
#SBATCH --output={out}/logs/shard-%a.out
{part}set -euo pipefail
BKS={bks_q}
PLAN={plan_q}
OUT={out_q}
N={n}
if [[ -n "${{SLURM_ARRAY_TASK_ID:-}}" ]]; then
  export RAYON_NUM_THREADS="${{SLURM_CPUS_PER_TASK:-1}}"
  exec "$BKS" sweep "$PLAN" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" --shard "$SLURM_ARRAY_TASK_ID/$N" --resume
fi
if [[ "${{1:-}}" == "--merge" ]]; then
  dirs=()
  for i in $(seq 1 "$N"); do dirs+=("$OUT/shard-$i"); done
  exec "$BKS" sweep merge "${{dirs[@]}}" --out "$OUT/merged"
fi
wait_flag=()
if [[ "${{1:-}}" == "--wait" ]]; then wait_flag=(--wait); fi
mkdir -p "$OUT/logs"
SELF=$(readlink -f "${{BASH_SOURCE[0]}}")
array=$(sbatch --parsable "$SELF")
array=${{array%%;*}}
echo "submitted job array $array: $N shards of $PLAN"
merge=$(sbatch --parsable "${{wait_flag[@]}}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --job-name={name}-merge --ntasks=1 --cpus-per-task=1 --time={time}{part_flag} \
  --output="$OUT/logs/merge.out" --wrap "bash '$SELF' --merge")
echo "submitted merge job ${{merge%%;*}} (after $array); merged results: $OUT/merged/index.html"
"#,
        cpus = o.cpus_per_task,
        time = o.time,
        bks_q = sh(&bks),
        plan_q = sh(&plan),
        out_q = sh(&out),
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> SlurmOptions {
        SlurmOptions {
            shards: 4,
            time: "00:10:00".into(),
            cpus_per_task: 2,
            partition: None,
        }
    }

    #[test]
    fn script_maps_array_index_to_shard_and_merges_after_the_array() {
        let s = script(
            &opts(),
            Path::new("/opt/bks"),
            Path::new("/p/plan.toml"),
            Path::new("/r"),
            "0123456789abcdef",
            10,
        )
        .unwrap();
        assert!(s.contains("#SBATCH --array=1-4\n"), "{s}");
        assert!(s.contains("--shard \"$SLURM_ARRAY_TASK_ID/$N\" --resume"));
        assert!(s.contains("--dependency=\"afterok:$array\""));
        assert!(s.contains("N=4\n") && s.contains("at most 3 cells each"));
        assert!(s.contains("#SBATCH --job-name=bks-sweep-01234567\n"));
    }

    #[test]
    fn bad_options_are_named() {
        for (o, flag) in [
            (
                SlurmOptions {
                    shards: 0,
                    ..opts()
                },
                "--shards",
            ),
            (
                SlurmOptions {
                    cpus_per_task: 0,
                    ..opts()
                },
                "--cpus-per-task",
            ),
            (
                SlurmOptions {
                    time: "1h".into(),
                    ..opts()
                },
                "--time",
            ),
            (
                SlurmOptions {
                    time: "1::2".into(),
                    ..opts()
                },
                "--time",
            ),
            (
                SlurmOptions {
                    partition: Some("a b".into()),
                    ..opts()
                },
                "--partition",
            ),
        ] {
            let e = check(&o).unwrap_err().to_string();
            assert!(e.starts_with(flag), "{e}");
        }
        let e = script(
            &opts(),
            Path::new("/opt/bks"),
            Path::new("/p q/plan.toml"),
            Path::new("/r"),
            "0123456789abcdef",
            1,
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("PLAN /p q/plan.toml"), "{e}");
    }
}
