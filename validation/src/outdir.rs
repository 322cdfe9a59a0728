//! The report directory of `bks validate --out DIR`: nothing the user owns is ever destroyed.
//!
//! * **Refusal up front** ([`OutDir::prepare`], before the suite runs): DIR must be a new path,
//!   an empty directory, or a previous report — a directory holding the marker file
//!   [`MARKER`], whose content lists every file the report wrote. Anything else (a regular
//!   file, a symlink, a directory of the user's, a report directory into which the user put
//!   other files) is refused with the exit-2 line, naming the path and the first foreign file.
//! * **Writability up front**: the staging directory `.NAME.bks-staging-PID` is created next to
//!   DIR and a probe file is written into it before the suite starts, so a read-only or missing
//!   location is reported in milliseconds, not after the whole run.
//! * **One atomic step** ([`OutDir::commit`]): the report is written into the staging directory,
//!   the checks are repeated, and the staging directory is exchanged with DIR by
//!   `renameat2(RENAME_EXCHANGE)` (or renamed into place if DIR does not exist), so a reader sees
//!   the old report or the new one, never a missing or half-written directory. The previous
//!   report, now under the staging name, is then removed — it held only the report's own files.
//!   A file system without `RENAME_EXCHANGE` gets the old report renamed aside first (two
//!   renames, rolled back on failure), the only case with a moment without DIR.
//! * **Stale staging** of processes that no longer exist (`kill -9` during a run) is removed at
//!   the next run: `.NAME.bks-staging-PID` directories, and the `NAME.tmp-PID` / `NAME.old-PID`
//!   directories of earlier versions of the writer (only when they hold a `summary.json`).

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Name of the marker file inside a report directory; its first line is [`MARKER_HEADER`] and
/// every further line names one file of the report.
pub const MARKER: &str = ".bks-report";
/// First line of the marker file.
pub const MARKER_HEADER: &str = "bks validate report v1";

/// A checked, writable report destination with its staging directory (removed on drop unless
/// committed).
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

fn staging_prefix(name: &str) -> String {
    format!(".{name}.bks-staging-")
}

fn pid_alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

/// What is at `target` now: `Ok(true)` = a replaceable previous report or empty directory,
/// `Ok(false)` = nothing; `Err` = something that must not be replaced.
fn inspect(target: &Path) -> Result<bool> {
    let shown = target.display();
    let meta = match std::fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => bail!("--out {shown}: cannot inspect: {e}"),
    };
    if meta.file_type().is_symlink() {
        bail!("--out {shown}: is a symbolic link; allowed: a new path, an empty directory or a previous bks report directory");
    }
    if !meta.is_dir() {
        bail!("--out {shown}: exists and is not a directory; allowed: a new path, an empty directory or a previous bks report directory (nothing was changed)");
    }
    let mut entries: Vec<String> = std::fs::read_dir(target)
        .with_context(|| format!("--out {shown}: cannot list"))?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<std::io::Result<_>>()
        .with_context(|| format!("--out {shown}: cannot list"))?;
    if entries.is_empty() {
        return Ok(true);
    }
    let marker = target.join(MARKER);
    let listed = match std::fs::read_to_string(&marker) {
        Ok(text) if text.lines().next() == Some(MARKER_HEADER) => text
            .lines()
            .skip(1)
            .map(str::to_string)
            .collect::<Vec<_>>(),
        _ => bail!(
            "--out {shown}: is a directory that is not a bks report (no {MARKER} marker); allowed: a new path, an empty directory or a previous report (nothing was changed)"
        ),
    };
    entries.sort();
    if let Some(foreign) = entries
        .iter()
        .find(|e| e.as_str() != MARKER && !listed.contains(e))
    {
        bail!(
            "--out {shown}: holds `{foreign}`, which is not part of the previous report; move it away or choose another --out (nothing was changed)"
        );
    }
    Ok(true)
}

impl OutDir {
    /// Checks `target` and prepares the staging directory (module docs). Call before the suite.
    ///
    /// # Errors
    /// A one-line message naming `--out` and the path, for every refusal.
    pub fn prepare(target: &Path) -> Result<Self> {
        if target.as_os_str().is_empty() {
            bail!("--out: empty path; allowed: a directory path");
        }
        let shown = target.display();
        let name = match target.file_name() {
            Some(n) => n.to_string_lossy().into_owned(),
            None => bail!("--out {shown}: has no directory name (`/`, `.` or `..`); allowed: a path ending in a new or report directory name"),
        };
        inspect(target)?;
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("--out {shown}: cannot create the parent directory"))?;
        clean_stale(&parent, &name);
        let staging = parent.join(format!("{}{}", staging_prefix(&name), std::process::id()));
        if staging.exists() {
            // Ours by name: a previous process with our (reused) pid died mid-run.
            std::fs::remove_dir_all(&staging)
                .with_context(|| format!("--out {shown}: removing stale {}", staging.display()))?;
        }
        std::fs::create_dir(&staging)
            .with_context(|| format!("--out {shown}: the parent directory is not writable"))?;
        let out = OutDir {
            target: target.to_path_buf(),
            staging,
            committed: false,
        };
        let probe = out.staging.join(".probe");
        std::fs::write(&probe, b"probe")
            .and_then(|()| std::fs::remove_file(&probe))
            .with_context(|| format!("--out {shown}: the parent directory is not writable"))?;
        Ok(out)
    }

    /// Writes `files` (relative names, bytes) as the report and puts it in place atomically;
    /// returns the final paths.
    ///
    /// # Errors
    /// An I/O failure, or `--out` having changed during the run into something that must not be
    /// replaced; the previous report is then untouched.
    pub fn commit(mut self, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
        let shown = self.target.display().to_string();
        let mut manifest = String::from(MARKER_HEADER);
        for (name, bytes) in files {
            if name == MARKER || name.contains('/') || name.starts_with('.') {
                bail!("--out {shown}: report file name `{name}` is not allowed");
            }
            let p = self.staging.join(name);
            std::fs::write(&p, bytes).with_context(|| format!("--out {shown}: writing {name}"))?;
            manifest.push('\n');
            manifest.push_str(name);
        }
        manifest.push('\n');
        std::fs::write(self.staging.join(MARKER), manifest)
            .with_context(|| format!("--out {shown}: writing {MARKER}"))?;
        let exists = inspect(&self.target)?;
        if exists {
            match exchange(&self.staging, &self.target) {
                Ok(()) => {
                    // The staging path now holds the previous report: only its own files.
                    self.committed = true;
                    let _ = std::fs::remove_dir_all(&self.staging);
                }
                Err(e) if matches!(e.raw_os_error(), Some(22) | Some(38) | Some(95)) => {
                    // EINVAL / ENOSYS / EOPNOTSUPP: no RENAME_EXCHANGE here; two renames.
                    let aside = self.staging.with_extension("old");
                    std::fs::rename(&self.target, &aside).with_context(|| {
                        format!("--out {shown}: moving the previous report aside")
                    })?;
                    if let Err(e) = std::fs::rename(&self.staging, &self.target) {
                        let _ = std::fs::rename(&aside, &self.target);
                        return Err(e)
                            .with_context(|| format!("--out {shown}: renaming into place"));
                    }
                    self.committed = true;
                    let _ = std::fs::remove_dir_all(&aside);
                }
                Err(e) => {
                    return Err(e)
                        .with_context(|| format!("--out {shown}: replacing the previous report"))
                }
            }
        } else {
            std::fs::rename(&self.staging, &self.target)
                .with_context(|| format!("--out {shown}: renaming into place"))?;
            self.committed = true;
        }
        Ok(files.iter().map(|(n, _)| self.target.join(n)).collect())
    }

    /// The staging directory (for tests).
    pub fn staging(&self) -> &Path {
        &self.staging
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Removes staging directories for `name` in `parent` left by processes that no longer exist.
fn clean_stale(parent: &Path, name: &str) {
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    let mine = staging_prefix(name);
    let old_tmp = format!("{name}.tmp-");
    let old_old = format!("{name}.old-");
    for e in rd.flatten() {
        let f = e.file_name().to_string_lossy().into_owned();
        let (rest, legacy) = if let Some(r) = f.strip_prefix(&mine) {
            (r.trim_end_matches(".old"), false)
        } else if let Some(r) = f
            .strip_prefix(&old_tmp)
            .or_else(|| f.strip_prefix(&old_old))
        {
            (r, true)
        } else {
            continue;
        };
        let Ok(pid) = rest.parse::<u32>() else {
            continue;
        };
        if pid == std::process::id() || pid_alive(pid) {
            continue;
        }
        let p = e.path();
        let is_dir = std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir());
        if !is_dir || (legacy && !p.join("summary.json").is_file()) {
            continue;
        }
        let _ = std::fs::remove_dir_all(&p);
    }
}

/// `renameat2(a, b, RENAME_EXCHANGE)`: swaps two existing paths atomically (Linux ≥ 3.15).
#[allow(unsafe_code)]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let ca = std::ffi::CString::new(a.as_os_str().as_bytes())?;
    let cb = std::ffi::CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: both pointers are valid NUL-terminated strings that outlive the call; the
    // syscall reads them only and does not retain them.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// `flock(fd, LOCK_EX | LOCK_NB)`: an exclusive advisory lock on an open file or directory,
/// released when the file is closed. `Ok(false)` if another process holds it. (std's
/// `File::try_lock` does the same from Rust 1.89; the workspace's MSRV is 1.85.)
#[allow(unsafe_code)]
pub fn try_lock_exclusive(file: &std::fs::File) -> std::io::Result<bool> {
    use std::os::unix::io::AsRawFd;
    // SAFETY: the descriptor is open for the lifetime of `file`, which outlives the call;
    // flock takes no pointers.
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
        Ok(false)
    } else {
        Err(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bks-outdir-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn files(v: &str) -> Vec<(String, Vec<u8>)> {
        vec![
            ("summary.json".into(), v.as_bytes().to_vec()),
            ("report.md".into(), b"# r".to_vec()),
        ]
    }

    #[test]
    fn new_then_replace_keeps_only_the_new_report() {
        let base = tmp("replace");
        let out = base.join("rep");
        OutDir::prepare(&out).unwrap().commit(&files("1")).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "1"
        );
        assert!(out.join(MARKER).is_file());
        OutDir::prepare(&out).unwrap().commit(&files("2")).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "2"
        );
        let left: Vec<_> = std::fs::read_dir(&base).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "no staging left: {left:?}");
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn refuses_files_foreign_dirs_symlinks_and_foreign_files_in_a_report() {
        let base = tmp("refuse");
        let f = base.join("file");
        std::fs::write(&f, "precious").unwrap();
        assert!(OutDir::prepare(&f)
            .unwrap_err()
            .to_string()
            .contains("not a directory"));
        let d = base.join("dir");
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("notes"), "mine").unwrap();
        assert!(OutDir::prepare(&d)
            .unwrap_err()
            .to_string()
            .contains("not a bks report"));
        let l = base.join("link");
        std::os::unix::fs::symlink(&d, &l).unwrap();
        assert!(OutDir::prepare(&l)
            .unwrap_err()
            .to_string()
            .contains("symbolic link"));
        let r = base.join("rep");
        OutDir::prepare(&r).unwrap().commit(&files("1")).unwrap();
        std::fs::write(r.join("my.txt"), "mine").unwrap();
        let e = OutDir::prepare(&r).unwrap_err().to_string();
        assert!(e.contains("holds `my.txt`"), "{e}");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "precious");
        assert_eq!(std::fs::read_to_string(d.join("notes")).unwrap(), "mine");
        assert_eq!(std::fs::read_to_string(r.join("my.txt")).unwrap(), "mine");
        // No staging left behind by the refusals.
        let stray = std::fs::read_dir(&base)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains("staging"))
            .count();
        assert_eq!(stray, 0);
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn stale_staging_of_dead_processes_is_removed() {
        let base = tmp("stale");
        // pid 4194304 is above the kernel's pid_max ceiling: never alive.
        let dead = base.join(".rep.bks-staging-4194304");
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join("summary.json"), "x").unwrap();
        let legacy = base.join("rep.tmp-4194304");
        std::fs::create_dir(&legacy).unwrap();
        std::fs::write(legacy.join("summary.json"), "x").unwrap();
        let not_ours = base.join("rep.tmp-4194305");
        std::fs::create_dir(&not_ours).unwrap(); // no summary.json: not a report, kept
        let live = base.join(format!(".rep.bks-staging-{}", 1)); // pid 1 is alive
        std::fs::create_dir(&live).unwrap();
        let o = OutDir::prepare(&base.join("rep")).unwrap();
        assert!(!dead.exists() && !legacy.exists());
        assert!(not_ours.exists() && live.exists());
        drop(o);
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn unwritable_parent_is_found_before_anything_runs() {
        let e = OutDir::prepare(Path::new("/proc/bks-report")).unwrap_err();
        assert!(e.to_string().starts_with("--out /proc/bks-report"), "{e}");
    }
}
