//! The Monte Carlo harness: runs a closure over seeds in parallel (rayon) with a progress bar
//! (indicatif) that is drawn only when stderr is a terminal — silent in CI, in pipes and in tests.
//!
//! Results come back in the order of the seeds given, whatever the scheduling, so a run is
//! deterministic as long as the closure is (seeded RNGs only).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;

/// Whether progress is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Draw on stderr if (and only if) stderr is a terminal.
    Auto,
    /// Never draw.
    Hidden,
}

/// A progress bar of `len` units labelled `label`, drawn on stderr only if `progress` is
/// [`Progress::Auto`] and stderr is a terminal (hidden otherwise: no output in pipes, CI, tests).
pub fn bar(len: usize, label: &str, progress: Progress) -> ProgressBar {
    let visible = progress == Progress::Auto && std::io::stderr().is_terminal();
    let target = if visible {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let pb = ProgressBar::with_draw_target(Some(len as u64), target);
    if let Ok(style) = ProgressStyle::with_template("{prefix:>24} [{bar:30}] {pos}/{len} {elapsed}")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_prefix(label.to_string());
    pb
}

/// Runs `f(seed)` for every seed in parallel and returns the results in seed order; the first
/// error (in seed order) is returned if any run fails.
pub fn run_seeds<T, E, F>(seeds: &[u64], label: &str, progress: Progress, f: F) -> Result<Vec<T>, E>
where
    T: Send,
    E: Send,
    F: Fn(u64) -> Result<T, E> + Sync + Send,
{
    run_jobs(seeds, label, progress, |&s| f(s))
}

/// Runs `f(job)` for every job in parallel, results in job order (the generalisation of
/// [`run_seeds`] to any list of work items, e.g. (case, controller, seed) triples).
pub fn run_jobs<J, T, E, F>(jobs: &[J], label: &str, progress: Progress, f: F) -> Result<Vec<T>, E>
where
    J: Sync,
    T: Send,
    E: Send,
    F: Fn(&J) -> Result<T, E> + Sync + Send,
{
    let pb = bar(jobs.len(), label, progress);
    let out: Vec<Result<T, E>> = jobs
        .par_iter()
        .map(|j| {
            let r = f(j);
            pb.inc(1);
            r
        })
        .collect();
    pb.finish_and_clear();
    out.into_iter().collect()
}

/// The seeds `base, base + 1, …` (n of them).
pub fn seeds(base: u64, n: usize) -> Vec<u64> {
    (0..n as u64).map(|i| base.wrapping_add(i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_seed_order() {
        let s = seeds(100, 64);
        let out: Vec<u64> =
            run_seeds(&s, "test", Progress::Hidden, |x| Ok::<_, String>(x * 2)).unwrap();
        assert_eq!(out, s.iter().map(|x| x * 2).collect::<Vec<_>>());
    }

    #[test]
    fn first_error_in_seed_order_is_returned() {
        let s = seeds(0, 20);
        let r = run_seeds(&s, "test", Progress::Auto, |x| {
            if x == 5 || x == 15 {
                Err(format!("seed {x} diverged"))
            } else {
                Ok(x)
            }
        });
        assert_eq!(r.unwrap_err(), "seed 5 diverged");
    }

    #[test]
    fn empty_seed_list_is_fine() {
        let out: Vec<u64> = run_seeds(&[], "test", Progress::Hidden, Ok::<_, ()>).unwrap();
        assert!(out.is_empty());
    }
}
