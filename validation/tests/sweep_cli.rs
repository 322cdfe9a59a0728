//! `bks sweep` end to end (issue 14): sharded runs merged equal the unsharded run byte for byte;
//! `--resume` after a real kill records every cell exactly once; a second writer is locked out; a torn last line is redone;
//! bad input exits 2 with one line naming the file and key (or flag) and writes nothing.

mod common;
use common::{assert_exit2, run as bks, run_text};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The shipped short base scenario (1 s, case 2 pulse in [0.3, 0.6] s, measurement noise on).
fn base() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/small-base.toml")
}

/// A fresh temporary directory for one test.
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bks-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes a plan into `dir` with the given [sweep] extras and [factors] body.
fn plan(dir: &Path, name: &str, sweep: &str, factors: &str) -> PathBuf {
    let p = dir.join(name);
    let text = format!(
        "[sweep]\nbase = {:?}\n{sweep}\n\n[factors]\n{factors}\n",
        base().display().to_string()
    );
    std::fs::write(&p, text).unwrap();
    p
}

const TWO_FACTORS: &str = "\"noise.measurement_sigma\" = [1e-4, 1e-3]\n\
initial_offset = [[0.05, 0.05, 0.05, 0.0, 0.0, 0.0], [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]]";
const SWEEP: &str = "controllers = [\"raw\", \"bks-smooth\"]\nbaseline = \"raw\"\nseeds = 3";

/// Every file of a directory (name → bytes).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn ok(args: &[&str]) {
    let out = bks(args);
    assert!(
        out.status.success(),
        "bks {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn sharded_runs_merged_equal_the_unsharded_run_byte_for_byte() {
    let d = tmp("shards");
    let p = plan(&d, "plan.toml", SWEEP, TWO_FACTORS);
    let full = d.join("full");
    ok(&["sweep", s(&p), "--out", s(&full), "--json"]);
    let reference = files(&full);
    for name in [
        "sweep.json",
        "cells.jsonl",
        "summary.json",
        "summary.csv",
        "index.html",
    ] {
        assert!(reference.contains_key(name), "{name} missing");
    }
    assert!(
        reference.contains_key("heatmap_initial_offset_x_noise_measurement_sigma_bks-smooth.svg"),
        "{:?}",
        reference.keys()
    );
    let cells = String::from_utf8(reference["cells.jsonl"].clone()).unwrap();
    assert_eq!(cells.lines().count(), 2 * 2 * 2 * 3);
    for n in [1usize, 3, 7] {
        let dirs: Vec<PathBuf> = (1..=n).map(|i| d.join(format!("n{n}/shard-{i}"))).collect();
        for (i, dir) in dirs.iter().enumerate() {
            ok(&[
                "sweep",
                s(&p),
                "--out",
                s(dir),
                "--shard",
                &format!("{}/{n}", i + 1),
            ]);
        }
        let merged = d.join(format!("n{n}/merged"));
        let mut args = vec!["sweep", "merge"];
        args.extend(dirs.iter().map(|p| s(p)));
        args.extend(["--out", s(&merged)]);
        ok(&args);
        let got = files(&merged);
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            reference.keys().collect::<Vec<_>>(),
            "N = {n}"
        );
        for (k, v) in &reference {
            assert!(got[k] == *v, "N = {n}: {k} differs from the unsharded run");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn lines_of(path: &Path) -> usize {
    std::fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

#[test]
fn resume_after_a_kill_records_every_cell_exactly_once() {
    let d = tmp("resume");
    // 2 controllers × 2 levels × 30 seeds = 120 cells of 2 s: a few seconds of work.
    let p = plan(
        &d,
        "plan.toml",
        "controllers = [\"raw\", \"bks-smooth\"]\nbaseline = \"raw\"\nseeds = 30",
        "duration = [2.0]\n\"noise.measurement_sigma\" = [1e-4, 1e-3]",
    );
    let total = 120;
    let reference = d.join("reference");
    ok(&["sweep", s(&p), "--out", s(&reference)]);
    let out = d.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bks"))
        .args(["sweep", s(&p), "--out", s(&out)])
        .env("RAYON_NUM_THREADS", "2")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let cells = out.join("cells.jsonl");
    let t0 = Instant::now();
    while lines_of(&cells) < 5 {
        assert!(t0.elapsed() < Duration::from_secs(120), "no progress");
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before the kill"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    // While it runs, a second sweep into the same directory is refused by its lock (one line,
    // exit 2), instead of interleaving lines with it.
    let (code, stdout, err) = run_text(&["sweep", s(&p), "--out", s(&out), "--resume"]);
    assert!(
        child.try_wait().unwrap().is_none(),
        "finished before the second sweep returned; the test needs a longer plan"
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        stdout.is_empty() && err.trim().lines().count() == 1,
        "{err}"
    );
    assert!(err.contains("lock is held"), "{err}");
    child.kill().unwrap(); // SIGKILL: no cleanup runs
    child.wait().unwrap();
    let before = lines_of(&cells);
    assert!(
        before < total,
        "the run finished before the kill ({before} lines); the test needs a longer plan"
    );
    assert!(
        !out.join("summary.json").exists(),
        "a killed run has no summary"
    );
    // Without --resume the directory is refused, and nothing changes.
    assert_exit2(&["sweep", s(&p), "--out", s(&out)], "--resume");
    assert_eq!(lines_of(&cells), before);
    let (code, stdout, err) = run_text(&["sweep", s(&p), "--out", s(&out), "--resume", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["cells_skipped"].as_u64().unwrap() as usize, before);
    assert_eq!(v["cells_run"].as_u64().unwrap() as usize, total - before);
    let text = std::fs::read_to_string(&cells).unwrap();
    let mut seen = vec![0usize; total];
    for line in text.lines() {
        let c: serde_json::Value = serde_json::from_str(line).unwrap();
        seen[c["index"].as_u64().unwrap() as usize] += 1;
    }
    assert!(
        seen.iter().all(|&k| k == 1),
        "every cell exactly once: {seen:?}"
    );
    // The result does not depend on the interruption.
    assert_eq!(files(&out), files(&reference));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_torn_last_line_is_detected_and_its_cell_redone() {
    let d = tmp("torn");
    let p = plan(
        &d,
        "plan.toml",
        SWEEP,
        "\"noise.measurement_sigma\" = [1e-4, 1e-3]",
    );
    let reference = d.join("reference");
    ok(&["sweep", s(&p), "--out", s(&reference)]);
    // A copy whose last line is cut in the middle, as by a kill during the write.
    let out = d.join("torn");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::copy(reference.join("sweep.json"), out.join("sweep.json")).unwrap();
    let text = std::fs::read_to_string(reference.join("cells.jsonl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut torn = lines[..lines.len() - 1].join("\n");
    torn.push('\n');
    torn.push_str(&lines[lines.len() - 1][..40]);
    std::fs::write(out.join("cells.jsonl"), torn).unwrap();
    let (code, stdout, err) = run_text(&["sweep", s(&p), "--out", s(&out), "--resume", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["torn_line_redone"], true);
    assert_eq!(v["cells_run"], 1);
    assert_eq!(files(&out), files(&reference));
    // A torn shard is refused by merge.
    let text = std::fs::read_to_string(out.join("cells.jsonl")).unwrap();
    std::fs::write(out.join("cells.jsonl"), &text[..text.len() - 10]).unwrap();
    assert_exit2(
        &["sweep", "merge", s(&out), "--out", s(&d.join("m"))],
        "torn line",
    );
    assert!(!d.join("m").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_outputs_do_not_depend_on_the_thread_count() {
    // Two factor combinations × 2 controllers: the summary's parallel bootstrap has work for
    // several threads. 1, 2 and 3 rayon threads give the same files byte for byte.
    let d = tmp("threads");
    let p = plan(&d, "plan.toml", SWEEP, TWO_FACTORS);
    let mut outs = Vec::new();
    for threads in ["1", "2", "3"] {
        let out = d.join(format!("t{threads}"));
        let o = Command::new(env!("CARGO_BIN_EXE_bks"))
            .args(["sweep", s(&p), "--out", s(&out)])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(files(&out));
    }
    assert!(outs[0].contains_key("summary.json"));
    assert_eq!(outs[0], outs[1], "1 vs 2 threads");
    assert_eq!(outs[0], outs[2], "1 vs 3 threads");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn cells_of_another_build_are_neither_resumed_nor_merged() {
    let d = tmp("build");
    let p = plan(
        &d,
        "plan.toml",
        SWEEP,
        "\"noise.measurement_sigma\" = [1e-4]",
    );
    let reference = d.join("reference");
    ok(&["sweep", s(&p), "--out", s(&reference)]);
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(reference.join("sweep.json")).unwrap()).unwrap();
    let commit = m["source_commit"].as_str().unwrap();
    assert!(
        commit == "unknown"
            || (commit.len() == 40 && commit.bytes().all(|b| b.is_ascii_hexdigit())),
        "{commit}"
    );
    // The same directory as written by a build from another commit (and, separately, from a
    // manifest that predates the field).
    for (tag, edit) in [("other", Some("0".repeat(40))), ("old", None)] {
        let out = d.join(tag);
        std::fs::create_dir_all(&out).unwrap();
        for f in ["cells.jsonl", "summary.json"] {
            std::fs::copy(reference.join(f), out.join(f)).unwrap();
        }
        let mut m2 = m.clone();
        match &edit {
            Some(c) => m2["source_commit"] = serde_json::json!(c),
            None => {
                m2.as_object_mut().unwrap().remove("source_commit");
            }
        }
        std::fs::write(out.join("sweep.json"), m2.to_string()).unwrap();
        let before = files(&out);
        let (code, stdout, err) = run_text(&["sweep", s(&p), "--out", s(&out), "--resume"]);
        assert_eq!(code, 2, "{tag}: {err}");
        assert!(stdout.is_empty());
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        let needle = match &edit {
            Some(c) => format!("built from commit {c}"),
            None => "(not recorded)".to_string(),
        };
        assert!(err.contains(&needle) && err.contains("refused"), "{err}");
        assert_eq!(files(&out), before, "{tag}: --resume touched the directory");
        refused(
            &d,
            &["sweep", "merge", s(&reference), s(&out)],
            &["sweep.json", "built from commit"],
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Exit 2 with one line containing every needle; `--out` is not created.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = dir.join("out-should-not-exist");
    let mut a: Vec<&str> = args.to_vec();
    a.extend(["--out", s(&out)]);
    let (code, stdout, err) = run_text(&a);
    assert_eq!(code, 2, "{a:?}: {err}");
    assert!(stdout.is_empty());
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{a:?}: `{}` lacks `{n}`", err.trim());
    }
    assert!(!out.exists(), "{a:?} wrote {}", out.display());
}

#[test]
fn bad_input_exits_2_naming_the_file_and_key_and_writes_nothing() {
    let d = tmp("bad");
    let bad = |name: &str, sweep: &str, factors: &str, needles: &[&str]| {
        let p = plan(&d, name, sweep, factors);
        let mut n = vec![s(&p)];
        n.extend_from_slice(needles);
        refused(&d, &["sweep", s(&p)], &n);
    };
    bad(
        "unknown-key.toml",
        SWEEP,
        "\"noise.bogus\" = [1.0]",
        &["key `factors.\"noise.bogus\"`", "unknown field `bogus`"],
    );
    bad(
        "unknown-top.toml",
        SWEEP,
        "\"not_a_key\" = [1.0]",
        &["key `factors.\"not_a_key\"`", "unknown field `not_a_key`"],
    );
    bad(
        "empty.toml",
        SWEEP,
        "\"noise.measurement_sigma\" = []",
        &["key `factors.\"noise.measurement_sigma\"`", "empty list"],
    );
    bad(
        "type.toml",
        SWEEP,
        "duration = [1.0, \"long\"]",
        &["key `factors.\"duration\"`", "value 2", "invalid type"],
    );
    bad(
        "not-a-list.toml",
        SWEEP,
        "duration = 1.0",
        &["key `factors.\"duration\"`", "list"],
    );
    bad(
        "semantic.toml",
        SWEEP,
        "duration = [-1.0]",
        &["key `factors.\"duration\"`", "-1"],
    );
    bad(
        "seedkey.toml",
        SWEEP,
        "\"nominal.seed\" = [1, 2]",
        &["key `factors.\"nominal.seed\"`", "sweep.seeds"],
    );
    bad(
        "controller.toml",
        "controllers = [\"raw\", \"nope\"]\nbaseline = \"raw\"\nseeds = 2",
        "",
        &["key `sweep.controllers`", "`nope` is not a controller"],
    );
    bad(
        "baseline.toml",
        "controllers = [\"raw\"]\nbaseline = \"pd\"\nseeds = 2",
        "",
        &["key `sweep.baseline`"],
    );
    bad(
        "seeds.toml",
        "controllers = [\"raw\"]\nbaseline = \"raw\"\nseeds = 0",
        "",
        &["key `sweep.seeds`"],
    );
    bad(
        "bigseed.toml",
        "controllers = [\"raw\"]\nbaseline = \"raw\"\nseeds = [1, 9223372036854775807]",
        "",
        &["key `sweep.seeds`", "item 2"],
    );
    bad(
        "sweepkey.toml",
        "controllers = [\"raw\"]\nbaseline = \"raw\"\nseeds = 2\nsed = 3",
        "",
        &["key `sweep.sed`", "unknown field"],
    );
    bad(
        "decisive.toml",
        "controllers = [\"raw\"]\nbaseline = \"raw\"\nseeds = 2\ndecisive = \"speed\"",
        "",
        &["key `sweep.decisive`"],
    );
    let good = plan(&d, "good.toml", SWEEP, "");
    for shard in ["0/0", "3/2", "0/2", "x/2"] {
        refused(
            &d,
            &["sweep", s(&good), "--shard", shard],
            &[&format!("--shard {shard}")],
        );
    }
    refused(
        &d,
        &["sweep", s(&d.join("missing.toml"))],
        &["missing.toml", "cannot read"],
    );
    // Merging shards of two different plans.
    let other = plan(
        &d,
        "other.toml",
        "controllers = [\"raw\"]\nbaseline = \"raw\"\nseeds = 2",
        "",
    );
    let (a, b) = (d.join("a"), d.join("b"));
    ok(&["sweep", s(&good), "--out", s(&a), "--shard", "1/2"]);
    ok(&["sweep", s(&other), "--out", s(&b), "--shard", "2/2"]);
    refused(
        &d,
        &["sweep", "merge", s(&a), s(&b)],
        &["plan hash", "different plans", "b/sweep.json"],
    );
    // A shard missing: refused too.
    refused(&d, &["sweep", "merge", s(&a)], &["cells missing"]);
    // Resuming into another plan's directory.
    assert_exit2(
        &["sweep", s(&other), "--out", s(&a), "--resume"],
        "another plan",
    );
    // --emit-slurm with a bad option writes no script.
    let script = d.join("job.sbatch");
    assert_exit2(
        &[
            "sweep",
            s(&good),
            "--out",
            s(&d.join("r")),
            "--emit-slurm",
            s(&script),
            "--shards",
            "0",
        ],
        "--shards 0",
    );
    assert!(!script.exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn emit_slurm_writes_an_array_script_for_the_plan() {
    let d = tmp("emit");
    let p = plan(&d, "plan.toml", SWEEP, "");
    let script = d.join("job.sbatch");
    ok(&[
        "sweep",
        s(&p),
        "--out",
        s(&d.join("results")),
        "--emit-slurm",
        s(&script),
        "--shards",
        "5",
    ]);
    let text = std::fs::read_to_string(&script).unwrap();
    assert!(text.contains("#SBATCH --array=1-5\n"), "{text}");
    assert!(text.contains(&format!("PLAN='{}'", s(&p))));
    assert!(text.contains("afterok:$array"));
    let _ = std::fs::remove_dir_all(&d);
}

/// Files inside `--out` are read bounded (issue 13/17 review): a `cells.jsonl` or `sweep.json`
/// that is a device, or larger than the plan's cells can fill, is refused with one line,
/// instead of being read until memory runs out (the pre-fix `std::fs::read` on /dev/zero).
#[test]
fn resume_and_merge_refuse_devices_and_oversized_files_in_the_output_directory() {
    let d = tmp("bounded");
    let p = plan(
        &d,
        "plan.toml",
        SWEEP,
        "\"noise.measurement_sigma\" = [1e-4, 1e-3]",
    );
    let reference = d.join("reference");
    ok(&["sweep", s(&p), "--out", s(&reference)]);
    // cells.jsonl -> /dev/zero
    let dev = d.join("dev");
    std::fs::create_dir_all(&dev).unwrap();
    std::fs::copy(reference.join("sweep.json"), dev.join("sweep.json")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dev.join("cells.jsonl")).unwrap();
    let (code, _, err) = run_text(&["sweep", s(&p), "--out", s(&dev), "--resume"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("cells.jsonl") && err.contains("a character device"),
        "{err}"
    );
    // cells.jsonl larger than 13 × 64 KiB (12 cells + 1): refused by size, before reading.
    let big = d.join("big");
    std::fs::create_dir_all(&big).unwrap();
    std::fs::copy(reference.join("sweep.json"), big.join("sweep.json")).unwrap();
    std::fs::write(big.join("cells.jsonl"), vec![b' '; 13 * 65536 + 1]).unwrap();
    let (code, _, err) = run_text(&["sweep", s(&p), "--out", s(&big), "--resume"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("allowed: at most 851968 bytes"), "{err}");
    // sweep.json -> /dev/zero, seen by merge.
    let man = d.join("man");
    std::fs::create_dir_all(&man).unwrap();
    std::fs::copy(reference.join("cells.jsonl"), man.join("cells.jsonl")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", man.join("sweep.json")).unwrap();
    let (code, _, err) = run_text(&["sweep", "merge", s(&man), "--out", s(&d.join("m"))]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("sweep.json") && err.contains("a character device"),
        "{err}"
    );
    assert!(!d.join("m").exists());
    let _ = std::fs::remove_dir_all(&d);
}
