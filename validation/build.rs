//! Build script: records the source commit (`git rev-parse HEAD`) as `BKS_SOURCE_COMMIT`, so a
//! sweep's plan hash names the code that ran it (issue 14: `--resume` and `bks sweep merge`
//! refuse cells recorded by a different build of bks). "unknown" outside a git checkout of this
//! project: no git, a source archive, or a copy unpacked inside some other repository (the
//! commit is used only if git tracks this very file). Uncommitted edits are not detected: the
//! commit identifies a checkout, not a dirty tree.
use std::path::PathBuf;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let ours = git(&["ls-files", "--error-unmatch", "build.rs"]).is_some();
    let commit = git(&["rev-parse", "HEAD"])
        .filter(|c| ours && c.len() == 40 && c.bytes().all(|b| b.is_ascii_hexdigit()))
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=BKS_SOURCE_COMMIT={commit}");
    if !ours {
        return;
    }
    // Re-run when HEAD moves: HEAD (checkout), its reflog (every commit, reset, checkout), the
    // branch's ref, the directory of loose branch refs (a commit after `git pack-refs` creates
    // the ref file anew) and the packed refs. Only existing paths are named (cargo re-runs on
    // every build for a missing one).
    let mut watch = vec![
        "HEAD".to_string(),
        "logs/HEAD".to_string(),
        "packed-refs".to_string(),
        "refs/heads".to_string(),
    ];
    if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch.push(r);
    }
    for w in watch {
        if let Some(p) = git(&["rev-parse", "--git-path", &w]) {
            let p = PathBuf::from(p);
            let p = if p.is_absolute() {
                p
            } else {
                std::env::current_dir().map(|d| d.join(&p)).unwrap_or(p)
            };
            if p.exists() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
}
