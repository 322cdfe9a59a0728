//! `bks sweep --emit-slurm` on a REAL single-node SLURM cluster (issue 14): the emitted script
//! is submitted (`bash SCRIPT --wait`: a 4-task job array, then the merge job that depends on
//! it), and the merged result must equal the local unsharded run byte for byte.
//!
//! The cluster is started by `scripts/slurm/start-single-node.sh` (installs Debian's slurm-wlm
//! and munge with apt-get when missing; needs root). When SLURM cannot be started or a job does
//! not run, this test FAILS with the reason — it never passes without running the array. It is
//! `#[ignore]`d in a plain `cargo test` (it installs packages and starts daemons); `.ci/run`
//! runs it with `cargo test -p bks-validation --test sweep_slurm -- --ignored`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "{what} failed ({}): {text}",
        out.status
    );
    text
}

#[test]
#[ignore = "starts a real SLURM cluster (root, apt-get); run by .ci/run with --ignored"]
fn a_four_shard_job_array_merges_to_the_local_result() {
    let start = repo().join("scripts/slurm/start-single-node.sh");
    run(
        Command::new("timeout").args(["600", "bash"]).arg(&start),
        "starting SLURM (scripts/slurm/start-single-node.sh)",
    );
    // A plan in a directory every job can read (the jobs run as the submitting user, root).
    let dir = std::env::temp_dir().join(format!("bks-sweep-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/small-base.toml");
    let plan = dir.join("plan.toml");
    std::fs::write(
        &plan,
        format!(
            "[sweep]\nbase = {:?}\ncontrollers = [\"raw\", \"bks-smooth\"]\nbaseline = \"raw\"\nseeds = 3\n\n\
             [factors]\n\"noise.measurement_sigma\" = [1e-4, 1e-3]\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let bks = env!("CARGO_BIN_EXE_bks");
    let local = dir.join("local");
    run(
        Command::new(bks)
            .args(["sweep"])
            .arg(&plan)
            .arg("--out")
            .arg(&local),
        "local run",
    );
    let results = dir.join("cluster");
    let script = dir.join("sweep.sbatch");
    run(
        Command::new(bks)
            .args(["sweep"])
            .arg(&plan)
            .arg("--out")
            .arg(&results)
            .arg("--emit-slurm")
            .arg(&script)
            .args(["--shards", "4", "--time", "00:05:00"]),
        "--emit-slurm",
    );
    let submitted = run(
        Command::new("timeout")
            .args(["300", "bash"])
            .arg(&script)
            .arg("--wait"),
        "submitting the job array and waiting for the merge job (bash SCRIPT --wait)",
    );
    assert!(submitted.contains("submitted job array"), "{submitted}");
    // Every array task ran its shard: a manifest naming shard I/4 and a complete cells file.
    for i in 1..=4 {
        let m = std::fs::read_to_string(results.join(format!("shard-{i}/sweep.json")))
            .unwrap_or_else(|e| {
                panic!(
                    "shard {i} did not run: {e}; logs in {}",
                    results.join("logs").display()
                )
            });
        assert!(m.contains(&format!("\"shard\": \"{i}/4\"")), "{m}");
        let log = results.join(format!("logs/shard-{i}.out"));
        assert!(log.exists(), "no SLURM log {}", log.display());
    }
    for f in [
        "summary.json",
        "cells.jsonl",
        "summary.csv",
        "index.html",
        "sweep.json",
    ] {
        let a = std::fs::read(local.join(f)).unwrap();
        let b = std::fs::read(results.join("merged").join(f)).unwrap_or_else(|e| {
            panic!(
                "merged/{f}: {e}; merge log {}",
                results.join("logs/merge.out").display()
            )
        });
        assert!(a == b, "merged {f} differs from the local run");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
