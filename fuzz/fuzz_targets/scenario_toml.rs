//! Scenario TOML files as `bks simulate --scenario` loads them: TOML parse located by span, the
//! resource bounds of `check_simulation`, the inline robot model, then `Scenario::build` (which
//! allocates the recording — after the bounds). Invariants: no panic, no abort, no unbounded
//! allocation (libFuzzer's -rss_limit_mb); every error names the file.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = std::path::Path::new("fuzz.toml");
    let lim = bks_validation::limits::Limits::new(false);
    if let Err(e) = bks_validation::cli::simulate::check_scenario_text(text, path, &lim) {
        let msg = e.to_string();
        assert!(msg.starts_with("fuzz.toml"), "{msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }
});
